#pragma once
// The name of a run's seed k, one convention for every place that writes or reads it:
// "<run>" for seed 0 and "<run>@k" for k > 0 (floc plan's run folders, the result files of
// experiments/tables.yaml, the rows of floc figure-curves).
#include <string>

namespace floc {

// "name" for seed 0, "name@k" otherwise.
std::string SeededName(const std::string& name, int seed);
// "@k" for seed k > 0, "" for seed 0 (the {seed} of a result path).
std::string SeedTag(int seed);

struct SeededRun {
  std::string name;
  int seed = 0;
};
// The inverse of SeededName; `what` (a path) names the error where the part after '@' is not a
// seed number.
SeededRun ParseSeededName(const std::string& seeded, const std::string& what);

}  // namespace floc
