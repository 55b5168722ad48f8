#pragma once
// torchvision's ResNet (BasicBlock / Bottleneck, replace_stride_with_dilation) with identical
// parameter names, so that a torchvision state dict loads unchanged. Used as a trunk: forward
// stops at the requested layer.
#include <torch/torch.h>

#include <array>
#include <string>

#include "floc/models/precision.h"

namespace floc::models {

struct ResNetOptions {
  int depth = 50;                                      // 18, 34 or 50
  std::array<bool, 3> dilate = {false, false, false};  // replace stride with dilation in layer2..4
  int last_layer = 4;                                  // forward returns layerN's output (1..4)
  bool include_fc = false;  // torchvision's avgpool + fc (for its full state dict)
  // trunk.layout: auto runs the BasicBlock trunks (ResNet-18/34) in channels-last layout inside
  // (resnet.cpp says why), nchw keeps them in NCHW (what numbers recorded with NCHW trunks need).
  bool channels_last = true;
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

class ResNetImpl : public torch::nn::Module {
 public:
  explicit ResNetImpl(const ResNetOptions& options);
  torch::Tensor forward(torch::Tensor x);
  // Outputs of layer1..layer4 (up to last_layer), for tests and feature taps.
  std::vector<torch::Tensor> ForwardLayers(torch::Tensor x);
  int OutChannels() const;  // channels of last_layer's output
  const ResNetOptions& options() const { return options_; }
  // At kBf16 the trunk runs under ScopedAutocast and hands back float32 features (see
  // ScopedTrunkPrecision); kFp32 by default.
  void set_precision(Precision p) { precision_ = p; }
  Precision precision() const { return precision_; }

  torch::nn::Conv2d conv1{nullptr};
  torch::nn::BatchNorm2d bn1{nullptr};
  std::array<torch::nn::Sequential, 4> layers;
  torch::nn::Linear fc{nullptr};

 private:
  bool ChannelsLast() const;  // the layout inside the trunk (resnet.cpp says why)
  // The outputs of layer1..last_layer (all), or of last_layer alone, in NCHW layout.
  std::vector<torch::Tensor> Layers(torch::Tensor x, bool all);

  ResNetOptions options_;
  Precision precision_ = Precision::kFp32;
};
TORCH_MODULE(ResNet);

// The precision of every ResNet trunk inside `model` while alive (the trainer sets
// train.precision for its training steps), then kFp32 again. At bf16 each trunk runs under
// ScopedAutocast and hands back float32 features, so the heads (cost volume, attention, depth
// distribution) stay float32; the trunks hold nearly all of a step's arithmetic. Autocasting the
// whole multi-view forward instead was slower (33.4 against 35.8 samples/s for the CPU preset's
// F3Loc_m step: the heads' element-wise ops on bfloat16 and mixed tensors, e.g. aten::add
// 16.5 ms against 3.2 at float32), and it moved a step's gradient a little more (40 % against
// 35 % relative norm at random initialization; float32 itself moves 20 % when the images are
// rounded to bfloat16's precision, see tests/models_parity_test.cpp).
class ScopedTrunkPrecision {
 public:
  ScopedTrunkPrecision(torch::nn::Module& model, Precision p);
  ~ScopedTrunkPrecision();
  ScopedTrunkPrecision(const ScopedTrunkPrecision&) = delete;
  ScopedTrunkPrecision& operator=(const ScopedTrunkPrecision&) = delete;

 private:
  std::vector<ResNetImpl*> trunks_;
};

}  // namespace floc::models
