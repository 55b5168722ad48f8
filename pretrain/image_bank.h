#pragma once
// The pre-training's images in memory: every cleaned image decoded once at the network input
// size (uint8 RGB), normalized like the observation models' inputs, and augmented in batches.
#include <torch/torch.h>

#include <random>

#include "pretrain/collection.h"
#include "pretrain/pretrain_options.h"

namespace floc::pretrain {

// Every image of `c`, resized to w x h (INTER_AREA), RGB uint8 [N, 3, h, w] (20,000 images at
// 64 x 64 are 246 MB). Throws naming the image that cannot be read.
torch::Tensor LoadBank(const Collection& c, int w, int h, int threads);

// uint8 RGB -> ImageNet-normalized float, as the observation models see their images.
torch::Tensor Normalize(const torch::Tensor& u8);

// Batched augmentation (one affine_grid + grid_sample for the batch): random resized crop,
// horizontal flip, brightness / contrast jitter; ImageNet-normalized output. theta_out
// (optional): the [B,2,3] affine of each sample (output -> input, normalized coordinates).
torch::Tensor Augment(const torch::Tensor& u8, const AugmentOptions& o, std::mt19937_64& rng,
                      torch::Tensor* theta_out = nullptr);

}  // namespace floc::pretrain
