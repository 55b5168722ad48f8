#include "floc/plan/plan.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/seed_name.h"

namespace floc::plan {
namespace {

namespace fs = std::filesystem;

std::string Absolute(const std::string& path) {
  return fs::absolute(path).lexically_normal().string();
}

// The set folder `key` of the inputs, or an error naming the manifest key that asked for it.
std::string SetDir(const PlanInputs& in, const ConfigNode& node, const std::string& field,
                   const std::string& key) {
  const auto it = in.sets.find(key);
  if (it == in.sets.end()) {
    node.Fail(field, fmt::format("set '{}' was not given to the plan (floc plan --set-dir {}=DIR)",
                                 key, key));
  }
  return it->second;
}

// base: [files...] then the overlay, as YAML text.
std::string Compose(const std::string& what, const std::vector<std::string>& bases,
                    const YAML::Node& overlay) {
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "base" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& b : bases) e << b;
  e << YAML::EndSeq;
  for (const auto& kv : overlay) e << YAML::Key << kv.first << YAML::Value << kv.second;
  e << YAML::EndMap;
  return "# " + what + ", composed by floc plan: the bases in order, then these keys.\n" +
         std::string(e.c_str()) + "\n";
}

}  // namespace

std::vector<PlannedRun> MakePlan(const PlanInputs& in) {
  if (in.seed < 0) throw Error(fmt::format("floc plan: seed {} (must be >= 0)", in.seed));
  const int seed = in.seed;
  if (!DirExists(in.preset_dir))
    throw Error(fmt::format("floc plan: preset folder '{}' does not exist", in.preset_dir));
  const ConfigNode manifest = ConfigNode::LoadFile(in.manifest);
  std::vector<PlannedRun> runs;
  const ConfigNode pretrain = manifest.Child("pretrain"), models = manifest.Child("models");
  std::vector<std::string> pretrain_names, model_names;
  for (const auto& kv : pretrain.node()) pretrain_names.push_back(kv.first.as<std::string>());
  for (const auto& kv : models.node()) model_names.push_back(kv.first.as<std::string>());
  auto has = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  const std::string preset_pretrain = in.preset_dir + "/pretrain.yaml",
                    preset_model = in.preset_dir + "/model.yaml";
  for (const auto& p : {preset_pretrain, preset_model}) {
    if (!FileExists(p)) throw Error(fmt::format("floc plan: the preset has no {}", p));
  }
  for (const std::string& name : pretrain_names) {
    const ConfigNode r = pretrain.Child(name);
    const std::string config = r.Require<std::string>("config");
    const std::string file = in.experiments + "/pretrain/" + config + ".yaml";
    if (!FileExists(file)) r.Fail("config", fmt::format("{} does not exist", file));
    YAML::Node overlay;
    overlay["data"]["episodes"] = SetDir(in, r, "config", "episodes");
    overlay["data"]["split_file"] = SetDir(in, r, "config", "f") + "/split.yaml";
    if (r.Has("maps")) {
      // The section of the config's method (depth_align, ego2map) takes the maps folder.
      const std::string maps = r.Require<std::string>("maps");
      const YAML::Node method = YAML::LoadFile(file)["method"];
      if (!method) r.Fail("maps", fmt::format("{} names no method whose section takes maps", file));
      overlay[method.as<std::string>()]["maps"] = SetDir(in, r, "maps", maps);
    }
    if (seed > 0) overlay["train"]["seed"] = seed;
    r.Finish();
    runs.push_back(
        {"pretrain",
         SeededName(name, seed),
         Compose("pre-training " + name, {Absolute(preset_pretrain), Absolute(file)}, overlay),
         {}});
  }
  for (const std::string& name : model_names) {
    const ConfigNode r = models.Child(name);
    // `variant` is one name or a list, composed in order: each adds models/<v>.yaml and the
    // preset's <v>.yaml where present (e.g. [mono, deep]: the single-frame net with the trunk
    // that the preset's deep.yaml sets).
    const std::vector<std::string> variants =
        r.Has("variant") && r.node()["variant"].IsSequence()
            ? r.Require<std::vector<std::string>>("variant")
            : std::vector<std::string>{r.Require<std::string>("variant")};
    if (variants.empty()) r.Fail("variant", "lists no variant");
    std::vector<std::string> bases = {Absolute(preset_model)};
    for (const std::string& variant : variants) {
      const std::string file = in.experiments + "/models/" + variant + ".yaml";
      if (!FileExists(file)) r.Fail("variant", fmt::format("{} does not exist", file));
      bases.push_back(Absolute(file));
      const std::string preset_variant = in.preset_dir + "/" + variant + ".yaml";
      if (FileExists(preset_variant)) bases.push_back(Absolute(preset_variant));
    }
    YAML::Node overlay;
    std::vector<std::string> needs;
    if (r.Has("method")) overlay["method"] = r.Require<std::string>("method");
    overlay["dataset"]["path"] = SetDir(in, r, "data", r.Require<std::string>("data"));
    if (r.Has("init_from")) {
      const std::string from = r.Require<std::string>("init_from");
      if (!has(pretrain_names, from))
        r.Fail("init_from", fmt::format("'{}' is not a pre-training of the manifest", from));
      overlay["model"]["trunk_init"] =
          in.run_dir + "/pretrain/" + SeededName(from, seed) + "/encoder.pt";
      needs.push_back("pretrain/" + SeededName(from, seed));
    }
    if (r.Has("trunk_from")) {
      // The trunk of another model run of the manifest (a single-frame run's best.pt): the
      // multi-view rows start from the single-frame row of the same initialization. With an
      // init_from as well, the encoder initializes the whole trunk first and the run's trunk
      // replaces the layers it has (a deeper multi-view trunk than the single-frame one).
      const std::string from = r.Require<std::string>("trunk_from");
      if (!has(model_names, from) || from == name)
        r.Fail("trunk_from", fmt::format("'{}' is not another model of the manifest", from));
      const std::string key = r.Has("init_from") ? "trunk_overlay" : "trunk_init";
      overlay["model"][key] = in.run_dir + "/models/" + SeededName(from, seed) + "/best.pt";
      overlay["model"][key + "_prefix"] = "model.mono.depth_feature.resnet.0.";
      needs.push_back("model/" + SeededName(from, seed));
    }
    if (r.Has("branches")) {
      const ConfigNode b = r.Child("branches");
      for (const char* branch : {"mono", "mv"}) {
        const std::string run = b.Require<std::string>(branch);
        if (!has(model_names, run) || run == name)
          b.Fail(branch, fmt::format("'{}' is not another model of the manifest", run));
        overlay["model"][std::string(branch) + "_checkpoint"] =
            in.run_dir + "/models/" + SeededName(run, seed) + "/best.pt";
        needs.push_back("model/" + SeededName(run, seed));
      }
      b.Finish();
    }
    if (seed > 0) overlay["train"]["seed"] = seed;
    r.Finish();
    runs.push_back({"model", SeededName(name, seed),
                    Compose("model " + SeededName(name, seed), bases, overlay), needs});
  }
  pretrain.Finish();
  models.Finish();
  manifest.Finish();
  return runs;
}

std::vector<std::string> WritePlan(const std::vector<PlannedRun>& runs,
                                   const std::string& out_dir) {
  std::vector<std::string> paths;
  for (const PlannedRun& r : runs) {
    const std::string dir = out_dir + "/" + r.kind;
    MakeDirs(dir);
    paths.push_back(dir + "/" + r.name + ".yaml");
    WriteFileAtomic(paths.back(), r.config);
  }
  return paths;
}

}  // namespace floc::plan
