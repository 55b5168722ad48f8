#include "pretrain/image_bank.h"

#include <fmt/format.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floc/core/error.h"
#include "floc/core/parallel.h"
#include "floc/core/progress.h"
#include "floc/data/torch_dataset.h"

namespace floc::pretrain {
namespace {

// [B,3,H,W] float RGB in [0, 1] -> ImageNet mean / std normalized.
torch::Tensor ImageNetNormalize(const torch::Tensor& x) {
  const auto& m = data::kImageNetMean;
  const auto& sd = data::kImageNetStd;
  const torch::Tensor mean = torch::tensor({m[0], m[1], m[2]}).view({1, 3, 1, 1});
  const torch::Tensor std = torch::tensor({sd[0], sd[1], sd[2]}).view({1, 3, 1, 1});
  return (x - mean) / std;
}

}  // namespace

torch::Tensor LoadBank(const Collection& c, int w, int h, int threads) {
  const int64_t n = static_cast<int64_t>(c.size());
  torch::Tensor bank = torch::empty({n, 3, h, w}, torch::kUInt8);
  uint8_t* out = bank.data_ptr<uint8_t>();
  Progress progress("load images", n);
  ParallelFor(
      n, threads,
      [&](int64_t i) {
        const cv::Mat img = cv::imread(c.ImagePath(i), cv::IMREAD_COLOR);
        if (img.empty()) throw Error(fmt::format("{}: cannot read the image", c.ImagePath(i)));
        cv::Mat small;
        cv::resize(img, small, {w, h}, 0, 0, cv::INTER_AREA);
        uint8_t* dst = out + i * 3 * h * w;
        for (int y = 0; y < h; ++y) {
          const uint8_t* row = small.ptr<uint8_t>(y);
          for (int x = 0; x < w; ++x) {
            for (int ch = 0; ch < 3; ++ch)
              dst[(2 - ch) * h * w + y * w + x] = row[3 * x + ch];  // BGR -> RGB
          }
        }
#pragma omp critical
        progress.Tick();
      },
      16);
  progress.Done();
  return bank;
}

torch::Tensor Normalize(const torch::Tensor& u8) {
  return ImageNetNormalize(u8.to(torch::kFloat) / 255.0f);
}

torch::Tensor Augment(const torch::Tensor& u8, const AugmentOptions& o, std::mt19937_64& rng,
                      torch::Tensor* theta_out) {
  const int64_t b = u8.size(0);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> theta(b * 6), bright(b), contrast(b);
  for (int64_t i = 0; i < b; ++i) {
    const float s = o.min_crop_scale + (1.0f - static_cast<float>(o.min_crop_scale)) * u(rng);
    const float tx = (1 - s) * (2 * u(rng) - 1), ty = (1 - s) * (2 * u(rng) - 1);
    const float flip = (o.flip && u(rng) < 0.5f) ? -1.0f : 1.0f;
    const float t[6] = {s * flip, 0, tx, 0, s, ty};
    std::copy(t, t + 6, theta.begin() + 6 * i);
    bright[i] = 1 + static_cast<float>(o.color_jitter) * (2 * u(rng) - 1);
    contrast[i] = 1 + static_cast<float>(o.color_jitter) * (2 * u(rng) - 1);
  }
  torch::Tensor x = u8.to(torch::kFloat) / 255.0f;
  const torch::Tensor th = torch::from_blob(theta.data(), {b, 2, 3}).clone();
  if (theta_out) *theta_out = th;
  namespace F = torch::nn::functional;
  const torch::Tensor grid = F::affine_grid(th, {b, 3, x.size(2), x.size(3)}, false);
  x = F::grid_sample(x, grid,
                     F::GridSampleFuncOptions()
                         .mode(torch::kBilinear)
                         .padding_mode(torch::kReflection)
                         .align_corners(false));
  if (o.color_jitter > 0) {
    const torch::Tensor br = torch::from_blob(bright.data(), {b, 1, 1, 1}).clone();
    const torch::Tensor co = torch::from_blob(contrast.data(), {b, 1, 1, 1}).clone();
    const torch::Tensor m = x.mean({1, 2, 3}, true);
    x = ((x - m) * co + m) * br;
    x = x.clamp(0, 1);
  }
  return ImageNetNormalize(x);
}

}  // namespace floc::pretrain
