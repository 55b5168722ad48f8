#include "floc/data/torch_dataset.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <unordered_map>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/parallel.h"
#include "floc/geometry/camera.h"

namespace floc::data {

ImageOptions LoadImageOptions(const ConfigNode& n) {
  ImageOptions o;
  o.width = n.GetInt("width", o.width, 16, 8192);
  o.height = n.GetInt("height", o.height, 16, 8192);
  o.resize = n.Get<bool>("resize", o.resize);
  o.max_roll_deg = n.GetDouble("max_roll_deg", o.max_roll_deg, 0.0, 45.0);
  o.max_pitch_deg = n.GetDouble("max_pitch_deg", o.max_pitch_deg, 0.0, 45.0);
  o.cache_mb = n.GetInt("cache_mb", o.cache_mb, 0, 1 << 24);
  n.Finish();
  return o;
}

namespace {

cv::Mat ReadBgr(const std::string& path, const ImageOptions& o) {
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) throw Error(fmt::format("{}: cannot read image (missing or corrupt)", path));
  if (m.cols != o.width || m.rows != o.height) {
    if (!o.resize) {
      throw Error(fmt::format(
          "{}: image is {} x {}, the config expects {} x {} (set images.resize: true to resize)",
          path, m.cols, m.rows, o.width, o.height));
    }
    cv::Mat r;
    cv::resize(m, r, cv::Size(o.width, o.height), 0, 0, cv::INTER_AREA);
    m = r;
  }
  return m;
}

// BGR uint8 -> [3, H, W] RGB float, ImageNet-normalized; masked-out pixels are 0 after
// normalization, as the reference crops them.
void ToTensor(const cv::Mat& bgr, const uint8_t* mask, float* out) {
  const float* mean = kImageNetMean;
  const float* stdv = kImageNetStd;
  const int H = bgr.rows, W = bgr.cols;
  for (int c = 0; c < 3; ++c) {
    float* plane = out + static_cast<size_t>(c) * H * W;
    for (int y = 0; y < H; ++y) {
      const uint8_t* row = bgr.ptr<uint8_t>(y);
      for (int x = 0; x < W; ++x) {
        const size_t i = static_cast<size_t>(y) * W + x;
        plane[i] = (mask && !mask[i]) ? 0.f : (row[x * 3 + (2 - c)] / 255.f - mean[c]) / stdv[c];
      }
    }
  }
}

}  // namespace

// The decoded images of a dataset, kept up to a budget. A training run reads each image once
// per epoch; decoding a 160 x 120 PNG took 0.34 ms (`floc bench-models`), and the loader thread
// that does it shares the cores with the training step: a multi-view run (16 images per step)
// did about 8 % more steps per second with every batch decoded in advance. The images are read
// only, so one decoded copy serves every thread.
class ChunkDataset::ImageCache {
 public:
  explicit ImageCache(size_t budget_bytes) : budget_(budget_bytes) {}
  cv::Mat Get(int scene, int chunk, int view, const std::function<cv::Mat()>& read) {
    const uint64_t key = (static_cast<uint64_t>(scene) << 40) |
                         (static_cast<uint64_t>(chunk) << 8) | static_cast<uint64_t>(view);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = images_.find(key);
      if (it != images_.end()) return it->second;
    }
    cv::Mat m = read();
    const size_t bytes = m.total() * m.elemSize();
    std::lock_guard<std::mutex> lock(mutex_);
    if (used_ + bytes <= budget_) {
      if (images_.emplace(key, m).second) used_ += bytes;
    } else if (!full_logged_) {
      full_logged_ = true;
      spdlog::info(
          "data: the image cache is full ({} MiB, images.cache_mb): later images are "
          "decoded each time",
          used_ >> 20);
    }
    return m;
  }

 private:
  const size_t budget_;
  std::mutex mutex_;
  std::unordered_map<uint64_t, cv::Mat> images_;
  size_t used_ = 0;
  bool full_logged_ = false;
};

torch::Tensor LoadImageTensor(const std::string& path, const ImageOptions& o) {
  const cv::Mat m = ReadBgr(path, o);
  torch::Tensor t = torch::empty({3, o.height, o.width});
  ToTensor(m, nullptr, t.data_ptr<float>());
  return t;
}

void RollPitchWarp(const std::vector<uint8_t>& in, int W, int H, double f, double roll,
                   double pitch, std::vector<uint8_t>* out, std::vector<uint8_t>* mask) {
  // R_cg = R_z(roll) R_x(-pitch); the image is warped by K R_gc K^-1 (R_gc = R_cg^T).
  const double p = -pitch, cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(p),
               sp = std::sin(p);
  cv::Matx33d Rx(1, 0, 0, 0, cp, sp, 0, -sp, cp), Rz(cr, sr, 0, -sr, cr, 0, 0, 0, 1);
  cv::Matx33d K(f, 0, W / 2.0, 0, f, H / 2.0, 0, 0, 1);
  const cv::Matx33d M = K * (Rz * Rx).t() * K.inv();
  cv::Mat src(H, W, CV_8UC3, const_cast<uint8_t*>(in.data())), dst;
  cv::warpPerspective(src, dst, cv::Mat(M), cv::Size(W, H), cv::INTER_LINEAR);
  cv::Mat ones(H, W, CV_8UC1, cv::Scalar(1)), m;
  cv::warpPerspective(ones, m, cv::Mat(M), cv::Size(W, H), cv::INTER_NEAREST);
  out->assign(dst.data, dst.data + dst.total() * 3);
  mask->assign(m.data, m.data + m.total());
}

torch::Tensor ChunkDataset::MeanDepth() const {
  FLOC_CHECK(!items_.empty(), "MeanDepth of an empty dataset");
  std::vector<double> sum(items_[0].depth.size(), 0.0);
  for (const Item& it : items_) {
    for (size_t c = 0; c < sum.size(); ++c) sum[c] += it.depth[c];
  }
  torch::Tensor mean = torch::empty({static_cast<int64_t>(sum.size())});
  for (size_t c = 0; c < sum.size(); ++c)
    mean[static_cast<int64_t>(c)] = static_cast<float>(sum[c] / items_.size());
  return mean;
}

ChunkDataset ChunkDataset::Shard(int rank, int world) const {
  ChunkDataset c = *this;
  c.items_.clear();
  for (size_t i = static_cast<size_t>(rank); i < items_.size(); i += static_cast<size_t>(world))
    c.items_.push_back(items_[i]);
  return c;
}

ChunkDataset::ChunkDataset(const FrameSet& set, const std::string& split,
                           const ImageOptions& images, int columns, double resolution,
                           int max_samples, const ChunkSampling& sampling)
    : set_(&set),
      images_(images),
      L_(set.source_frames()),
      sampling_(sampling),
      cache_(std::make_shared<ImageCache>(static_cast<size_t>(images.cache_mb) << 20)) {
  FLOC_CHECK(!(sampling.every_view && sampling.sources),
             "every view as a sample has no source views before it");
  if (set.layout() == SetLayout::kTrajectory)
    throw Error(
        fmt::format("{}: training needs chunks or single frames, not trajectories", set.dir()));
  if (sampling.sources && L_ == 0) {
    throw Error(fmt::format(
        "{}: a {} set has no source views: a multi-view model cannot read it (model.type mono)",
        set.dir(), LayoutName(set.layout())));
  }
  scenes_ = set.split().Get(split);
  if (scenes_.empty())
    throw Error(fmt::format("{}/split.yaml: split '{}' has no scenes", set.dir(), split));
  FLOC_CHECK(sampling.floors > 0.0 && sampling.floors <= 1.0 && sampling.repeat >= 1,
             "floor fraction in (0, 1], repeat >= 1");
  const size_t keep = static_cast<size_t>(std::ceil(sampling.floors * scenes_.size() - 1e-9));
  scenes_.resize(std::clamp<size_t>(keep, 1, scenes_.size()));
  LoadItems(set, columns, resolution, max_samples);
  const size_t n = items_.size();
  items_.reserve(n * static_cast<size_t>(sampling.repeat));
  for (int r = 1; r < sampling.repeat; ++r)
    for (size_t i = 0; i < n; ++i) items_.push_back(items_[i]);
}

void ChunkDataset::LoadItems(const FrameSet& set, int columns, double resolution, int max_samples) {
  const ChunkSampling& sampling = sampling_;
  const int views = L_ + 1;
  for (size_t s = 0; s < scenes_.size(); ++s) {
    const bool have_file =
        FileExists(fmt::format("{}/depth{}.txt", set.SceneDir(scenes_[s]), columns));
    const SceneData d = set.LoadScene(scenes_[s], have_file ? columns : 0);
    std::unique_ptr<geometry::Floorplan> fp;
    if (!have_file)
      fp = std::make_unique<geometry::Floorplan>(
          geometry::Floorplan::LoadPng(set.MapPath(scenes_[s]), resolution));
    const int chunks = static_cast<int>(d.poses.size()) / views;
    for (int k = 0; k < chunks; ++k) {
      for (int view = sampling.every_view ? 0 : L_; view <= L_; ++view) {
        Item it;
        it.scene = static_cast<int>(s);
        it.chunk = k;
        it.view = view;
        const size_t ref = static_cast<size_t>(k) * views + view;
        it.ref = d.poses[ref];
        if (sampling.sources) {
          for (int v = 0; v < L_; ++v)
            it.src.push_back(d.poses[static_cast<size_t>(k) * views + v]);
        }
        it.depth = have_file ? d.depths[ref]
                             : geometry::ColumnDepths(*fp, it.ref, columns, set.camera().f_w, 15.0);
        items_.push_back(std::move(it));
        if (max_samples > 0 && static_cast<int>(items_.size()) >= max_samples) return;
      }
    }
  }
}

ChunkBatch ChunkDataset::Get(const std::vector<int>& idx, int threads, int64_t augment_seed) const {
  const int64_t B = static_cast<int64_t>(idx.size()), H = images_.height, W = images_.width,
                L = sampling_.sources ? L_ : 0;
  const bool augment = augment_seed >= 0 && (images_.max_roll_deg > 0 || images_.max_pitch_deg > 0);
  ChunkBatch b;
  b.index = idx;
  b.ref_img = torch::empty({B, 3, H, W});
  b.ref_pose = torch::empty({B, 3});
  if (sampling_.sources) {
    b.src_img = torch::empty({B, L, 3, H, W});
    b.src_pose = torch::empty({B, L, 3});
  }
  const int64_t cols = items_.empty() ? 0 : static_cast<int64_t>(items_[0].depth.size());
  b.ref_depth = torch::empty({B, cols});
  if (augment) {
    b.ref_mask = torch::empty({B, H, W}, torch::kUInt8);
    if (sampling_.sources) b.src_mask = torch::empty({B, L, H, W}, torch::kUInt8);
  }
  const double f_px = set_->camera().f_w * W;
  // Decoding errors (a missing or unreadable image) leave the loop as one floc::Error.
  ParallelFor(B, std::max(1, threads), [&](int64_t i) {
    const Item& it = items_.at(idx[i]);
    std::mt19937_64 rng(static_cast<uint64_t>(augment_seed) * 1000003ULL +
                        static_cast<uint64_t>(idx[i]));
    std::uniform_real_distribution<double> ur(-images_.max_roll_deg, images_.max_roll_deg),
        up(-images_.max_pitch_deg, images_.max_pitch_deg);
    for (int64_t v = 0; v <= L; ++v) {  // the sources (if decoded), then the sample's view
      const bool is_ref = v == L;
      const int view = is_ref ? it.view : static_cast<int>(v);
      const cv::Mat bgr = cache_->Get(it.scene, it.chunk, view, [&] {
        return ReadBgr(set_->ChunkImagePath(scenes_[it.scene], it.chunk, view), images_);
      });
      float* dst = is_ref ? b.ref_img[i].data_ptr<float>() : b.src_img[i][v].data_ptr<float>();
      if (augment) {
        std::vector<uint8_t> in(bgr.data, bgr.data + bgr.total() * 3), out, mask;
        RollPitchWarp(in, static_cast<int>(W), static_cast<int>(H), f_px, ur(rng) * M_PI / 180,
                      up(rng) * M_PI / 180, &out, &mask);
        ToTensor(cv::Mat(static_cast<int>(H), static_cast<int>(W), CV_8UC3, out.data()),
                 mask.data(), dst);
        uint8_t* m =
            is_ref ? b.ref_mask[i].data_ptr<uint8_t>() : b.src_mask[i][v].data_ptr<uint8_t>();
        std::copy(mask.begin(), mask.end(), m);
      } else {
        ToTensor(bgr, nullptr, dst);
      }
    }
    float* rp = b.ref_pose[i].data_ptr<float>();
    rp[0] = static_cast<float>(it.ref.x_m);
    rp[1] = static_cast<float>(it.ref.y_m);
    rp[2] = static_cast<float>(it.ref.yaw_rad);
    for (int64_t v = 0; v < L; ++v) {
      float* sp = b.src_pose[i][v].data_ptr<float>();
      sp[0] = static_cast<float>(it.src[v].x_m);
      sp[1] = static_cast<float>(it.src[v].y_m);
      sp[2] = static_cast<float>(it.src[v].yaw_rad);
    }
    std::copy(it.depth.begin(), it.depth.end(), b.ref_depth[i].data_ptr<float>());
  });
  return b;
}

}  // namespace floc::data
