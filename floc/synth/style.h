#pragma once
// The style catalogue: per room type, the materials of walls and floor, ceiling colour,
// lighting tint and furniture, each drawn with per-instance variation (colours, sizes,
// placements) so that the room type is learnable from images but not a single colour.
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace floc::synth {

using Rgb = std::array<float, 3>;  // linear RGB in [0, 1]

enum class MaterialKind { kPaint, kTiles, kStripes, kPanels, kPlanks, kCarpet, kChecker };
const char* MaterialName(MaterialKind kind);

struct Material {
  MaterialKind kind = MaterialKind::kPaint;
  Rgb base{0.8f, 0.8f, 0.8f}, alt{0.6f, 0.6f, 0.6f};
  float scale_m = 0.3f;  // tile / stripe / plank size
  float noise = 0.03f;   // amplitude of the colour noise
};

struct RoomStyle {
  Material wall, floor;
  Rgb ceiling{0.92f, 0.92f, 0.9f};
  Rgb tint{1.f, 1.f, 1.f};  // multiplies everything lit in the room
};

// An axis-aligned furniture box (metres). Boxes occlude walls in images but are not in the
// floorplan.
struct Box {
  double x0, y0, x1, y1, z0, z1;
  Rgb colour;
  int room = -1;
  std::string kind;
};

RoomStyle SampleRoomStyle(const std::string& room_type, std::mt19937_64& rng);

struct FurnitureSpec {
  std::string kind;
  double w, d, h;  // nominal size (width along the wall, depth, height)
  double z0 = 0;   // > 0 for wall-mounted items
  Rgb colour;
  int min_count, max_count;
};
const std::vector<FurnitureSpec>& FurnitureFor(const std::string& room_type);
// Every furniture kind of the catalogue, sorted (the order of the renderer's class ids).
std::vector<std::string> FurnitureKinds();

}  // namespace floc::synth
