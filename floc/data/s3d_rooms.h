#pragma once
// Room-type rasters from Structured3D's own annotation: a scene prepared by F3Loc's helper scripts
// keeps annotation_3d.json beside map.png, and map.png is drawn from that file's floor polygons
// (viewmap_s3d.py). This reader draws the same polygons filled with their room type, on the same
// pixel grid, so that a Structured3D set reads as room-labelled without a rooms.png.
//
// The file's parts used here (see Structured3D's data_organization.md):
//   junctions[j].coordinate        [x, y, z] in millimetres
//   planes[p].type                 "floor", "ceiling" or "wall"
//   semantics[s].type, .planeID    a room type, "door", "window" or "outwall"; its planes
//   planeLineMatrix[p][l]          1 iff line l lies on plane p
//   lineJunctionMatrix[l][j]       1 iff junction j is an end of line l
// A semantic's floor planes are its polygons (the first closed loop of their lines' junctions).
// The grid is viewmap_s3d.py's: the bounds of every polygon except windows, widened outwards to
// multiples of 0.5 m, at the map's resolution, x along columns and y along rows.
#include <string>
#include <vector>

#include "floc/data/rooms.h"

namespace floc::data {

// Structured3D's room types in the order of their ids (1..15); "undefined" rooms read as 0 (no
// label), doors as 0 (a door opening), windows and outer walls are not drawn. Spaces become
// underscores ("living room" -> living_room), as the synthetic sets name their types.
const std::vector<std::string>& S3dRoomTypes();

// The raster of `json_path`'s rooms at `resolution_m_per_px`. Throws floc::Error naming the file
// and the entry: malformed JSON, a missing or mistyped field, an index out of range, a line
// without exactly two junctions, a floor plane whose lines do not close, an unknown semantic
// type, and a grid of another size than map_rows x map_cols (a map.png that was not drawn from
// this file; 0 skips that check).
RoomRaster S3dRoomRaster(const std::string& json_path, double resolution_m_per_px, int map_rows = 0,
                         int map_cols = 0);

}  // namespace floc::data
