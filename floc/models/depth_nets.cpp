#include "floc/models/depth_nets.h"

#include <fmt/format.h>

#include <limits>

#include "floc/core/error.h"

namespace floc::models {
namespace nn = torch::nn;
namespace F = torch::nn::functional;
using torch::indexing::Slice;

namespace {

// Nearest-neighbour resize of an image mask [N, H, W] to the feature grid, true where valid.
torch::Tensor ResizeMask(const torch::Tensor& mask, int64_t fH, int64_t fW) {
  torch::Tensor m = mask.to(torch::kFloat).unsqueeze(1);
  m = F::interpolate(
      m, F::InterpolateFuncOptions().size(std::vector<int64_t>{fH, fW}).mode(torch::kNearest));
  return m.squeeze(1) > 0.5;
}

}  // namespace

MonoHeadImpl::MonoHeadImpl(int in_channels, int channels, bool quirk) : quirk_(quirk) {
  conv = register_module("conv", ConvBnReLU(in_channels, channels, 3, 1, 1));
  pos_mlp_2d = register_module("pos_mlp_2d", PositionMlp(2, 32));
  pos_mlp_1d = register_module("pos_mlp_1d", PositionMlp(1, 32));
  q_proj =
      register_module("q_proj", nn::Linear(nn::LinearOptions(channels + 32, channels).bias(false)));
  k_proj =
      register_module("k_proj", nn::Linear(nn::LinearOptions(channels + 32, channels).bias(false)));
  v_proj =
      register_module("v_proj", nn::Linear(nn::LinearOptions(channels + 32, channels).bias(false)));
}

// As in MvHeadImpl::forward (which says why), the query is projected instead of every position:
// q k = (q Wk_x) x + (q Wk_p) pos2d, sum w v = (sum w x) Wv_x + (sum w pos2d) Wv_p. Forward and
// backward on [8, 128, 15, 20] (the CPU preset's batch), 2 threads: 16.1 -> 12.3 ms. The plain
// form (F3Loc's) is in tests/models_parity_test.cpp, which compares values and gradients.
std::pair<torch::Tensor, torch::Tensor> MonoHeadImpl::forward(const torch::Tensor& feat,
                                                              const torch::Tensor& mask) {
  const torch::Tensor x4 = conv->forward(feat.contiguous(torch::MemoryFormat::ChannelsLast));
  const int64_t N = x4.size(0), C = x4.size(1), fH = x4.size(2), fW = x4.size(3);
  const torch::Tensor xhw = x4.permute({0, 2, 3, 1});    // [N, fH, fW, C], a view
  torch::Tensor query = xhw.mean(1);                     // [N, fW, C]
  const torch::Tensor x = xhw.reshape({N, fH * fW, C});  // row-major (h, w)
  const auto opts = x.options();
  torch::Tensor pos_x = torch::linspace(0, 1, fW, opts) - 0.5,
                pos_y = torch::linspace(0, 1, fH, opts) - 0.5;
  torch::Tensor grid;
  if (quirk_) {
    // F3Loc: meshgrid(pos_x, pos_y) (ij) is (fW, fH) and is flattened w-major, while the features
    // are flattened h-major; the two orders disagree unless fH == fW.
    auto g = torch::meshgrid({pos_x, pos_y}, "ij");
    grid = torch::stack({g[0], g[1]}, -1).reshape({fW * fH, 2});
  } else {
    auto g = torch::meshgrid({pos_y, pos_x}, "ij");  // [fH, fW]: feature (h, w) gets (x_w, y_h)
    grid = torch::stack({g[1], g[0]}, -1).reshape({fH * fW, 2});
  }
  const torch::Tensor pos2d = pos_mlp_2d->forward(grid);  // [fH fW, 32]
  const torch::Tensor pos1d =
      pos_mlp_1d->forward(pos_x.reshape({fW, 1})).unsqueeze(0).expand({N, fW, 32});
  query = torch::cat({query, pos1d}, -1);
  const torch::Tensor q = q_proj->forward(query);                // [N, fW, C]
  const torch::Tensor wk = k_proj->weight, wv = v_proj->weight;  // [C, C + 32]
  torch::Tensor qk = torch::bmm(torch::matmul(q, wk.narrow(1, 0, C)), x.transpose(1, 2)) +
                     torch::matmul(torch::matmul(q, wk.narrow(1, C, 32)), pos2d.t());
  if (mask.defined()) {
    qk = qk.masked_fill(torch::logical_not(ResizeMask(mask, fH, fW)).reshape({N, 1, fH * fW}),
                        -std::numeric_limits<float>::infinity());
  }
  const double d = static_cast<double>(C);
  const torch::Tensor w = torch::softmax(qk / (d * d), 2);  // [N, fW, fH fW]
  const torch::Tensor out = torch::matmul(torch::bmm(w, x), wv.narrow(1, 0, C).t()) +
                            torch::matmul(torch::matmul(w, pos2d), wv.narrow(1, C, 32).t());
  return {out, w};
}

MonoFeatureImpl::MonoFeatureImpl(const MonoNetOptions& o) {
  trunk = ResNet(o.trunk);
  resnet = register_module("resnet", nn::Sequential(trunk));
  head = MonoHead(trunk->OutChannels(), o.feature_channels, o.position_code_quirk);
  // The head's modules sit directly under depth_feature, as in F3Loc.
  register_module("conv", head->conv);
  register_module("pos_mlp_2d", head->pos_mlp_2d);
  register_module("pos_mlp_1d", head->pos_mlp_1d);
  register_module("q_proj", head->q_proj);
  register_module("k_proj", head->k_proj);
  register_module("v_proj", head->v_proj);
}

std::pair<torch::Tensor, torch::Tensor> MonoFeatureImpl::forward(const torch::Tensor& image,
                                                                 const torch::Tensor& mask) {
  return head->forward(trunk->forward(image), mask);
}

MonoDepthNetImpl::MonoDepthNetImpl(const MonoNetOptions& o) : options_(o) {
  if (o.feature_channels != o.depth.num_hypotheses) {
    throw Error(fmt::format(
        "mono net: feature_channels ({}) must equal the number of depth hypotheses ({}): the "
        "attention outputs are the logits over them",
        o.feature_channels, o.depth.num_hypotheses));
  }
  depth_feature = register_module("depth_feature", MonoFeature(o));
  // Not a buffer: F3Loc's state dicts have no such key.
  d_vals_ = DepthHypotheses(o.depth.d_min, o.depth.d_max, o.depth.d_hyp, o.depth.num_hypotheses);
}

DepthPrediction MonoDepthNetImpl::Finish(const torch::Tensor& logits, const torch::Tensor& attn) {
  DepthPrediction p;
  p.prob = torch::softmax(logits, -1);
  p.depth = (p.prob * d_vals_.to(p.prob.device())).sum(-1);
  p.attn = attn;
  return p;
}

DepthPrediction MonoDepthNetImpl::forward(const torch::Tensor& image, const torch::Tensor& mask) {
  auto [logits, attn] = depth_feature->forward(image, mask);
  return Finish(logits, attn);
}

DepthPrediction MonoDepthNetImpl::ForwardFeatures(const torch::Tensor& feat,
                                                  const torch::Tensor& mask) {
  auto [logits, attn] = depth_feature->head->forward(feat, mask);
  return Finish(logits, attn);
}

MvHeadImpl::MvHeadImpl(int in_channels, int channels) : channels_(channels) {
  conv = register_module("conv", ConvBnReLU(in_channels, channels, 3, 1, 1));
  pos_mlp_1d = register_module("pos_mlp_1d", PositionMlp(1, 32));
  q_proj = register_module("q_proj", nn::Linear(nn::LinearOptions(channels, channels).bias(false)));
  k_proj =
      register_module("k_proj", nn::Linear(nn::LinearOptions(channels + 32, channels).bias(false)));
  v_proj =
      register_module("v_proj", nn::Linear(nn::LinearOptions(channels + 32, channels).bias(false)));
}

// F3Loc's head projects every feature position to a key and a value (k_proj, v_proj over the
// features concatenated with a row code) and lets each column's one query attend over its rows.
// Both projections are linear without bias, so the query is projected instead: q k = (q Wk_x) x +
// (q Wk_p) pos, and the weighted sum of values is Wv_x (sum w x) + Wv_p (sum w pos). That is the
// same arithmetic up to the order of additions, without the [B, fH fW, C + 32] concatenation, the
// two projections of every position and their column-major copies, which halves the head's
// forward and backward time at 40 columns (docs/PERFORMANCE.md). The plain form is in
// tests/models_parity_test.cpp, which compares values and gradients. The conv runs in
// channels-last layout, in which [B, fH, fW, C] is a view.
std::pair<torch::Tensor, torch::Tensor> MvHeadImpl::forward(const torch::Tensor& feat,
                                                            const torch::Tensor& mask) {
  const torch::Tensor x4 = conv->forward(feat.contiguous(torch::MemoryFormat::ChannelsLast));
  const int64_t fH = x4.size(2), fW = x4.size(3);
  const torch::Tensor x = x4.permute({0, 2, 3, 1});  // [B, fH, fW, C]
  torch::Tensor query, m;
  if (mask.defined()) {
    m = ResizeMask(mask, fH, fW);  // [B, fH, fW]
    const torch::Tensor mf = m.to(x.scalar_type());
    query = (x * mf.unsqueeze(-1)).sum(1) / mf.sum(1).unsqueeze(-1);
    query = torch::nan_to_num(query, 0.0, 0.0, 0.0);
  } else {
    query = x.mean(1);  // [B, fW, C]
  }
  const torch::Tensor q = q_proj->forward(query);  // [B, fW, C]
  const torch::Tensor pos_y = torch::linspace(0, 1, fH, x.options()) - 0.5;
  const torch::Tensor pos = pos_mlp_1d->forward(pos_y.unsqueeze(1));      // [fH, 32]
  const torch::Tensor wk = k_proj->weight, wv = v_proj->weight;           // [C, C + 32]
  const torch::Tensor qx = torch::matmul(q, wk.narrow(1, 0, channels_)),  // [B, fW, C]
      qp = torch::matmul(q, wk.narrow(1, channels_, 32));                 // [B, fW, 32]
  torch::Tensor qk = (x * qx.unsqueeze(1)).sum(-1) + torch::matmul(pos, qp.transpose(1, 2));
  if (m.defined())
    qk = qk.masked_fill(torch::logical_not(m), -std::numeric_limits<float>::infinity());
  const double d = static_cast<double>(channels_);
  const torch::Tensor w = torch::softmax(qk / (d * d), 1);  // [B, fH, fW], over the rows
  const torch::Tensor xa = (x * w.unsqueeze(-1)).sum(1);    // [B, fW, C]
  const torch::Tensor wt = w.transpose(1, 2);               // [B, fW, fH]
  const torch::Tensor out = torch::matmul(xa, wv.narrow(1, 0, channels_).t()) +
                            torch::matmul(torch::matmul(wt, pos), wv.narrow(1, channels_, 32).t());
  return {out, wt.contiguous()};
}

MvFeatureImpl::MvFeatureImpl(const MvNetOptions& o) {
  resnet = register_module("resnet", ResNet(o.trunk));
  int in = resnet->OutChannels();
  if (!o.upsample.empty()) {
    upsample = nn::Sequential();
    for (size_t i = 0; i < o.upsample.size(); ++i) {
      upsample->push_back(nn::ConvTranspose2d(
          nn::ConvTranspose2dOptions(in, o.upsample[i], 2).stride(2).bias(false)));
      if (i + 1 < o.upsample.size()) {
        upsample->push_back(nn::BatchNorm2d(o.upsample[i]));
        upsample->push_back(nn::ReLU());
      }
      in = o.upsample[i];
    }
    register_module("upsample", upsample);
  }
  head = MvHead(in, o.feature_channels);
  register_module("conv", head->conv);
  register_module("pos_mlp_1d", head->pos_mlp_1d);
  register_module("q_proj", head->q_proj);
  register_module("k_proj", head->k_proj);
  register_module("v_proj", head->v_proj);
}

torch::Tensor MvFeatureImpl::Features(const torch::Tensor& image) {
  const torch::Tensor f = resnet->forward(image);
  return upsample ? upsample->forward(f) : f;
}

std::pair<torch::Tensor, torch::Tensor> MvFeatureImpl::forward(const torch::Tensor& image,
                                                               const torch::Tensor& mask) {
  return head->forward(Features(image), mask);
}

CostFilterImpl::CostFilterImpl(int c) {
  cbr1 = register_module("cbr1", ConvBnReLU(c, 8, 3, 1, 1));
  down1 = register_module("down1",
                          nn::Sequential(ConvBnReLU(8, 16, 3, 2, 1), ConvBnReLU(16, 16, 3, 1, 1)));
  down2 = register_module("down2",
                          nn::Sequential(ConvBnReLU(16, 32, 3, 2, 1), ConvBnReLU(32, 32, 3, 1, 1)));
  down3 = register_module("down3",
                          nn::Sequential(ConvBnReLU(32, 64, 3, 2, 1), ConvBnReLU(64, 64, 3, 1, 1)));
  up1 = register_module("up1", ConvTransBnReLU(64, 32, 3, 2, 1, 1));
  up2 = register_module("up2", ConvTransBnReLU(32, 16, 3, 2, 1, 1));
  up3 = register_module("up3", ConvTransBnReLU(16, 8, 3, 2, 1, 1));
  conv = register_module("conv", nn::Conv2d(nn::Conv2dOptions(8, 1, 3).stride(1).padding(1)));
}

torch::Tensor CostFilterImpl::forward(const torch::Tensor& volume) {
  // Three stride-2 levels: a width or depth count that is not a multiple of 8 (20 columns of a
  // stride-8 trunk) is zero-padded on its far side and the output cropped back. At F3Loc's
  // shapes (40 columns, 128 hypotheses) nothing is padded.
  const int64_t W = volume.size(-2), D = volume.size(-1);
  const int64_t pad_w = (8 - W % 8) % 8, pad_d = (8 - D % 8) % 8;
  const torch::Tensor x =
      pad_w || pad_d ? F::pad(volume, F::PadFuncOptions({0, pad_d, 0, pad_w})) : volume;
  torch::Tensor o1 = cbr1->forward(x);
  torch::Tensor o2 = down1->forward(o1);
  torch::Tensor o3 = down2->forward(o2);
  torch::Tensor y = down3->forward(o3);
  y = o3 + up1->forward(y);
  y = o2 + up2->forward(y);
  y = o1 + up3->forward(y);
  y = conv->forward(y);
  return pad_w || pad_d ? y.index({"...", Slice(0, W), Slice(0, D)}) : y;
}

torch::Tensor RelativePoses(const torch::Tensor& ref, const torch::Tensor& src) {
  torch::Tensor rel = src - ref.unsqueeze(1);  // [N, L, 3]
  torch::Tensor c = torch::cos(ref.index({Slice(), 2})).unsqueeze(-1),
                s = torch::sin(ref.index({Slice(), 2})).unsqueeze(-1);
  torch::Tensor dx = rel.index({Slice(), Slice(), 0}), dy = rel.index({Slice(), Slice(), 1});
  torch::Tensor yaw = torch::remainder(rel.index({Slice(), Slice(), 2}) + M_PI, 2 * M_PI) - M_PI;
  return torch::stack({c * dx + s * dy, -s * dx + c * dy, yaw}, -1);
}

torch::Tensor ProjectToSources(const torch::Tensor& ref_pose, const torch::Tensor& src_pose,
                               const torch::Tensor& d_vals, int64_t W, double f_w) {
  const double focal = W * f_w, centre = (W - 1) / 2.0;
  const auto opts = d_vals.options();
  torch::Tensor w = torch::arange(W, opts).view({1, 1, W, 1});  // reference column
  torch::Tensor d = d_vals.view({1, 1, 1, -1});                 // depth
  torch::Tensor x_ref = d, y_ref = -(w - centre) / focal * d;   // [1, 1, W, D]
  auto col = [](const torch::Tensor& p, int i) { return p.index({"...", i}); };
  torch::Tensor cr = torch::cos(col(ref_pose, 2)).view({-1, 1, 1, 1}),
                sr = torch::sin(col(ref_pose, 2)).view({-1, 1, 1, 1});
  torch::Tensor cs = torch::cos(col(src_pose, 2)).unsqueeze(-1).unsqueeze(-1),
                ss = torch::sin(col(src_pose, 2)).unsqueeze(-1).unsqueeze(-1);
  torch::Tensor dxp = (col(ref_pose, 0).unsqueeze(1) - col(src_pose, 0))
                          .unsqueeze(-1)
                          .unsqueeze(-1);  // [N, L, 1, 1]
  torch::Tensor dyp =
      (col(ref_pose, 1).unsqueeze(1) - col(src_pose, 1)).unsqueeze(-1).unsqueeze(-1);
  torch::Tensor x_w = x_ref * cr - y_ref * sr + dxp, y_w = x_ref * sr + y_ref * cr + dyp;
  torch::Tensor x_src = x_w * cs + y_w * ss, y_src = -x_w * ss + y_w * cs;
  return -y_src / x_src * focal + centre;  // [N, L, W, D]
}

// Written by hand as a matrix product because grid_sample's backward (a scatter into the feature
// map, one grid point at a time) took 11 % of a multi-view training step at 40 columns (`floc
// bench-models --profile`); the product's backward is another product. The matrix has two
// non-zeros per grid point, so the sums are grid_sample's up to the order of additions. Being
// dense, the product does W times the arithmetic of the two-term sums: small at the CPU preset's
// 20-40 columns, and at the paper preset's 160 it is not among the 8 slowest ops of a profiled
// training step (its ResNet-50 convolutions and batch norms are 90 % of it).
torch::Tensor SampleColumns(const torch::Tensor& feat, const torch::Tensor& g) {
  FLOC_CHECK(feat.dim() == 3 && g.dim() == 3 && g.size(0) == feat.size(0),
             "SampleColumns: feat [B, C, W] and positions [B, W', D]");
  FLOC_CHECK(!g.requires_grad(), "SampleColumns: the positions take no gradient");
  const int64_t B = feat.size(0), C = feat.size(1), W = feat.size(2), Q = g.size(1) * g.size(2);
  // Pixel coordinates; a position that is not finite (a point at the source's camera plane) or
  // far outside reads zero, as in grid_sample.
  const torch::Tensor p =
      torch::nan_to_num(((g.reshape({B, 1, Q}).to(torch::kFloat) + 1) * W - 1) / 2, -2.0, -2.0,
                        -2.0)
          .clamp(-2, W + 1);
  const torch::Tensor i0 = p.floor();
  const torch::Tensor w1 = p - i0, w0 = 1 - w1;
  auto inside = [&](const torch::Tensor& i) {
    return torch::logical_and(i >= 0, i <= W - 1).to(torch::kFloat);
  };
  const torch::Tensor lo = i0.clamp(0, W - 1).to(torch::kLong),
                      hi = (i0 + 1).clamp(0, W - 1).to(torch::kLong);
  torch::Tensor m = torch::zeros({B, W, Q}, feat.options().dtype(torch::kFloat));
  m.scatter_add_(1, lo, w0 * inside(i0));
  m.scatter_add_(1, hi, w1 * inside(i0 + 1));
  return torch::bmm(feat, m.to(feat.scalar_type())).reshape({B, C, g.size(1), g.size(2)});
}

MvDepthNetImpl::MvDepthNetImpl(const MvNetOptions& o) : options_(o) {
  depth_feature = register_module("depth_feature", MvFeature(o));
  cost_filter = register_module("cost_filter", CostFilter(o.feature_channels));
  d_vals_ = DepthHypotheses(o.depth.d_min, o.depth.d_max, o.depth.d_hyp, o.depth.num_hypotheses);
}

MvIntermediates MvDepthNetImpl::ForwardFeatures(const torch::Tensor& feats,
                                                const torch::Tensor& ref_pose,
                                                const torch::Tensor& src_pose,
                                                const torch::Tensor& masks, bool keep_volumes) {
  const int64_t N = ref_pose.size(0), L = src_pose.size(1), C = options_.feature_channels;
  FLOC_CHECK(
      feats.size(0) == N * (L + 1),
      fmt::format("mv net: {} feature maps for {} samples of {} views", feats.size(0), N, L + 1));
  MvIntermediates r;
  auto [col, attn] = depth_feature->head->forward(feats, masks);  // [N(L+1), fW, C]
  const int64_t fW = col.size(1), D = d_vals_.size(0);
  const torch::Tensor d_vals = d_vals_.to(feats.device());
  r.column_feat = col.permute({0, 2, 1}).reshape({N, L + 1, C, fW});
  torch::Tensor ref_feat = r.column_feat.index({Slice(), 0});         // [N, C, fW]
  torch::Tensor src_feat = r.column_feat.index({Slice(), Slice(1)});  // [N, L, C, fW]
  torch::Tensor w_src =
      ProjectToSources(ref_pose, src_pose, d_vals, fW, options_.f_w);  // [N, L, fW, D]
  // F3Loc normalizes by W (not W - 1) and samples with align_corners = false: kept for parity.
  torch::Tensor g = w_src / static_cast<double>(fW) * 2 - 1;
  torch::Tensor valid_src = torch::logical_and(g > -1, g < 1);
  torch::Tensor sampled =
      SampleColumns(src_feat.reshape({N * L, C, fW}), g.reshape({N * L, fW, D}).detach())
          .reshape({N, L, C, fW, D});
  // Variance over the valid views (the reference is always valid), without the [N, L+1, C, fW,
  // D] volume of every view: the reference enters by broadcast. keep_volumes also returns that
  // volume and its mask, F3Loc's intermediates, which the parity test compares.
  const torch::Tensor valid = valid_src.unsqueeze(2).to(sampled.dtype());  // [N, L, 1, fW, D]
  const torch::Tensor count = valid.sum(1) + 1;                            // [N, 1, fW, D]
  const torch::Tensor ref = ref_feat.unsqueeze(-1);                        // [N, C, fW, 1]
  const torch::Tensor mean = (ref + (sampled * valid).sum(1)) / count;     // [N, C, fW, D]
  r.cost_vol =
      ((ref - mean).pow(2) + ((sampled - mean.unsqueeze(1)).pow(2) * valid).sum(1)) / count;
  if (keep_volumes) {
    r.feat_vol =
        torch::cat({ref_feat.unsqueeze(1).unsqueeze(-1).expand({N, 1, C, fW, D}), sampled}, 1);
    r.valid_vol =
        torch::cat({torch::ones({N, 1, fW, D},
                                torch::TensorOptions().dtype(torch::kBool).device(feats.device())),
                    valid_src},
                   1);
  }
  r.cost_filtered = cost_filter->forward(r.cost_vol).squeeze(1);  // [N, fW, D]
  r.out.prob = torch::softmax(-r.cost_filtered, -1);
  r.out.depth = (r.out.prob * d_vals).sum(-1);
  r.out.attn = attn.reshape({N, L + 1, fW, -1});
  return r;
}

DepthPrediction MvDepthNetImpl::forward(const torch::Tensor& ref_img, const torch::Tensor& src_img,
                                        const torch::Tensor& ref_pose,
                                        const torch::Tensor& src_pose,
                                        const torch::Tensor& ref_mask,
                                        const torch::Tensor& src_mask) {
  const int64_t N = src_img.size(0), L = src_img.size(1), H = src_img.size(3), W = src_img.size(4);
  torch::Tensor images =
      torch::cat({ref_img.unsqueeze(1), src_img}, 1).reshape({N * (L + 1), 3, H, W});
  torch::Tensor masks;
  if (ref_mask.defined())
    masks = torch::cat({ref_mask.unsqueeze(1), src_mask}, 1).reshape({N * (L + 1), H, W});
  return ForwardFeatures(depth_feature->Features(images), ref_pose, src_pose, masks).out;
}

SelectorImpl::SelectorImpl(int L, int c) : L_(L) {
  mlp = register_module("mlp", nn::Sequential(nn::Linear(3 * L + 2, c), nn::BatchNorm1d(c),
                                              nn::ReLU(), nn::Linear(c, c), nn::BatchNorm1d(c),
                                              nn::ReLU(), nn::Linear(c, 2), nn::Softmax(-1)));
}

torch::Tensor SelectorImpl::forward(const torch::Tensor& rel_pose, const torch::Tensor& d_pair) {
  return mlp->forward(torch::cat({rel_pose.reshape({-1, 3 * L_}), d_pair}, -1));
}

FusedPrediction FuseProbabilities(const torch::Tensor& weights, const torch::Tensor& prob_mv,
                                  const torch::Tensor& prob_mono, const torch::Tensor& d_vals) {
  FusedPrediction f;
  f.weights = weights;
  const int64_t fW = prob_mv.size(2), D = prob_mv.size(3);
  f.prob_mono_resized = F::interpolate(prob_mono, F::InterpolateFuncOptions()
                                                      .size(std::vector<int64_t>{fW, D})
                                                      .mode(torch::kBilinear)
                                                      .align_corners(false));
  f.prob =
      (torch::cat({prob_mv, f.prob_mono_resized}, 1) * weights.unsqueeze(-1).unsqueeze(-1)).sum(1);
  f.depth = (f.prob * d_vals).sum(-1);
  return f;
}

DepthLoss ComputeDepthLoss(const torch::Tensor& pred, const torch::Tensor& gt,
                           double shape_weight) {
  DepthLoss l;
  l.l1 = (pred - gt).abs().mean();
  l.shape = 1 - F::cosine_similarity(pred, gt, F::CosineSimilarityFuncOptions().dim(-1)).mean();
  l.total = l.l1 + shape_weight * l.shape;
  return l;
}

}  // namespace floc::models
