#pragma once
// The tiny synthetic training set shared by the trainers' unit tests and the executable's
// training tests, and what those tests compare runs by (test support; links floc_synth and
// floc_models).
#include <string>

namespace floc::testing {

// Writes the synthetic benchmark that `yaml` (a `floc synth` data config) describes into a new
// temporary folder named after `tag`; returns the folder (its sets under it: synth_f, ...).
// Callers keep it in a function-local static: written once per test binary run.
std::string WriteSynthSet(const std::string& tag, const std::string& yaml);

// synth_f at 160 x 120 (2 train, 1 val, 1 test scenes, 4 chunks each) and a 30-frame trajectory
// of the test scene in synth_t, written once per test binary run; returns the synth_f folder.
const std::string& TinyTrainSet();

// The largest absolute difference between the floating-point "model." tensors of two
// checkpoints (tensor dicts written by floc's trainers); *compared: how many there were.
double MaxWeightDifference(const std::string& checkpoint_a, const std::string& checkpoint_b,
                           int* compared);
// A run's metrics.csv without its last `timing_columns` columns (the wall times), line by line.
std::string MetricsWithoutTimings(const std::string& csv_path, int timing_columns);

}  // namespace floc::testing
