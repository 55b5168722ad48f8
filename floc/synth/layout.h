#pragma once
// Layout: the documented JSON description of a floor (metres, world frame).
//
//   {
//     "format": "floc-layout-1",
//     "name": "apt_0003",
//     "wall_thickness_m": 0.1,
//     "ceiling_height_m": 2.7,
//     "rooms": [ {"id": 0, "type": "corridor", "polygon": [[x, y], ...]}, ... ],
//     "doors": [ {"a": [x, y], "b": [x, y]}, ... ]
//   }
//
// Fields: `format` and `rooms` are required; `name` (default "layout"), `wall_thickness_m`
// (0.1), `ceiling_height_m` (2.7) and `doors` (none) are optional. Each room needs `id` (unique
// integer), `type` (one of RoomTypes(): bedroom, bathroom, kitchen, living_room, office,
// corridor, meeting_room, storage) and `polygon` (at least 3 distinct [x, y] vertices in
// metres). Coordinates are the map's: x grows along map.png's columns (to the right), y along
// its rows (downwards), and rendering centres the layout's bounds on the map's centre.
//
// Every room edge is a wall (shared edges of neighbouring rooms are one wall). A door is a
// segment lying on a wall; it is cut through the wall's full thickness. Rooms connect only
// through doors: every room must be reachable from every other. Rooms may share edges but not
// overlap, nest or repeat. Polygons are closed implicitly (a repeated first vertex at the end
// is accepted).
#include <array>
#include <string>
#include <vector>

namespace floc::synth {

// Known room types; a layout naming another type is rejected.
const std::vector<std::string>& RoomTypes();
int RoomTypeIndex(const std::string& type);  // -1 when unknown

struct Room {
  int id = 0;
  std::string type;
  std::vector<std::array<double, 2>> polygon;  // metres
};

struct Door {
  std::array<double, 2> a{}, b{};
};

struct Layout {
  std::string name = "layout";
  double wall_thickness_m = 0.1;
  double ceiling_height_m = 2.7;
  std::vector<Room> rooms;
  std::vector<Door> doors;
};

// Throws floc::Error naming the room or door and what is wrong: fewer than 3 distinct
// vertices (an open room), zero area, self-intersection, unknown type, duplicate id, two rooms
// that overlap (one inside the other, or the same room twice), a door not on any wall, a room
// that no door connects to the others, non-finite numbers.
void ValidateLayout(const Layout& layout, const std::string& source);

std::string LayoutToJson(const Layout& layout);
// Parses and validates; `source` names the file in messages.
Layout LayoutFromJson(const std::string& text, const std::string& source);
Layout LoadLayout(const std::string& path);
void SaveLayout(const std::string& path, const Layout& layout);

// Axis-aligned bounds of every polygon: {min_x, min_y, max_x, max_y}.
std::array<double, 4> LayoutBounds(const Layout& layout);
// The same layout moved so that its bounds are centred on the origin (map images put the world
// origin at their centre).
Layout CentredLayout(const Layout& layout);
// Index of the room containing (x, y), or -1.
int RoomAt(const Layout& layout, double x, double y);
double PolygonArea(const std::vector<std::array<double, 2>>& polygon);

}  // namespace floc::synth
