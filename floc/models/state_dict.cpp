#include "floc/models/state_dict.h"

#include <fmt/format.h>

#include <fstream>
#include <iterator>
#include <set>
#include <sstream>

#include "floc/core/error.h"
#include "floc/core/file_io.h"

namespace floc::models {
namespace {

std::string Shape(const torch::Tensor& t) {
  std::string s = "[";
  for (int64_t i = 0; i < t.dim(); ++i) s += (i ? ", " : "") + std::to_string(t.size(i));
  return s + "]";
}

}  // namespace

TensorDict ReadTensorDict(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(fmt::format("{}: cannot open checkpoint", path));
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  c10::IValue v;
  try {
    v = torch::pickle_load(bytes);
  } catch (const c10::Error& e) {
    throw Error(fmt::format("{}: not a readable torch.save file (truncated or another format): {}",
                            path, std::string(e.what_without_backtrace()).substr(0, 200)));
  }
  if (!v.isGenericDict()) throw Error(fmt::format("{}: expected a dict of tensors", path));
  TensorDict out;
  for (const auto& kv : v.toGenericDict()) {
    if (!kv.key().isString()) throw Error(fmt::format("{}: a key is not a string", path));
    const std::string k = kv.key().toStringRef();
    if (!kv.value().isTensor())
      throw Error(fmt::format("{}: value of '{}' is not a tensor", path, k));
    out[k] = kv.value().toTensor();
  }
  return out;
}

void WriteTensorDict(const std::string& path, const TensorDict& dict) {
  c10::Dict<std::string, torch::Tensor> d;
  for (const auto& [k, t] : dict) d.insert(k, t.detach().cpu().contiguous());
  const std::vector<char> bytes = torch::pickle_save(c10::IValue(d));
  WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

TensorDict StateDict(const torch::nn::Module& m) {
  TensorDict d;
  for (const auto& p : m.named_parameters(true)) d[p.key()] = p.value();
  for (const auto& b : m.named_buffers(true)) d[b.key()] = b.value();
  return d;
}

std::string StateDictReport::Describe(size_t max_each) const {
  std::string s;
  auto list = [&](const char* what, const std::vector<std::string>& v) {
    if (v.empty()) return;
    s += fmt::format(" {} {} ({}", v.size(), what, v[0]);
    for (size_t i = 1; i < std::min(v.size(), max_each); ++i) s += ", " + v[i];
    s += v.size() > max_each ? ", ...)" : ")";
    s += ";";
  };
  list("missing", missing);
  list("unexpected", unexpected);
  list("mis-shaped", mismatched);
  return s.empty() ? "all keys match" : s;
}

StateDictReport LoadStateDict(torch::nn::Module& module, const TensorDict& dict,
                              const std::string& prefix, bool strict,
                              const std::vector<std::string>& ignore, const std::string& source) {
  StateDictReport r;
  TensorDict own = StateDict(module);
  auto ignored = [&](const std::string& name) {
    for (const auto& ig : ignore)
      if (name.compare(0, ig.size(), ig) == 0) return true;
    return false;
  };
  std::set<std::string> seen;
  torch::NoGradGuard no_grad;
  for (const auto& [key, t] : dict) {
    if (key.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string name = key.substr(prefix.size());
    if (ignored(name)) continue;
    auto it = own.find(name);
    if (it == own.end()) {
      r.unexpected.push_back(name);
      continue;
    }
    seen.insert(name);
    if (it->second.sizes() != t.sizes()) {
      r.mismatched.push_back(
          fmt::format("{}: file {} vs model {}", name, Shape(t), Shape(it->second)));
      continue;
    }
    it->second.copy_(t.to(it->second.dtype()));
    ++r.loaded;
  }
  for (const auto& [name, t] : own) {
    if (!seen.count(name) && !ignored(name)) r.missing.push_back(name);
  }
  if (strict && !r.ok()) {
    throw Error(fmt::format("{}: does not fit the model:{}", source, r.Describe()));
  }
  return r;
}

}  // namespace floc::models
