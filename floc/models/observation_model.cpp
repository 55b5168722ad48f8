#include "floc/models/observation_model.h"

#include <fmt/format.h>

#include <cstring>
#include <sstream>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/models/train_state.h"

namespace floc::models {

const char* ModelTypeName(ModelType type) {
  switch (type) {
    case ModelType::kMono:
      return "mono";
    case ModelType::kMv:
      return "mv";
    case ModelType::kComp:
      return "comp";
    case ModelType::kHard:
      return "hard";
  }
  return "?";
}
ResNetOptions LoadResNetOptions(const ConfigNode& n, ResNetOptions o) {
  o.depth = n.GetInt("depth", o.depth, 18, 50);
  const auto dil = n.Get<std::vector<bool>>("dilate", {o.dilate[0], o.dilate[1], o.dilate[2]});
  if (dil.size() != 3) n.Fail("dilate", "must list 3 booleans (layer2, layer3, layer4)");
  o.dilate = {dil[0], dil[1], dil[2]};
  o.last_layer = n.GetInt("last_layer", o.last_layer, 1, 4);
  o.channels_last =
      n.GetChoice("layout", o.channels_last ? "auto" : "nchw", {"auto", "nchw"}) == "auto";
  n.Finish();
  if (o.depth != 18 && o.depth != 34 && o.depth != 50) n.Fail("depth", "must be 18, 34 or 50");
  return o;
}

namespace {

DepthRange LoadRange(const ConfigNode& n) {
  DepthRange r;
  r.d_min = n.GetDouble("d_min", r.d_min, 1e-3, 100.0);
  r.d_max = n.GetDouble("d_max", r.d_max, r.d_min, 1000.0);
  r.d_hyp = n.GetDouble("d_hyp", r.d_hyp, -10.0, 10.0);
  if (r.d_hyp == 0) n.Fail("d_hyp", "must not be 0");
  r.num_hypotheses = n.GetInt("num_hypotheses", static_cast<int>(r.num_hypotheses), 2, 4096);
  n.Finish();
  return r;
}

int StridedOut(int n, int k, int s, int p) { return (n + 2 * p - k) / s + 1; }

int TrunkColumns(const ResNetOptions& t, int w) {
  w = StridedOut(w, 7, 2, 3);  // conv1
  w = StridedOut(w, 3, 2, 1);  // maxpool
  for (int li = 2; li <= t.last_layer; ++li) {
    if (!t.dilate[li - 2]) w = StridedOut(w, 3, 2, 1);
  }
  return w;
}

}  // namespace

ModelOptions LoadModelOptions(const ConfigNode& n, double f_w) {
  ModelOptions o;
  const std::string type =
      n.GetChoice("type", ModelTypeName(o.type), {"mono", "mv", "comp", "hard"});
  for (ModelType t : {ModelType::kMono, ModelType::kMv, ModelType::kComp, ModelType::kHard}) {
    if (type == ModelTypeName(t)) o.type = t;
  }
  o.source_frames = n.GetInt("source_frames", o.source_frames, 1, 16);
  const ConfigNode m = n.Child("mono");
  o.mono.trunk = LoadResNetOptions(m.Child("trunk"), o.mono.trunk);
  o.mono.depth = LoadRange(m.Child("depth"));
  o.mono.feature_channels =
      m.GetInt("feature_channels", static_cast<int>(o.mono.depth.num_hypotheses), 1, 4096);
  o.mono.position_code_quirk = m.Get<bool>("position_code_quirk", o.mono.position_code_quirk);
  if (o.mono.feature_channels != o.mono.depth.num_hypotheses) {
    m.Fail("feature_channels",
           fmt::format(
               "must equal depth.num_hypotheses ({}): the head's outputs are the logits over them",
               o.mono.depth.num_hypotheses));
  }
  m.Finish();
  const ConfigNode v = n.Child("mv");
  o.mv.trunk = LoadResNetOptions(v.Child("trunk"), o.mv.trunk);
  o.mv.depth = LoadRange(v.Child("depth"));
  o.mv.feature_channels = v.GetInt("feature_channels", o.mv.feature_channels, 1, 4096);
  o.mv.upsample = v.Get<std::vector<int>>("upsample", {});
  for (int c : o.mv.upsample)
    if (c < 1 || c > 8192) v.Fail("upsample", fmt::format("channel count {} (1..8192)", c));
  v.Finish();
  o.mv.f_w = f_w;
  o.selector_channels = n.GetInt("selector_channels", o.selector_channels, 1, 4096);
  o.hard_threshold = n.GetDouble("hard_threshold", o.hard_threshold, 0.0, 1e6);
  o.mono_checkpoint = n.Get<std::string>("mono_checkpoint", "");
  o.mv_checkpoint = n.Get<std::string>("mv_checkpoint", "");
  o.trunk_init = n.Get<std::string>("trunk_init", "");
  o.trunk_init_prefix = n.Get<std::string>("trunk_init_prefix", "");
  o.trunk_overlay = n.Get<std::string>("trunk_overlay", "");
  o.trunk_overlay_prefix = n.Get<std::string>("trunk_overlay_prefix", "");
  if (!o.trunk_overlay.empty() && o.trunk_init.empty())
    n.Fail("trunk_overlay", "goes over a trunk_init (without one, give it as trunk_init)");
  o.loss_shape_weight = n.GetDouble("loss_shape_weight", o.loss_shape_weight, 0.0, 1e3);
  if ((o.type == ModelType::kComp || o.type == ModelType::kHard) &&
      o.mono.depth.num_hypotheses != o.mv.depth.num_hypotheses) {
    n.Fail("type", "comp / hard fuse probabilities: mono and mv need the same num_hypotheses");
  }
  n.Finish();
  return o;
}

ObservationModelImpl::ObservationModelImpl(const ModelOptions& o) : options_(o) {
  if (o.type == ModelType::kMono || o.type == ModelType::kComp || o.type == ModelType::kHard)
    mono = register_module("mono", MonoDepthNet(o.mono));
  if (o.type == ModelType::kMv || o.type == ModelType::kComp || o.type == ModelType::kHard)
    mv = register_module("mv", MvDepthNet(o.mv));
  if (o.type == ModelType::kComp) {
    selector = register_module("selector", Selector(o.source_frames, o.selector_channels));
    // The branches stay frozen while the selector trains (F3Loc).
    for (auto& p : mono->parameters()) p.set_requires_grad(false);
    for (auto& p : mv->parameters()) p.set_requires_grad(false);
  }
  const DepthRange& r = o.type == ModelType::kMono ? o.mono.depth : o.mv.depth;
  d_vals_ = DepthHypotheses(r.d_min, r.d_max, r.d_hyp, r.num_hypotheses);
}

int ObservationModelImpl::OutputColumns(int w) const {
  if (options_.type == ModelType::kMono) return TrunkColumns(options_.mono.trunk, w);
  // Each 2 x 2 stride-2 transposed convolution doubles the columns.
  return TrunkColumns(options_.mv.trunk, w) << options_.mv.upsample.size();
}

std::string ObservationModelImpl::Architecture() const {
  auto trunk = [](const ResNetOptions& t) {
    return fmt::format("resnet{}[dil {}{}{}, to layer{}]", t.depth, int(t.dilate[0]),
                       int(t.dilate[1]), int(t.dilate[2]), t.last_layer);
  };
  std::string s = std::string("type ") + ModelTypeName(options_.type);
  if (mono)
    s += fmt::format("; mono {} C{} D{}", trunk(options_.mono.trunk),
                     options_.mono.feature_channels, options_.mono.depth.num_hypotheses);
  if (mv) {
    std::string up;
    for (int c : options_.mv.upsample) up += fmt::format(" up{}", c);
    s += fmt::format("; mv {}{} C{} D{}", trunk(options_.mv.trunk), up,
                     options_.mv.feature_channels, options_.mv.depth.num_hypotheses);
  }
  if (selector)
    s += fmt::format("; selector L{} C{}", options_.source_frames, options_.selector_channels);
  return s;
}

std::vector<torch::Tensor> ObservationModelImpl::TrainableParameters() {
  if (options_.type == ModelType::kHard)
    throw Error("the hard-threshold selector has nothing to train; train mono and mv");
  if (selector) return selector->parameters();
  return parameters();
}

std::vector<StateDictReport> ObservationModelImpl::InitTrunks(const TensorDict& w,
                                                              const std::string& prefix,
                                                              bool partial) {
  std::vector<StateDictReport> reps;
  // A trunk keeps only the layers it uses, so later layers and the classifier are ignored.
  std::vector<std::string> ignore = {"fc."};
  int last_given = 4;  // partial: the deepest layer the weights hold
  if (partial) {
    last_given = 0;
    for (const auto& [key, value] : w) {
      if (key.rfind(prefix, 0) != 0) continue;
      for (int l = 4; l > last_given; --l)
        if (key.compare(prefix.size(), 6, fmt::format("layer{}", l)) == 0) last_given = l;
    }
  }
  auto load = [&](ResNetImpl& t) {
    std::vector<std::string> ig = ignore;
    for (int l = std::min(t.options().last_layer, last_given) + 1; l <= 4; ++l)
      ig.push_back(fmt::format("layer{}.", l));
    reps.push_back(LoadStateDict(t, w, prefix, true, ig, "trunk_init"));
  };
  if (mono) load(*mono->depth_feature->trunk);
  if (mv) load(*mv->depth_feature->resnet);
  return reps;
}

ModelOutput ObservationModelImpl::forward(
    const torch::Tensor& ref_img, const torch::Tensor& src_img, const torch::Tensor& ref_pose,
    const torch::Tensor& src_pose, const torch::Tensor& ref_mask, const torch::Tensor& src_mask) {
  if (options_.type == ModelType::kMono) {
    const auto p = mono->forward(ref_img, ref_mask);
    return {p.depth, p.prob, {}, {}, {}};
  }
  if (options_.type == ModelType::kMv) {
    const auto p = mv->forward(ref_img, src_img, ref_pose, src_pose, ref_mask, src_mask);
    return {p.depth, p.prob, {}, {}, {}};
  }
  const auto pm = mv->forward(ref_img, src_img, ref_pose, src_pose, ref_mask, src_mask);
  const auto po = mono->forward(ref_img, ref_mask);
  torch::Tensor weights;
  if (options_.type == ModelType::kComp) {
    const torch::Tensor rel = RelativePoses(ref_pose, src_pose);
    weights = selector->forward(rel, torch::stack({pm.depth.mean(-1), po.depth.mean(-1)}, -1));
  } else {
    // Hard threshold: variance over the L + 1 positions (x and y summed), mono when small.
    const torch::Tensor pos = torch::cat({ref_pose.unsqueeze(1), src_pose}, 1)
                                  .index({torch::indexing::Slice(), torch::indexing::Slice(),
                                          torch::indexing::Slice(0, 2)});
    const torch::Tensor var = pos.var(1, /*unbiased=*/true).sum(-1);
    const torch::Tensor use_mono = (var < options_.hard_threshold).to(torch::kFloat);
    weights = torch::stack({1 - use_mono, use_mono}, -1);
  }
  const torch::Tensor d_vals = d_vals_.to(pm.prob.device());
  const auto f = FuseProbabilities(weights, pm.prob.unsqueeze(1), po.prob.unsqueeze(1), d_vals);
  return {f.depth, f.prob, weights, pm.depth, (f.prob_mono_resized.squeeze(1) * d_vals).sum(-1)};
}

void SaveCheckpoint(const std::string& path, const Checkpoint& c) {
  TensorDict d;
  for (const auto& [k, t] : c.model) d["model." + k] = t;
  if (!c.optimizer.empty()) d["optimizer"] = BytesTensor(c.optimizer);
  d["meta.architecture"] = BytesTensor(c.architecture);
  d["meta.epoch"] = torch::tensor({c.epoch}, torch::kInt64);
  d["meta.best_metric"] = torch::tensor({c.best_metric}, torch::kFloat64);
  if (!c.torch_rng.empty()) d["meta.torch_rng"] = BytesTensor(c.torch_rng);
  d["meta.seconds"] = torch::tensor({c.seconds}, torch::kFloat64);
  WriteTensorDict(path, d);
}

Checkpoint LoadCheckpoint(const std::string& path) {
  const TensorDict d = ReadTensorDict(path);
  Checkpoint c;
  for (const auto& [k, t] : d) {
    if (k.rfind("model.", 0) == 0) c.model[k.substr(6)] = t;
  }
  auto need = [&](const char* k) -> const torch::Tensor& {
    const auto it = d.find(k);
    if (it == d.end()) throw Error(fmt::format("{}: not a floc checkpoint (no '{}')", path, k));
    return it->second;
  };
  c.architecture = TensorBytes(need("meta.architecture"));
  c.epoch = need("meta.epoch").item<int64_t>();
  c.best_metric = need("meta.best_metric").item<double>();
  if (d.count("optimizer")) c.optimizer = TensorBytes(d.at("optimizer"));
  if (d.count("meta.torch_rng")) c.torch_rng = TensorBytes(d.at("meta.torch_rng"));
  // Checkpoints written before the key existed count their run's time as 0.
  if (d.count("meta.seconds")) c.seconds = d.at("meta.seconds").item<double>();
  return c;
}

void LoadModelWeights(ObservationModelImpl& model, const std::string& path) {
  const Checkpoint c = LoadCheckpoint(path);
  if (c.architecture != model.Architecture()) {
    throw Error(fmt::format("{}: checkpoint of another architecture ({}); the config builds {}",
                            path, c.architecture, model.Architecture()));
  }
  LoadStateDict(model, c.model, "", true, {}, path);
}

void LoadBranchCheckpoints(ObservationModelImpl& model) {
  const ModelOptions& o = model.options();
  FLOC_CHECK(model.mono && model.mv, "only comp and hard models have mono and mv branches");
  if (o.mono_checkpoint.empty() || o.mv_checkpoint.empty()) {
    throw Error(fmt::format("model type {} needs model.mono_checkpoint and model.mv_checkpoint",
                            ModelTypeName(o.type)));
  }
  ModelOptions mo = o, vo = o;
  mo.type = ModelType::kMono;
  vo.type = ModelType::kMv;
  ObservationModel mono(mo), mv(vo);
  LoadModelWeights(*mono, o.mono_checkpoint);
  LoadModelWeights(*mv, o.mv_checkpoint);
  LoadStateDict(*model.mono, StateDict(*mono->mono), "", true, {}, o.mono_checkpoint);
  LoadStateDict(*model.mv, StateDict(*mv->mv), "", true, {}, o.mv_checkpoint);
}

}  // namespace floc::models
