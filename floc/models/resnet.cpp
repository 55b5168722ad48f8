#include "floc/models/resnet.h"

#include <fmt/format.h>

#include <atomic>

#include "floc/core/error.h"
#include "floc/models/precision.h"

namespace floc::models {
namespace nn = torch::nn;

namespace {

nn::Conv2d Conv(int in, int out, int k, int stride, int padding, int dilation) {
  return nn::Conv2d(
      nn::Conv2dOptions(in, out, k).stride(stride).padding(padding).dilation(dilation).bias(false));
}

nn::Sequential Downsample(int in, int out, int stride) {
  return nn::Sequential(Conv(in, out, 1, stride, 0, 1), nn::BatchNorm2d(out));
}

}  // namespace

// torchvision refuses dilation in BasicBlock; here both 3x3 convolutions take it (padding =
// dilation keeps the size), so a ResNet-18/34 can trade a stride for dilation as a ResNet-50 does:
// the first block of a dilated layer keeps the previous dilation (stride 1), the others dilate.
// Without dilation the block is torchvision's (same parameter names and shapes).
BasicBlockImpl::BasicBlockImpl(int inplanes, int planes, int stride, bool ds, int dilation) {
  conv1 = register_module("conv1", Conv(inplanes, planes, 3, stride, dilation, dilation));
  bn1 = register_module("bn1", nn::BatchNorm2d(planes));
  conv2 = register_module("conv2", Conv(planes, planes, 3, 1, dilation, dilation));
  bn2 = register_module("bn2", nn::BatchNorm2d(planes));
  if (ds) downsample = register_module("downsample", Downsample(inplanes, planes, stride));
}

torch::Tensor BasicBlockImpl::forward(const torch::Tensor& x) {
  torch::Tensor out = torch::relu(bn1->forward(conv1->forward(x)));
  out = bn2->forward(conv2->forward(out));
  return torch::relu(out + (downsample ? downsample->forward(x) : x));
}

BottleneckImpl::BottleneckImpl(int inplanes, int planes, int stride, bool ds, int dilation) {
  conv1 = register_module("conv1", Conv(inplanes, planes, 1, 1, 0, 1));
  bn1 = register_module("bn1", nn::BatchNorm2d(planes));
  conv2 = register_module("conv2", Conv(planes, planes, 3, stride, dilation, dilation));
  bn2 = register_module("bn2", nn::BatchNorm2d(planes));
  conv3 = register_module("conv3", Conv(planes, planes * kExpansion, 1, 1, 0, 1));
  bn3 = register_module("bn3", nn::BatchNorm2d(planes * kExpansion));
  if (ds)
    downsample = register_module("downsample", Downsample(inplanes, planes * kExpansion, stride));
}

torch::Tensor BottleneckImpl::forward(const torch::Tensor& x) {
  torch::Tensor out = torch::relu(bn1->forward(conv1->forward(x)));
  out = torch::relu(bn2->forward(conv2->forward(out)));
  out = bn3->forward(conv3->forward(out));
  return torch::relu(out + (downsample ? downsample->forward(x) : x));
}

ResNetImpl::ResNetImpl(const ResNetOptions& o) : options_(o) {
  std::array<int, 4> blocks;
  bool bottleneck = false;
  switch (o.depth) {
    case 18:
      blocks = {2, 2, 2, 2};
      break;
    case 34:
      blocks = {3, 4, 6, 3};
      break;
    case 50:
      blocks = {3, 4, 6, 3};
      bottleneck = true;
      break;
    default:
      throw Error(fmt::format("resnet: depth must be 18, 34 or 50 (got {})", o.depth));
  }
  if (o.last_layer < 1 || o.last_layer > 4)
    throw Error(fmt::format("resnet: last_layer must be 1..4 (got {})", o.last_layer));
  conv1 = register_module("conv1", Conv(3, 64, 7, 2, 3, 1));
  bn1 = register_module("bn1", nn::BatchNorm2d(64));
  const int expansion = bottleneck ? 4 : 1;
  int inplanes = 64, dilation = 1;
  // Only the layers the trunk uses exist, as with torchvision's IntermediateLayerGetter.
  if (o.include_fc && o.last_layer != 4) throw Error("resnet: include_fc needs last_layer 4");
  for (int li = 0; li < o.last_layer; ++li) {
    const int planes = 64 << li;
    int stride = li == 0 ? 1 : 2;
    const int previous_dilation = dilation;
    if (li > 0 && o.dilate[li - 1]) {
      dilation *= stride;
      stride = 1;
    }
    nn::Sequential layer;
    for (int b = 0; b < blocks[li]; ++b) {
      const bool first = b == 0;
      const int s = first ? stride : 1;
      const bool ds = first && (stride != 1 || inplanes != planes * expansion);
      const int dil = first ? previous_dilation : dilation;
      if (bottleneck)
        layer->push_back(Bottleneck(inplanes, planes, s, ds, dil));
      else
        layer->push_back(BasicBlock(inplanes, planes, s, ds, dil));
      inplanes = planes * expansion;
    }
    layers[li] = register_module(fmt::format("layer{}", li + 1), layer);
  }
  if (o.include_fc) fc = register_module("fc", nn::Linear(512 * expansion, 1000));
  // torchvision's initialization: Kaiming normal (fan_out, relu) for convs, BN weight 1, bias 0.
  for (auto& m : modules(false)) {
    if (auto* c = m->as<nn::Conv2d>())
      nn::init::kaiming_normal_(c->weight, 0.0, torch::kFanOut, torch::kReLU);
    if (auto* b = m->as<nn::BatchNorm2d>()) {
      nn::init::ones_(b->weight);
      nn::init::zeros_(b->bias);
    }
  }
}

// The trunk of BasicBlocks (ResNet-18/34) runs in channels-last layout inside (unless
// trunk.layout says nchw), and hands its outputs back in the usual NCHW layout: oneDNN's
// convolutions and max pooling are faster so at the CPU preset's shapes (docs/PERFORMANCE.md gives
// the training steps measured). ResNet-50 stays NCHW: at the paper's shapes channels-last made its
// multi-view training step twice as slow and its single-frame one no faster.
bool ResNetImpl::ChannelsLast() const { return options_.depth != 50 && options_.channels_last; }

ScopedTrunkPrecision::ScopedTrunkPrecision(torch::nn::Module& model, Precision p) {
  if (auto* self = model.as<ResNetImpl>()) trunks_.push_back(self);
  for (const auto& m : model.modules(/*include_self=*/false))
    if (auto* r = m->as<ResNetImpl>()) trunks_.push_back(r);
  for (ResNetImpl* r : trunks_) r->set_precision(p);
}
ScopedTrunkPrecision::~ScopedTrunkPrecision() {
  for (ResNetImpl* r : trunks_) r->set_precision(Precision::kFp32);
}

std::vector<torch::Tensor> ResNetImpl::Layers(torch::Tensor x, bool all) {
  // train.precision bf16: the trunk under autocast, its features handed back in float32.
  const ScopedAutocast autocast(precision_);
  if (ChannelsLast()) x = x.contiguous(torch::MemoryFormat::ChannelsLast);
  x = torch::relu(bn1->forward(conv1->forward(x)));
  x = torch::max_pool2d(x, 3, 2, 1);
  std::vector<torch::Tensor> outs;
  for (int li = 0; li < options_.last_layer; ++li) {
    x = layers[li]->forward(x);
    if (all || li + 1 == options_.last_layer) outs.push_back(x.contiguous().to(torch::kFloat));
  }
  return outs;
}

std::vector<torch::Tensor> ResNetImpl::ForwardLayers(torch::Tensor x) {
  return Layers(std::move(x), /*all=*/true);
}

torch::Tensor ResNetImpl::forward(torch::Tensor x) {
  return Layers(std::move(x), /*all=*/false).back();
}

int ResNetImpl::OutChannels() const {
  const int expansion = options_.depth == 50 ? 4 : 1;
  return (64 << (options_.last_layer - 1)) * expansion;
}

}  // namespace floc::models
