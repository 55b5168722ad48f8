#include "pretrain/methods/depth_align.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <map>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/parallel.h"
#include "floc/data/dataset.h"
#include "floc/dist/distributed.h"
#include "floc/geometry/camera.h"
#include "floc/geometry/floorplan.h"
#include "pretrain/image_bank.h"
#include "pretrain/methods/cross_modal.h"

namespace floc::pretrain {
namespace {

// Planar column depths [N, C] (metres) of every image of `c` from its scene's floorplan at its
// capture pose.
torch::Tensor DepthTargets(const Collection& c, const DepthAlignOptions& d, double f_w,
                           int threads) {
  RequireCapturePoses(c, "depth_align");
  const int64_t n = static_cast<int64_t>(c.size());
  torch::Tensor out = torch::empty({n, d.columns});
  float* dst = out.data_ptr<float>();
  const auto maps =
      PerSceneMaps<geometry::Floorplan>(c, d.maps, "depth_align.maps", [&](const std::string& dir) {
        return geometry::Floorplan::LoadPng(dir + "/map.png", d.resolution_m_per_px);
      });
  ParallelFor(
      n, threads,
      [&](int64_t i) {
        try {
          const std::vector<float> v = geometry::ColumnDepths(maps.at(c.meta[i].scene), c.poses[i],
                                                              d.columns, f_w, d.max_range_m);
          std::copy(v.begin(), v.end(), dst + i * d.columns);
        } catch (const Error& e) {
          throw Error(
              fmt::format("{}: depth targets of image {}: {}", c.dir, c.images[i], e.what()));
        }
      },
      64);
  for (int64_t i = 0; i < n * d.columns; ++i) {
    if (!(dst[i] > 0.0f) || !std::isfinite(dst[i])) {
      const int64_t k = i / d.columns;
      throw Error(fmt::format(
          "{}: depth {} at column {} of image {} (pose {:.3f}, {:.3f}): is the capture inside the "
          "map {}?",
          c.dir, dst[i], i % d.columns, c.images[k], c.poses[k].x_m, c.poses[k].y_m, d.maps));
    }
  }
  return out;
}

class DepthAlign final : public CrossModalMethod {
 public:
  DepthAlign(const DepthAlignOptions& d, const MethodSetup& s)
      : CrossModalMethod(s, d.projection_dim, d.tau, "align_top1"),
        depth_net_(d.columns, d.hidden, d.projection_dim) {
    double f_w = d.f_w;
    if (f_w == 0.0) {
      const data::CameraInfo cam = data::LoadCameraInfo(o_.data.episodes_dir);
      if (!cam.from_file) {
        throw Error(fmt::format(
            "{}/camera.yaml does not exist: depth_align needs the capture camera's F_W (or "
            "depth_align.f_w)",
            o_.data.episodes_dir));
      }
      f_w = cam.f_w;
    }
    targets_ = DepthTargets(s.collection, d, f_w, s.threads);
    spdlog::info(
        "pretrain: depth_align targets: {} columns per image (F_W {:.3f}, max {:.1f} m) from the "
        "maps in {}, median depth {:.2f} m",
        d.columns, f_w, d.max_range_m, d.maps, targets_.median().item<float>());
  }

  torch::nn::Module* PartnerNet() override { return depth_net_.get(); }
  // The depths follow each image's crop / flip.
  torch::Tensor Partners(const StepInput& in, const torch::Tensor& theta) override {
    const torch::Tensor dep =
        ResampleColumns(targets_.index_select(0, in.bank_rows), theta).narrow(0, in.begin, in.size);
    return depth_net_->forward(dep.log());
  }

 private:
  DepthNet depth_net_;
  torch::Tensor targets_;  // [N, C] planar depths of the bank's images
};

}  // namespace

DepthAlignOptions LoadDepthAlignOptions(const ConfigNode& n) {
  DepthAlignOptions o;
  o.tau = n.GetDouble("tau", o.tau, 1e-4, 10.0);
  o.projection_dim = n.GetInt("projection_dim", o.projection_dim, 1, 100000);
  o.maps = n.Require<std::string>("maps");
  o.resolution_m_per_px = n.GetDouble("resolution_m_per_px", o.resolution_m_per_px, 1e-4, 1.0);
  o.columns = n.GetInt("columns", o.columns, 2, 4096);
  o.max_range_m = n.GetDouble("max_range_m", o.max_range_m, 0.1, 1000.0);
  o.f_w = n.GetDouble("f_w", o.f_w, 0.0, 100.0);
  o.hidden = n.GetInt("hidden", o.hidden, 1, 100000);
  n.Finish();
  if (!DirExists(o.maps)) n.Fail("maps", fmt::format("'{}' does not exist", o.maps));
  return o;
}

std::shared_ptr<const MethodSpec> LoadDepthAlign(const ConfigNode& section,
                                                 const PretrainOptions& /*common*/) {
  return std::make_shared<OptionsSpec<DepthAlign, DepthAlignOptions>>(
      LoadDepthAlignOptions(section));
}

}  // namespace floc::pretrain
