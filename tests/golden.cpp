#include "tests/golden.h"

#include <torch/torch.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "floc/core/error.h"
#include "tests/golden_params.h"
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

namespace floc::testing {

models::TensorDict RegenerateParameters(int64_t seed, const std::string& names_text,
                                        const std::string& source) {
  torch::manual_seed(seed);
  models::TensorDict params;
  std::istringstream lines(names_text);
  std::string line;
  int line_no = 0;
  const auto ends_with = [](const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
  };
  while (std::getline(lines, line)) {
    ++line_no;
    if (line.empty()) continue;
    std::istringstream fields(line);
    std::string name;
    fields >> name;
    std::vector<int64_t> shape;
    int64_t dim = 0;
    while (fields >> dim) shape.push_back(dim);
    if (name.empty() || shape.empty() || !fields.eof()) {
      throw Error(source + ": param_names line " + std::to_string(line_no) + " '" + line +
                  "' is not 'name dim dim ...'");
    }
    torch::Tensor t;
    if (ends_with(name, "running_var")) {
      t = 1 + 0.5 * torch::rand(shape);
    } else if (ends_with(name, "running_mean") || ends_with(name, "bias")) {
      t = 0.1 * torch::randn(shape);
    } else if (shape.size() == 1) {
      t = 1 + 0.1 * torch::randn(shape);
    } else {
      const double fan_in = static_cast<double>(c10::multiply_integers(shape)) / shape[0];
      t = torch::randn(shape) / std::sqrt(fan_in);
    }
    params[name] = t;
    if (ends_with(name, "running_var")) {
      params[name.substr(0, name.size() - 11) + "num_batches_tracked"] =
          torch::zeros({}, torch::kLong);
    }
  }
  if (params.empty()) throw Error(source + ": param_names lists no entry");
  return params;
}

models::TensorDict FixtureParameters(const models::TensorDict& fixture, const std::string& name) {
  models::TensorDict params;
  for (const auto& [key, value] : fixture) {
    if (key.rfind("param.", 0) == 0) params[key.substr(6)] = value;
  }
  const auto seed = fixture.find("param_seed");
  if (seed == fixture.end()) return params;  // stored (or none: a fixture of a loss)
  if (!params.empty()) throw Error(name + ": fixture has both param.* and param_seed");
  const auto names = fixture.find("param_names");
  if (names == fixture.end()) throw Error(name + ": param_seed without param_names");
  const torch::Tensor bytes = names->second.to(torch::kUInt8).contiguous();
  const std::string text(reinterpret_cast<const char*>(bytes.data_ptr<uint8_t>()),
                         static_cast<size_t>(bytes.numel()));
  return RegenerateParameters(seed->second.item<int64_t>(), text, name);
}

}  // namespace floc::testing
