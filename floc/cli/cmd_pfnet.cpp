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
  auto resume = std::make_shared<bool>(false);
  AddTrainFlags(app, {&a->config, &a->out, resume.get(), &a->set, &a->flags},
                "PF-net config (experiments/baselines/pfnet.yaml)", "Training set folder (chunks)");
  return [a, resume]() {
    const RunConfig rc = LoadRunConfig(a->config, a->set, a->flags);
    const pf::PfNetRunOptions o = pf::LoadPfNetRunOptions(rc.node);
    torch::set_num_threads(ResolveThreads(o.threads));
    const RunSummary s = pf::TrainPfNet(o, a->out, rc.resolved_yaml, *resume);
    spdlog::info("pfnet train: {}", RunSummaryLine(s, "chunks", a->out));
    spdlog::info("pfnet train: val loss with uniform weights (ignoring the images) {:.4f}",
                 s.extra.at("val_loss_uniform").get<double>());
    WriteJson(a->out + "/summary.json", RunSummaryJson(s, "train_chunks_per_second"), rc);
    return 0;
  };
}

Runner AddPfNetEvalCommand(CLI::App& app) {
  auto a = std::make_shared<PfNetArgs>();
  AddCheckpointFlags(app, "PF-net", "pfnet-train", &a->config, &a->checkpoint, &a->split);
  a->flags.Add(app, "--dataset", "dataset.path", "Evaluate on this set instead of the config's");
  AddResultFlags(app, {&a->out, &a->table, &a->json, &a->cache, &a->set, &a->flags});
  return [a]() {
    const RunConfig rc = LoadRunConfig(a->config, a->set, a->flags);
    pf::PfNetRunOptions o = pf::LoadPfNetRunOptions(rc.node);
    torch::set_num_threads(ResolveThreads(o.threads));
    pf::PfNetObservationModel model(o.model);
    pf::LoadPfNetWeights(model, a->checkpoint);
    // Chunks of 4 views, or Structured3D frames (one view each: a single update).
    const data::FrameSet set =
        OpenLocalizerSet(o.dataset, o.resolution_m_per_px, "pfnet-eval", "", &o.localization);
    const int views = set.source_frames() + 1;
    pf::PfNetLocalizer localizer(model, o);
    const std::string cache = a->cache.empty() ? DefaultDesdfCache(o.dataset) : a->cache;
    const eval::ObservationResult r =
        eval::EvaluateImageLocalizer(localizer, set, a->split, o.localization, cache, views);
    const std::string method = pf::PfNetLabel(o, views == 1);
    const nlohmann::json j =
        LocalizerResultJson(r, method, "pfnet", views, a->checkpoint, o.dataset, a->split);
    EmitResults(a->out, a->table, a->json, j,
                eval::RecallTableHeader() + eval::RecallTableRow(method, r.metrics), rc);
    return 0;
  };
}

}  // namespace floc::cli
