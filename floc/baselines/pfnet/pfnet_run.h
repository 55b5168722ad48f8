#pragma once
// PF-net as a run of this codebase: the YAML options (experiments/baselines/pfnet.yaml), end to
// end training by backpropagation through time over the 4 views of each training chunk (PF-net's
// "tracking" initialization), and the localizer that single-frame evaluation feeds frames
// (eval::ImageLocalizer): K particles uniform over the free cells, one observation update per
// view with the odometry between views, the weighted mean as the estimate.
#include <torch/torch.h>

#include <limits>
#include <map>
#include <string>

#include "floc/baselines/pfnet/pfnet_filter.h"
#include "floc/baselines/pfnet/pfnet_model.h"
#include "floc/eval/image_localizer.h"
#include "floc/eval/oracle.h"
#include "floc/models/train_state.h"

namespace floc {
class ConfigNode;
}

namespace floc::baselines::pfnet {

struct PfNetRunOptions {
  std::string method;  // the table label ("" = the default PF-net label)
  std::string dataset, train_split = "train", val_split = "val";
  double resolution_m_per_px = 0.01;
  int max_train_chunks = 0, max_val_chunks = 0;  // 0: all
  PfNetOptions model;
  // Training (PF-net's train.conf, except the epochs that the preset sets).
  int epochs = 12, batch_size = 24, train_particles = 30, patience = 0, log_every = 20;
  int min_epochs = 0;  // no early stop before this many epochs
  double min_delta = 0.0;
  double init_std_m = 0.3, init_std_deg = 30.0;
  double lr = 1e-4, lr_decay = 0.5, weight_decay = 4e-6, rmsprop_alpha = 0.9;
  int lr_decay_epochs = 4;
  uint64_t seed = 0;
  int threads = 0;
  // The evaluation filter (PF-net's eval-localization.conf, global initialization).
  int particles = 1000;
  double resample_alpha = 1.0, trans_std_m = 0.04, rot_std_deg = 5.0;
  // Scenes, DESDF (its cells give the free-cell mask and the scoring grid), as every localizer.
  eval::OracleOptions localization;
};
// Sections dataset, model, train, filter and localization (eval::LoadModelLocalizationOptions);
// an unknown key anywhere is an error naming it.
PfNetRunOptions LoadPfNetRunOptions(const ConfigNode& node);
std::string PfNetLabel(const PfNetRunOptions& o, bool single_view);

// PF-net's image preprocessing: RGB resized to size x size (area interpolation), scaled to
// [-1, 1]: [3, size, size]. Throws floc::Error naming the file when it cannot be read.
torch::Tensor LoadPfNetImage(const std::string& path, int size);

// Trains into out_dir: best.pt / last.pt (tensor dicts, atomic), metrics.jsonl / .csv,
// config.yaml (resolved_yaml). The summary's items are training chunks; its extra holds
// val_loss_uniform: the validation loss of the same particles with uniform weights (a filter
// that ignores the images; NaN if no validation ran in this process and the last.pt predates
// it), and learned: whether the best validation loss is below it by more than train.min_delta
// (relative; a model that is not has not converged, whatever its plateau did). Model selection and
// early stopping on the validation loss. With resume, continues from out_dir/last.pt (weights,
// optimizer, data order, particle draws and the validation-loss record), so that a killed and
// resumed run ends as an uninterrupted one; without it, a run folder that holds a last.pt is an
// error.
RunSummary TrainPfNet(const PfNetRunOptions& o, const std::string& out_dir,
                      const std::string& resolved_yaml, bool resume);
// Weights of a checkpoint written by TrainPfNet into a model (strict: every key).
void LoadPfNetWeights(PfNetObservationModel& model, const std::string& checkpoint);

class PfNetLocalizer final : public eval::ImageLocalizer {
 public:
  PfNetLocalizer(PfNetObservationModel model, const PfNetRunOptions& o);
  void UseScene(const eval::SceneMaps& maps) override;
  void Begin(uint64_t episode) override;
  filters::CellPose Observe(const eval::ObservedFrame& frame) override;
  void Move(const geometry::Pose2& from, const geometry::Pose2& to) override;
  std::map<std::string, double> Stats() const override;

 private:
  PfNetObservationModel model_;
  const PfNetRunOptions& o_;
  const eval::SceneMaps* maps_ = nullptr;
  CoarseMap map_;
  std::vector<int64_t> free_cells_;  // DESDF cell indices whose map pixel is free
  ParticleState state_;
  c10::optional<at::Generator> gen_;
  int64_t frames_ = 0;
  double ms_ = 0;
};

}  // namespace floc::baselines::pfnet
