// floc train / eval / track / bench-models: the learned observation models.
#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/cli/dist_flags.h"
#include "floc/cli/result_flags.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/log.h"
#include "floc/eval/figures.h"
#include "floc/eval/model_eval.h"
#include "floc/eval/report.h"
#include "floc/train/trainer.h"

namespace floc::cli {
namespace {

struct ModelArgs {
  std::string config, checkpoint, split = "test", out, table, figure, cache;
  std::string trajectories;  // floc track: the trajectory set (the model's dataset stays)
  std::vector<std::string> set;
  bool json = false;
  // --threads, --dataset (train, eval), --traj-len, --max-scenes (track): config keys.
  ConfigFlags flags;
};

// The config that runs: file, --set, then the config flags, loaded once and checked by the
// loader; `resolved_yaml` is what a run writes as its config.yaml.
using ResolvedModelConfig = Resolved<train::TrainOptions>;
ResolvedModelConfig Options(const ModelArgs& a) {
  return Resolve<train::TrainOptions>(
      a.config, a.set, a.flags, [](const ConfigNode& n) { return train::LoadTrainOptions(n); });
}

std::string MethodName(const train::TrainOptions& o) {
  if (!o.method.empty()) return o.method;
  const models::ModelOptions& m = o.model;
  if (m.type == models::ModelType::kMono) return "F3Loc_s";
  if (m.type == models::ModelType::kMv) return "F3Loc_m";
  if (m.type == models::ModelType::kComp) return "F3Loc_f";
  return "F3Loc (hard threshold)";
}

// eval --dump-columns: per batch, the predicted and true column depths [B, fW] and, for comp /
// hard models, w_mv [B] and each branch's depth [B, fW].
struct ColumnDump {
  std::vector<torch::Tensor> pred, gt, w_mv, mv, mono;
};

// One row per (frame, column): frame (evaluation order), scene, chunk, column, pred_m, gt_m,
// then w_mv, mv_m, mono_m where the model fuses two branches, then the frame's localization
// errors. Written atomically.
void WriteColumnDump(const std::string& path, const ColumnDump& d,
                     const eval::ObservationResult& obs) {
  const torch::Tensor pred = torch::cat(d.pred).to(torch::kFloat).contiguous();
  const torch::Tensor gt = torch::cat(d.gt).to(torch::kFloat).contiguous();
  const bool fused = !d.w_mv.empty();
  FLOC_CHECK(pred.size(0) == static_cast<int64_t>(obs.frames.size()),
             "--dump-columns: one prediction per evaluated frame");
  torch::Tensor w, mv, mono;
  if (fused) {
    w = torch::cat(d.w_mv).to(torch::kFloat).contiguous();
    mv = torch::cat(d.mv).to(torch::kFloat).contiguous();
    mono = torch::cat(d.mono).to(torch::kFloat).contiguous();
  }
  const int64_t n = pred.size(0), cols = pred.size(1);
  std::string out = fmt::format("frame,scene,chunk,column,pred_m,gt_m{},error_m,yaw_error_deg\n",
                                fused ? ",w_mv,mv_m,mono_m" : "");
  const float* p = pred.data_ptr<float>();
  const float* g = gt.data_ptr<float>();
  for (int64_t i = 0; i < n; ++i) {
    const eval::FrameRecord& f = obs.frames[static_cast<size_t>(i)];
    for (int64_t c = 0; c < cols; ++c) {
      out += fmt::format("{},{},{},{},{:.4f},{:.4f}", i, f.scene, f.index, c, p[i * cols + c],
                         g[i * cols + c]);
      if (fused) {
        out +=
            fmt::format(",{:.4f},{:.4f},{:.4f}", w.data_ptr<float>()[i],
                        mv.data_ptr<float>()[i * cols + c], mono.data_ptr<float>()[i * cols + c]);
      }
      out += fmt::format(",{:.4f},{:.3f}\n", f.error_m, f.yaw_error_deg);
    }
  }
  WriteFileAtomic(path, out);
}

// Every eval / track result of a trained model carries its convergence (converged, epochs_run,
// best_epoch from the run's summary.json), which the tables mark.
void Emit(const ModelArgs& a, nlohmann::json j, const std::string& table, const RunConfig& ran) {
  AddTrainingSummary(a.checkpoint, &j);
  EmitResults(a.out, a.table, a.json, j, table, ran);
}

// Flags shared by eval and track.
void AddEvaluationFlags(CLI::App& app, ModelArgs* a) {
  app.add_option("--config", a->config, "The model's config")->required();
  app.add_option("--checkpoint", a->checkpoint, "best.pt / last.pt of a run");
  app.add_option("--split", a->split, "train, val or test")
      ->check(CLI::IsMember({"train", "val", "test"}));
  AddResultFlags(app, {&a->out, &a->table, &a->json, &a->cache, &a->set, &a->flags});
}

// A model ready for evaluation: comp/hard get their branches from the checkpoints named in the
// config (hard) or the comp checkpoint itself (comp).
models::ObservationModel BuildForEval(const train::TrainOptions& o, const std::string& checkpoint) {
  models::ObservationModel model(o.model);
  if (o.model.type == models::ModelType::kHard) {
    models::LoadBranchCheckpoints(*model);
  } else {
    if (checkpoint.empty()) throw Error("--checkpoint is required");
    models::LoadModelWeights(*model, checkpoint);
  }
  model->eval();
  return model;
}

Runner AddTrain(CLI::App& app) {
  auto a = std::make_shared<ModelArgs>();
  auto resume = std::make_shared<bool>(false);
  AddTrainFlags(app, {&a->config, &a->out, resume.get(), &a->set, &a->flags},
                "Model config (experiments/models/*.yaml)", "Training set folder");
  auto dist = std::make_shared<DistFlags>();
  AddDistFlags(app, dist.get());
  return [a, resume, dist]() {
    const ResolvedModelConfig rc = Options(*a);
    const train::TrainOptions& o = rc.options;
    const dist::DistOptions d = ResolveDist(*dist);
    const auto s = train::Train(o, a->out, *resume, rc.config.resolved_yaml, d);
    if (d.rank != 0) return 0;  // rank 0 reports and writes
    spdlog::info("train: {}", RunSummaryLine(s, "img", a->out));
    const nlohmann::json j = RunSummaryJson(s, "train_images_per_second");
    WriteJson(a->out + "/summary.json", j, rc.config);
    return 0;
  };
}

// The no-image baseline's predictor: the per-column mean depth of the training targets of the
// config's own dataset (a --dataset flag names the set to evaluate on, not the one the mean is
// taken from).
eval::DepthPredictor ConstantPredictor(const ModelArgs& a, const data::ImageOptions& images,
                                       int columns) {
  const train::TrainOptions t = train::LoadTrainOptions(LoadRunConfig(a.config, a.set, {}).node);
  const data::FrameSet train_set =
      data::FrameSet::Open(t.dataset, "chunks", t.model.source_frames, t.resolution_m_per_px);
  const data::ChunkDataset train_ds(train_set, t.train_split, images, columns,
                                    t.resolution_m_per_px, t.max_train_samples,
                                    {t.train_every_view, false});
  return eval::ConstantDepthPredictor(train_ds);
}

// floc eval's result: the observation metrics, the room prior (which completes `method`), the
// localizer's statistics, the depth errors and timings.
nlohmann::json EvalJson(const eval::ModelEvalResult& r, const train::TrainOptions& o,
                        const std::string& split, int columns, std::string* method) {
  const eval::OracleOptions& lo = o.localization;
  nlohmann::json j = eval::ObservationJson(r.observation);
  eval::AddRoomPrior(lo, &j, method);
  j["method"] = *method;
  j["localizer"] = lo.localizer.method;
  for (const auto& [k, v] : r.observation.localizer_stats) j[k] = v;
  j["dataset"] = o.dataset;
  j["split"] = split;
  j["columns"] = columns;
  j["loss"] = r.loss;
  j["l1_m"] = r.l1_m;
  j["shape"] = r.shape;
  j["network_ms_per_frame"] = r.network_ms_per_frame;
  j["matching_ms_per_frame"] = r.matching_ms_per_frame;
  return j;
}

Runner AddEval(CLI::App& app) {
  auto a = std::make_shared<ModelArgs>();
  AddEvaluationFlags(app, a.get());
  a->flags.Add(app, "--dataset", "dataset.path", "Evaluate on this set instead of the config's");
  auto constant = std::make_shared<bool>(false);
  app.add_flag("--constant-depth", *constant,
               "Evaluate the no-image baseline instead of a checkpoint: every frame gets the "
               "per-column mean depth of the config's training split, at the model's columns");
  auto posefree = std::make_shared<bool>(false);
  app.add_flag("--sources-at-reference", *posefree,
               "Diagnostic for multi-view models: every source pose replaced by the reference "
               "pose (a model that uses multi-view geometry gets worse)");
  auto dump = std::make_shared<std::string>();
  app.add_option("--dump-columns", *dump,
                 "Diagnostic: a CSV of every test frame's predicted and true depth per column, "
                 "its localization error and, for comp / hard models, the selection weight "
                 "w_mv and each branch's depth");
  return [a, constant, posefree, dump]() {
    const ResolvedModelConfig rc = Options(*a);
    const train::TrainOptions& o = rc.options;
    const filters::LocalizerEntry& localizer =
        filters::FindLocalizer(o.localization.localizer.method);
    // A multi-frame localizer (MCL) integrates every view of a chunk.
    const bool multi_frame = localizer.multi_frame;
    if (multi_frame && !dump->empty())
      throw Error(
          "--dump-columns writes one row per reference frame: not with a multi-frame "
          "localizer");
    if (multi_frame && o.model.type != models::ModelType::kMono) {
      rc.config.node.Child("localization")
          .Fail("method",
                fmt::format("{} in floc eval runs on the rays a single-frame model predicts from "
                            "each view of a chunk; model.type is {} (floc track runs it with "
                            "any model)",
                            localizer.name, models::ModelTypeName(o.model.type)));
    }
    torch::set_num_threads(ResolveThreads(o.threads));
    if (*constant && !a->checkpoint.empty())
      throw Error("--constant-depth evaluates no checkpoint: drop --checkpoint");
    models::ObservationModel model =
        *constant ? models::ObservationModel(o.model) : BuildForEval(o, a->checkpoint);
    const int columns = model->OutputColumns(o.images.width);
    const data::FrameSet set =
        data::FrameSet::Open(o.dataset, "chunks", o.model.source_frames, o.resolution_m_per_px);
    data::ImageOptions images = o.images;
    images.max_roll_deg = images.max_pitch_deg = 0;
    // MCL integrates every view of a chunk: a single-frame model predicts each from its image.
    const data::ChunkDataset ds(set, a->split, images, columns, o.resolution_m_per_px, 0,
                                {multi_frame, model->uses_sources() && !*constant && !multi_frame});
    const eval::OracleOptions& lo = o.localization;
    const std::string cache = a->cache.empty() ? DefaultDesdfCache(o.dataset) : a->cache;
    // What predicts the depths: the no-image baseline, the diagnostic, or the model.
    std::string method = MethodName(o);
    eval::DepthPredictor predict;
    // --dump-columns: what each batch predicted, in evaluation order (one reference per sample).
    const auto cols = std::make_shared<ColumnDump>();
    const bool dumping = !dump->empty();
    const auto forward = [&model, cols, dumping](const data::ChunkBatch& b,
                                                 const torch::Tensor& src_pose) {
      const models::ModelOutput m = model->forward(b.ref_img, b.src_img, b.ref_pose, src_pose);
      if (dumping && m.weights.defined()) {
        cols->w_mv.push_back(m.weights.select(1, 0).contiguous());
        cols->mv.push_back(m.mv_depth.contiguous());
        cols->mono.push_back(m.mono_depth.contiguous());
      }
      return m.depth;
    };
    if (*constant) {
      predict = ConstantPredictor(*a, images, columns);
      method = fmt::format("Constant depth (no image, {} columns)", columns);
    } else if (*posefree) {
      if (!model->uses_sources())
        throw Error("--sources-at-reference: model.type mono has no source views");
      predict = [forward](const data::ChunkBatch& b) {
        return forward(b, b.ref_pose.unsqueeze(1).expand_as(b.src_pose).contiguous());
      };
      method += " (diagnostic: source poses at the reference)";
    } else {
      predict = [forward](const data::ChunkBatch& b) { return forward(b, b.src_pose); };
    }
    if (dumping) {
      predict = [inner = predict, cols](const data::ChunkBatch& b) {
        torch::Tensor d = inner(b);
        cols->pred.push_back(d.contiguous());
        cols->gt.push_back(b.ref_depth.contiguous());
        return d;
      };
    }
    // The room prior's classifier source: p(t | I) of each frame from its image.
    std::optional<eval::RoomClassifier> classifier;
    eval::RoomTypeBatchSource room;
    if (lo.room_prior.source == "classifier") {
      classifier.emplace(eval::RoomClassifier::Load(lo.room_prior.classifier));
      room = {classifier->types(),
              [&classifier](const data::ChunkBatch& b) { return classifier->Predict(b.ref_img); }};
    }
    const eval::ModelEvalResult r =
        eval::EvaluateDepths(predict, o.model.loss_shape_weight, set, ds, lo, cache, o.batch_size,
                             o.data_threads, classifier ? &room : nullptr);
    if (*localizer.label)
      method += fmt::format(" + {} ({} views)", localizer.label,
                            eval::ChunkFrames(lo, set.source_frames() + 1));
    if (dumping) WriteColumnDump(*dump, *cols, r.observation);
    nlohmann::json j = EvalJson(r, o, a->split, columns, &method);
    j["architecture"] = *constant ? "constant" : model->Architecture();
    Emit(*a, j, eval::RecallTableHeader() + eval::RecallTableRow(method, r.observation.metrics),
         rc.config);
    return 0;
  };
}

Runner AddTrack(CLI::App& app) {
  auto a = std::make_shared<ModelArgs>();
  AddEvaluationFlags(app, a.get());
  app.add_option("--dataset", a->trajectories, "Trajectory set (gibson_t / synth_t layout)")
      ->required();
  app.add_option(
      "--figure", a->figure,
      "PNG of likelihood and posterior of the first piece (rows: --figure-steps, last frame)");
  const auto steps = AddFigureStepsFlag(app);
  auto batch = std::make_shared<int>(16);
  app.add_option("--batch", *batch, "Single-frame models: frames per forward pass (default 16)")
      ->check(CLI::Range(1, 4096));
  a->flags.Add(app, "--traj-len", "localization.traj_len", "Frames per piece (default 100)");
  a->flags.Add(app, "--max-scenes", "localization.max_scenes", "At most this many scenes");
  return [a, steps, batch]() {
    const std::string& traj = a->trajectories;
    // The config's dataset stays the model's; the trajectories come from --dataset.
    const ResolvedModelConfig rc = Options(*a);
    const train::TrainOptions& o = rc.options;
    torch::set_num_threads(ResolveThreads(o.threads));
    models::ObservationModel model = BuildForEval(o, a->checkpoint);
    const data::FrameSet set = data::FrameSet::Open(traj, "trajectory", o.model.source_frames);
    const eval::OracleOptions& lo = o.localization;
    data::ImageOptions images = o.images;
    images.max_roll_deg = images.max_pitch_deg = 0;
    const std::string cache = a->cache.empty() ? DefaultDesdfCache(traj) : a->cache;
    const auto provider = eval::ModelRayProvider(*model, set, images, lo, *batch);
    std::optional<eval::RoomClassifier> classifier;
    eval::RoomTypeSource room;
    if (lo.room_prior.source == "classifier") {
      classifier.emplace(eval::RoomClassifier::Load(lo.room_prior.classifier));
      room = eval::ClassifierRoomSource(*classifier, set, images, *batch);
    }
    const auto r = eval::EvaluateTracking(
        set, a->split, lo, cache,
        a->figure.empty() ? nullptr : eval::ProbabilityMapRecorder(a->figure, *steps), provider,
        classifier ? &room : nullptr);
    nlohmann::json j = eval::TrackingResultJson(r);
    // The filter is named where it is not the histogram filter of F3Loc.
    const filters::LocalizerEntry& localizer = filters::FindLocalizer(lo.localizer.method);
    std::string label =
        MethodName(o) + (*localizer.label ? std::string(" + ") + localizer.label : "");
    eval::AddRoomPrior(lo, &j, &label);
    eval::AddOdometry(lo, &j, &label);
    j["method"] = label;
    j["localizer"] = lo.localizer.method;
    j["dataset"] = traj;
    j["traj_len"] = lo.traj_len;
    j["network_ms_per_frame"] = r.provider_ms_per_frame;
    j["likelihood_ms_per_frame"] = r.likelihood_ms_per_frame;
    j["filter_ms_per_frame"] = r.filter_ms_per_frame;
    for (const auto& [k, v] : r.localizer_stats) j[k] = v;
    Emit(*a, j, eval::TrackingTableHeader() + eval::TrackingTableRow(label, r.metrics), rc.config);
    return 0;
  };
}

}  // namespace

Runner AddTrainCommand(CLI::App& app) { return AddTrain(app); }
Runner AddEvalCommand(CLI::App& app) { return AddEval(app); }
Runner AddTrackCommand(CLI::App& app) { return AddTrack(app); }

}  // namespace floc::cli
