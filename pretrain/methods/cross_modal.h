#pragma once
// What the cross-modal alternatives of Table 6 share (depth_align: image <-> depth profile,
// ego2map: image <-> egocentric class map): the image embedding (encoder and projection head)
// aligned by InfoNCE, both directions, with the embedding of each image's partner, batches that
// cycle over the training images, and the retrieval top-1 log column. A method adds its partner
// branch and how a step's partners are made; CrossModalMethod does the rest.
#include <fmt/format.h>

#include <map>
#include <string>
#include <vector>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "pretrain/method.h"
#include "pretrain/methods/simclr.h"

namespace floc::pretrain {

class CrossModalMethod : public PretrainMethod {
 public:
  // column: the retrieval top-1 log column (e.g. "align_top1").
  CrossModalMethod(const MethodSetup& s, int projection_dim, double tau, std::string column);

  std::vector<torch::nn::Module*> Heads() override;  // the projection head, then PartnerNet()
  int64_t BeginEpoch(const EpochContext& ctx, std::mt19937_64& rng) override;
  Batch SampleBatch(int size, ShuffledCycle& images, std::mt19937_64& rng) override;
  // InfoNCE over this rank's slice between the augmented images and their partners.
  torch::Tensor Loss(StyleEncoder& enc, const StepInput& in, std::mt19937_64& rng) override;
  std::vector<std::string> LogColumns() const override { return {column_}; }
  std::vector<double> EndEpoch(StyleEncoder&, const EpochEnd&, dist::Distributed& dd,
                               std::mt19937_64&) override {
    return {top1_.EpochMean(dd)};
  }

 protected:
  // The partner branch (trained with the projection head).
  virtual torch::nn::Module* PartnerNet() = 0;
  // The partners' embeddings [in.size, projection_dim] of the slice [in.begin, in.begin +
  // in.size) of the step's images, under the augmentation `theta` of the whole step.
  virtual torch::Tensor Partners(const StepInput& in, const torch::Tensor& theta) = 0;

  const PretrainOptions& o_;

 private:
  double tau_;
  std::string column_;
  torch::nn::Sequential proj_;
  RetrievalTop1 top1_;
};

// The capture poses a method needs, or an error naming captures.csv and the method.
void RequireCapturePoses(const Collection& c, const std::string& method);

// load(<maps>/<scene>) once for each scene that has images in `c`; an error naming `key` (the
// config key of the maps folder) where <maps>/<scene>/map.png does not exist.
template <class T, class Load>
std::map<int, T> PerSceneMaps(const Collection& c, const std::string& maps, const std::string& key,
                              Load load) {
  std::map<int, T> out;
  for (const ImageMeta& m : c.meta) {
    if (out.count(m.scene)) continue;
    const std::string dir = maps + "/" + c.scene_names[m.scene];
    if (!FileExists(dir + "/map.png")) {
      throw Error(fmt::format("{}: {}/map.png does not exist (scene {})", key, dir,
                              c.scene_names[m.scene]));
    }
    out.emplace(m.scene, load(dir));
  }
  return out;
}

}  // namespace floc::pretrain
