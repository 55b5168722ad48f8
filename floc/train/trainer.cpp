#include "floc/train/trainer.h"

#include <ATen/CPUGeneratorImpl.h>
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <future>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <sstream>

#include "floc/core/config.h"
#include "floc/core/epoch_loop.h"
#include "floc/core/epoch_loop_keys.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/log.h"
#include "floc/core/run_log.h"
#include "floc/core/stopwatch.h"
#include "floc/data/dataset_section.h"
#include "floc/dist/distributed.h"
#include "floc/eval/model_eval.h"
#include "floc/models/train_state.h"

namespace floc::train {
namespace {

double LearningRate(const TrainOptions& o, int epoch) {
  if (o.lr_schedule == TrainOptions::LrSchedule::kStep)
    return o.lr * std::pow(o.lr_gamma, epoch / o.lr_step_epochs);
  if (o.lr_schedule == TrainOptions::LrSchedule::kCosine)
    return o.lr * 0.5 * (1 + std::cos(M_PI * epoch / std::max(1, o.epochs)));
  return o.lr;
}

// Keeps the frozen branches of comp in eval mode (batch statistics stay those they were trained
// with), every BatchNorm with freeze_batchnorm, and a frozen (probed) trunk.
void SetTrainMode(models::ObservationModelImpl& m, bool freeze_batchnorm, bool freeze_trunk) {
  m.train();
  if (freeze_trunk) m.mono->depth_feature->trunk->eval();
  if (m.options().type == models::ModelType::kComp) {
    m.mono->eval();
    m.mv->eval();
  }
  if (freeze_batchnorm) {
    for (const auto& sub : m.modules(/*include_self=*/false)) {
      if (sub->as<torch::nn::BatchNorm2d>() || sub->as<torch::nn::BatchNorm1d>()) sub->eval();
    }
  }
}

// The epochs of a run before a resume, from its metrics.jsonl (the checkpoint holds only the
// best metric), so that model selection and early stopping go on as in an uninterrupted run, and
// its training images and seconds, so that the summary's rate covers every epoch.
RunRecord ReadRunRecord(const std::string& jsonl, bool val_recall, double min_delta, int epochs) {
  RunRecord r;
  std::istringstream lines(FileExists(jsonl) ? ReadFile(jsonl) : "");
  std::string line;
  int line_no = 0;
  while (std::getline(lines, line)) {
    ++line_no;
    if (line.empty()) continue;
    try {
      const auto j = nlohmann::json::parse(line);
      const int epoch = j.at("epoch").get<int>();
      if (epoch >= epochs) break;  // a later epoch than the checkpoint: not part of this run
      const double loss = j.at("val_loss").get<double>();
      r.RecordEpoch(epoch, loss, val_recall ? j.at("val_recall_1m").get<double>() : -loss,
                    min_delta);
      r.last_train_loss = j.at("train_loss").get<double>();
      const double seconds = j.at("train_seconds").get<double>();
      r.train_seconds += seconds;
      r.items += std::round(j.at("train_images_per_second").get<double>() * seconds);
    } catch (const nlohmann::json::exception& e) {
      throw Error(fmt::format("{}:{}: not a metrics line: {}", jsonl, line_no, e.what()));
    }
  }
  return r;
}

// The learning rate of every parameter group.
void SetLearningRate(torch::optim::Adam& optimizer, double lr) {
  for (auto& g : optimizer.param_groups())
    static_cast<torch::optim::AdamOptions&>(g.options()).lr(lr);
}

// What one training epoch did on this process (summed over ranks by the caller).
struct EpochTraining {
  double loss_sum = 0;
  int64_t seen = 0;
  double seconds = 0;
};

// One epoch of training steps: the seed's data order, the next batch decoded while this one
// trains, each rank its slice of the global batch, gradients all-reduced.
EpochTraining TrainEpoch(const TrainOptions& o, int epoch, models::ObservationModel& model,
                         torch::optim::Adam& optimizer, const std::vector<torch::Tensor>& trainable,
                         const data::ChunkDataset& train_ds, dist::Distributed& dd) {
  std::vector<int> order(static_cast<size_t>(train_ds.size()));
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(o.seed * 7919ULL + static_cast<uint64_t>(epoch));
  std::shuffle(order.begin(), order.end(), rng);
  const size_t global_batch = static_cast<size_t>(o.batch_size) * dd.world();
  int steps = static_cast<int>((order.size() + global_batch - 1) / global_batch);
  if (o.max_steps_per_epoch > 0) steps = std::min(steps, o.max_steps_per_epoch);
  const int64_t aug_seed = static_cast<int64_t>(o.seed * 1000ULL + static_cast<uint64_t>(epoch));
  // Step s: the global batch order[s * G, (s + 1) * G), of which this rank takes its slice.
  auto global_size = [&](int s) {
    return std::min(order.size(), (s + 1) * global_batch) - s * global_batch;
  };
  auto batch_at = [&](int s) {
    const size_t g0 = static_cast<size_t>(s) * global_batch,
                 end = std::min(order.size(), g0 + global_batch);
    const size_t a = std::min(end, g0 + static_cast<size_t>(dd.rank()) * o.batch_size),
                 b = std::min(end, a + o.batch_size);
    std::vector<int> idx(order.begin() + a, order.begin() + b);
    return idx.empty() ? data::ChunkBatch{} : train_ds.Get(idx, o.data_threads, aug_seed);
  };
  SetTrainMode(*model, o.freeze_batchnorm, o.freeze_trunk);
  const auto t_epoch = Clock::now();
  EpochTraining t;
  std::future<data::ChunkBatch> next = std::async(std::launch::async, batch_at, 0);
  for (int s = 0; s < steps; ++s) {
    data::ChunkBatch b = next.get();
    if (s + 1 < steps) next = std::async(std::launch::async, batch_at, s + 1);
    int64_t local_n = b.ref_img.defined() ? b.ref_img.size(0) : 0;
    if (local_n < 2 && model->options().type == models::ModelType::kComp)
      local_n = 0;  // BatchNorm1d needs 2
    if (local_n == 0 && !dd.active()) continue;
    optimizer.zero_grad();
    models::DepthLoss loss;
    if (local_n > 0) {
      torch::Tensor depth;
      {
        // At bf16 only the trunks run in bfloat16; they hand back float32 features, so the
        // depths and the loss are float32.
        const models::ScopedTrunkPrecision trunks(*model, o.precision);
        depth = model->forward(b.ref_img, b.src_img, b.ref_pose, b.src_pose, b.ref_mask, b.src_mask)
                    .depth;
      }
      loss = models::ComputeDepthLoss(depth, b.ref_depth, o.model.loss_shape_weight);
      if (!std::isfinite(loss.total.item<double>()))
        throw Error(fmt::format("train: loss is not finite at epoch {} step {}", epoch, s));
      loss.total.backward();
      t.loss_sum += loss.total.item<double>() * local_n;
      t.seen += local_n;
    }
    dd.ReduceGradients(trainable, local_n, static_cast<int64_t>(global_size(s)));
    optimizer.step();
    if (dd.main() && local_n > 0 && ((s + 1) % o.log_every == 0 || s + 1 == steps)) {
      const double sec = std::chrono::duration<double>(Clock::now() - t_epoch).count();
      const double ips = t.seen / std::max(sec, 1e-9);
      const double eta = (steps - s - 1) * o.batch_size / std::max(ips, 1e-9) +
                         (o.epochs - epoch - 1) * steps * o.batch_size / std::max(ips, 1e-9);
      spdlog::info(
          "epoch {} of {} step {}/{} loss {:.4f} (l1 {:.3f}, shape {:.3f}) {:.1f} img/s ETA "
          "{:.0f} s",
          epoch, o.epochs, s + 1, steps, loss.total.item<double>(), loss.l1.item<double>(),
          loss.shape.item<double>(), ips, eta);
    }
  }
  t.seconds = std::chrono::duration<double>(Clock::now() - t_epoch).count();
  const std::vector<double> tl = dd.AllReduceSum({t.loss_sum, static_cast<double>(t.seen)});
  t.loss_sum = tl[0];
  t.seen = static_cast<int64_t>(tl[1]);
  return t;
}

// Validation: loss and localization recall with the predicted rays (sharded over ranks, the
// metrics all-reduced). Its threads are train.threads (loader); the validation recall is F3Loc's
// single-frame localization (histogram filter on the reference view) whatever
// localization.method says.
eval::ModelEvalResult Validate(const TrainOptions& o, models::ObservationModel& model,
                               const data::FrameSet& set, const data::ChunkDataset& val_ds,
                               const std::string& run_dir, dist::Distributed& dd) {
  eval::OracleOptions lo = o.localization;
  lo.localizer.method = "histogram";
  const data::ChunkDataset val_shard = val_ds.Shard(dd.rank(), dd.world());
  auto v = eval::EvaluateModel(*model, set, val_shard, lo, run_dir + "/cache/desdf", o.batch_size,
                               o.data_threads);
  if (dd.active()) {
    auto& vm = v.observation.metrics;
    const double n = vm.n;
    const auto r = dd.AllReduceSum({n, n * v.loss, n * vm.recall_0_1m, n * vm.recall_0_5m,
                                    n * vm.recall_1m, n * vm.recall_1m_30deg, n * v.l1_m});
    const double total = std::max(r[0], 1.0);
    vm.n = static_cast<int>(r[0]);
    v.loss = r[1] / total;
    vm.recall_0_1m = r[2] / total;
    vm.recall_0_5m = r[3] / total;
    vm.recall_1m = r[4] / total;
    vm.recall_1m_30deg = r[5] / total;
    v.l1_m = r[6] / total;
  }
  return v;
}

// The model before its first step: the trunk's initialization, a fusion's branches, rank 0's
// weights on every rank, a frozen trunk for the encoder probe.
void PrepareModel(const TrainOptions& o, models::ObservationModel& model, dist::Distributed& dd) {
  if (!o.model.trunk_init.empty()) {
    const auto reps =
        model->InitTrunks(models::ReadTensorDict(o.model.trunk_init), o.model.trunk_init_prefix);
    for (const auto& r : reps)
      spdlog::info("train: trunk initialized from {} ({} tensors)", o.model.trunk_init, r.loaded);
  }
  if (!o.model.trunk_overlay.empty()) {
    const auto reps = model->InitTrunks(models::ReadTensorDict(o.model.trunk_overlay),
                                        o.model.trunk_overlay_prefix, /*partial=*/true);
    for (const auto& r : reps)
      spdlog::info("train: {} tensors of the trunk replaced from {}", r.loaded,
                   o.model.trunk_overlay);
  }
  if (o.model.type == models::ModelType::kComp)
    models::LoadBranchCheckpoints(*model);  // the selector trains on top of them
  if (dd.active()) {
    std::vector<torch::Tensor> state = model->parameters();
    for (const auto& b : model->buffers()) state.push_back(b);
    dd.Broadcast(state);  // every rank starts from rank 0's weights
  }
  if (o.freeze_trunk) {
    for (auto& p : model->mono->depth_feature->trunk->parameters()) p.set_requires_grad(false);
    spdlog::info("train: the trunk is frozen (encoder probe): only the head trains");
  }
}

// The run so far from last.pt (weights, optimizer, generator) and metrics.jsonl (the epochs).
RunRecord ResumeRun(const TrainOptions& o, const std::string& run_dir,
                    models::ObservationModelImpl& model, torch::optim::Adam& optimizer) {
  const std::string last_path = run_dir + "/last.pt";
  const models::Checkpoint c = models::LoadCheckpoint(last_path);
  if (c.architecture != model.Architecture()) {
    throw Error(fmt::format("{}: checkpoint of another architecture ({}); the config builds {}",
                            last_path, c.architecture, model.Architecture()));
  }
  models::LoadStateDict(model, c.model, "", true, {}, last_path);
  models::RestoreOptimizer(optimizer, c.optimizer);
  if (!c.torch_rng.empty()) models::SetTorchRngState(c.torch_rng);
  RunRecord record = ReadRunRecord(run_dir + "/metrics.jsonl", o.val_recall, o.min_delta,
                                   static_cast<int>(c.epoch) + 1);
  if (record.plateau.epochs != c.epoch + 1) {
    // Killed between last.pt and its metrics line: that epoch's loss is not in the record.
    spdlog::warn("train: {}/metrics.jsonl records {} epochs, last.pt is of epoch {}", run_dir,
                 record.plateau.epochs, c.epoch);
    record.plateau.epochs = static_cast<int>(c.epoch) + 1;
  }
  record.best_metric = c.best_metric;
  record.seconds = c.seconds;
  spdlog::info("train: resuming {} after epoch {}", run_dir, c.epoch);
  return record;
}

void LogMixedPrecision() {
  spdlog::info(
      "train: mixed precision: the ResNet trunks in bfloat16 under CPU autocast; heads, "
      "loss, weights, gradients and optimizer in float32");
  if (!models::CpuHasBf16())
    spdlog::warn(
        "train: this CPU has no bfloat16 instructions (avx512_bf16, amx_bf16): oneDNN "
        "emulates them and train.precision bf16 is slower than fp32 here");
}

}  // namespace

TrainOptions LoadTrainOptions(const ConfigNode& n) {
  TrainOptions o;
  const ConfigNode d =
      data::LoadRunHead(n, "samples", &o, &o.max_train_samples, &o.max_val_samples);
  const std::string views = d.GetChoice("train_views", "auto", {"auto", "every", "reference"});
  o.train_floor_fraction = d.GetDouble("train_floor_fraction", 1.0, 1e-6, 1.0);
  o.train_repeat = d.GetInt("train_repeat", 1, 1, 1000);
  d.Finish();
  o.images = data::LoadImageOptions(n.Child("images"));
  const data::CameraInfo cam = data::LoadCameraInfo(o.dataset);
  o.model = models::LoadModelOptions(n.Child("model"), cam.f_w);
  o.train_every_view =
      views == "every" || (views == "auto" && o.model.type == models::ModelType::kMono);
  if (o.train_every_view && o.model.type != models::ModelType::kMono) {
    d.Fail("train_views", fmt::format("'every' is for single-frame models (model.type {} needs "
                                      "the source views before its reference view)",
                                      models::ModelTypeName(o.model.type)));
  }
  const ConfigNode op = n.Child("optim");
  o.lr = op.GetDouble("lr", o.lr, 0.0, 10.0);
  o.weight_decay = op.GetDouble("weight_decay", o.weight_decay, 0.0, 1.0);
  const std::string schedule =
      op.GetChoice("lr_schedule", "constant", {"constant", "step", "cosine"});
  o.lr_schedule = schedule == "step"     ? TrainOptions::LrSchedule::kStep
                  : schedule == "cosine" ? TrainOptions::LrSchedule::kCosine
                                         : TrainOptions::LrSchedule::kConstant;
  o.lr_gamma = op.GetDouble("lr_gamma", o.lr_gamma, 0.0, 1.0);
  o.lr_step_epochs = op.GetInt("lr_step_epochs", o.lr_step_epochs, 1, 100000);
  op.Finish();
  const ConfigNode t = n.Child("train");
  ReadEpochLoopKeys(t, &o);
  o.batch_size = t.GetInt("batch_size", o.batch_size, 1, 4096);
  o.data_threads = t.GetInt("data_threads", o.data_threads, 1, 256);
  o.val_recall = t.Get<bool>("val_recall", o.val_recall);
  o.max_steps_per_epoch = t.GetInt("max_steps_per_epoch", 0, 0, 100000000);
  o.freeze_batchnorm = t.Get<bool>("freeze_batchnorm", o.freeze_batchnorm);
  o.freeze_trunk = t.Get<bool>("freeze_trunk", o.freeze_trunk);
  if (o.freeze_trunk && o.model.type != models::ModelType::kMono)
    t.Fail("freeze_trunk", "the encoder probe is of the single-frame model (model.type mono)");
  o.precision = t.GetChoice("precision", "fp32", {"fp32", "bf16"}) == "bf16"
                    ? models::Precision::kBf16
                    : models::Precision::kFp32;
  t.Finish();
  const ConfigNode loc = n.Child("localization");
  o.localization = eval::LoadModelLocalizationOptions(loc);
  // What the dataset, the model and train.threads decide (refused as keys above).
  o.localization.resolution_m_per_px = o.resolution_m_per_px;
  o.localization.source_frames = o.model.source_frames;
  o.localization.threads = o.threads;
  // The localization's rules again, now with the model's source frames (model.source_frames).
  loc.Check(eval::Validate(o.localization));
  n.Finish();
  return o;
}

RunSummary Train(const TrainOptions& o, const std::string& run_dir, bool resume,
                 const std::string& resolved, const dist::DistOptions& dist) {
  if (o.model.type == models::ModelType::kHard)
    throw Error(
        "train: model type 'hard' is a fixed rule with nothing to train; train mono and mv, then "
        "evaluate it");
  if (o.localization.room_prior.source == "classifier")
    throw Error(
        "train: localization.room_prior.source classifier is an evaluation setting (floc eval / "
        "floc track); the training's validation recall runs without the room classifier");
  // Before any data is read: a trunk initialization that is not there stops the run at once.
  if (!o.model.trunk_init.empty() && !FileExists(o.model.trunk_init))
    throw Error("train: model.trunk_init: " + MissingWeightsMessage(o.model.trunk_init));
  EpochLoopOptions loop = EpochLoopOptionsOf("train", o);
  loop.best_metric_name = o.val_recall ? "val_recall_1m" : "-val_loss";
  MakeDirs(run_dir);
  dist::Distributed dd(dist);
  loop.main_rank = dd.main();
  torch::set_num_threads(ResolveThreads(o.threads));
  torch::manual_seed(o.seed);
  const data::FrameSet set =
      data::FrameSet::Open(o.dataset, "chunks", o.model.source_frames, o.resolution_m_per_px);
  models::ObservationModel model(o.model);
  const int columns = model->OutputColumns(o.images.width);
  // A single-frame model decodes only its own view; it may train on every view of a chunk.
  const bool sources = model->uses_sources();
  const data::ChunkDataset train_ds(
      set, o.train_split, o.images, columns, o.resolution_m_per_px, o.max_train_samples,
      {o.train_every_view, sources, o.train_floor_fraction, o.train_repeat});
  if (o.train_floor_fraction < 1.0 || o.train_repeat > 1) {
    spdlog::info("train: {} of the {} training floors, each sample {} times an epoch",
                 train_ds.scenes().size(), set.split().Get(o.train_split).size(), o.train_repeat);
  }
  data::ImageOptions val_images = o.images;
  val_images.max_roll_deg = val_images.max_pitch_deg = 0;
  const data::ChunkDataset val_ds(set, o.val_split, val_images, columns, o.resolution_m_per_px,
                                  o.max_val_samples, {false, sources});
  PrepareModel(o, model, dd);
  std::vector<torch::Tensor> trainable;
  for (const auto& p : model->TrainableParameters())
    if (p.requires_grad()) trainable.push_back(p);
  torch::optim::Adam optimizer(trainable,
                               torch::optim::AdamOptions(o.lr).weight_decay(o.weight_decay));
  RunRecord record;
  const std::string last_path = run_dir + "/last.pt", best_path = run_dir + "/best.pt";
  models::CheckRunFolder(run_dir, resume);
  if (resume) record = ResumeRun(o, run_dir, *model, optimizer);
  if (!resume && dd.main()) WriteFileAtomic(run_dir + "/config.yaml", resolved);
  const RunLog log(run_dir + "/metrics",
                   {"epoch", "lr", "train_loss", "val_loss", "val_recall_0.1m", "val_recall_0.5m",
                    "val_recall_1m", "val_recall_1m_30deg", "val_l1_m", "train_seconds",
                    "train_images_per_second"},
                   resume || !dd.main() ? RunLog::Mode::kResume : RunLog::Mode::kFresh);
  spdlog::info("train: {} ({} train / {} val samples, {} columns, {} threads)",
               model->Architecture(), train_ds.size(), val_ds.size(), columns,
               torch::get_num_threads());
  if (o.precision == models::Precision::kBf16) LogMixedPrecision();
  EpochHooks hooks;
  hooks.run = [&](int epoch) {
    const double lr = LearningRate(o, epoch);
    SetLearningRate(optimizer, lr);
    const EpochTraining t = TrainEpoch(o, epoch, model, optimizer, trainable, train_ds, dd);
    const eval::ModelEvalResult v = Validate(o, model, set, val_ds, run_dir, dd);
    const auto& m = v.observation.metrics;
    EpochOutcome e;
    e.train_loss = t.seen ? t.loss_sum / t.seen : 0;
    e.val_loss = v.loss;
    e.metric = o.val_recall ? m.recall_1m : -v.loss;
    e.items = static_cast<double>(t.seen);
    e.train_seconds = t.seconds;
    e.row = {{"epoch", epoch},
             {"lr", lr},
             {"train_loss", e.train_loss},
             {"val_loss", v.loss},
             {"val_recall_0.1m", m.recall_0_1m},
             {"val_recall_0.5m", m.recall_0_5m},
             {"val_recall_1m", m.recall_1m},
             {"val_recall_1m_30deg", m.recall_1m_30deg},
             {"val_l1_m", v.l1_m},
             {"train_seconds", t.seconds},
             {"train_images_per_second", t.seen / std::max(t.seconds, 1e-9)}};
    e.text = fmt::format(
        "train loss {:.4f}, val loss {:.4f}, val recall 0.1/0.5/1 m: {:.1f}/{:.1f}/{:.1f} %",
        e.train_loss, v.loss, 100 * m.recall_0_1m, 100 * m.recall_0_5m, 100 * m.recall_1m);
    return e;
  };
  hooks.save = [&](int epoch, bool improved, const RunRecord& r) {
    models::Checkpoint c;
    c.model = models::StateDict(*model);
    c.optimizer = models::SerializeOptimizer(optimizer);
    c.architecture = model->Architecture();
    c.epoch = epoch;
    c.best_metric = r.best_metric;
    c.torch_rng = models::TorchRngState();
    c.seconds = r.seconds;
    if (dd.main()) {
      if (improved) models::SaveCheckpoint(best_path, c);
      models::SaveCheckpoint(last_path, c);
    }
    dd.Barrier();  // checkpoints are on disk before any rank moves on
  };
  RunSummary s = RunEpochs(loop, record, hooks, &log);
  s.extra["precision"] = models::PrecisionName(o.precision);
  return s;
}

}  // namespace floc::train
