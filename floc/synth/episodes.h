#pragma once
// Navigation episodes for pre-training: start/goal pairs with geodesic path length (Dijkstra on
// the free space with a robot radius), in three difficulty bins, and the captures taken at both
// ends of each episode.
#include <random>
#include <string>
#include <vector>

#include "floc/synth/scene.h"

namespace floc::synth {

struct DifficultyBin {
  std::string name;
  double min_m, max_m;
};
// easy 1.5-3 m, medium 3-5 m, hard 5-10 m.
const std::vector<DifficultyBin>& DifficultyBins();
// The bin holding a geodesic length, or "" when none does.
std::string DifficultyOf(double geodesic_m);

struct Episode {
  std::string scene;
  int id = 0;
  std::string difficulty;
  double start_x, start_y, goal_x, goal_y;
  double geodesic_m;
};

// `count` episodes, difficulties taken in turn; bins the floor cannot hold are skipped (the
// returned list is then shorter). radius_m: robot radius for the free space.
std::vector<Episode> SampleEpisodes(const Scene& scene, const std::string& scene_name, int count,
                                    double radius_m, std::mt19937_64& rng);

}  // namespace floc::synth
