#include "floc/synth/layout.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"

namespace floc::synth {
namespace {

using P = std::array<double, 2>;

double Cross(const P& o, const P& a, const P& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

bool SegmentsIntersect(const P& p1, const P& p2, const P& q1, const P& q2) {
  const double d1 = Cross(q1, q2, p1), d2 = Cross(q1, q2, p2), d3 = Cross(p1, p2, q1),
               d4 = Cross(p1, p2, q2);
  return ((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0));
}

// Distance from point p to segment ab, and the projection parameter.
double PointSegmentDistance(const P& p, const P& a, const P& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}

std::vector<P> Distinct(std::vector<P> poly) {
  if (poly.size() > 1 && poly.front() == poly.back()) poly.pop_back();
  return poly;
}

double SignedArea(const std::vector<P>& poly) {
  double a = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    const P& p = poly[i];
    const P& q = poly[(i + 1) % poly.size()];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a / 2;
}

double BoundaryDistance(const P& p, const std::vector<P>& poly) {
  double d = 1e300;
  for (size_t i = 0; i < poly.size(); ++i)
    d = std::min(d, PointSegmentDistance(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

// Even-odd rule; points on the boundary may fall either way (callers keep off it).
bool Inside(const P& p, const std::vector<P>& poly) {
  bool in = false;
  for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const P &a = poly[i], &b = poly[j];
    if ((a[1] > p[1]) != (b[1] > p[1]) &&
        p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0])
      in = !in;
  }
  return in;
}

bool StrictlyInside(const P& p, const std::vector<P>& poly) {
  return BoundaryDistance(p, poly) > 1e-6 && Inside(p, poly);
}

// Whether the interiors of two simple polygons overlap: an edge of one crosses an edge of the
// other, or a point of one's interior (a vertex, or a point just inside the middle of an edge)
// lies strictly inside the other. Neighbours that share edges or vertices do not overlap; a
// polygon inside another, or the same polygon twice, does.
bool InteriorsOverlap(const std::vector<P>& a, const std::vector<P>& b) {
  for (size_t i = 0; i < a.size(); ++i)
    for (size_t j = 0; j < b.size(); ++j)
      if (SegmentsIntersect(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
  auto probes = [](const std::vector<P>& poly) {
    std::vector<P> pts(poly.begin(), poly.end());
    const double s = SignedArea(poly) > 0 ? 1.0 : -1.0;  // counter-clockwise: inside is left
    for (size_t i = 0; i < poly.size(); ++i) {
      const P &p = poly[i], &q = poly[(i + 1) % poly.size()];
      const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
      if (len <= 0) continue;
      const double e = 1e-3;  // 1 mm inside the edge's middle
      pts.push_back({(p[0] + q[0]) / 2 - s * e * (q[1] - p[1]) / len,
                     (p[1] + q[1]) / 2 + s * e * (q[0] - p[0]) / len});
    }
    return pts;
  };
  for (const P& p : probes(a))
    if (StrictlyInside(p, b)) return true;
  for (const P& p : probes(b))
    if (StrictlyInside(p, a)) return true;
  return false;
}

// Whether segment [c, d] lies on an edge of `poly` (both ends within 1 cm of one edge).
bool OnWallOf(const P& c, const P& d, const std::vector<P>& poly) {
  for (size_t i = 0; i < poly.size(); ++i) {
    const P& a = poly[i];
    const P& b = poly[(i + 1) % poly.size()];
    if (PointSegmentDistance(c, a, b) < 0.01 && PointSegmentDistance(d, a, b) < 0.01) return true;
  }
  return false;
}

}  // namespace

const std::vector<std::string>& RoomTypes() {
  static const std::vector<std::string> types = {"bedroom",      "bathroom", "kitchen",
                                                 "living_room",  "office",   "corridor",
                                                 "meeting_room", "storage"};
  return types;
}

int RoomTypeIndex(const std::string& type) {
  const auto& t = RoomTypes();
  const auto it = std::find(t.begin(), t.end(), type);
  return it == t.end() ? -1 : static_cast<int>(it - t.begin());
}

double PolygonArea(const std::vector<P>& poly) { return std::fabs(SignedArea(poly)); }

void ValidateLayout(const Layout& L, const std::string& src) {
  if (!(L.wall_thickness_m > 0 && L.wall_thickness_m < 2)) {
    throw Error(
        fmt::format("{}: wall_thickness_m must be in (0, 2) m (got {})", src, L.wall_thickness_m));
  }
  if (!(L.ceiling_height_m > 1 && L.ceiling_height_m < 20)) {
    throw Error(
        fmt::format("{}: ceiling_height_m must be in (1, 20) m (got {})", src, L.ceiling_height_m));
  }
  if (L.rooms.empty()) throw Error(fmt::format("{}: the layout has no rooms", src));
  std::set<int> ids;
  std::vector<std::vector<P>> polys;  // each room's distinct vertices
  polys.reserve(L.rooms.size());
  for (const Room& r : L.rooms) {
    const std::string who = fmt::format("{}: room {} ({})", src, r.id, r.type);
    if (!ids.insert(r.id).second) throw Error(fmt::format("{}: duplicate room id {}", src, r.id));
    if (RoomTypeIndex(r.type) < 0) {
      throw Error(fmt::format("{}: unknown room type '{}' (known: {})", who, r.type,
                              fmt::join(RoomTypes(), ", ")));
    }
    for (const P& p : r.polygon) {
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
        throw Error(who + ": a vertex is not finite");
    }
    const auto& poly = polys.emplace_back(Distinct(r.polygon));
    std::set<P> unique(poly.begin(), poly.end());
    if (unique.size() < 3) throw Error(who + ": the room is open (fewer than 3 distinct vertices)");
    if (PolygonArea(poly) < 1e-4) throw Error(who + ": the room encloses no area");
    const size_t n = poly.size();
    for (size_t i = 0; i < n; ++i) {
      for (size_t j = i + 1; j < n; ++j) {
        if (j == i + 1 || (i == 0 && j == n - 1)) continue;  // neighbouring edges share a vertex
        if (SegmentsIntersect(poly[i], poly[(i + 1) % n], poly[j], poly[(j + 1) % n])) {
          throw Error(
              fmt::format("{}: the polygon intersects itself (edges {} and {})", who, i, j));
        }
      }
    }
  }
  auto who = [&](size_t k) { return fmt::format("room {} ({})", L.rooms[k].id, L.rooms[k].type); };
  for (size_t i = 0; i < polys.size(); ++i) {
    for (size_t j = i + 1; j < polys.size(); ++j) {
      if (InteriorsOverlap(polys[i], polys[j])) {
        throw Error(fmt::format(
            "{}: {} and {} overlap (a room inside another, or the same room twice); rooms may "
            "share walls but not floor",
            src, who(i), who(j)));
      }
    }
  }
  // Rooms connect through doors: a door joins every room on whose wall it lies.
  std::vector<int> component(L.rooms.size());
  for (size_t k = 0; k < component.size(); ++k) component[k] = static_cast<int>(k);
  std::function<int(int)> find = [&](int k) {
    return component[k] == k ? k : component[k] = find(component[k]);
  };
  for (size_t d = 0; d < L.doors.size(); ++d) {
    const Door& door = L.doors[d];
    if (!std::isfinite(door.a[0]) || !std::isfinite(door.a[1]) || !std::isfinite(door.b[0]) ||
        !std::isfinite(door.b[1])) {
      throw Error(fmt::format("{}: door {}: a coordinate is not finite", src, d));
    }
    if (std::hypot(door.b[0] - door.a[0], door.b[1] - door.a[1]) < 0.3) {
      throw Error(fmt::format("{}: door {} is narrower than 0.3 m", src, d));
    }
    int first = -1;
    for (size_t k = 0; k < polys.size(); ++k) {
      if (!OnWallOf(door.a, door.b, polys[k])) continue;
      if (first < 0) {
        first = static_cast<int>(k);
      } else {
        component[find(static_cast<int>(k))] = find(first);
      }
    }
    if (first < 0) {
      throw Error(
          fmt::format("{}: door {} ({:.2f}, {:.2f})-({:.2f}, {:.2f}) does not lie on any wall", src,
                      d, door.a[0], door.a[1], door.b[0], door.b[1]));
    }
  }
  for (size_t k = 1; k < component.size(); ++k) {
    if (find(static_cast<int>(k)) != find(0)) {
      throw Error(fmt::format(
          "{}: {} cannot be reached from {}: no chain of doors connects them (a door is a "
          "segment on a wall both rooms share)",
          src, who(k), who(0)));
    }
  }
}

std::string LayoutToJson(const Layout& L) {
  nlohmann::json j;
  j["format"] = "floc-layout-1";
  j["name"] = L.name;
  j["wall_thickness_m"] = L.wall_thickness_m;
  j["ceiling_height_m"] = L.ceiling_height_m;
  j["rooms"] = nlohmann::json::array();
  for (const Room& r : L.rooms)
    j["rooms"].push_back({{"id", r.id}, {"type", r.type}, {"polygon", r.polygon}});
  j["doors"] = nlohmann::json::array();
  for (const Door& d : L.doors) j["doors"].push_back({{"a", d.a}, {"b", d.b}});
  return j.dump(1) + "\n";
}

Layout LayoutFromJson(const std::string& text, const std::string& src) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: invalid JSON: {}", src, e.what()));
  }
  Layout L;
  try {
    static const std::set<std::string> known = {"format",           "name",  "wall_thickness_m",
                                                "ceiling_height_m", "rooms", "doors"};
    for (const auto& [k, v] : j.items()) {
      if (!known.count(k)) throw Error(fmt::format("{}: unknown key '{}'", src, k));
    }
    if (j.value("format", "") != "floc-layout-1") {
      throw Error(fmt::format("{}: 'format' must be \"floc-layout-1\"", src));
    }
    L.name = j.value("name", L.name);
    L.wall_thickness_m = j.value("wall_thickness_m", L.wall_thickness_m);
    L.ceiling_height_m = j.value("ceiling_height_m", L.ceiling_height_m);
    if (!j.contains("rooms") || !j.at("rooms").is_array())
      throw Error(fmt::format("{}: missing field 'rooms' (a list of rooms)", src));
    size_t index = 0;
    for (const auto& r : j.at("rooms")) {
      // The room as a message names it: its position, and its id and type where they parse.
      std::string who = fmt::format("{}: rooms[{}]", src, index++);
      if (!r.is_object()) throw Error(who + ": a room must be an object");
      if (r.contains("id") && r.at("id").is_number_integer())
        who += fmt::format(" (id {})", r.at("id").get<int>());
      for (const auto& [k, v] : r.items()) {
        if (k != "id" && k != "type" && k != "polygon") {
          throw Error(fmt::format("{}: unknown key '{}'{}", who, k,
                                  DidYouMean(k, {"id", "type", "polygon"})));
        }
      }
      for (const char* field : {"id", "type", "polygon"}) {
        if (!r.contains(field)) throw Error(fmt::format("{}: missing field '{}'", who, field));
      }
      Room room;
      try {
        room.id = r.at("id").get<int>();
        room.type = r.at("type").get<std::string>();
        room.polygon = r.at("polygon").get<std::vector<P>>();
      } catch (const nlohmann::json::exception&) {
        throw Error(who +
                    ": 'id' must be an integer, 'type' a string and 'polygon' a list of "
                    "[x, y] pairs");
      }
      L.rooms.push_back(std::move(room));
    }
    if (j.contains("doors")) {
      index = 0;
      for (const auto& d : j.at("doors")) {
        const std::string who = fmt::format("{}: doors[{}]", src, index++);
        if (!d.is_object() || !d.contains("a") || !d.contains("b"))
          throw Error(who + ": a door needs fields 'a' and 'b' ([x, y] ends on a wall)");
        for (const auto& [k, v] : d.items()) {
          if (k != "a" && k != "b") throw Error(fmt::format("{}: unknown key '{}'", who, k));
        }
        try {
          L.doors.push_back({d.at("a").get<P>(), d.at("b").get<P>()});
        } catch (const nlohmann::json::exception&) {
          throw Error(who + ": 'a' and 'b' must be [x, y] pairs");
        }
      }
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(fmt::format("{}: malformed layout: {}", src, e.what()));
  }
  ValidateLayout(L, src);
  return L;
}

Layout LoadLayout(const std::string& path) { return LayoutFromJson(ReadFile(path), path); }

void SaveLayout(const std::string& path, const Layout& L) {
  WriteFileAtomic(path, LayoutToJson(L));
}

std::array<double, 4> LayoutBounds(const Layout& L) {
  std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
  for (const Room& r : L.rooms)
    for (const P& p : r.polygon) {
      b[0] = std::min(b[0], p[0]);
      b[1] = std::min(b[1], p[1]);
      b[2] = std::max(b[2], p[0]);
      b[3] = std::max(b[3], p[1]);
    }
  return b;
}

Layout CentredLayout(const Layout& L) {
  const auto b = LayoutBounds(L);
  // Shifted by whole decimetres so that walls on a 0.1 m grid stay on it.
  const double cx = std::round((b[0] + b[2]) / 2 * 10) / 10,
               cy = std::round((b[1] + b[3]) / 2 * 10) / 10;
  Layout out = L;
  for (Room& r : out.rooms)
    for (P& p : r.polygon) p = {p[0] - cx, p[1] - cy};
  for (Door& d : out.doors) {
    d.a = {d.a[0] - cx, d.a[1] - cy};
    d.b = {d.b[0] - cx, d.b[1] - cy};
  }
  return out;
}

int RoomAt(const Layout& L, double x, double y) {
  for (size_t k = 0; k < L.rooms.size(); ++k) {
    const auto poly = Distinct(L.rooms[k].polygon);
    bool inside = false;
    for (size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
      const P& a = poly[i];
      const P& b = poly[j];
      if ((a[1] > y) != (b[1] > y) && x < (b[0] - a[0]) * (y - a[1]) / (b[1] - a[1]) + a[0])
        inside = !inside;
    }
    if (inside) return static_cast<int>(k);
  }
  return -1;
}

}  // namespace floc::synth
