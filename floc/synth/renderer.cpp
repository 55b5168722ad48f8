#include "floc/synth/renderer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "floc/core/error.h"
#include "floc/geometry/raycast.h"

namespace floc::synth {
namespace {

inline uint32_t Hash(int32_t a, int32_t b, int32_t c = 0) {
  uint32_t h = static_cast<uint32_t>(a) * 0x8da6b343u ^ static_cast<uint32_t>(b) * 0xd8163841u ^
               static_cast<uint32_t>(c) * 0xcb1ab31fu;
  h ^= h >> 13;
  h *= 0x5bd1e995u;
  h ^= h >> 15;
  return h;
}
inline float Hash01(int32_t a, int32_t b, int32_t c = 0) {
  return (Hash(a, b, c) & 0xffffff) / 16777216.f;
}
inline int32_t Cell(double v, double s) { return static_cast<int32_t>(std::floor(v / s)); }
inline float Frac(double v, double s) { return static_cast<float>(v / s - std::floor(v / s)); }

Rgb Mix(const Rgb& a, const Rgb& b, float t) {
  return {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
}
Rgb Scale(const Rgb& a, float s) { return {a[0] * s, a[1] * s, a[2] * s}; }

// Material colour at surface coordinates (u along the surface, v up or across).
Rgb Shade(const Material& m, double u, double v) {
  const float n = 1.f + m.noise * (Hash01(Cell(u, 0.04), Cell(v, 0.04), 7) - 0.5f) * 2.f;
  switch (m.kind) {
    case MaterialKind::kPaint:
      return Scale(m.base, n);
    case MaterialKind::kTiles: {
      if (Frac(u, m.scale_m) < 0.07f || Frac(v, m.scale_m) < 0.07f) return Scale(m.alt, 0.9f);
      return Scale(m.base, n * (0.96f + 0.08f * Hash01(Cell(u, m.scale_m), Cell(v, m.scale_m), 3)));
    }
    case MaterialKind::kStripes:
      return Scale(Cell(u, m.scale_m) % 2 ? m.alt : m.base, n);
    case MaterialKind::kPanels: {
      if (v < 0.95) return Scale(m.alt, n * (Frac(u, m.scale_m) < 0.04f ? 0.7f : 1.f));
      if (v < 1.02) return Scale(m.alt, 0.75f);
      return Scale(m.base, n);
    }
    case MaterialKind::kPlanks: {
      const int32_t row = Cell(v, m.scale_m);
      const double shift = Hash01(row, 11) * 1.2;
      const int32_t plank = Cell(u + shift, 1.2);
      if (Frac(v, m.scale_m) < 0.05f || Frac(u + shift, 1.2) < 0.01f) return Scale(m.alt, 0.6f);
      return Scale(Mix(m.base, m.alt, Hash01(row, plank, 5)), n);
    }
    case MaterialKind::kCarpet:
      return Scale(m.base, 0.88f + 0.24f * Hash01(Cell(u, 0.015), Cell(v, 0.015), 9));
    case MaterialKind::kChecker:
      return Scale((Cell(u, m.scale_m) + Cell(v, m.scale_m)) & 1 ? m.alt : m.base, n);
  }
  return m.base;
}

const RoomStyle& StyleOf(const Scene& s, int room) {
  static const RoomStyle fallback;
  return room >= 0 && room < static_cast<int>(s.styles.size()) ? s.styles[room] : fallback;
}

// One 2-D ray from the camera: the first wall and the furniture boxes it crosses before it.
struct RayHits {
  double wall_t = 1e9;  // horizontal distance to the wall, metres
  double wall_x = 0, wall_y = 0;
  bool wall_normal_x = true;  // wall plane perpendicular to x
  int wall_room = -1;
  struct BoxHit {
    double t_in, t_out;
    int box;
    bool normal_x;
  };
  std::vector<BoxHit> boxes;
};

void CastHorizontal(const Scene& s, double x, double y, double angle, double max_m, RayHits* h) {
  const auto& fp = s.floorplan;
  const double res = fp.resolution_m_per_px();
  geometry::GridView g{fp.values().data(), fp.rows(), fp.cols(), fp.cols()};
  const double row = fp.WorldToRow(y), col = fp.WorldToCol(x);
  const double px = geometry::CastRayPx(g, row, col, angle, max_m / res);
  const double c = std::cos(angle), sn = std::sin(angle);
  h->wall_t = px * res;
  const double hr = row + sn * px, hc = col + c * px;
  h->wall_x = fp.ColToWorld(hc);
  h->wall_y = fp.RowToWorld(hr);
  h->wall_normal_x = std::fabs(hc - std::round(hc)) < std::fabs(hr - std::round(hr));
  // The room of the wall: the pixel just before the hit, on the camera side.
  const double back = std::min(px, 2.0);
  h->wall_room = s.RoomAtPixel(static_cast<int>(std::floor(hr - sn * back)),
                               static_cast<int>(std::floor(hc - c * back)));
  h->boxes.clear();
  for (size_t i = 0; i < s.boxes.size(); ++i) {
    const Box& b = s.boxes[i];
    // Slab test against the footprint.
    double t0 = -1e9, t1 = 1e9;
    bool nx = true;
    if (std::fabs(c) < 1e-12) {
      if (x < b.x0 || x > b.x1) continue;
    } else {
      double a0 = (b.x0 - x) / c, a1 = (b.x1 - x) / c;
      if (a0 > a1) std::swap(a0, a1);
      t0 = a0;
      t1 = a1;
    }
    if (std::fabs(sn) < 1e-12) {
      if (y < b.y0 || y > b.y1) continue;
    } else {
      double a0 = (b.y0 - y) / sn, a1 = (b.y1 - y) / sn;
      if (a0 > a1) std::swap(a0, a1);
      if (a0 > t0) {
        t0 = a0;
        nx = false;
      }
      t1 = std::min(t1, a1);
    }
    if (t0 > t1 || t1 <= 0 || t0 >= h->wall_t || t0 < 0)
      continue;  // missed, behind, or camera inside
    h->boxes.push_back({t0, t1, static_cast<int>(i), nx});
  }
}

// What a pixel's ray hits: the horizontal distance to it and its class id.
struct SurfaceHit {
  double t = 1e18;
  uint8_t cls = 0;
};

// Colour seen along the 3-D ray whose horizontal part is (angle, hits) and which rises `slope`
// metres per horizontal metre from the camera at height cam_z; `hit` gets what it sees.
Rgb ShadeRay(const Scene& s, double x, double y, double angle, const RayHits& h, double slope,
             double cam_z, SurfaceHit* hit) {
  const double ceil_z = s.layout.ceiling_height_m;
  const double c = std::cos(angle), sn = std::sin(angle);
  // Light from a fixed direction; walls facing it are brighter.
  const double lx = 0.6, ly = 0.8;
  double best_t = 1e18;
  Rgb colour{0.f, 0.f, 0.f};
  int room = -1;
  uint8_t cls = 0;
  // Walls (full height).
  const double zw = cam_z + h.wall_t * slope;
  if (zw >= 0 && zw <= ceil_z) {
    best_t = h.wall_t;
    room = h.wall_room;
    cls = 1;
    const RoomStyle& st = StyleOf(s, room);
    const double u = h.wall_normal_x ? h.wall_y : h.wall_x;
    const float diffuse = static_cast<float>(0.62 + 0.38 * std::fabs(h.wall_normal_x ? lx : ly));
    colour = Scale(Shade(st.wall, u, zw), diffuse);
  } else if (slope < 0) {
    best_t = -cam_z / slope;
    const double fx = x + c * best_t, fy = y + sn * best_t;
    room = s.RoomAtWorld(fx, fy);
    colour = Scale(Shade(StyleOf(s, room).floor, fx, fy), 0.85f);
    cls = 2;
  } else if (slope > 0) {
    best_t = (ceil_z - cam_z) / slope;
    const double fx = x + c * best_t, fy = y + sn * best_t;
    room = s.RoomAtWorld(fx, fy);
    cls = 3;
    const float lamp = 0.9f + 0.1f * static_cast<float>(std::cos(fx * 2.0) * std::cos(fy * 2.0));
    colour = Scale(StyleOf(s, room).ceiling, lamp);
  }
  for (const auto& bh : h.boxes) {
    if (bh.t_in >= best_t) continue;
    const Box& b = s.boxes[bh.box];
    const double z_in = cam_z + bh.t_in * slope;
    double t_hit = -1;
    Rgb col = b.colour;
    if (z_in >= b.z0 && z_in <= b.z1) {
      t_hit = bh.t_in;
      col = Scale(col, static_cast<float>(0.6 + 0.4 * std::fabs(bh.normal_x ? lx : ly)));
      // A darker band marks drawers / cushions so that boxes are not flat.
      if (std::fabs(z_in - (b.z0 + b.z1) / 2) < 0.02) col = Scale(col, 0.7f);
    } else if (slope < 0 && z_in > b.z1) {
      const double tt = (b.z1 - cam_z) / slope;
      if (tt <= bh.t_out) t_hit = tt;
    } else if (slope > 0 && z_in < b.z0) {
      const double tt = (b.z0 - cam_z) / slope;
      if (tt <= bh.t_out) {
        t_hit = tt;
        col = Scale(col, 0.55f);
      }
    }
    if (t_hit >= 0 && t_hit < best_t) {
      best_t = t_hit;
      colour = col;
      room = b.room;
      cls = hit ? SurfaceClassId(b.kind) : 0;
    }
  }
  if (hit) *hit = {best_t, cls};
  const RoomStyle& st = StyleOf(s, room);
  const float fog = static_cast<float>(1.0 / (1.0 + 0.03 * best_t));
  return {colour[0] * st.tint[0] * fog, colour[1] * st.tint[1] * fog, colour[2] * st.tint[2] * fog};
}

struct Noise {
  uint64_t state;
  // Irwin-Hall approximation of a unit Gaussian: fast and deterministic.
  float Next() {
    float acc = 0;
    for (int i = 0; i < 4; ++i) {
      state ^= state << 13;
      state ^= state >> 7;
      state ^= state << 17;
      acc += (state & 0xffff) / 65536.f;
    }
    return (acc - 2.f) * 1.7320508f;
  }
};

}  // namespace

const std::vector<std::string>& SurfaceClassNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n = {"none", "wall", "floor", "ceiling"};
    for (const std::string& k : FurnitureKinds()) n.push_back(k);
    return n;
  }();
  return names;
}

uint8_t SurfaceClassId(const std::string& name) {
  const auto& n = SurfaceClassNames();
  const auto it = std::find(n.begin(), n.end(), name);
  if (it == n.end()) throw Error(fmt::format("render: '{}' is not a surface class", name));
  return static_cast<uint8_t>(it - n.begin());
}

double FwFromFovDeg(double fov_deg) { return 1.0 / (2.0 * std::tan(fov_deg / 2.0 * M_PI / 180.0)); }

Image8 Render(const Scene& s, const geometry::Pose2& pose, const CameraModel& cam,
              const RenderOptions& opt, RenderTargets* targets) {
  if (cam.width < 1 || cam.height < 1 || !(cam.f_w > 0))
    throw Error("render: camera needs a positive size and F_W");
  Image8 img;
  img.rows = cam.height;
  img.cols = cam.width;
  img.channels = 3;
  img.data.resize(static_cast<size_t>(cam.width) * cam.height * 3);
  const double f = cam.f_w * cam.width, cx = (cam.width - 1) / 2.0, cy = (cam.height - 1) / 2.0;
  const double max_m = 60.0;
  Noise noise{opt.seed * 0x9E3779B97F4A7C15ULL + 0x1234567ULL};
  auto put = [&](int u, int v, const Rgb& c) {
    uint8_t* p = &img.data[(static_cast<size_t>(v) * cam.width + u) * 3];
    for (int k = 0; k < 3; ++k) {
      float val = c[2 - k] * 255.f;  // BGR
      if (opt.noise_sigma > 0) val += static_cast<float>(opt.noise_sigma) * noise.Next();
      p[k] = static_cast<uint8_t>(std::clamp(val + 0.5f, 0.f, 255.f));
    }
  };
  if (targets) {
    targets->rows = cam.height;
    targets->cols = cam.width;
    targets->depth_mm.assign(static_cast<size_t>(cam.width) * cam.height, 0);
    targets->classes.assign(static_cast<size_t>(cam.width) * cam.height, 0);
  }
  // The pixel's depth along the optical axis: the hit's horizontal distance over the horizontal
  // length of the ray's direction with unit forward component.
  SurfaceHit hit;
  auto record = [&](int u, int v, double hlen) {
    if (!targets) return;
    const size_t i = static_cast<size_t>(v) * cam.width + u;
    const double mm = hit.t / hlen * 1000.0;
    targets->depth_mm[i] = mm < 65535.5 ? static_cast<uint16_t>(std::lround(mm)) : 0;
    targets->classes[i] = hit.cls;
  };
  SurfaceHit* want = targets ? &hit : nullptr;
  RayHits hits;
  if (cam.pitch_rad == 0.0 && cam.roll_rad == 0.0) {
    for (int u = 0; u < cam.width; ++u) {
      const double left = (cx - u) / f;  // lateral offset per unit forward
      const double angle = pose.yaw_rad + std::atan(left);
      const double k = std::sqrt(1.0 + left * left);  // horizontal length per unit forward
      CastHorizontal(s, pose.x_m, pose.y_m, angle, max_m, &hits);
      for (int v = 0; v < cam.height; ++v) {
        const double slope = (cy - v) / f / k;
        put(u, v, ShadeRay(s, pose.x_m, pose.y_m, angle, hits, slope, cam.height_m, want));
        record(u, v, k);
      }
    }
    return img;
  }
  // General camera: rotate each pixel's ray (forward x, left y, up z) by pitch then roll.
  const double cp = std::cos(cam.pitch_rad), sp = std::sin(cam.pitch_rad);
  const double cr = std::cos(cam.roll_rad), sr = std::sin(cam.roll_rad);
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      double dx = 1.0, dy = (cx - u) / f, dz = (cy - v) / f;
      // roll about the forward axis
      const double ry = cr * dy - sr * dz, rz = sr * dy + cr * dz;
      dy = ry;
      dz = rz;
      // pitch about the left axis
      const double px = cp * dx - sp * dz, pz = sp * dx + cp * dz;
      dx = px;
      dz = pz;
      const double hlen = std::hypot(dx, dy);
      const double angle = pose.yaw_rad + std::atan2(dy, dx);
      CastHorizontal(s, pose.x_m, pose.y_m, angle, max_m, &hits);
      put(u, v, ShadeRay(s, pose.x_m, pose.y_m, angle, hits, dz / hlen, cam.height_m, want));
      record(u, v, hlen);
    }
  }
  return img;
}

}  // namespace floc::synth
