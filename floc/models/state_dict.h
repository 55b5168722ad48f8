#pragma once
// State dicts by name: read a torch.save'd dict of tensors (torch::pickle_load), load it into a
// module matching names and shapes, and report every missing, unexpected or mis-shaped key.
#include <torch/torch.h>

#include <map>
#include <string>
#include <vector>

namespace floc::models {

using TensorDict = std::map<std::string, torch::Tensor>;

// A flat {name: tensor} dict saved with torch.save(dict(...)) (zip format). Non-tensor values
// are an error naming the key. Throws floc::Error naming the file when unreadable or truncated.
TensorDict ReadTensorDict(const std::string& path);
// Atomic write of a {name: tensor} dict readable by Python's torch.load.
void WriteTensorDict(const std::string& path, const TensorDict& dict);

// Parameters and buffers (running stats, num_batches_tracked) by dotted name.
TensorDict StateDict(const torch::nn::Module& module);

struct StateDictReport {
  std::vector<std::string> missing, unexpected,
      mismatched;  // mismatched: "name: file [..] vs model [..]"
  int loaded = 0;
  bool ok() const { return missing.empty() && unexpected.empty() && mismatched.empty(); }
  std::string Describe(size_t max_each = 8) const;
};

// Copies every tensor of `dict` whose name, after stripping `prefix` (only keys starting with
// it are considered), names a parameter or buffer of `module` with the same shape. With
// strict, any missing, unexpected or mis-shaped key throws floc::Error listing them; keys
// starting with one of `ignore` are skipped silently on both sides (e.g. "fc." of a classifier
// in the file, or layers of the module that the file does not hold and are not to be loaded).
StateDictReport LoadStateDict(torch::nn::Module& module, const TensorDict& dict,
                              const std::string& prefix, bool strict,
                              const std::vector<std::string>& ignore = {},
                              const std::string& source = "state dict");

}  // namespace floc::models
