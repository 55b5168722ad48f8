#include "floc/data/rooms.h"

#include <fmt/format.h>

#include <set>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/s3d_rooms.h"

namespace floc::data {

bool HasRoomRaster(const std::string& dir) {
  return FileExists(dir + "/rooms.png") || FileExists(dir + "/annotation_3d.json");
}

namespace {

std::map<int, std::string> LoadRoomNames(const std::string& path) {
  if (!FileExists(path)) {
    throw Error(fmt::format("{}: no such file (the id -> room type table of rooms.png)", path));
  }
  const ConfigNode root = ConfigNode::LoadFile(path);
  const ConfigNode types = root.Child("types");
  root.Finish();
  if (!types.node().IsMap() || types.node().size() == 0)
    throw Error(fmt::format("{}: 'types' must map room-type ids 1..255 to names", path));
  std::map<int, std::string> names;
  std::set<std::string> seen;
  for (const auto& kv : types.node()) {
    const std::string key = kv.first.as<std::string>();
    const std::string where = types.Where(key);
    int id = 0;
    try {
      id = kv.first.as<int>();
    } catch (const YAML::Exception&) {
      throw Error(fmt::format("{}: '{}' is not a room-type id (1..255)", where, key));
    }
    if (id < 1 || id > 255) throw Error(fmt::format("{}: id {} outside 1..255", where, id));
    std::string name;
    if (kv.second.IsScalar()) name = kv.second.as<std::string>();
    if (name.empty()) throw Error(fmt::format("{}: the name of id {} is empty", where, id));
    if (!seen.insert(name).second)
      throw Error(fmt::format("{}: room type '{}' named twice", where, name));
    names[id] = name;
  }
  return names;
}

}  // namespace

RoomRaster LoadRoomRaster(const std::string& dir, int expected_rows, int expected_cols,
                          double resolution_m_per_px) {
  const std::string png = dir + "/rooms.png";
  if (!FileExists(png) && FileExists(dir + "/annotation_3d.json"))
    return S3dRoomRaster(dir + "/annotation_3d.json", resolution_m_per_px, expected_rows,
                         expected_cols);
  if (!FileExists(png)) {
    throw Error(fmt::format(
        "{}: no rooms.png (this needs room-labelled floorplans: one room-type id per map pixel "
        "and rooms.yaml, or a Structured3D scene's annotation_3d.json; floc synth writes them, "
        "`floc synth rooms --data DIR` adds them to a synthetic set written without)",
        dir));
  }
  RoomRaster r;
  r.source = png;
  r.names = LoadRoomNames(dir + "/rooms.yaml");
  const Image8 img = ReadPng(png);
  if (img.channels != 1)
    throw Error(fmt::format("{}: {} channels, expected one (room-type ids)", png, img.channels));
  if (expected_rows > 0 && (img.rows != expected_rows || img.cols != expected_cols)) {
    throw Error(fmt::format("{}: {} x {} pixels, but map.png has {} x {}", png, img.cols, img.rows,
                            expected_cols, expected_rows));
  }
  r.rows = img.rows;
  r.cols = img.cols;
  r.ids = img.data;
  std::set<int> unknown;
  for (const uint8_t id : r.ids)
    if (id != 0 && !r.names.count(id)) unknown.insert(id);
  if (!unknown.empty()) {
    throw Error(fmt::format("{}: id {} occurs in the image but rooms.yaml does not name it", png,
                            *unknown.begin()));
  }
  return r;
}

void SaveRoomRaster(const std::string& dir, const RoomRaster& r) {
  FLOC_CHECK(r.ids.size() == static_cast<size_t>(r.rows) * r.cols, "room raster size");
  std::string yaml = "# Room-type ids of rooms.png (0: no room).\ntypes:\n";
  for (const auto& [id, name] : r.names) yaml += fmt::format("  {}: {}\n", id, name);
  WriteFileAtomic(dir + "/rooms.yaml", yaml);
  WritePngAtomic(dir + "/rooms.png", Image8{r.rows, r.cols, 1, r.ids});
}

}  // namespace floc::data
