#pragma once
// The tiny synthetic training set shared by the trainer's unit tests and the executable's
// training tests (test support; links floc_synth).
#include <string>

namespace floc::testing {

// synth_f at 160 x 120 (2 train, 1 val, 1 test scenes, 4 chunks each) and a 30-frame trajectory
// of the test scene in synth_t, written once per test binary run; returns the synth_f folder.
const std::string& TinyTrainSet();

}  // namespace floc::testing
