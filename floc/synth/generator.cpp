#include "floc/synth/generator.h"

#include <fmt/format.h>

#include <algorithm>
#include <random>

#include "floc/core/config.h"
#include "floc/core/error.h"

namespace floc::synth {

GeneratorOptions LoadGeneratorOptions(const ConfigNode& n) {
  GeneratorOptions o;
  o.kind = n.GetChoice("kind", o.kind, {"apartment", "office", "mixed"});
  o.min_rooms = n.GetInt("min_rooms", o.min_rooms, 4, 15);
  o.max_rooms = n.GetInt("max_rooms", o.max_rooms, 4, 15);
  if (o.max_rooms < o.min_rooms) n.Fail("max_rooms", "must be >= min_rooms");
  o.repetition = n.GetDouble("repetition", o.repetition, 0.0, 1.0);
  o.corridor_width_m = n.GetDouble("corridor_width_m", o.corridor_width_m, 0.8, 5.0);
  o.min_room_width_m = n.GetDouble("min_room_width_m", o.min_room_width_m, 1.5, 20.0);
  o.max_room_width_m =
      n.GetDouble("max_room_width_m", o.max_room_width_m, o.min_room_width_m, 20.0);
  o.min_room_depth_m = n.GetDouble("min_room_depth_m", o.min_room_depth_m, 1.5, 20.0);
  o.max_room_depth_m =
      n.GetDouble("max_room_depth_m", o.max_room_depth_m, o.min_room_depth_m, 20.0);
  o.door_width_m = n.GetDouble("door_width_m", o.door_width_m, 0.5, 2.0);
  o.internal_door_probability =
      n.GetDouble("internal_door_probability", o.internal_door_probability, 0.0, 1.0);
  o.wall_thickness_m = n.GetDouble("wall_thickness_m", o.wall_thickness_m, 0.02, 0.5);
  o.ceiling_height_m = n.GetDouble("ceiling_height_m", o.ceiling_height_m, 2.0, 6.0);
  if (o.door_width_m + 0.4 > o.min_room_width_m)
    n.Fail("door_width_m", "leaves no wall beside the door in the narrowest room");
  n.Finish();
  return o;
}

namespace {

// The side rooms' types: a floor kind's four core rooms, then draws from its mix, shuffled.
// (A uniform_real_distribution keeps no state: drawing here continues the caller's sequence.)
std::vector<std::string> RoomTypes(const std::string& kind, int side_rooms, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0, 1);
  // The four core rooms, then draws: the first type whose cumulative share exceeds r.
  const bool apartment = kind == "apartment";
  std::vector<std::string> types =
      apartment ? std::vector<std::string>{"living_room", "kitchen", "bathroom", "bedroom"}
                : std::vector<std::string>{"office", "meeting_room", "bathroom", "kitchen"};
  const std::vector<std::pair<double, const char*>> mix =
      apartment ? std::vector<std::pair<double, const char*>>{{0.5, "bedroom"},
                                                              {0.7, "bathroom"},
                                                              {0.85, "storage"},
                                                              {2.0, "living_room"}}
                : std::vector<std::pair<double, const char*>>{
                      {0.6, "office"}, {0.75, "meeting_room"}, {0.9, "storage"}, {2.0, "bathroom"}};
  while (static_cast<int>(types.size()) < side_rooms) {
    const double r = u01(rng);
    for (const auto& [share, type] : mix) {
      if (r < share) {
        types.push_back(type);
        break;
      }
    }
  }
  types.resize(side_rooms);
  std::shuffle(types.begin(), types.end(), rng);
  return types;
}

}  // namespace

Layout GenerateLayout(uint64_t seed, const GeneratorOptions& o, const std::string& name) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  auto uniform = [&](double a, double b) { return a + (b - a) * u01(rng); };
  auto chance = [&](double p) { return u01(rng) < p; };
  // Sizes snap to 0.1 m so that walls fall on whole DESDF cells, as in real floorplans.
  auto snap = [](double v) { return std::round(v * 10) / 10; };

  const std::string kind = o.kind == "mixed" ? (chance(0.5) ? "apartment" : "office") : o.kind;
  const int total = std::uniform_int_distribution<int>(o.min_rooms, o.max_rooms)(rng);
  const int side_rooms = total - 1;  // the corridor is a room too
  const int top_n = (side_rooms + 1) / 2, bottom_n = side_rooms / 2;

  const double w0 = snap(uniform(o.min_room_width_m, o.max_room_width_m));
  const double d0 = snap(uniform(o.min_room_depth_m, o.max_room_depth_m));
  auto width = [&]() {
    return chance(o.repetition) ? w0 : snap(uniform(o.min_room_width_m, o.max_room_width_m));
  };
  std::vector<double> top(top_n), bottom(bottom_n);
  for (double& w : top) w = width();
  const bool mirrored = chance(o.repetition);
  for (int i = 0; i < bottom_n; ++i) bottom[i] = mirrored ? top[i] : width();
  const double depth_top =
      chance(o.repetition) ? d0 : snap(uniform(o.min_room_depth_m, o.max_room_depth_m));
  const double depth_bottom =
      mirrored
          ? depth_top
          : (chance(o.repetition) ? d0 : snap(uniform(o.min_room_depth_m, o.max_room_depth_m)));
  double len_top = 0, len_bottom = 0;
  for (double w : top) len_top += w;
  for (double w : bottom) len_bottom += w;
  const double length = std::max(len_top, len_bottom);
  // The shorter row's last room takes up the difference so that both rows end with the corridor.
  if (!top.empty()) top.back() += length - len_top;
  if (!bottom.empty()) bottom.back() += length - len_bottom;

  const std::vector<std::string> types = RoomTypes(kind, side_rooms, rng);

  Layout L;
  L.name = name;
  L.wall_thickness_m = o.wall_thickness_m;
  L.ceiling_height_m = o.ceiling_height_m;
  const double hc = o.corridor_width_m / 2;
  L.rooms.push_back({0, "corridor", {{0, -hc}, {length, -hc}, {length, hc}, {0, hc}}});
  const double door_offset = snap(uniform(0.3, w0 - o.door_width_m - 0.3));
  int next_type = 0;
  auto add_row = [&](const std::vector<double>& widths, double depth, bool above) {
    double x = 0;
    int prev_id = -1;
    for (double w : widths) {
      const int id = static_cast<int>(L.rooms.size());
      const double y0 = above ? hc : -hc - depth, y1 = above ? hc + depth : -hc;
      // Rooms drawn independently may get a notch in a far corner (an L-shaped room around a
      // shaft or closet): structure that tells rooms apart, absent from repeated modules.
      std::vector<std::array<double, 2>> poly = {{x, y0}, {x + w, y0}, {x + w, y1}, {x, y1}};
      if (!chance(o.repetition) && chance(0.7) && w > 2.0 && depth > 2.4) {
        const double nw = snap(uniform(0.6, std::min(1.2, w / 2))), nd = snap(uniform(0.6, 1.1));
        const bool right = chance(0.5);
        if (above) {
          poly = right ? std::vector<std::array<double, 2>>{{x, y0},          {x + w, y0},
                                                            {x + w, y1 - nd}, {x + w - nw, y1 - nd},
                                                            {x + w - nw, y1}, {x, y1}}
                       : std::vector<std::array<double, 2>>{{x, y0},           {x + w, y0},
                                                            {x + w, y1},       {x + nw, y1},
                                                            {x + nw, y1 - nd}, {x, y1 - nd}};
        } else {
          poly = right ? std::vector<std::array<double, 2>>{{x, y0},
                                                            {x + w - nw, y0},
                                                            {x + w - nw, y0 + nd},
                                                            {x + w, y0 + nd},
                                                            {x + w, y1},
                                                            {x, y1}}
                       : std::vector<std::array<double, 2>>{{x, y0 + nd}, {x + nw, y0 + nd},
                                                            {x + nw, y0}, {x + w, y0},
                                                            {x + w, y1},  {x, y1}};
        }
      }
      L.rooms.push_back({id, types[next_type++], poly});
      // Corridor door: at the module's regular offset, or anywhere along the wall.
      const double off = chance(o.repetition) && door_offset + o.door_width_m + 0.2 <= w
                             ? door_offset
                             : snap(uniform(0.2, w - o.door_width_m - 0.2));
      const double yd = above ? hc : -hc;
      L.doors.push_back({{x + off, yd}, {x + off + o.door_width_m, yd}});
      // Internal doors stay within the near 1.3 m-free part of the side walls, clear of notches.
      if (prev_id >= 0 && chance(o.internal_door_probability) && depth > o.door_width_m + 1.6) {
        const double dy = snap(uniform(0.3, depth - o.door_width_m - 1.3));
        const double ya = above ? hc + dy : -hc - dy;
        const double yb = above ? ya + o.door_width_m : ya - o.door_width_m;
        L.doors.push_back({{x, ya}, {x, yb}});
      }
      prev_id = id;
      x += w;
    }
  };
  add_row(top, depth_top, true);
  add_row(bottom, depth_bottom, false);
  Layout centred = CentredLayout(L);
  ValidateLayout(centred, "generator:" + name);
  return centred;
}

}  // namespace floc::synth
