#include "tests/golden.h"

#include <torch/torch.h>

#include <fstream>
#include <iterator>

#include "floc/core/error.h"
#include "tests/testing.h"

namespace floc::testing {

std::map<std::string, GoldenTensor> LoadGolden(const std::string& name) {
  const std::string path = GoldenDir() + "/f3loc/" + name;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open fixture");
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const c10::IValue v = torch::pickle_load(bytes);
  std::map<std::string, GoldenTensor> out;
  for (const auto& kv : v.toGenericDict()) {
    if (!kv.value().isTensor()) continue;
    torch::Tensor t = kv.value().toTensor().contiguous();
    GoldenTensor g;
    g.shape = t.sizes().vec();
    g.dtype = std::string(c10::toString(t.scalar_type()));
    torch::Tensor d = t.to(torch::kFloat64).contiguous();
    g.values.assign(d.data_ptr<double>(), d.data_ptr<double>() + d.numel());
    out[kv.key().toStringRef()] = std::move(g);
  }
  return out;
}

}  // namespace floc::testing
