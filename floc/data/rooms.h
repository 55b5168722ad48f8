#pragma once
// Room-labelled floorplans: a scene may carry rooms.png beside map.png, one 8-bit room-type id
// per map pixel (0: no room: walls, outside, unlabelled), and rooms.yaml, the id -> name table:
//
//   # Room-type ids of rooms.png (0: no room).
//   types:
//     1: bedroom
//     2: bathroom
//
// `floc synth` writes both for every scene (the layouts know each room's type); a Structured3D
// scene without them is read from its own annotation_3d.json (s3d_rooms.h). A set with neither
// reads as before, and only what needs room types (the room prior) asks for them.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace floc::data {

struct RoomRaster {
  int rows = 0, cols = 0;
  std::vector<uint8_t> ids;          // [rows, cols]
  std::map<int, std::string> names;  // id (1..255) -> type name
  std::string source;                // the rooms.png read, for messages
  // The id at a map pixel; 0 outside the raster.
  int IdAt(int row, int col) const {
    if (row < 0 || col < 0 || row >= rows || col >= cols) return 0;
    return ids[static_cast<size_t>(row) * cols + col];
  }
  // One past the largest id that occurs in the table (the size of a probability vector over
  // the ids).
  int NumIds() const { return names.empty() ? 1 : names.rbegin()->first + 1; }
};

// rooms.png, or annotation_3d.json (a Structured3D scene's own room annotation).
bool HasRoomRaster(const std::string& scene_dir);
// rooms.png and rooms.yaml of a scene folder; without rooms.png, the scene's annotation_3d.json
// drawn on the map's grid at resolution_m_per_px (S3dRoomRaster). Throws naming the file: a
// missing file (with what writes it), a malformed table (ids outside 1..255, empty or repeated
// names, unknown keys), a multi-channel image, an id in the image that the table does not name,
// or a size other than expected_rows x expected_cols (the map's; 0 skips the check).
RoomRaster LoadRoomRaster(const std::string& scene_dir, int expected_rows = 0,
                          int expected_cols = 0, double resolution_m_per_px = 0.02);
// Writes both files atomically.
void SaveRoomRaster(const std::string& scene_dir, const RoomRaster& raster);

}  // namespace floc::data
