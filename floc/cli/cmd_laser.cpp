// floc laser-train / laser-eval / laser-track: the LASER baseline (re-implemented;
// floc/baselines/laser) trained on the single views of the training floors, evaluated as a
// single-frame localizer (Tables 1, 3) and, with its score volumes as the likelihood of the
// histogram filter, along trajectories (Table 2).
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <nlohmann/json.hpp>

#include "floc/baselines/laser/laser_run.h"
#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/cli/result_flags.h"
#include "floc/core/error.h"
#include "floc/data/dataset.h"
#include "floc/eval/report.h"

namespace floc::cli {
namespace {

namespace ls = baselines::laser;

struct LaserArgs {
  std::string config, out, checkpoint, split = "test", table, cache, trajectories;
  std::vector<std::string> set;
  bool json = false;
  ConfigFlags flags;
};

// What the evaluation commands start from: the config (threads set from it), the checkpoint's
// network and the label with its training iterations.
struct LoadedLaser {
  RunConfig rc;
  ls::LaserRunOptions o;
  ls::LaserNet net{nullptr};
  std::string method;
};
LoadedLaser LoadForEval(const LaserArgs& a) {
  LoadedLaser l{LoadRunConfig(a.config, a.set, a.flags), {}, nullptr, ""};
  l.o = ls::LoadLaserRunOptions(l.rc.node);
  torch::set_num_threads(ResolveThreads(l.o.threads));
  l.net = ls::LaserNet(l.o.model);
  l.method = ls::LaserLabel(l.o, ls::LoadLaserWeights(l.net, a.checkpoint));
  return l;
}

}  // namespace

Runner AddLaserTrainCommand(CLI::App& app) {
  auto a = std::make_shared<LaserArgs>();
  auto resume = std::make_shared<bool>(false);
  AddTrainFlags(app, {&a->config, &a->out, resume.get(), &a->set, &a->flags},
                "LASER config (experiments/baselines/laser.yaml)",
                "Training set folder (chunks or frames)");
  return [a, resume]() {
    const RunConfig rc = LoadRunConfig(a->config, a->set, a->flags);
    const ls::LaserRunOptions o = ls::LoadLaserRunOptions(rc.node);
    torch::set_num_threads(ResolveThreads(o.threads));
    const RunSummary s = ls::TrainLaser(o, a->out, rc.resolved_yaml, *resume);
    spdlog::info("laser train: {} iterations; {}", s.extra.at("steps").get<int64_t>(),
                 RunSummaryLine(s, "images", a->out));
    WriteJson(a->out + "/summary.json", RunSummaryJson(s, "train_images_per_second"), rc);
    return 0;
  };
}

Runner AddLaserEvalCommand(CLI::App& app) {
  auto a = std::make_shared<LaserArgs>();
  AddCheckpointFlags(app, "LASER", "laser-train", &a->config, &a->checkpoint, &a->split);
  a->flags.Add(app, "--dataset", "dataset.path", "Evaluate on this set instead of the config's");
  AddResultFlags(app, {&a->out, &a->table, &a->json, &a->cache, &a->set, &a->flags});
  return [a]() {
    auto [rc, o, net, method] = LoadForEval(*a);
    const data::FrameSet set = OpenLocalizerSet(o.dataset, o.resolution_m_per_px, "laser-eval",
                                                "laser-track runs them", &o.localization);
    ls::LaserLocalizer localizer(net, o, set.camera().f_w);
    const std::string cache = a->cache.empty() ? DefaultDesdfCache(o.dataset) : a->cache;
    // LASER localizes one image: the reference view of each chunk.
    const eval::ObservationResult r =
        eval::EvaluateImageLocalizer(localizer, set, a->split, o.localization, cache, 1);
    const nlohmann::json j =
        LocalizerResultJson(r, method, "laser", 1, a->checkpoint, o.dataset, a->split);
    EmitResults(a->out, a->table, a->json, j,
                eval::RecallTableHeader() + eval::RecallTableRow(method, r.metrics), rc);
    return 0;
  };
}

Runner AddLaserTrackCommand(CLI::App& app) {
  auto a = std::make_shared<LaserArgs>();
  AddCheckpointFlags(app, "LASER", "laser-train", &a->config, &a->checkpoint, &a->split);
  app.add_option("--dataset", a->trajectories, "Trajectory set (gibson_t / synth_t layout)")
      ->required();
  AddResultFlags(app, {&a->out, &a->table, &a->json, &a->cache, &a->set, &a->flags});
  a->flags.Add(app, "--traj-len", "localization.traj_len", "Frames per piece (default 100)");
  a->flags.Add(app, "--max-scenes", "localization.max_scenes", "At most this many scenes");
  return [a]() {
    auto [rc, o, net, method] = LoadForEval(*a);
    const std::string& traj = a->trajectories;
    // One image per update; the pieces start after L = 3 frames, as those of the observation
    // models (whose multi-view variants need them), so every row of Table 2 scores the same
    // frames with the same history.
    const int L = 3;
    const data::FrameSet set = data::FrameSet::Open(traj, "trajectory", L, o.resolution_m_per_px);
    o.localization.layout = "trajectory";
    o.localization.source_frames = L;
    ls::LaserVolumes volumes(net, o, set);
    const std::string cache = a->cache.empty() ? DefaultDesdfCache(traj) : a->cache;
    const auto r = eval::EvaluateTrackingVolumes(
        set, a->split, o.localization, cache, nullptr,
        [&](const eval::SceneMaps& maps, const data::SceneData& scene, size_t i,
            filters::LikelihoodVolume* out) { volumes(maps, scene, i, out); });
    std::string label = method + " scores + F3Loc histogram filter";
    nlohmann::json j = eval::TrackingResultJson(r);
    eval::AddOdometry(o.localization, &j, &label);
    j["method"] = label;
    j["localizer"] = "histogram";
    j["dataset"] = traj;
    j["traj_len"] = o.localization.traj_len;
    j["temperature"] = o.temperature;
    j["network_ms_per_frame"] = r.provider_ms_per_frame;
    j["filter_ms_per_frame"] = r.filter_ms_per_frame;
    AddTrainingSummary(a->checkpoint, &j);
    j["split"] = a->split;
    EmitResults(a->out, a->table, a->json, j,
                eval::TrackingTableHeader() + eval::TrackingTableRow(label, r.metrics), rc);
    return 0;
  };
}

}  // namespace floc::cli
