#pragma once
// Network parameters of a parity fixture (test support; LibTorch). The full fixtures store them
// as `param.<name>` tensors; the seeded fixtures that live in the repository (tests/golden/f3loc)
// store a recipe instead (`param_seed`, `param_names`), regenerated here with LibTorch's default
// CPU generator exactly as tests/golden/f3loc/README.md prescribes.
#include <string>

#include "floc/models/state_dict.h"

namespace floc::testing {

// The fixture's parameters by the reference's names: the `param.` entries with the prefix
// stripped, or, when the fixture has `param_seed`, the regenerated ones (empty for a fixture
// without parameters). Throws floc::Error naming the fixture when a recipe is malformed.
models::TensorDict FixtureParameters(const models::TensorDict& fixture, const std::string& name);

// The recipe itself: torch::manual_seed(seed), then one draw of each entry's full shape, in the
// order of `names_text` (one "name dim dim ..." line per float32 entry). A `num_batches_tracked`
// buffer (integer, not listed, never read in eval mode) is added as 0 beside each `running_var`
// so that strict loads still check every entry.
models::TensorDict RegenerateParameters(int64_t seed, const std::string& names_text,
                                        const std::string& source);

}  // namespace floc::testing
