#pragma once
// Strict YAML configuration: every key must be known, typed and in range. A ConfigNode wraps
// one YAML map; loaders read keys with Get/Require and call Finish(), which rejects every key
// they did not read (with a "did you mean" hint for misspellings).
#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "floc/core/error.h"
#include "floc/core/option_problem.h"
#include "floc/core/parallel.h"  // ResolveThreads, for the loaders' callers

namespace floc {

// " (did you mean 'x'?)" for the name in `known` closest to `name` (edit distance at most 2),
// or "" when none is that close: the hint of every "unknown key / command" error.
std::string DidYouMean(const std::string& name, const std::vector<std::string>& known);

class ConfigNode {
 public:
  // An empty map, for callers that use defaults only.
  ConfigNode();
  ConfigNode(YAML::Node node, std::string file, std::string path);
  // A file may start from others: `base: other.yaml` or `base: [a.yaml, b.yaml]` (relative to
  // the file) are loaded first, in order, and each later one and then this file override them,
  // maps merging key by key.
  static ConfigNode LoadFile(const std::string& path);
  // LoadFile, then each "dotted.key=value" override replaces (or adds) one scalar or list value,
  // parsed as YAML ("layout.repetition=0.9", "synth_t.splits=[val, test]").
  static ConfigNode LoadFile(const std::string& path, const std::vector<std::string>& overrides);

  // One override and where it came from, e.g. {"traj_len=5", "--traj-len"}: messages about the
  // key then name the flag instead of a line of the file.
  struct Override {
    std::string assignment;        // dotted.key=value
    std::string origin = "--set";  // the flag that gave it
  };
  // The file (or, for an empty path, the defaults: an empty map named "<defaults>"), then the
  // overrides in order (a later one wins).
  static ConfigNode Load(const std::string& path, const std::vector<Override>& overrides);
  static ConfigNode FromString(const std::string& yaml_text, const std::string& name);

  bool Has(const std::string& key) const;
  // A nested map; an absent key yields an empty map (all defaults).
  ConfigNode Child(const std::string& key) const;

  template <typename T>
  T Get(const std::string& key, const T& default_value) const {
    if (!Has(key)) {
      MarkUsed(key);
      return default_value;
    }
    return Require<T>(key);
  }
  template <typename T>
  T Require(const std::string& key) const;

  // Range checks throw an Error naming the key and the file.
  double GetDouble(const std::string& key, double default_value, double min_value,
                   double max_value) const;
  int GetInt(const std::string& key, int default_value, int min_value, int max_value) const;
  std::string GetChoice(const std::string& key, const std::string& default_value,
                        const std::vector<std::string>& choices) const;

  // Throws for every key of this map that no Get/Require/Child call read.
  void Finish() const;

  // "file:line: key 'a.b'" for messages about a key.
  std::string Where(const std::string& key) const;
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  // Fails on the first of `problems` (a Validate's, floc/core/option_problem.h), naming its
  // key at its line; nothing when empty.
  void Check(const std::vector<OptionProblem>& problems) const;
  // Refuses a key that is not a setting of this map because something else decides its value
  // (`decided_by` says what): "f_w ... is set by the dataset's camera.yaml (F_W)".
  void Refuse(const std::string& key, const std::string& decided_by) const;
  const std::string& file() const { return file_; }
  const YAML::Node& node() const { return node_; }

 private:
  void MarkUsed(const std::string& key) const { used_->insert(key); }
  std::string FullKey(const std::string& key) const;
  void ApplyOverride(const Override& override_value);

  YAML::Node node_;
  std::string file_;
  std::string path_;  // dotted path of this map inside the file, "" at the root
  std::shared_ptr<std::set<std::string>> used_;
  // Dotted keys set by an override -> "--flag value" (shared with every child of the root).
  std::shared_ptr<std::map<std::string, std::string>> origins_;
  // Dotted keys -> "file:line" where the value was written (the file of a `base:` chain that
  // set it: merged nodes carry no position); empty for configs not read from a file.
  std::shared_ptr<std::map<std::string, std::string>> locations_;
};

template <typename T>
T ConfigNode::Require(const std::string& key) const {
  MarkUsed(key);
  if (!Has(key)) Fail(key, "is required but missing");
  // `key:` with nothing after it, `~` or `null`: no setting reads a null as a value (as a
  // string it would read "null").
  if (node_[key].IsNull()) Fail(key, "has no value (null); for an empty string write \"\"");
  try {
    return node_[key].as<T>();
  } catch (const YAML::Exception&) {
    Fail(key, "has the wrong type (value '" + YAML::Dump(node_[key]) + "')");
  }
}

}  // namespace floc
