#include "floc/models/blocks.h"

namespace floc::models {
namespace nn = torch::nn;

ConvBnImpl::ConvBnImpl(int in, int out, int kernel, int stride, int padding) {
  convbn = register_module(
      "convbn",
      nn::Sequential(nn::Conv2d(nn::Conv2dOptions(in, out, kernel).stride(stride).padding(padding)),
                     nn::BatchNorm2d(out)));
}

ConvBnReLUImpl::ConvBnReLUImpl(int in, int out, int kernel, int stride, int padding) {
  convbn = register_module("convbn", ConvBn(in, out, kernel, stride, padding));
}

ConvTransBnImpl::ConvTransBnImpl(int in, int out, int kernel, int stride, int padding,
                                 int output_padding) {
  convtransbn = register_module(
      "convtransbn", nn::Sequential(nn::ConvTranspose2d(nn::ConvTranspose2dOptions(in, out, kernel)
                                                            .stride(stride)
                                                            .padding(padding)
                                                            .output_padding(output_padding)),
                                    nn::BatchNorm2d(out)));
}

ConvTransBnReLUImpl::ConvTransBnReLUImpl(int in, int out, int kernel, int stride, int padding,
                                         int output_padding) {
  convtransbn =
      register_module("convtransbn", ConvTransBn(in, out, kernel, stride, padding, output_padding));
}

nn::Sequential PositionMlp(int in, int hidden) {
  return nn::Sequential(nn::Linear(in, hidden), nn::Tanh(), nn::Linear(hidden, hidden), nn::Tanh());
}

std::pair<torch::Tensor, torch::Tensor> Attention(const torch::Tensor& q, const torch::Tensor& k,
                                                  const torch::Tensor& v,
                                                  const torch::Tensor& attn_mask) {
  // Every F3Loc head asks one query per column (L = 1). ATen runs a batched product of such
  // thin matrices as one small gemm per batch entry on the CPU (B x fW of them per call, each
  // with its selects), so that case is a broadcast product and a sum instead: the same sums.
  const bool one_query = q.size(1) == 1;
  torch::Tensor qk = one_query ? (k * q).sum(-1).unsqueeze(1)            // [N, 1, S]
                               : torch::einsum("nld,nsd->nls", {q, k});  // [N, L, S]
  if (attn_mask.defined()) qk = qk.masked_fill(attn_mask, -std::numeric_limits<float>::infinity());
  const double d = static_cast<double>(q.size(2));
  torch::Tensor w = torch::softmax(qk / (d * d), 2);
  torch::Tensor x = one_query ? (v * w.transpose(1, 2)).sum(1, /*keepdim=*/true)  // [N, 1, D]
                              : torch::einsum("nsd,nls->nld", {v, w});
  return {x, w};
}

torch::Tensor DepthHypotheses(double d_min, double d_max, double d_hyp, int64_t D) {
  return torch::linspace(std::pow(d_min, d_hyp), std::pow(d_max, d_hyp), D).pow(1.0 / d_hyp);
}

}  // namespace floc::models
