#include "pretrain/methods/ego2map.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <map>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/parallel.h"
#include "floc/dist/distributed.h"
#include "floc/geometry/floorplan.h"
#include "pretrain/image_bank.h"
#include "pretrain/methods/cross_modal.h"

namespace floc::pretrain {

ClassRaster LoadClassRaster(const std::string& dir, double res) {
  ClassRaster r;
  r.resolution_m_per_px = res;
  const std::string sem = dir + "/semantics.png";
  if (FileExists(sem)) {
    r.ids = ReadPng(sem);
    if (r.ids.channels != 1)
      throw Error(fmt::format("{}: a class raster has one channel, not {}", sem, r.ids.channels));
    r.semantic = true;
    return r;
  }
  const geometry::Floorplan fp = geometry::Floorplan::LoadPng(dir + "/map.png", res);
  r.ids.rows = fp.rows();
  r.ids.cols = fp.cols();
  r.ids.channels = 1;
  r.ids.data.resize(fp.values().size());
  for (size_t i = 0; i < r.ids.data.size(); ++i) r.ids.data[i] = fp.values()[i] == 255 ? 2 : 1;
  return r;
}

std::vector<uint8_t> EgoWindow(const ClassRaster& raster, const geometry::Pose2& pose, int cells,
                               double cell_m, bool mirror) {
  std::vector<uint8_t> w(static_cast<size_t>(cells) * cells, 0);
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  const Image8& m = raster.ids;
  const double res = raster.resolution_m_per_px;
  for (int r = 0; r < cells; ++r) {
    const double ahead = (cells / 2.0 - r - 0.5) * cell_m;
    for (int q = 0; q < cells; ++q) {
      const double right = (q + 0.5 - cells / 2.0) * cell_m;
      // Ahead along (c, s); the right-hand side is (s, -c) (floc's world frame, as PF-net's map
      // patches).
      const double x = pose.x_m + ahead * c + right * s, y = pose.y_m + ahead * s - right * c;
      const int col = static_cast<int>(std::floor(x / res + m.cols / 2.0)),
                row = static_cast<int>(std::floor(y / res + m.rows / 2.0));
      if (row < 0 || col < 0 || row >= m.rows || col >= m.cols) continue;
      const int out = mirror ? cells - 1 - q : q;
      w[static_cast<size_t>(r) * cells + out] = m.data[static_cast<size_t>(row) * m.cols + col];
    }
  }
  return w;
}

namespace {

// The map branch: class embedding, three stride-2 convolutions, average pool, linear.
class MapNetImpl : public torch::nn::Module {
 public:
  MapNetImpl(int channels, int out) {
    namespace nn = torch::nn;
    embed = register_module("embed", nn::Embedding(256, 8));
    auto conv = [](int in, int o) {
      return nn::Conv2d(nn::Conv2dOptions(in, o, 3).stride(2).padding(1));
    };
    // One flat Sequential (LibTorch cannot nest them).
    convs = register_module(
        "convs", nn::Sequential(conv(8, channels), nn::BatchNorm2d(channels), nn::ReLU(),
                                conv(channels, 2 * channels), nn::BatchNorm2d(2 * channels),
                                nn::ReLU(), conv(2 * channels, 4 * channels),
                                nn::BatchNorm2d(4 * channels), nn::ReLU()));
    fc = register_module("fc", nn::Linear(4 * channels, out));
  }
  // windows uint8 [B, S, S] -> [B, out].
  torch::Tensor forward(const torch::Tensor& windows) {
    const torch::Tensor x = embed(windows.to(torch::kLong)).permute({0, 3, 1, 2});
    return fc(convs->forward(x).mean({2, 3}));
  }
  torch::nn::Embedding embed{nullptr};
  torch::nn::Sequential convs{nullptr};
  torch::nn::Linear fc{nullptr};
};
TORCH_MODULE(MapNet);

class Ego2Map final : public CrossModalMethod {
 public:
  Ego2Map(const Ego2MapOptions& e, const MethodSetup& s)
      : CrossModalMethod(s, e.projection_dim, e.tau, "map_top1"),
        map_net_(e.channels, e.projection_dim) {
    const Collection& c = s.collection;
    RequireCapturePoses(c, "ego2map");
    const auto rasters = PerSceneMaps<ClassRaster>(
        c, e.maps, "ego2map.maps",
        [&](const std::string& dir) { return LoadClassRaster(dir, e.resolution_m_per_px); });
    int semantic = 0;
    for (const auto& [scene, r] : rasters) semantic += r.semantic;
    const int64_t n = static_cast<int64_t>(c.size()), S = e.cells;
    windows_ = torch::empty({n, S, S}, torch::kUInt8);
    flipped_ = torch::empty({n, S, S}, torch::kUInt8);
    uint8_t* w = windows_.data_ptr<uint8_t>();
    uint8_t* f = flipped_.data_ptr<uint8_t>();
    ParallelFor(
        n, s.threads,
        [&](int64_t i) {
          const ClassRaster& r = rasters.at(c.meta[i].scene);
          const auto a = EgoWindow(r, c.poses[i], e.cells, e.cell_m, false);
          const auto b = EgoWindow(r, c.poses[i], e.cells, e.cell_m, true);
          std::copy(a.begin(), a.end(), w + i * S * S);
          std::copy(b.begin(), b.end(), f + i * S * S);
        },
        64);
    spdlog::info(
        "pretrain: ego2map windows: {} x {} cells of {:.2f} m around each capture, from {} of {} "
        "floors' class rasters (semantics.png; the others: map.png walls / free) in {}",
        S, S, e.cell_m, semantic, rasters.size(), e.maps);
  }

  torch::nn::Module* PartnerNet() override { return map_net_.get(); }
  // A flipped image reads the mirrored window.
  torch::Tensor Partners(const StepInput& in, const torch::Tensor& theta) override {
    const torch::Tensor flip = (theta.select(1, 0).select(1, 0) < 0).narrow(0, in.begin, in.size);
    const torch::Tensor rows = in.bank_rows.narrow(0, in.begin, in.size);
    const torch::Tensor win = torch::where(flip.view({-1, 1, 1}), flipped_.index_select(0, rows),
                                           windows_.index_select(0, rows));
    return map_net_->forward(win);
  }

 private:
  MapNet map_net_;
  torch::Tensor windows_, flipped_;  // uint8 [N, S, S] per bank image
};

}  // namespace

Ego2MapOptions LoadEgo2MapOptions(const ConfigNode& n) {
  Ego2MapOptions o;
  o.tau = n.GetDouble("tau", o.tau, 1e-4, 10.0);
  o.projection_dim = n.GetInt("projection_dim", o.projection_dim, 1, 100000);
  o.maps = n.Require<std::string>("maps");
  o.resolution_m_per_px = n.GetDouble("resolution_m_per_px", o.resolution_m_per_px, 1e-4, 1.0);
  o.cells = n.GetInt("cells", o.cells, 8, 1024);
  o.cell_m = n.GetDouble("cell_m", o.cell_m, 0.005, 10.0);
  o.channels = n.GetInt("channels", o.channels, 1, 4096);
  n.Finish();
  if (!DirExists(o.maps)) n.Fail("maps", fmt::format("'{}' does not exist", o.maps));
  return o;
}

std::shared_ptr<const MethodSpec> LoadEgo2Map(const ConfigNode& section,
                                              const PretrainOptions& /*common*/) {
  return std::make_shared<OptionsSpec<Ego2Map, Ego2MapOptions>>(LoadEgo2MapOptions(section));
}

}  // namespace floc::pretrain
