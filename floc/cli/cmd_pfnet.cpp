// floc pfnet-train / pfnet-eval: the PF-net baseline (re-implemented; floc/baselines/pfnet)
// trained end to end on 4-view chunks and evaluated as a single-frame localizer (Tables 1, 3).
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <nlohmann/json.hpp>

#include "floc/baselines/pfnet/pfnet_run.h"
#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/cli/result_flags.h"
#include "floc/core/error.h"
#include "floc/data/dataset.h"
#include "floc/eval/report.h"

namespace floc::cli {
namespace {

namespace pf = baselines::pfnet;

struct PfNetArgs {
  std::string config, out, checkpoint, split = "test", table, cache;
  std::vector<std::string> set;
  bool json = false;
  ConfigFlags flags;
};

}  // namespace

Runner AddPfNetTrainCommand(CLI::App& app) {
  auto a = std::make_shared<PfNetArgs>();
  app.add_option("--config", a->config, "PF-net config (experiments/baselines/pfnet.yaml)")
      ->required();
  app.add_option("--out", a->out, "Run folder (best.pt, last.pt, metrics, config.yaml)")
      ->required();
  a->flags.Add(app, "--dataset", "dataset.path", "Training set folder (chunks)");
  app.add_option("--set", a->set, "Override a config value (repeatable)");
  a->flags.Add(app, "--threads", "train.threads", "Intra-op threads (0: all cores)");
  auto resume = std::make_shared<bool>(false);
  app.add_flag("--resume", *resume, "Continue the run in --out from its last.pt");
  return [a, resume]() {
    const RunConfig rc = LoadRunConfig(a->config, a->set, a->flags);
    const pf::PfNetRunOptions o = pf::LoadPfNetRunOptions(rc.node);
    torch::set_num_threads(ResolveThreads(o.threads));
    const pf::PfNetTrainSummary s = pf::TrainPfNet(o, a->out, rc.resolved_yaml, *resume);
    spdlog::info("pfnet train: {}", models::RunSummaryLine(s, "chunks", a->out));
    spdlog::info("pfnet train: val loss with uniform weights (ignoring the images) {:.4f}",
                 s.val_loss_uniform);
    nlohmann::json summary = models::RunSummaryJson(s, "train_chunks_per_second");
    summary["val_loss_uniform"] = s.val_loss_uniform;  // NaN is written as null
    WriteJson(a->out + "/summary.json", summary);
    return 0;
  };
}

Runner AddPfNetEvalCommand(CLI::App& app) {
  auto a = std::make_shared<PfNetArgs>();
  app.add_option("--config", a->config, "PF-net config the checkpoint was trained with")
      ->required();
  app.add_option("--checkpoint", a->checkpoint, "best.pt / last.pt of a pfnet-train run")
      ->required();
  app.add_option("--split", a->split, "train, val or test")
      ->check(CLI::IsMember({"train", "val", "test"}));
  a->flags.Add(app, "--dataset", "dataset.path", "Evaluate on this set instead of the config's");
  AddResultFlags(app, {&a->out, &a->table, &a->json, &a->cache, &a->set, &a->flags});
  return [a]() {
    const RunConfig rc = LoadRunConfig(a->config, a->set, a->flags);
    pf::PfNetRunOptions o = pf::LoadPfNetRunOptions(rc.node);
    torch::set_num_threads(ResolveThreads(o.threads));
    pf::PfNetObservationModel model(o.model);
    pf::LoadPfNetWeights(model, a->checkpoint);
    // Chunks of 4 views, or Structured3D frames (one view each: a single update).
    const data::FrameSet set = data::FrameSet::Open(o.dataset, "auto", 3, o.resolution_m_per_px);
    if (set.layout() == data::SetLayout::kTrajectory)
      throw Error(fmt::format("{}: pfnet-eval localizes chunks or single frames, not trajectories",
                              o.dataset));
    o.localization.layout = data::LayoutName(set.layout());
    o.localization.source_frames = set.source_frames();
    const int views = set.source_frames() + 1;
    pf::PfNetLocalizer localizer(model, o);
    const std::string cache = a->cache.empty() ? DefaultDesdfCache(o.dataset) : a->cache;
    const eval::ObservationResult r =
        eval::EvaluateImageLocalizer(localizer, set, a->split, o.localization, cache, views);
    const std::string method = pf::PfNetLabel(o, views == 1);
    nlohmann::json j = eval::ObservationJson(r);
    j["method"] = method;
    j["localizer"] = "pfnet";
    j["views"] = views;
    AddTrainingSummary(a->checkpoint, &j);
    for (const auto& [k, v] : r.localizer_stats) j[k] = v;
    j["dataset"] = o.dataset;
    j["split"] = a->split;
    EmitResults(a->out, a->table, a->json, j,
                eval::RecallTableHeader() + eval::RecallTableRow(method, r.metrics));
    return 0;
  };
}

}  // namespace floc::cli
