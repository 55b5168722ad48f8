#pragma once
// Reads the reference's torch.save'd fixture dicts into plain vectors (test-only; LibTorch).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace floc::testing {

struct GoldenTensor {
  std::vector<int64_t> shape;
  std::vector<double> values;  // converted from any dtype
  std::string dtype;
  std::vector<float> AsFloat() const { return {values.begin(), values.end()}; }
  double Scalar() const { return values.at(0); }
};

// All tensors of <golden>/f3loc/<name>.
std::map<std::string, GoldenTensor> LoadGolden(const std::string& name);

}  // namespace floc::testing
