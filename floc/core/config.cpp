#include "floc/core/config.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>

namespace floc {
namespace {

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string DidYouMean(const std::string& name, const std::vector<std::string>& known) {
  std::string hint;
  size_t best = 3;
  for (const auto& k : known) {
    const size_t d = EditDistance(name, k);
    if (d < best) {
      best = d;
      hint = fmt::format(" (did you mean '{}'?)", k);
    }
  }
  return hint;
}

ConfigNode::ConfigNode()
    : node_(YAML::NodeType::Map),
      file_("<defaults>"),
      used_(std::make_shared<std::set<std::string>>()),
      origins_(std::make_shared<std::map<std::string, std::string>>()),
      locations_(std::make_shared<std::map<std::string, std::string>>()) {}

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      used_(std::make_shared<std::set<std::string>>()),
      origins_(std::make_shared<std::map<std::string, std::string>>()),
      locations_(std::make_shared<std::map<std::string, std::string>>()) {
  if (node_.IsNull()) node_ = YAML::Node(YAML::NodeType::Map);
  if (!node_.IsMap()) {
    throw Error(fmt::format("{}:{}: '{}' must be a map of keys", file_, node_.Mark().line + 1,
                            path_.empty() ? "<root>" : path_));
  }
}

namespace {

// Deep merge: maps merge key by key, anything else in `over` replaces `base`.
YAML::Node Merge(const YAML::Node& base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  YAML::Node out = YAML::Clone(base);
  for (const auto& kv : over) {
    const std::string k = kv.first.as<std::string>();
    out[k] = out[k] ? Merge(out[k], kv.second) : YAML::Clone(kv.second);
  }
  return out;
}

using Locations = std::map<std::string, std::string>;

// Records "file:line" of every key of `node` (a map of this file) under its dotted path.
void RecordLocations(const YAML::Node& node, const std::string& file, const std::string& prefix,
                     Locations* out) {
  for (const auto& kv : node) {
    const std::string k = kv.first.as<std::string>();
    const std::string full = prefix.empty() ? k : prefix + "." + k;
    (*out)[full] = fmt::format("{}:{}", file, kv.first.Mark().line + 1);
    if (kv.second.IsMap()) RecordLocations(kv.second, file, full, out);
  }
}

// Loads `path` with its `base:` files merged under it; `locations` gets where each key was
// written (the bases first, then this file's keys over them, as the merge does).
YAML::Node LoadWithBase(const std::string& path, int depth, Locations* locations) {
  std::ifstream in(path);
  if (!in) throw Error(fmt::format("{}: cannot open config file", path));
  if (depth > 16) throw Error(fmt::format("{}: 'base' chain deeper than 16 (a cycle?)", path));
  YAML::Node node;
  try {
    node = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: YAML syntax error: {}", path, e.mark.line + 1, e.msg));
  }
  if (!node.IsMap() || !node["base"]) {
    if (node.IsMap()) RecordLocations(node, path, "", locations);
    return node;
  }
  // `base: other.yaml` or `base: [a.yaml, b.yaml]` (relative to this file): the bases merge in
  // order, then this file's keys override them.
  const YAML::Node bases = node["base"];
  std::vector<std::string> rels;
  try {
    if (bases.IsSequence()) {
      for (const auto& b : bases) rels.push_back(b.as<std::string>());
    } else {
      rels.push_back(bases.as<std::string>());
    }
  } catch (const YAML::Exception&) {
    throw Error(fmt::format("{}:{}: 'base' must be a file name or a list of file names", path,
                            bases.Mark().line + 1));
  }
  const std::string dir =
      path.find('/') == std::string::npos ? "." : path.substr(0, path.rfind('/'));
  YAML::Node merged;
  for (const std::string& rel : rels) {
    const std::string base_path = !rel.empty() && rel[0] == '/' ? rel : dir + "/" + rel;
    const YAML::Node base = LoadWithBase(base_path, depth + 1, locations);
    merged = merged.IsDefined() && !merged.IsNull() ? Merge(merged, base) : base;
  }
  node.remove("base");
  RecordLocations(node, path, "", locations);
  return merged.IsDefined() && !merged.IsNull() ? Merge(merged, node) : node;
}

}  // namespace

ConfigNode ConfigNode::LoadFile(const std::string& path) {
  // Where each key was written: a merged config's nodes know no lines (YAML::Clone drops them).
  Locations locations;
  ConfigNode c(LoadWithBase(path, 0, &locations), path, "");
  *c.locations_ = std::move(locations);
  return c;
}

ConfigNode ConfigNode::LoadFile(const std::string& path,
                                const std::vector<std::string>& overrides) {
  std::vector<Override> with_origin;
  for (const std::string& o : overrides) with_origin.push_back({o, "--set"});
  return Load(path, with_origin);
}

ConfigNode ConfigNode::Load(const std::string& path, const std::vector<Override>& overrides) {
  ConfigNode c = path.empty() ? ConfigNode() : LoadFile(path);
  for (const Override& o : overrides) c.ApplyOverride(o);
  return c;
}

void ConfigNode::ApplyOverride(const Override& ov) {
  const std::string& o = ov.assignment;
  const size_t eq = o.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error(fmt::format("{} '{}': expected key.path=value", ov.origin, o));
  const std::string key = o.substr(0, eq);
  if (eq + 1 == o.size()) {
    throw Error(fmt::format("{} '{}': no value for key '{}' (for an empty string write {}=\"\")",
                            ov.origin, o, key, key));
  }
  YAML::Node value;
  try {
    value = YAML::Load(o.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{} '{}': bad YAML value: {}", ov.origin, o, e.msg));
  }
  // Walk (creating maps as needed) to the parent of the last key. yaml-cpp nodes are handles,
  // so each step must rebind a fresh handle rather than assign through the old one.
  std::vector<std::string> parts;
  size_t start = 0;
  for (size_t dot; (dot = key.find('.', start)) != std::string::npos; start = dot + 1)
    parts.push_back(key.substr(start, dot - start));
  parts.push_back(key.substr(start));
  std::vector<YAML::Node> chain{node_};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = chain.back()[parts[i]];
    if (!next.IsDefined() || next.IsNull()) {
      chain.back()[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = chain.back()[parts[i]];
    }
    if (!next.IsMap())
      throw Error(fmt::format("{} '{}': '{}' is not a map", ov.origin, o, parts[i]));
    chain.push_back(next);
  }
  chain.back()[parts.back()] = value;
  (*origins_)[key] = ov.origin == "--set" ? "--set " + o : ov.origin + " " + o.substr(eq + 1);
}

ConfigNode ConfigNode::FromString(const std::string& yaml_text, const std::string& name) {
  try {
    return ConfigNode(YAML::Load(yaml_text), name, "");
  } catch (const YAML::Exception& e) {
    throw Error(fmt::format("{}:{}: YAML syntax error: {}", name, e.mark.line + 1, e.msg));
  }
}

bool ConfigNode::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

ConfigNode ConfigNode::Child(const std::string& key) const {
  MarkUsed(key);
  if (Has(key) && !node_[key].IsMap() && !node_[key].IsNull()) Fail(key, "must be a map of keys");
  ConfigNode child(Has(key) ? node_[key] : YAML::Node(YAML::NodeType::Map), file_, FullKey(key));
  child.origins_ = origins_;
  child.locations_ = locations_;
  return child;
}

std::string ConfigNode::FullKey(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

std::string ConfigNode::Where(const std::string& key) const {
  const auto origin = origins_->find(FullKey(key));
  if (origin != origins_->end()) {
    if (file_ == "<defaults>") return fmt::format("{}: key '{}'", origin->second, FullKey(key));
    return fmt::format("{} (over {}): key '{}'", origin->second, file_, FullKey(key));
  }
  if (const auto loc = locations_->find(FullKey(key)); loc != locations_->end())
    return fmt::format("{}: key '{}'", loc->second, FullKey(key));
  int line = node_.Mark().line + 1;
  if (Has(key)) line = node_[key].Mark().line + 1;
  if (line <= 0) return fmt::format("{}: key '{}'", file_, FullKey(key));
  return fmt::format("{}:{}: key '{}'", file_, line, FullKey(key));
}

void ConfigNode::Fail(const std::string& key, const std::string& message) const {
  throw Error(Where(key) + " " + message);
}

void ConfigNode::Check(const std::vector<OptionProblem>& problems) const {
  if (problems.empty()) return;
  // A dotted key names the nested map's key, so that the message gives its line.
  ConfigNode node = *this;
  std::string key = problems.front().key;
  for (size_t dot; (dot = key.find('.')) != std::string::npos; key = key.substr(dot + 1))
    node = node.Child(key.substr(0, dot));
  node.Fail(key, problems.front().message);
}

void ConfigNode::Refuse(const std::string& key, const std::string& decided_by) const {
  if (Has(key)) Fail(key, "is not a setting here: " + decided_by);
}

double ConfigNode::GetDouble(const std::string& key, double default_value, double min_value,
                             double max_value) const {
  const double v = Get<double>(key, default_value);
  if (!std::isfinite(v) || v < min_value || v > max_value) {
    Fail(key, fmt::format("must be in [{}, {}] (got {})", min_value, max_value, v));
  }
  return v;
}

int ConfigNode::GetInt(const std::string& key, int default_value, int min_value,
                       int max_value) const {
  const int v = Get<int>(key, default_value);
  if (v < min_value || v > max_value) {
    Fail(key, fmt::format("must be in [{}, {}] (got {})", min_value, max_value, v));
  }
  return v;
}

std::string ConfigNode::GetChoice(const std::string& key, const std::string& default_value,
                                  const std::vector<std::string>& choices) const {
  const std::string v = Get<std::string>(key, default_value);
  if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
    Fail(key, fmt::format("must be one of [{}] (got '{}')", fmt::join(choices, ", "), v));
  }
  return v;
}

void ConfigNode::Finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (used_->count(key)) continue;
    const std::string hint = DidYouMean(key, {used_->begin(), used_->end()});
    const auto origin = origins_->find(FullKey(key));
    if (origin != origins_->end()) {
      throw Error(fmt::format("{}: unknown key '{}'{}", origin->second, FullKey(key), hint));
    }
    if (const auto loc = locations_->find(FullKey(key)); loc != locations_->end())
      throw Error(fmt::format("{}: unknown key '{}'{}", loc->second, FullKey(key), hint));
    throw Error(fmt::format("{}:{}: unknown key '{}'{}", file_, kv.first.Mark().line + 1,
                            FullKey(key), hint));
  }
}

}  // namespace floc
