#include "floc/synth/scene.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "floc/core/error.h"

namespace floc::synth {
namespace {

using P = std::array<double, 2>;

struct Rect {
  double x0, y0, x1, y1;
  bool Overlaps(const Rect& o, double gap) const {
    return x0 < o.x1 + gap && o.x0 < x1 + gap && y0 < o.y1 + gap && o.y0 < y1 + gap;
  }
};

cv::Point Px(const geometry::Floorplan& fp, double x, double y) {
  return {static_cast<int>(std::lround(fp.WorldToCol(x))),
          static_cast<int>(std::lround(fp.WorldToRow(y)))};
}

// A filled rectangle around segment ab: `along` extends past the ends, `across` to each side.
void FillSegment(cv::Mat& m, const geometry::Floorplan& fp, const P& a, const P& b, double along,
                 double across, int value) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], len = std::hypot(dx, dy);
  const double ux = dx / len, uy = dy / len, nx = -uy, ny = ux;
  const P a2{a[0] - ux * along, a[1] - uy * along}, b2{b[0] + ux * along, b[1] + uy * along};
  std::vector<cv::Point> poly = {Px(fp, a2[0] + nx * across, a2[1] + ny * across),
                                 Px(fp, b2[0] + nx * across, b2[1] + ny * across),
                                 Px(fp, b2[0] - nx * across, b2[1] - ny * across),
                                 Px(fp, a2[0] - nx * across, a2[1] - ny * across)};
  cv::fillConvexPoly(m, poly, cv::Scalar(value), cv::LINE_8);
}

void PlaceFurniture(Scene& s, int room_index, std::mt19937_64& rng) {
  const Room& room = s.layout.rooms[room_index];
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const P& p : room.polygon) {
    x0 = std::min(x0, p[0]);
    y0 = std::min(y0, p[1]);
    x1 = std::max(x1, p[0]);
    y1 = std::max(y1, p[1]);
  }
  const double inset = s.layout.wall_thickness_m / 2 + 0.02;
  x0 += inset;
  y0 += inset;
  x1 -= inset;
  y1 -= inset;
  // Keep doorways and a path through them free.
  std::vector<Rect> keep_free;
  for (const Door& d : s.layout.doors) {
    const double m = 0.9;
    keep_free.push_back({std::min(d.a[0], d.b[0]) - m, std::min(d.a[1], d.b[1]) - m,
                         std::max(d.a[0], d.b[0]) + m, std::max(d.a[1], d.b[1]) + m});
  }
  std::vector<Rect> placed;
  std::uniform_real_distribution<double> u01(0, 1), size(0.85, 1.15);
  std::normal_distribution<float> shade(0.f, 0.06f);
  for (const FurnitureSpec& spec : FurnitureFor(room.type)) {
    const int count = std::uniform_int_distribution<int>(spec.min_count, spec.max_count)(rng);
    for (int k = 0; k < count; ++k) {
      const double w = spec.w * size(rng), d = spec.d * size(rng), h = spec.h * size(rng);
      const bool centre = spec.kind == "table" || spec.kind == "conference_table";
      for (int attempt = 0; attempt < 40; ++attempt) {
        Rect r;
        if (centre) {
          const double cx = (x0 + x1) / 2 + (u01(rng) - 0.5) * 0.6,
                       cy = (y0 + y1) / 2 + (u01(rng) - 0.5) * 0.6;
          const bool along_x = (x1 - x0) >= (y1 - y0);
          const double hw = (along_x ? w : d) / 2, hd = (along_x ? d : w) / 2;
          r = {cx - hw, cy - hd, cx + hw, cy + hd};
        } else {
          const int side = static_cast<int>(u01(rng) * 4);  // 0: y0 wall, 1: y1, 2: x0, 3: x1
          if (side < 2) {
            const double x = x0 + u01(rng) * std::max(0.0, (x1 - x0) - w);
            r = side == 0 ? Rect{x, y0, x + w, y0 + d} : Rect{x, y1 - d, x + w, y1};
          } else {
            const double y = y0 + u01(rng) * std::max(0.0, (y1 - y0) - w);
            r = side == 2 ? Rect{x0, y, x0 + d, y + w} : Rect{x1 - d, y, x1, y + w};
          }
        }
        if (r.x0 < x0 || r.y0 < y0 || r.x1 > x1 || r.y1 > y1) continue;
        bool ok = RoomAt(s.layout, r.x0, r.y0) == room_index &&
                  RoomAt(s.layout, r.x1, r.y1) == room_index &&
                  RoomAt(s.layout, r.x0, r.y1) == room_index &&
                  RoomAt(s.layout, r.x1, r.y0) == room_index;
        for (const Rect& f : keep_free) ok = ok && !r.Overlaps(f, 0.0);
        if (spec.z0 == 0) {
          for (const Rect& p : placed) ok = ok && !r.Overlaps(p, 0.15);
        }
        // Leave the room walkable: floor furniture covers at most 45% of it.
        double covered = (r.x1 - r.x0) * (r.y1 - r.y0);
        for (const Rect& p : placed) covered += (p.x1 - p.x0) * (p.y1 - p.y0);
        ok = ok && covered < 0.45 * (x1 - x0) * (y1 - y0);
        if (!ok) continue;
        if (spec.z0 == 0) placed.push_back(r);
        Rgb c = spec.colour;
        const float g = shade(rng);
        for (float& v : c) v = std::clamp(v + g, 0.02f, 1.f);
        s.boxes.push_back({r.x0, r.y0, r.x1, r.y1, spec.z0, spec.z0 + h, c, room_index, spec.kind});
        break;
      }
    }
  }
}

}  // namespace

int Scene::RoomAtWorld(double x, double y) const {
  return RoomAtPixel(static_cast<int>(std::floor(floorplan.WorldToRow(y))),
                     static_cast<int>(std::floor(floorplan.WorldToCol(x))));
}

Scene BuildScene(const Layout& input, uint64_t seed, double res) {
  ValidateLayout(input, "scene " + input.name);
  Scene s;
  s.layout = CentredLayout(input);
  const auto b = LayoutBounds(s.layout);
  const double margin = 0.5;
  const double half_w = std::max(std::fabs(b[0]), std::fabs(b[2])) + margin;
  const double half_h = std::max(std::fabs(b[1]), std::fabs(b[3])) + margin;
  const int cols = 2 * static_cast<int>(std::ceil(half_w / res)),
            rows = 2 * static_cast<int>(std::ceil(half_h / res));
  if (static_cast<int64_t>(rows) * cols > 400000000LL) {
    throw Error(fmt::format("scene {}: {} x {} px map is too large; use a coarser resolution",
                            input.name, rows, cols));
  }
  s.floorplan = geometry::Floorplan(
      rows, cols, std::vector<uint8_t>(static_cast<size_t>(rows) * cols, 255), res);
  cv::Mat map(rows, cols, CV_8UC1, cv::Scalar(255));
  cv::Mat rooms(rows, cols, CV_16SC1, cv::Scalar(-1));
  const double t = s.layout.wall_thickness_m;
  for (size_t k = 0; k < s.layout.rooms.size(); ++k) {
    std::vector<cv::Point> poly;
    for (const P& p : s.layout.rooms[k].polygon) poly.push_back(Px(s.floorplan, p[0], p[1]));
    cv::fillPoly(rooms, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(static_cast<int>(k)));
  }
  for (const Room& r : s.layout.rooms) {
    const size_t n = r.polygon.size();
    for (size_t i = 0; i < n; ++i) {
      const P& a = r.polygon[i];
      const P& c = r.polygon[(i + 1) % n];
      if (a == c) continue;
      FillSegment(map, s.floorplan, a, c, t / 2, t / 2, 0);
    }
  }
  for (const Door& d : s.layout.doors) FillSegment(map, s.floorplan, d.a, d.b, 0.0, t, 255);
  s.floorplan =
      geometry::Floorplan(rows, cols, std::vector<uint8_t>(map.data, map.data + map.total()), res);
  s.room_px.assign(reinterpret_cast<const int16_t*>(rooms.data),
                   reinterpret_cast<const int16_t*>(rooms.data) + rooms.total());

  std::mt19937_64 rng(seed);
  for (const Room& r : s.layout.rooms) s.styles.push_back(SampleRoomStyle(r.type, rng));
  for (size_t k = 0; k < s.layout.rooms.size(); ++k) PlaceFurniture(s, static_cast<int>(k), rng);

  // Clearance from walls and floor furniture (wall-mounted items hang above a walking camera).
  cv::Mat walk = map.clone();
  for (const Box& bx : s.boxes) {
    if (bx.z0 > 0) continue;
    cv::rectangle(walk, Px(s.floorplan, bx.x0, bx.y0), Px(s.floorplan, bx.x1, bx.y1), cv::Scalar(0),
                  cv::FILLED);
  }
  // Outside the building is free in the map but no place for a camera.
  walk.setTo(0, rooms < 0);
  cv::Mat dist;
  cv::distanceTransform(walk == 255, dist, cv::DIST_L2, 5, CV_32F);
  s.clearance_m.assign(dist.begin<float>(), dist.end<float>());
  for (float& v : s.clearance_m) v *= static_cast<float>(res);
  return s;
}

}  // namespace floc::synth
