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

torch::Tensor DepthHypotheses(double d_min, double d_max, double d_hyp, int64_t D) {
  return torch::linspace(std::pow(d_min, d_hyp), std::pow(d_max, d_hyp), D).pow(1.0 / d_hyp);
}

}  // namespace floc::models
