#include "floc/synth/episodes.h"

#include <cmath>

#include "floc/synth/navigation.h"

namespace floc::synth {

const std::vector<DifficultyBin>& DifficultyBins() {
  static const std::vector<DifficultyBin> bins = {
      {"easy", 1.5, 3.0}, {"medium", 3.0, 5.0}, {"hard", 5.0, 10.0}};
  return bins;
}

std::string DifficultyOf(double g) {
  for (const auto& b : DifficultyBins()) {
    if (g >= b.min_m && g < b.max_m) return b.name;
  }
  return "";
}

std::vector<Episode> SampleEpisodes(const Scene& scene, const std::string& name, int count,
                                    double radius_m, std::mt19937_64& rng) {
  const NavGrid grid(scene.floorplan, scene.clearance_m, 0.1, radius_m);
  std::vector<Episode> out;
  if (grid.free_cells().empty()) return out;
  std::uniform_int_distribution<size_t> pick(0, grid.free_cells().size() - 1);
  const auto& bins = DifficultyBins();
  std::vector<int> failures(bins.size(), 0);
  size_t next = 0;
  for (int k = 0; static_cast<int>(out.size()) < count && k < count * 50; ++k) {
    // Bins are taken in turn; one that failed 40 times is taken to be impossible on this floor.
    size_t tried = 0;
    while (failures[next] > 40 && tried < bins.size()) {
      next = (next + 1) % bins.size();
      ++tried;
    }
    if (tried == bins.size()) break;
    const size_t b = next;
    const int start = grid.free_cells()[pick(rng)];
    const std::vector<float> d = grid.Distances(start);
    std::vector<int> goals;
    for (int c : grid.free_cells()) {
      if (d[c] >= bins[b].min_m && d[c] < bins[b].max_m) goals.push_back(c);
    }
    if (goals.empty()) {
      ++failures[b];
      continue;
    }
    const int goal = goals[std::uniform_int_distribution<size_t>(0, goals.size() - 1)(rng)];
    const auto [sx, sy] = grid.Centre(start);
    const auto [gx, gy] = grid.Centre(goal);
    out.push_back({name, static_cast<int>(out.size()), bins[b].name, sx, sy, gx, gy, d[goal]});
    next = (next + 1) % bins.size();
  }
  return out;
}

}  // namespace floc::synth
