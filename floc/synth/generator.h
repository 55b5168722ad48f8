#pragma once
// Procedural floors: a corridor with a row of rooms on each side (apartments or offices),
// every room opening onto the corridor, some neighbours connected directly. `repetition`
// controls how ambiguous the walls alone are: at 1, every room of a row has the same size,
// the rows mirror each other and doors sit at the same place in every room; at 0 sizes and door
// positions are drawn independently.
#include <cstdint>
#include <string>

#include "floc/synth/layout.h"

namespace floc {
class ConfigNode;
}

namespace floc::synth {

struct GeneratorOptions {
  std::string kind = "mixed";         // apartment | office | mixed (drawn per floor)
  int min_rooms = 4, max_rooms = 12;  // rooms including the corridor (4..15)
  double repetition = 0.5;            // 0..1, see above
  double corridor_width_m = 1.6;
  double min_room_width_m = 2.4, max_room_width_m = 4.5;
  double min_room_depth_m = 2.8, max_room_depth_m = 4.8;
  double door_width_m = 0.9;
  double internal_door_probability = 0.3;
  double wall_thickness_m = 0.1;
  double ceiling_height_m = 2.7;
};
GeneratorOptions LoadGeneratorOptions(const ConfigNode& node);

// Deterministic for (seed, options); the result is centred on the origin and valid.
Layout GenerateLayout(uint64_t seed, const GeneratorOptions& options, const std::string& name);

}  // namespace floc::synth
