// Parity of the LibTorch observation networks with the F3Loc reference (tests/golden/f3loc),
// parameters loaded by name from the fixtures (stored, or regenerated from their seeded recipe).
// LibTorch pulls in glog, whose CHECK macro would shadow Catch's: Catch comes last.
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "floc/models/blocks.h"
#include "floc/models/depth_nets.h"
#include "floc/models/observation_model.h"
#include "floc/models/precision.h"
#include "floc/models/resnet.h"
#include "floc/models/state_dict.h"
#include "tests/golden_params.h"
#include "tests/testing.h"
#undef CHECK
#include <ATen/autocast_mode.h>

#include <catch2/catch.hpp>
#include <set>

using namespace floc::models;

namespace {

struct Fixture {
  TensorDict all;
  TensorDict params;  // by the reference's names (stored or regenerated)
  torch::Tensor operator[](const std::string& k) const {
    auto it = all.find(k);
    REQUIRE(it != all.end());
    return it->second;
  }
};

Fixture Load(const std::string& name) {
  Fixture f;
  f.all = ReadTensorDict(floc::testing::GoldenDir() + "/f3loc/" + name);
  f.params = floc::testing::FixtureParameters(f.all, name);
  return f;
}

// max |a - b| / max |b|: the relative error at the scale of the tensor.
double RelErr(const torch::Tensor& a, const torch::Tensor& b) {
  REQUIRE(a.sizes() == b.sizes());
  const double scale = b.abs().max().item<double>();
  return (a.to(torch::kFloat64) - b.to(torch::kFloat64)).abs().max().item<double>() /
         (scale > 0 ? scale : 1.0);
}

}  // namespace

TEST_CASE("seeded fixtures: the parameter recipe regenerates the reference's draws exactly",
          "[parity][models]") {
  const Fixture f = Load("resnet18.pt");
  if (!f.all.count("param_seed")) {
    SUCCEED("a full fixture set (FLOC_GOLDEN_DIR): its parameters are stored, not regenerated");
    return;
  }
  // Sum of |p| over every float entry as computed by PyTorch from the same recipe (README).
  double sum_abs = 0;
  for (const auto& [k, v] : f.params) {
    if (v.is_floating_point()) sum_abs += v.to(torch::kFloat64).abs().sum().item<double>();
  }
  CHECK(sum_abs == Approx(197000.5130768501).epsilon(1e-9));
  CHECK(f.params.count("conv1.weight") == 1);
  CHECK(f.params.at("bn1.num_batches_tracked").item<int64_t>() == 0);
  CHECK_THROWS_WITH(floc::testing::RegenerateParameters(0, "conv1.weight 64 x\n", "toy.pt"),
                    Catch::Contains("toy.pt: param_names line 1"));
}

TEST_CASE("resnet18.pt: torchvision ResNet-18 trunk, every layer", "[parity][models]") {
  torch::NoGradGuard ng;
  const Fixture f = Load("resnet18.pt");
  ResNet net(ResNetOptions{18, {false, false, false}, 4, false});
  const auto rep = LoadStateDict(*net, f.params, "", true, {"fc."}, "resnet18.pt");
  CHECK(rep.ok());
  net->eval();
  const auto outs = net->ForwardLayers(f["image"]);
  for (int i = 0; i < 4; ++i) {
    INFO("layer" << i + 1);
    CHECK(RelErr(outs[i], f["layer" + std::to_string(i + 1)]) < 1e-4);
  }
}

TEST_CASE("ResNet-18 trunk: its channels-last run equals the plain NCHW one, values and gradients",
          "[models]") {
  torch::manual_seed(5);
  ResNet net(ResNetOptions{18, {false, false, false}, 2, false});
  net->train();  // batch statistics, as in training
  const torch::Tensor x = torch::randn({3, 3, 56, 72});
  // The plain form: the same modules, one after another, on NCHW tensors.
  auto plain = [&](const torch::Tensor& in) {
    torch::Tensor y = torch::relu(net->bn1->forward(net->conv1->forward(in.contiguous())));
    y = torch::max_pool2d(y, 3, 2, 1);
    std::vector<torch::Tensor> outs;
    for (int li = 0; li < 2; ++li) {
      y = net->layers[li]->forward(y);
      REQUIRE(y.is_contiguous());
      outs.push_back(y);
    }
    return outs;
  };
  auto grads = [&] {
    std::vector<torch::Tensor> g;
    for (const torch::Tensor& p : net->parameters()) {
      g.push_back(p.grad().clone());
      p.mutable_grad().zero_();
    }
    return g;
  };
  // The NCHW form inside ForwardLayers (trunk.layout: nchw, the same weights) gives the same
  // values too.
  std::vector<torch::Tensor> nchw;
  {
    ResNetOptions no = net->options();
    no.channels_last = false;
    ResNet nchw_net(no);
    nchw_net->train();
    torch::NoGradGuard ng;
    const auto src = net->named_parameters(), dst = nchw_net->named_parameters();
    for (const auto& kv : src) dst[kv.key()].copy_(kv.value());
    const auto bsrc = net->named_buffers(), bdst = nchw_net->named_buffers();
    for (const auto& kv : bsrc) bdst[kv.key()].copy_(kv.value());
    nchw = nchw_net->ForwardLayers(x);
  }
  const std::vector<torch::Tensor> ref = plain(x);
  for (int i = 0; i < 2; ++i) CHECK(RelErr(nchw[i], ref[i]) < 1e-6);
  (ref[0].square().sum() + ref[1].sum()).backward();
  const std::vector<torch::Tensor> g_ref = grads();
  const std::vector<torch::Tensor> outs = net->ForwardLayers(x);
  REQUIRE(outs.size() == 2);
  (outs[0].square().sum() + outs[1].sum()).backward();
  const std::vector<torch::Tensor> g = grads();
  for (int i = 0; i < 2; ++i) {
    CHECK(outs[i].is_contiguous());  // handed back in NCHW layout
    CHECK(RelErr(outs[i], ref[i]) < 1e-5);
  }
  CHECK(RelErr(net->forward(x), ref[1]) < 1e-5);
  REQUIRE(g.size() == g_ref.size());
  for (size_t i = 0; i < g.size(); ++i) {
    INFO("parameter " << i);
    CHECK(RelErr(g[i], g_ref[i]) < 1e-4);
  }
}

// Replacing a stride by dilation (a trous): with the same weights, every second row and column
// of the dilated trunk's output is the strided trunk's output. Holds for BasicBlock trunks, which
// torchvision refuses to dilate; checked at layer3 and layer4 with BatchNorm in eval mode.
TEST_CASE("ResNet-18 with dilated layer3 and layer4: its even pixels equal the strided trunk's",
          "[models]") {
  torch::manual_seed(11);
  torch::NoGradGuard ng;
  ResNet strided(ResNetOptions{18, {false, false, false}, 4, false});
  for (const auto& d :
       std::vector<std::array<bool, 3>>{{false, false, true}, {false, true, true}}) {
    ResNetOptions o = strided->options();
    o.dilate = d;
    ResNet dilated(o);
    const auto src = strided->named_parameters(), dst = dilated->named_parameters();
    REQUIRE(src.size() == dst.size());
    for (const auto& kv : src) dst[kv.key()].copy_(kv.value());
    // Non-trivial running statistics, so that eval-mode BatchNorm is not the identity.
    for (const auto& kv : strided->named_buffers()) {
      if (kv.key().find("running_") != std::string::npos) kv.value().uniform_(0.5, 1.5);
      dilated->named_buffers()[kv.key()].copy_(kv.value());
    }
    strided->eval();
    dilated->eval();
    const torch::Tensor x = torch::randn({2, 3, 128, 160});
    const auto a = strided->ForwardLayers(x), b = dilated->ForwardLayers(x);
    const int factor = d[1] ? 4 : 2;  // output stride 8 or 16 instead of 32
    CHECK(b[3].size(3) == a[3].size(3) * factor);
    const torch::Tensor sub =
        b[3].slice(2, 0, c10::nullopt, factor).slice(3, 0, c10::nullopt, factor);
    INFO("dilate layer3 " << d[1]);
    CHECK(RelErr(sub, a[3]) < 1e-5);
    if (d[1])
      CHECK(RelErr(b[2].slice(2, 0, c10::nullopt, 2).slice(3, 0, c10::nullopt, 2), a[2]) < 1e-5);
  }
}

TEST_CASE("bottleneck_dilated.pt: one dilated Bottleneck with a 1x1 downsample",
          "[parity][models]") {
  torch::NoGradGuard ng;
  const Fixture f = Load("bottleneck_dilated.pt");
  Bottleneck b(64, 16, 1, true, 2);
  LoadStateDict(*b, f.params, "", true, {}, "bottleneck_dilated.pt");
  b->eval();
  CHECK(RelErr(b->forward(f["input"]), f["output"]) < 1e-4);
}

TEST_CASE("mono_head.pt: single-frame head with and without mask (position-code quirk)",
          "[parity][models]") {
  torch::NoGradGuard ng;
  const Fixture f = Load("mono_head.pt");
  MonoDepthNet net(MonoNetOptions{});
  const auto rep = LoadStateDict(*net, f.params, "", false, {}, "mono_head.pt");
  CHECK(rep.unexpected.empty());
  CHECK(rep.mismatched.empty());
  for (const auto& m : rep.missing) REQUIRE(m.rfind("depth_feature.resnet.", 0) == 0);
  net->eval();
  const auto p = net->ForwardFeatures(f["feat"]);
  CHECK(RelErr(p.depth, f["d"]) < 1e-4);
  CHECK(RelErr(p.attn, f["attn"]) < 1e-4);
  CHECK(RelErr(p.prob, f["prob"]) < 1e-4);
  const auto pm = net->ForwardFeatures(f["feat"], f["mask"]);
  CHECK(RelErr(pm.depth, f["d_masked"]) < 1e-4);
  CHECK(RelErr(pm.attn, f["attn_masked"]) < 1e-4);
  CHECK(RelErr(pm.prob, f["prob_masked"]) < 1e-4);
  // The corrected position order differs when fH != fW (it is a real switch).
  MonoNetOptions fixed;
  fixed.position_code_quirk = false;
  MonoDepthNet net2(fixed);
  LoadStateDict(*net2, f.params, "", false);
  net2->eval();
  const double quirk_effect = RelErr(net2->ForwardFeatures(f["feat"]).attn, f["attn"]);
  INFO("corrected-order attention differs by " << quirk_effect);
  CHECK(quirk_effect > 1e-6);
}

TEST_CASE("mv_head.pt: multi-view net, every intermediate", "[parity][models]") {
  torch::NoGradGuard ng;
  const Fixture f = Load("mv_head.pt");
  MvDepthNet net(MvNetOptions{});
  const auto rep = LoadStateDict(*net, f.params, "", false, {}, "mv_head.pt");
  CHECK(rep.unexpected.empty());
  CHECK(rep.mismatched.empty());
  for (const auto& m : rep.missing) REQUIRE(m.rfind("depth_feature.resnet.", 0) == 0);
  net->eval();
  const auto r = net->ForwardFeatures(f["feats"], f["ref_pose"], f["src_pose"], {},
                                      /*keep_volumes=*/true);
  CHECK(RelErr(r.column_feat, f["column_feat"]) < 1e-4);
  CHECK(RelErr(r.feat_vol, f["feat_vol"]) < 1e-4);
  CHECK(torch::equal(r.valid_vol, f["valid_vol"]));
  CHECK(RelErr(r.cost_vol, f["cost_vol"]) < 1e-4);
  {  // The broadcast variance against F3Loc's formula over the volume of every view.
    const torch::Tensor vm = r.valid_vol.unsqueeze(2).to(torch::kFloat);
    const torch::Tensor count = r.valid_vol.sum(1).unsqueeze(1).to(torch::kFloat);
    const torch::Tensor fv = r.feat_vol * vm;
    const torch::Tensor plain =
        ((fv - (fv.sum(1) / count).unsqueeze(1)).pow(2) * vm).sum(1) / count;
    CHECK(RelErr(r.cost_vol, plain) < 1e-5);
  }
  CHECK(RelErr(r.cost_filtered, f["cost_filtered"]) < 1e-4);
  CHECK(RelErr(r.out.prob, f["prob"]) < 1e-4);
  CHECK(RelErr(r.out.depth, f["d"]) < 1e-4);
}

TEST_CASE("selector.pt: selection weights, resized mono probabilities, fusion",
          "[parity][models]") {
  torch::NoGradGuard ng;
  const Fixture f = Load("selector.pt");
  Selector s(3, 64);
  LoadStateDict(*s, f.params, "", true, {}, "selector.pt");
  s->eval();
  const torch::Tensor w = s->forward(f["rel_pose"], f["d_pair"]);
  CHECK(RelErr(w, f["weights"]) < 1e-4);
  const auto fused = FuseProbabilities(f["weights"], f["prob_mv"], f["prob_mono"],
                                       DepthHypotheses(0.1, 15.0, -0.2, 128));
  CHECK(RelErr(fused.prob_mono_resized, f["prob_mono_resized"]) < 1e-4);
  CHECK(RelErr(fused.prob, f["prob_comp"]) < 1e-4);
  CHECK(RelErr(fused.depth, f["d_comp"]) < 1e-4);
}

TEST_CASE("loss.pt: L1 + (1 - cosine) shape loss", "[parity][models]") {
  const Fixture f = Load("loss.pt");
  const auto l = ComputeDepthLoss(f["pred"], f["gt"], 1.0);
  CHECK(l.l1.item<double>() == Approx(f["l1"].item<double>()).epsilon(1e-5));
  CHECK(l.shape.item<double>() == Approx(f["shape"].item<double>()).epsilon(1e-4));
  CHECK(l.total.item<double>() == Approx(f["total_w1"].item<double>()).epsilon(1e-5));
}

TEST_CASE("ResNet-50 (dilated layer4) state-dict keys and shapes equal torchvision's",
          "[parity][models]") {
  ResNet net(ResNetOptions{50, {false, false, true}, 4, true});
  std::map<std::string, std::string> ours;
  for (const auto& [k, t] : StateDict(*net)) {
    std::string s;
    for (int64_t i = 0; i < t.dim(); ++i) s += std::to_string(t.size(i)) + " ";
    ours[k] = s;
  }
  std::ifstream in(floc::testing::GoldenDir() + "/f3loc/resnet50_state_dict_keys.txt");
  REQUIRE(in);
  std::map<std::string, std::string> ref;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream ss(line);
    std::string name, dims, d;
    ss >> name;
    while (ss >> d) dims += d + " ";
    ref[name] = dims;
  }
  REQUIRE(ref.size() == 320);
  CHECK(ours == ref);
}

namespace {

// An image mask [N, H, W] at the feature grid, true where valid (nearest neighbour, as F3Loc).
torch::Tensor PlainResizeMask(const torch::Tensor& mask, int64_t fH, int64_t fW) {
  namespace F = torch::nn::functional;
  return F::interpolate(
             mask.to(torch::kFloat).unsqueeze(1),
             F::InterpolateFuncOptions().size(std::vector<int64_t>{fH, fW}).mode(torch::kNearest))
             .squeeze(1) > 0.5;
}

// F3Loc's multi-view head as written (mv_depth_feature_res): the features concatenated with the
// row code, a key and a value for every position, one query per column. MvHeadImpl::forward
// projects the query instead (the same sums in another order).
std::pair<torch::Tensor, torch::Tensor> PlainMvHead(MvHeadImpl& h, const torch::Tensor& feat,
                                                    const torch::Tensor& mask) {
  torch::Tensor x = h.conv->forward(feat);
  const int64_t B = x.size(0), C = x.size(1), fH = x.size(2), fW = x.size(3);
  torch::Tensor query, attn_mask;
  if (mask.defined()) {
    const torch::Tensor m = PlainResizeMask(mask, fH, fW);
    query = (x * m.unsqueeze(1)).sum(-2) / m.sum(-2).unsqueeze(-2);
    query = torch::nan_to_num(query, 0.0, 0.0, 0.0);
    attn_mask = torch::logical_not(m).permute({0, 2, 1}).reshape({B * fW, 1, fH});
  } else {
    query = x.mean(2);
  }
  query = query.permute({0, 2, 1});
  x = x.reshape({B, C, fH * fW}).permute({0, 2, 1});
  const torch::Tensor pos_y = torch::linspace(0, 1, fH, x.options()) - 0.5;
  const torch::Tensor pos = h.pos_mlp_1d->forward(pos_y.unsqueeze(1))
                                .unsqueeze(1)
                                .expand({fH, fW, 32})
                                .reshape({fH * fW, 32});
  x = torch::cat({x, pos.unsqueeze(0).expand({B, fH * fW, 32})}, -1);
  const torch::Tensor q = h.q_proj->forward(query).reshape({B * fW, 1, C});
  auto columns = [&](const torch::Tensor& t) {
    return t.reshape({B, fH, fW, C}).permute({0, 2, 1, 3}).reshape({B * fW, fH, C});
  };
  const torch::Tensor k = columns(h.k_proj->forward(x)), v = columns(h.v_proj->forward(x));
  torch::Tensor qk = torch::einsum("nld,nsd->nls", {q, k});
  if (attn_mask.defined()) qk = qk.masked_fill(attn_mask, -std::numeric_limits<float>::infinity());
  const torch::Tensor w = torch::softmax(qk / (double(C) * C), 2);
  const torch::Tensor out = torch::einsum("nsd,nls->nld", {v, w});
  return {out.reshape({B, fW, C}), w.reshape({B, fW, fH})};
}

// F3Loc's single-frame head as written (depth_feature_res): keys and values for every position of
// the features concatenated with the 2-D code. MonoHeadImpl::forward projects the query instead.
std::pair<torch::Tensor, torch::Tensor> PlainMonoHead(MonoHeadImpl& h, bool quirk,
                                                      const torch::Tensor& feat,
                                                      const torch::Tensor& mask) {
  torch::Tensor x = h.conv->forward(feat);
  const int64_t N = x.size(0), C = x.size(1), fH = x.size(2), fW = x.size(3);
  torch::Tensor query = x.mean(2).permute({0, 2, 1});
  x = x.reshape({N, C, fH * fW}).permute({0, 2, 1});
  const torch::Tensor pos_x = torch::linspace(0, 1, fW, x.options()) - 0.5,
                      pos_y = torch::linspace(0, 1, fH, x.options()) - 0.5;
  torch::Tensor grid;
  if (quirk) {
    auto g = torch::meshgrid({pos_x, pos_y}, "ij");
    grid = torch::stack({g[0], g[1]}, -1).reshape({fW * fH, 2});
  } else {
    auto g = torch::meshgrid({pos_y, pos_x}, "ij");
    grid = torch::stack({g[1], g[0]}, -1).reshape({fH * fW, 2});
  }
  x = torch::cat({x, h.pos_mlp_2d->forward(grid).unsqueeze(0).expand({N, fH * fW, 32})}, -1);
  query = torch::cat(
      {query, h.pos_mlp_1d->forward(pos_x.reshape({fW, 1})).unsqueeze(0).expand({N, fW, 32})}, -1);
  torch::Tensor attn_mask;
  if (mask.defined()) {
    const torch::Tensor m = PlainResizeMask(mask, fH, fW);
    attn_mask = torch::logical_not(m).reshape({N, 1, fH * fW}).expand({N, fW, fH * fW});
  }
  const torch::Tensor q = h.q_proj->forward(query), k = h.k_proj->forward(x),
                      v = h.v_proj->forward(x);
  torch::Tensor qk = torch::einsum("nld,nsd->nls", {q, k});
  if (attn_mask.defined()) qk = qk.masked_fill(attn_mask, -std::numeric_limits<float>::infinity());
  const torch::Tensor w = torch::softmax(qk / (double(C) * C), 2);
  return {torch::einsum("nsd,nls->nld", {v, w}), w};
}

// Values, the input's gradient and every parameter's gradient of a head against its plain form.
// A conv bias that feeds a batch norm has a zero gradient up to rounding: it is held to an
// absolute bound at the scale of the others.
template <typename Head, typename Fast, typename Plain>
void CompareHeads(Head& head, const torch::Tensor& feat0, Fast fast_fn, Plain plain_fn) {
  auto run = [&](bool plain) {
    head->zero_grad();
    const torch::Tensor feat = feat0.clone().requires_grad_();
    const auto [out, w] = plain ? plain_fn(feat) : fast_fn(feat);
    // A loss that reads every output and the attention weights.
    const torch::Tensor g = torch::linspace(-1, 1, out.numel()).reshape(out.sizes());
    ((out * g).sum() + (w * w).sum()).backward();
    std::vector<torch::Tensor> r = {out.detach(), w.detach(), feat.grad()};
    for (const auto& p : head->parameters()) r.push_back(p.grad().clone());
    return r;
  };
  const auto fast = run(false), plain = run(true);
  REQUIRE(fast.size() == plain.size());
  const auto names = head->named_parameters().keys();
  for (size_t i = 0; i < fast.size(); ++i) {
    const std::string name = i < 3 ? std::string("out, w, feat grad") : names[i - 3];
    INFO("tensor " << i << " (" << name << "): max " << plain[i].abs().max().item().toDouble());
    REQUIRE(fast[i].sizes() == plain[i].sizes());
    if (name == "conv.convbn.convbn.0.bias")
      CHECK((fast[i] - plain[i]).abs().max().item().toDouble() < 1e-5);
    else
      CHECK(RelErr(fast[i], plain[i]) < 1e-5);
  }
}

}  // namespace

TEST_CASE("mv head: the projected query equals F3Loc's keys and values, values and gradients",
          "[models]") {
  torch::manual_seed(5);
  MvHead head(32, 16);
  const torch::Tensor feat = torch::randn({3, 32, 6, 10});
  torch::Tensor mask = torch::ones({3, 24, 40});
  mask.index_put_({0, torch::indexing::Slice(0, 8)}, 0);  // rows 0-1 of the feature grid
  mask.index_put_({1, torch::indexing::Slice(0, 12), torch::indexing::Slice(0, 12)}, 0);
  for (const bool masked : {false, true}) {
    INFO("masked " << masked);
    const torch::Tensor m = masked ? mask : torch::Tensor();
    CompareHeads(
        head, feat, [&](const torch::Tensor& x) { return head->forward(x, m); },
        [&](const torch::Tensor& x) { return PlainMvHead(*head, x, m); });
  }
}

TEST_CASE("mono head: the projected query equals F3Loc's keys and values, values and gradients",
          "[models]") {
  torch::manual_seed(6);
  const torch::Tensor feat = torch::randn({3, 24, 5, 8});
  torch::Tensor mask = torch::ones({3, 20, 32});
  mask.index_put_({0, torch::indexing::Slice(0, 8)}, 0);
  mask.index_put_({2, torch::indexing::Slice(), torch::indexing::Slice(0, 12)}, 0);
  for (const bool quirk : {true, false}) {
    MonoHead head(24, 16, quirk);
    for (const bool masked : {false, true}) {
      INFO("quirk " << quirk << ", masked " << masked);
      const torch::Tensor m = masked ? mask : torch::Tensor();
      CompareHeads(
          head, feat, [&](const torch::Tensor& x) { return head->forward(x, m); },
          [&](const torch::Tensor& x) { return PlainMonoHead(*head, quirk, x, m); });
    }
  }
}

TEST_CASE("mv net: a stride-8 trunk (20 columns) pads the cost filter and trains", "[models]") {
  torch::manual_seed(0);
  MvNetOptions o;
  o.trunk.depth = 18;
  o.trunk.last_layer = 2;  // stride 8: 20 columns at 160 px, not a multiple of the filter's 8
  MvDepthNet net(o);
  const int N = 2, L = 3;
  const torch::Tensor ref = torch::randn({N, 3, 120, 160}), src = torch::randn({N, L, 3, 120, 160});
  const torch::Tensor ref_pose = torch::zeros({N, 3});
  const torch::Tensor src_pose =
      torch::tensor({-0.3f, 0.f, 0.f, -0.2f, 0.f, 0.1f, -0.1f, 0.05f, 0.f})
          .reshape({1, L, 3})
          .repeat({N, 1, 1});
  const DepthPrediction p = net->forward(ref, src, ref_pose, src_pose);
  REQUIRE(p.depth.sizes() == torch::IntArrayRef({N, 20}));
  REQUIRE(p.prob.sizes() == torch::IntArrayRef({N, 20, o.depth.num_hypotheses}));
  CHECK(torch::allclose(p.prob.sum(-1), torch::ones({N, 20}), 1e-5, 1e-5));
  p.depth.sum().backward();
  const torch::Tensor g = net->cost_filter->conv->weight.grad();
  REQUIRE(g.defined());
  CHECK(g.abs().sum().item<double>() > 0);
  CHECK(torch::isfinite(p.depth).all().item<bool>());
}

TEST_CASE("mv net with 3DP's upsampling: full trunk, transposed convolutions back to 20 columns",
          "[models]") {
  torch::manual_seed(0);
  ModelOptions mo;
  mo.type = ModelType::kMv;
  mo.mv.trunk.depth = 18;
  mo.mv.trunk.last_layer = 4;   // stride 32: 5 columns at 160 px ...
  mo.mv.upsample = {256, 128};  // ... twice doubled: 20
  ObservationModel model(mo);
  CHECK(model->OutputColumns(160) == 20);
  CHECK_THAT(model->Architecture(), Catch::Contains("to layer4] up256 up128"));
  // BN + ReLU between the transposed convolutions, none after the last (3DP's layout).
  const auto& up = model->mv->depth_feature->upsample;
  REQUIRE(up);
  CHECK(up->size() == 4);
  const torch::Tensor f = model->mv->depth_feature->Features(torch::randn({2, 3, 120, 160}));
  CHECK(f.sizes() == torch::IntArrayRef({2, 128, 16, 20}));
  const int N = 1, L = 3;
  const ModelOutput out =
      model->forward(torch::randn({N, 3, 120, 160}), torch::randn({N, L, 3, 120, 160}),
                     torch::zeros({N, 3}), torch::zeros({N, L, 3}));
  CHECK(out.depth.sizes() == torch::IntArrayRef({N, 20}));
  // An encoder's full ResNet-18 (torchvision names) initializes the whole trunk.
  ResNetOptions enc_o;
  enc_o.depth = 18;
  ResNet enc(enc_o);
  TensorDict w;
  for (const auto& p : enc->named_parameters()) w[p.key()] = p.value().detach().clone();
  for (const auto& b : enc->named_buffers()) w[b.key()] = b.value().detach().clone();
  const auto reps = model->InitTrunks(w, "");
  REQUIRE(reps.size() == 1);
  CHECK(torch::equal(model->mv->depth_feature->resnet->layers[3]->named_parameters()[0].value(),
                     enc->layers[3]->named_parameters()[0].value()));
  // A single-frame run's trunk to layer2 (under its checkpoint prefix) goes over it: conv1 to
  // layer2 from the run, layer3 and layer4 stay the encoder's (3DP_m from 3DP_s).
  ResNetOptions s_o = enc_o;
  s_o.last_layer = 2;
  ResNet s_trunk(s_o);
  TensorDict run;
  const std::string prefix = "model.mono.depth_feature.resnet.0.";
  for (const auto& p : s_trunk->named_parameters())
    run[prefix + p.key()] = p.value().detach().clone();
  for (const auto& b : s_trunk->named_buffers()) run[prefix + b.key()] = b.value().detach().clone();
  run["model.mono.head.weight"] = torch::zeros({3});  // other keys of the checkpoint: not read
  const auto over = model->InitTrunks(run, prefix, /*partial=*/true);
  REQUIRE(over.size() == 1);
  CHECK(over[0].loaded == static_cast<int>(run.size()) - 1);
  const auto& trunk = model->mv->depth_feature->resnet;
  CHECK(torch::equal(trunk->layers[1]->named_parameters()[0].value(),
                     s_trunk->layers[1]->named_parameters()[0].value()));
  CHECK_FALSE(torch::equal(trunk->layers[1]->named_parameters()[0].value(),
                           enc->layers[1]->named_parameters()[0].value()));
  CHECK(torch::equal(trunk->layers[3]->named_parameters()[0].value(),
                     enc->layers[3]->named_parameters()[0].value()));
  // Without partial, the same weights are refused: layer3 and layer4 are missing.
  CHECK_THROWS_WITH(model->InitTrunks(run, prefix), Catch::Contains("layer3"));
}

TEST_CASE("mixed precision: a bf16 training step stays near float32, in float32 weights and grads",
          "[models]") {
  for (const ModelType type : {ModelType::kMono, ModelType::kMv}) {
    INFO("model " << ModelTypeName(type));
    torch::manual_seed(4);
    ModelOptions mo;
    mo.type = type;
    mo.mono.trunk.depth = mo.mv.trunk.depth = 18;
    mo.mono.trunk.dilate = {false, false, false};
    mo.mono.trunk.last_layer = mo.mv.trunk.last_layer = 2;
    mo.mono.position_code_quirk = false;
    ObservationModel model(mo);
    model->train();
    const int N = 2, L = mo.source_frames;
    torch::Tensor ref = torch::randn({N, 3, 120, 160}), src = torch::randn({N, L, 3, 120, 160}),
                  ref_pose = torch::zeros({N, 3});
    const torch::Tensor src_pose =
        torch::tensor({-0.3f, 0.f, 0.f, -0.2f, 0.f, 0.1f, -0.1f, 0.05f, 0.f})
            .reshape({1, L, 3})
            .repeat({N, 1, 1});
    const torch::Tensor gt = torch::rand({N, 20}) * 4 + 1;
    // The precisions of the model's ResNet trunks.
    auto trunk_precisions = [&] {
      std::set<std::string> ps;
      for (const auto& m : model->modules(false))
        if (const auto* r = m->as<ResNetImpl>()) ps.insert(PrecisionName(r->precision()));
      return ps;
    };
    // One forward and backward at `p`, as the trainer runs it: the loss in float32.
    auto step = [&](Precision p) {
      for (const torch::Tensor& w : model->parameters())
        if (w.grad().defined()) w.mutable_grad().zero_();
      torch::Tensor depth;
      {
        const ScopedTrunkPrecision trunks(*model, p);
        CHECK(trunk_precisions() == std::set<std::string>{PrecisionName(p)});
        depth = model->forward(ref, src, ref_pose, src_pose).depth;
        CHECK_FALSE(at::autocast::is_cpu_enabled());  // only inside the trunks
        CHECK(depth.scalar_type() == torch::kFloat);
      }
      // the scope restores the state
      CHECK(trunk_precisions() == std::set<std::string>{"fp32"});
      ComputeDepthLoss(depth, gt, 1.0).total.backward();
      std::vector<torch::Tensor> grads;
      for (const torch::Tensor& w : model->parameters()) {
        REQUIRE(w.grad().defined());
        CHECK(w.grad().scalar_type() == torch::kFloat);
        grads.push_back(w.grad().clone());
      }
      return std::make_pair(depth.detach(), grads);
    };
    const auto [d32, g32] = step(Precision::kFp32);
    const auto [d16, g16] = step(Precision::kBf16);
    // The yardstick: how far float32's own gradient moves when the images change by bfloat16's
    // rounding (relative 2^-8). At random initialization, with batch statistics, the gradients
    // are ill-conditioned (sums of many opposite terms): that alone moves them by 7 % (mono) and
    // 20 % (mv) here, and bf16 by 9 % and 35 %.
    const torch::Tensor ref0 = ref.clone();
    ref = ref0 * (1 + std::ldexp(1.0, -8) * torch::randn_like(ref0));
    const auto [dp, gp] = step(Precision::kFp32);
    ref = ref0;
    for (const torch::Tensor& w : model->parameters()) CHECK(w.scalar_type() == torch::kFloat);
    // bfloat16 keeps 8 bits of mantissa: near, and not equal (the bf16 path really ran).
    CHECK(RelErr(d16, d32) < 2e-2);
    CHECK(RelErr(d16, d32) > 1e-5);
    auto flat = [](const std::vector<torch::Tensor>& gs) {
      std::vector<torch::Tensor> f;
      for (const auto& g : gs) f.push_back(g.flatten());
      return torch::cat(f);
    };
    const torch::Tensor all32 = flat(g32), all16 = flat(g16), perturbed = flat(gp);
    // Gradients as a whole, against the yardstick.
    const double err16 = ((all16 - all32).norm() / all32.norm()).item<double>();
    const double err_noise = ((perturbed - all32).norm() / all32.norm()).item<double>();
    INFO("gradient: bf16 relative norm error " << err16 << ", float32 with rounded images "
                                               << err_noise);
    CHECK(err16 < 2.5 * err_noise);
    CHECK(torch::cosine_similarity(all16, all32, 0).item<double>() > 0.9);
  }
}

TEST_CASE("SampleColumns equals grid_sample on the one-pixel-wide map, values and gradients",
          "[models]") {
  torch::manual_seed(6);
  const int64_t B = 3, C = 5, W = 8, Wq = 8, D = 6;
  const torch::Tensor feat = torch::randn({B, C, W}).requires_grad_(true);
  torch::Tensor g = torch::rand({B, Wq, D}) * 2.6 - 1.3;  // inside and outside (-1, 1)
  g.index_put_({0, 0, 0}, -1.0);                          // the outer edges ...
  g.index_put_({0, 0, 1}, 1.0);
  g.index_put_({0, 0, 2}, 1.0 / W - 1);                             // ... a column centre ...
  g.index_put_({0, 0, 3}, std::numeric_limits<float>::infinity());  // ... and no position
  g.index_put_({0, 0, 4}, std::numeric_limits<float>::quiet_NaN());
  namespace F = torch::nn::functional;
  // The plain form: F3Loc's call.
  const torch::Tensor grid = torch::stack({torch::zeros_like(g), g}, -1);  // [B, Wq, D, 2]
  const torch::Tensor ref = F::grid_sample(feat.reshape({B, C, W, 1}), grid,
                                           F::GridSampleFuncOptions()
                                               .mode(torch::kBilinear)
                                               .padding_mode(torch::kZeros)
                                               .align_corners(false));
  const torch::Tensor out = SampleColumns(feat, g);
  REQUIRE(out.sizes() == ref.sizes());
  CHECK(torch::isfinite(out).all().item<bool>());
  // grid_sample reads nothing at an infinite position; a NaN one it does not define: not compared.
  const torch::Tensor keep = torch::isfinite(g).unsqueeze(1).expand_as(ref);
  CHECK(RelErr(out.masked_select(keep), ref.masked_select(keep)) < 1e-6);
  const torch::Tensor w = torch::randn_like(ref).masked_fill(keep.logical_not(), 0);
  const torch::Tensor g_ref =
      torch::autograd::grad({(ref.masked_fill(keep.logical_not(), 0) * w).sum()}, {feat})[0];
  const torch::Tensor g_out = torch::autograd::grad({(out * w).sum()}, {feat})[0];
  CHECK(RelErr(g_out, g_ref) < 1e-6);
  CHECK_THROWS(SampleColumns(feat, g.requires_grad_(true)));
}
