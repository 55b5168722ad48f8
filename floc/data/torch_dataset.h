#pragma once
// Training and evaluation samples as tensors, from the Gibson layout (real or synthetic):
// images decoded on worker threads (BGR -> RGB, / 255, ImageNet-normalized, as F3Loc), poses and
// ground-truth column depths at the network's column count, optional roll/pitch augmentation
// with valid-pixel masks. The torch-free readers live in dataset.h.
#include <torch/torch.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "floc/data/dataset.h"
#include "floc/geometry/floorplan.h"

namespace floc {
class ConfigNode;
}

namespace floc::data {

// The ImageNet statistics that every RGB input is normalized with (RGB order), as torchvision's
// pre-trained ResNets expect: (x / 255 - mean) / std.
inline constexpr float kImageNetMean[3] = {0.485f, 0.456f, 0.406f};
inline constexpr float kImageNetStd[3] = {0.229f, 0.224f, 0.225f};

struct ImageOptions {
  int width = 160, height = 120;  // network input size
  bool resize = false;            // resize images of another size instead of failing
  double max_roll_deg = 0.0;      // training augmentation (gravity misalignment); 0: off
  double max_pitch_deg = 0.0;
  // Decoded (and resized) images a dataset keeps in memory for its later epochs, in MiB; once
  // full, the rest are decoded each time they are read. 0: none kept.
  int cache_mb = 1024;
};
ImageOptions LoadImageOptions(const ConfigNode& node);

// [3, H, W] float, ImageNet-normalized. Throws naming the file when unreadable or of the wrong
// size (unless resize).
torch::Tensor LoadImageTensor(const std::string& path, const ImageOptions& options);

struct ChunkBatch {
  torch::Tensor ref_img;             // [B, 3, H, W]
  torch::Tensor src_img;             // [B, L, 3, H, W]
  torch::Tensor ref_pose;            // [B, 3] world (x, y, yaw)
  torch::Tensor src_pose;            // [B, L, 3]
  torch::Tensor ref_depth;           // [B, columns] ground-truth planar depth of the reference view
  torch::Tensor ref_mask, src_mask;  // [B, H, W] / [B, L, H, W] uint8 (only with augmentation)
  std::vector<int> index;            // sample indices
};

// Which views of a chunk are samples, and which images a sample decodes.
struct ChunkSampling {
  // Every one of the L + 1 views of a chunk is a sample (single-frame training: each labelled
  // view counts); else only the reference view L.
  bool every_view = false;
  // Decode the L source views with their poses (multi-view models); false leaves src_img,
  // src_pose and src_mask undefined, so a single-frame model decodes only what it uses.
  bool sources = true;
  // Label efficiency: only the first ceil(floors * n) of the split's n floors (in split.yaml's
  // order, so a smaller fraction's floors are part of a larger one's), each sample listed
  // `repeat` times, so that an epoch over a fraction 1 / repeat takes as many steps as over all.
  double floors = 1.0;
  int repeat = 1;
};

// Samples of a set in the chunks layout (gibson_f / gibson_g): views 0..L-1 of a chunk are the
// sources, view L the reference; see ChunkSampling.
class ChunkDataset {
 public:
  // depth_columns: the network's output columns. depth<N>.txt is used when present, else the
  // depths are cast on map.png (same code as the dataset writers). max_samples 0: all.
  // every_view needs sources false (the sources of view v < L are not before it).
  ChunkDataset(const FrameSet& set, const std::string& split, const ImageOptions& images,
               int depth_columns, double resolution_m_per_px, int max_samples = 0,
               const ChunkSampling& sampling = {});
  int64_t size() const { return static_cast<int64_t>(items_.size()); }
  int source_frames() const { return L_; }
  // Decodes the samples on `threads` threads. augment_seed >= 0 draws roll/pitch per sample
  // from (augment_seed, index); < 0 leaves images as they are.
  ChunkBatch Get(const std::vector<int>& indices, int threads, int64_t augment_seed = -1) const;
  // The per-column mean of the samples' depth targets, [columns] float.
  torch::Tensor MeanDepth() const;
  // Every world-th sample starting at rank (distributed validation); the same set when world is 1.
  ChunkDataset Shard(int rank, int world) const;
  const std::string& scene_of(int index) const { return scenes_[items_[index].scene]; }
  int chunk_of(int index) const { return items_[index].chunk; }
  int view_of(int index) const { return items_[index].view; }  // L for the reference view
  const std::vector<std::string>& scenes() const { return scenes_; }

 private:
  struct Item {
    int scene, chunk, view;
    geometry::Pose2 ref;
    std::vector<geometry::Pose2> src;
    std::vector<float> depth;
  };
  // The samples of scenes_ (every view or the reference; up to max_samples, 0: all).
  void LoadItems(const FrameSet& set, int columns, double resolution, int max_samples);
  const FrameSet* set_;
  ImageOptions images_;
  int L_ = 3;
  ChunkSampling sampling_;
  std::vector<std::string> scenes_;
  std::vector<Item> items_;
  class ImageCache;  // torch_dataset.cpp; shared by copies and shards of a dataset
  std::shared_ptr<ImageCache> cache_;
};

// Warps an image as if the camera had the given roll and pitch and then was gravity-aligned
// (the reference's homography K R K^-1), returning the valid-pixel mask. f_px: focal in pixels.
void RollPitchWarp(const std::vector<uint8_t>& bgr_in, int width, int height, double f_px,
                   double roll_rad, double pitch_rad, std::vector<uint8_t>* bgr_out,
                   std::vector<uint8_t>* mask);

}  // namespace floc::data
