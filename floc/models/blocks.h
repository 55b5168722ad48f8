#pragma once
// Building blocks with F3Loc's module names (network_utils.py), so that its checkpoints load by
// name: ConvBnReLU.convbn.convbn.{0: Conv2d, 1: BatchNorm2d}, and the transposed variants.
#include <torch/torch.h>

namespace floc::models {

class ConvBnImpl : public torch::nn::Module {
 public:
  ConvBnImpl(int in, int out, int kernel, int stride, int padding);
  torch::Tensor forward(const torch::Tensor& x) { return convbn->forward(x); }
  torch::nn::Sequential convbn;
};
TORCH_MODULE(ConvBn);

class ConvBnReLUImpl : public torch::nn::Module {
 public:
  ConvBnReLUImpl(int in, int out, int kernel, int stride, int padding);
  torch::Tensor forward(const torch::Tensor& x) { return torch::relu(convbn->forward(x)); }
  ConvBn convbn{nullptr};
};
TORCH_MODULE(ConvBnReLU);

class ConvTransBnImpl : public torch::nn::Module {
 public:
  ConvTransBnImpl(int in, int out, int kernel, int stride, int padding, int output_padding);
  torch::Tensor forward(const torch::Tensor& x) { return convtransbn->forward(x); }
  torch::nn::Sequential convtransbn;
};
TORCH_MODULE(ConvTransBn);

class ConvTransBnReLUImpl : public torch::nn::Module {
 public:
  ConvTransBnReLUImpl(int in, int out, int kernel, int stride, int padding, int output_padding);
  torch::Tensor forward(const torch::Tensor& x) { return torch::relu(convtransbn->forward(x)); }
  ConvTransBn convtransbn{nullptr};
};
TORCH_MODULE(ConvTransBnReLU);

// Linear(in, hidden) -> Tanh -> Linear(hidden, hidden) -> Tanh: the position-code MLPs.
torch::nn::Sequential PositionMlp(int in, int hidden);

// linspace(d_min^h, d_max^h, D)^(1/h): depth hypotheses, denser near the camera for h < 0.
torch::Tensor DepthHypotheses(double d_min, double d_max, double d_hyp, int64_t D);

}  // namespace floc::models
