#pragma once
// The reproduction's runs from one manifest (experiments/runs.yaml): for each pre-training and
// observation model, its config composed from the preset (experiments/presets/<preset>/), the
// run's own config (experiments/pretrain/<config>.yaml, experiments/models/<variant>.yaml) and
// the manifest's settings (data, initialization, branches, label), and the runs it needs first.
// scripts/reproduce.sh runs what `floc plan` prints. Torch-free.
#include <map>
#include <string>
#include <vector>

namespace floc::plan {

struct PlanInputs {
  std::string manifest = "experiments/runs.yaml";
  std::string experiments = "experiments";  // where pretrain/ and models/ configs live
  std::string preset_dir;                   // e.g. experiments/presets/cpu
  std::string run_dir;  // encoders and checkpoints: <run>/pretrain, <run>/models
  // Set folders by key: f, g, t, s3d (the manifest's `data` and `maps` name them) and episodes
  // (the pre-training captures). A key the plan needs and does not get is an error.
  std::map<std::string, std::string> sets;
  // Training seed k > 0: every run is named <name>@k, sets train.seed = k (pre-trainings and
  // models), and reads the encoders and checkpoints of the @k runs it needs; 0 leaves the plan
  // as written (seed 0 keeps the plain names).
  int seed = 0;
};

struct PlannedRun {
  std::string kind;  // "pretrain" or "model"
  std::string name;
  std::string config;              // the composed YAML
  std::vector<std::string> needs;  // runs that must finish first, as "<kind>/<name>"
};

// Reads the manifest strictly (unknown keys, unknown variants, configs or runs named by
// init_from / branches fail naming the key). Pre-trainings first, then models, each in manifest
// order.
std::vector<PlannedRun> MakePlan(const PlanInputs& inputs);
// Writes <out_dir>/<kind>/<name>.yaml (atomically) for each run; returns the paths in order.
std::vector<std::string> WritePlan(const std::vector<PlannedRun>& runs, const std::string& out_dir);

}  // namespace floc::plan
