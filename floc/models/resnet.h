#pragma once
// torchvision's ResNet (BasicBlock / Bottleneck, replace_stride_with_dilation) with identical
// parameter names, so that a torchvision state dict loads unchanged. Used as a trunk: forward
// stops at the requested layer.
#include <torch/torch.h>

#include <array>
#include <string>

namespace floc::models {

struct ResNetOptions {
  int depth = 50;                                      // 18, 34 or 50
  std::array<bool, 3> dilate = {false, false, false};  // replace stride with dilation in layer2..4
  int last_layer = 4;                                  // forward returns layerN's output (1..4)
  bool include_fc = false;  // torchvision's avgpool + fc (for its full state dict)
};

class BasicBlockImpl : public torch::nn::Module {
 public:
  static constexpr int kExpansion = 1;
  BasicBlockImpl(int inplanes, int planes, int stride, bool downsample, int dilation);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr};
  torch::nn::BatchNorm2d bn1{nullptr}, bn2{nullptr};
  torch::nn::Sequential downsample{nullptr};
};
TORCH_MODULE(BasicBlock);

class BottleneckImpl : public torch::nn::Module {
 public:
  static constexpr int kExpansion = 4;
  BottleneckImpl(int inplanes, int planes, int stride, bool downsample, int dilation);
  torch::Tensor forward(const torch::Tensor& x);
  torch::nn::Conv2d conv1{nullptr}, conv2{nullptr}, conv3{nullptr};
  torch::nn::BatchNorm2d bn1{nullptr}, bn2{nullptr}, bn3{nullptr};
  torch::nn::Sequential downsample{nullptr};
};
TORCH_MODULE(Bottleneck);

// Whether the ResNet-18/34 trunks run in channels-last layout inside (the default; resnet.cpp
// says why). Only for tests whose recorded numbers were made with NCHW trunks: sets the layout
// for the whole process while it lives (not thread-safe against trunks running meanwhile).
class ScopedTrunkLayout {
 public:
  explicit ScopedTrunkLayout(bool channels_last);
  ~ScopedTrunkLayout();
  ScopedTrunkLayout(const ScopedTrunkLayout&) = delete;
  ScopedTrunkLayout& operator=(const ScopedTrunkLayout&) = delete;

 private:
  bool previous_;
};

class ResNetImpl : public torch::nn::Module {
 public:
  explicit ResNetImpl(const ResNetOptions& options);
  torch::Tensor forward(torch::Tensor x);
  // Outputs of layer1..layer4 (up to last_layer), for tests and feature taps.
  std::vector<torch::Tensor> ForwardLayers(torch::Tensor x);
  int OutChannels() const;  // channels of last_layer's output
  const ResNetOptions& options() const { return options_; }

  torch::nn::Conv2d conv1{nullptr};
  torch::nn::BatchNorm2d bn1{nullptr};
  std::array<torch::nn::Sequential, 4> layers;
  torch::nn::Linear fc{nullptr};

 private:
  bool ChannelsLast() const;  // the layout inside the trunk (resnet.cpp says why)
  // The outputs of layer1..last_layer (all), or of last_layer alone, in NCHW layout.
  std::vector<torch::Tensor> Layers(torch::Tensor x, bool all);

  ResNetOptions options_;
};
TORCH_MODULE(ResNet);

}  // namespace floc::models
