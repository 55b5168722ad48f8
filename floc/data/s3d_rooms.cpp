#include "floc/data/s3d_rooms.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "floc/core/error.h"
#include "floc/core/file_io.h"

namespace floc::data {

const std::vector<std::string>& S3dRoomTypes() {
  static const std::vector<std::string> types = {
      "living_room", "kitchen",      "bedroom", "bathroom", "balcony",
      "corridor",    "dining_room",  "study",   "studio",   "store_room",
      "garden",      "laundry_room", "office",  "basement", "garage"};
  return types;
}

namespace {

using nlohmann::json;

struct Polygon {
  std::string type;                         // the semantic's type, as in the file
  std::vector<std::array<double, 2>> xy_m;  // vertices in metres
};

// Structured3D's name with spaces as underscores.
std::string TypeName(const std::string& s3d_type) {
  std::string name = s3d_type;
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

class Reader {
 public:
  Reader(const std::string& path, json root) : path_(path), root_(std::move(root)) {}

  const json& Array(const json& parent, const std::string& key, const std::string& where) const {
    if (!parent.is_object() || !parent.contains(key))
      throw Error(fmt::format("{}: {} has no '{}'", path_, where, key));
    const json& a = parent.at(key);
    if (!a.is_array()) throw Error(fmt::format("{}: {}.{} is not an array", path_, where, key));
    return a;
  }
  std::string String(const json& parent, const std::string& key, const std::string& where) const {
    if (!parent.is_object() || !parent.contains(key) || !parent.at(key).is_string())
      throw Error(fmt::format("{}: {} has no string '{}'", path_, where, key));
    return parent.at(key).get<std::string>();
  }
  // Index into an array of `size`, read from an integer JSON value.
  size_t Index(const json& v, size_t size, const std::string& where) const {
    if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<uint64_t>() >= size) {
      throw Error(
          fmt::format("{}: {} = {} is not an index below {}", path_, where, v.dump(), size));
    }
    return v.get<size_t>();
  }
  // The columns holding a non-zero entry of a 0/1 matrix row.
  std::vector<size_t> NonZero(const json& row, size_t size, const std::string& where) const {
    if (!row.is_array() || row.size() != size) {
      throw Error(fmt::format("{}: {} is not a row of {} entries", path_, where, size));
    }
    std::vector<size_t> cols;
    for (size_t i = 0; i < row.size(); ++i) {
      if (!row[i].is_number())
        throw Error(fmt::format("{}: {}[{}] is not a number", path_, where, i));
      if (row[i].get<double>() != 0.0) cols.push_back(i);
    }
    return cols;
  }

  std::vector<Polygon> FloorPolygons() const {
    const json& junctions = Array(root_, "junctions", "the file");
    const json& planes = Array(root_, "planes", "the file");
    const json& semantics = Array(root_, "semantics", "the file");
    const json& plane_lines = Array(root_, "planeLineMatrix", "the file");
    const json& line_junctions = Array(root_, "lineJunctionMatrix", "the file");
    if (plane_lines.size() != planes.size()) {
      throw Error(fmt::format("{}: planeLineMatrix has {} rows for {} planes", path_,
                              plane_lines.size(), planes.size()));
    }
    const size_t n_lines = line_junctions.size();
    std::vector<std::array<double, 2>> xy(junctions.size());
    for (size_t j = 0; j < junctions.size(); ++j) {
      const std::string where = fmt::format("junctions[{}]", j);
      const json& c = Array(junctions[j], "coordinate", where);
      if (c.size() < 2 || !c[0].is_number() || !c[1].is_number() ||
          !std::isfinite(c[0].get<double>()) || !std::isfinite(c[1].get<double>())) {
        throw Error(fmt::format("{}: {}.coordinate is not a finite [x, y, z]", path_, where));
      }
      xy[j] = {c[0].get<double>() / 1000.0, c[1].get<double>() / 1000.0};  // mm -> m
    }
    std::vector<Polygon> out;
    for (size_t s = 0; s < semantics.size(); ++s) {
      const std::string where = fmt::format("semantics[{}]", s);
      const std::string type = String(semantics[s], "type", where);
      const json& ids = Array(semantics[s], "planeID", where);
      for (size_t k = 0; k < ids.size(); ++k) {
        const std::string pwhere = fmt::format("{}.planeID[{}]", where, k);
        const size_t p = Index(ids[k], planes.size(), pwhere);
        if (String(planes[p], "type", fmt::format("planes[{}]", p)) != "floor") continue;
        const std::string rwhere = fmt::format("planeLineMatrix[{}]", p);
        std::vector<std::array<size_t, 2>> edges;
        for (const size_t l : NonZero(plane_lines[p], n_lines, rwhere)) {
          const std::string lwhere = fmt::format("lineJunctionMatrix[{}]", l);
          const std::vector<size_t> ends = NonZero(line_junctions[l], junctions.size(), lwhere);
          if (ends.size() != 2) {
            throw Error(fmt::format("{}: {} marks {} junctions, a line has two", path_, lwhere,
                                    ends.size()));
          }
          edges.push_back({ends[0], ends[1]});
        }
        out.push_back({type, {}});
        for (const size_t j : FirstLoop(edges, fmt::format("{} (plane {})", where, p)))
          out.back().xy_m.push_back(xy[j]);
      }
    }
    return out;
  }

 private:
  // The first closed loop of a set of edges, walked from the first edge (as F3Loc's helper, which
  // keeps a floor plane's first polygon): junction ids in order.
  std::vector<size_t> FirstLoop(std::vector<std::array<size_t, 2>> edges,
                                const std::string& where) const {
    if (edges.size() < 3) {
      throw Error(fmt::format("{}: {}'s floor has {} lines, a polygon needs three", path_, where,
                              edges.size()));
    }
    std::vector<size_t> loop = {edges[0][0], edges[0][1]};
    edges.erase(edges.begin());
    while (true) {
      const size_t last = loop.back();
      const auto it = std::find_if(edges.begin(), edges.end(),
                                   [last](const auto& e) { return e[0] == last || e[1] == last; });
      if (it == edges.end()) {
        throw Error(
            fmt::format("{}: {}'s floor lines do not close (junction {} ends a line "
                        "that no other continues)",
                        path_, where, last));
      }
      const size_t next = (*it)[0] == last ? (*it)[1] : (*it)[0];
      edges.erase(it);
      if (next == loop.front()) return loop;
      if (std::find(loop.begin(), loop.end(), next) != loop.end()) {
        throw Error(fmt::format("{}: {}'s floor lines cross at junction {}", path_, where, next));
      }
      loop.push_back(next);
    }
  }

  std::string path_;
  json root_;
};

}  // namespace

RoomRaster S3dRoomRaster(const std::string& path, double resolution, int map_rows, int map_cols) {
  FLOC_CHECK(resolution > 0.0, "map resolution");
  json root;
  try {
    root = json::parse(ReadFile(path));
  } catch (const json::exception& e) {
    throw Error(fmt::format("{}: not valid JSON ({})", path, e.what()));
  }
  const std::vector<Polygon> polygons = Reader(path, std::move(root)).FloorPolygons();

  const std::vector<std::string>& types = S3dRoomTypes();
  RoomRaster r;
  r.source = path;
  for (size_t t = 0; t < types.size(); ++t) r.names[static_cast<int>(t) + 1] = types[t];
  // Every polygon's type must be known: a room type, undefined, door, window or outwall.
  std::vector<int> id_of(polygons.size(), 0);
  for (size_t i = 0; i < polygons.size(); ++i) {
    const std::string& t = polygons[i].type;
    if (t == "door" || t == "window" || t == "outwall" || t == "undefined") continue;
    const auto it = std::find(types.begin(), types.end(), TypeName(t));
    if (it == types.end()) {
      throw Error(
          fmt::format("{}: unknown semantic type '{}' (room types: {}; or undefined, door, "
                      "window, outwall)",
                      path, t, fmt::join(types, ", ")));
    }
    id_of[i] = static_cast<int>(it - types.begin()) + 1;
  }

  // The grid of viewmap_s3d.py: bounds of every polygon but windows, out to multiples of 0.5 m.
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-lo[0], -lo[1]};
  for (const Polygon& p : polygons) {
    if (p.type == "window") continue;
    for (const auto& v : p.xy_m) {
      for (int a = 0; a < 2; ++a) {
        lo[a] = std::min(lo[a], v[a]);
        hi[a] = std::max(hi[a], v[a]);
      }
    }
  }
  if (!std::isfinite(lo[0])) throw Error(fmt::format("{}: no floor polygon", path));
  const double scale = 1.0 / resolution;
  double origin_px[2], size_px[2];
  for (int a = 0; a < 2; ++a) {
    const double min_m = std::floor(lo[a] / 0.5) * 0.5;
    const double max_m = (std::floor(hi[a] / 0.5) + 1.0) * 0.5;
    origin_px[a] = min_m * scale;
    size_px[a] = max_m * scale - origin_px[a];
  }
  r.cols = static_cast<int>(size_px[0]);
  r.rows = static_cast<int>(size_px[1]);
  if (map_rows > 0 && (r.rows != map_rows || r.cols != map_cols)) {
    throw Error(
        fmt::format("{}: its floor polygons span {} x {} pixels at {} m/px, but map.png "
                    "has {} x {} (a map.png not drawn from this annotation?)",
                    path, r.cols, r.rows, resolution, map_cols, map_rows));
  }

  // Rooms first, then door floors cleared to 0 (openings carry no room), in file order; vertices
  // truncated to pixels as viewmap_s3d.py draws the walls.
  cv::Mat ids(r.rows, r.cols, CV_8UC1, cv::Scalar(0));
  auto fill = [&](const Polygon& p, int id) {
    std::vector<cv::Point> pts;
    for (const auto& v : p.xy_m) {
      pts.emplace_back(static_cast<int>(v[0] * scale - origin_px[0]),
                       static_cast<int>(v[1] * scale - origin_px[1]));
    }
    cv::fillPoly(ids, std::vector<std::vector<cv::Point>>{pts}, cv::Scalar(id));
  };
  for (size_t i = 0; i < polygons.size(); ++i)
    if (id_of[i] > 0) fill(polygons[i], id_of[i]);
  for (const Polygon& p : polygons)
    if (p.type == "door") fill(p, 0);
  r.ids.assign(ids.datastart, ids.dataend);
  return r;
}

}  // namespace floc::data
