#include <fmt/format.h>

#include <filesystem>
#include <iostream>

#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/log.h"
#include "floc/eval/figures.h"
#include "floc/eval/oracle.h"
#include "floc/eval/report.h"

namespace floc::cli {
namespace {

struct OracleArgs {
  std::string dataset, split = "test", out, config, cache, table, figure;
  std::vector<std::string> set;
  bool json = false;
  ConfigFlags flags;  // --method, --depth-source, --threads, --max-scenes, --traj-len
};

void AddCommon(CLI::App& app, OracleArgs* a) {
  app.add_option("--dataset", a->dataset, "Set folder holding split.yaml (e.g. .../gibson_f)")
      ->required();
  app.add_option("--split", a->split, "train, val or test")
      ->check(CLI::IsMember({"train", "val", "test"}));
  app.add_option("--out", a->out, "Results JSON (written atomically)");
  app.add_flag("--json", a->json, "Print the results JSON on stdout");
  app.add_option("--config", a->config, "Oracle YAML (see experiments/oracle/default.yaml)");
  app.add_option("--cache", a->cache, "DESDF cache folder (default runs/cache/desdf/<set>-<hash>)");
  app.add_option("--table", a->table, "Also write the Markdown table here");
  app.add_option("--set", a->set, "Override a config value: --set likelihood.lambda=20");
  a->flags.Add(app, "--method", "method", "histogram (F3Loc) or mcl");
  a->flags.Add(app, "--depth-source", "depth_source", "file (depthN.txt) or map (cast on map.png)");
  a->flags.Add(app, "--threads", "threads", "Threads (0: all cores)");
  a->flags.Add(app, "--max-scenes", "max_scenes", "Evaluate at most this many scenes (0: all)");
}

// Flags and --set go through the config, so the loader checks them (and names the flag).
using ResolvedOracle = Resolved<eval::OracleOptions>;
ResolvedOracle ResolveOptions(const OracleArgs& a) {
  return Resolve<eval::OracleOptions>(a.config, a.set, a.flags, [](const ConfigNode& n) {
    eval::OracleOptions o = eval::LoadOracleOptions(n);
    // The oracle reads depths, not images: an image classifier has nothing to look at.
    if (o.room_prior.source == "classifier")
      n.Child("room_prior")
          .Fail("source",
                "classifier needs images: floc eval / floc track run it (the oracle "
                "takes source: truth)");
    return o;
  });
}

// The result's method ("oracle-<localizer>", with the room prior's suffix and settings where it
// ran with one); returns the label of its table row.
std::string LabelOracleResult(const eval::OracleOptions& o, nlohmann::json* j) {
  std::string suffix;
  eval::AddRoomPrior(o, j, &suffix);
  (*j)["method"] = "oracle-" + o.localizer.method + suffix;
  return "Oracle (" + o.localizer.method + ")" + suffix;
}

}  // namespace

Runner AddEvalOracleCommand(CLI::App& app) {
  auto a = std::make_shared<OracleArgs>();
  AddCommon(app, a.get());
  return [a]() {
    const ResolvedOracle ro = ResolveOptions(*a);
    const eval::OracleOptions& o = ro.options;
    const std::string cache = a->cache.empty() ? DefaultDesdfCache(a->dataset) : a->cache;
    // A Structured3D-layout set (poses_map.txt) is localized frame by frame.
    const auto r = eval::EvaluateOracleObservation(
        data::FrameSet::Open(a->dataset, o.layout, o.source_frames, o.resolution_m_per_px),
        a->split, o, cache);
    nlohmann::json j = eval::ObservationJson(r);
    const std::string label = LabelOracleResult(o, &j);
    j["dataset"] = a->dataset;
    j["split"] = a->split;
    j["depth_columns"] = o.depth_columns;
    j["depth_source"] = o.depth_source == eval::OracleOptions::DepthSource::kMap ? "map" : "file";
    j["likelihood_ms_per_frame"] = r.likelihood_ms_per_frame;
    for (const auto& [k, v] : r.localizer_stats) j[k] = v;
    const std::string table = eval::RecallTableHeader() + eval::RecallTableRow(label, r.metrics);
    spdlog::info("eval-oracle: {} frames, likelihood {:.2f} ms/frame", r.metrics.n,
                 r.likelihood_ms_per_frame);
    EmitResults(a->out, a->table, a->json, j, table, ro.config);
    return 0;
  };
}

Runner AddTrackOracleCommand(CLI::App& app) {
  auto a = std::make_shared<OracleArgs>();
  AddCommon(app, a.get());
  a->flags.Add(app, "--traj-len", "traj_len", "Frames per trajectory piece (default 100)");
  app.add_option(
      "--figure", a->figure,
      "PNG of the likelihood and posterior of the first piece (rows: --figure-steps, last frame)");
  const auto steps = AddFigureStepsFlag(app);
  return [a, steps]() {
    const ResolvedOracle ro = ResolveOptions(*a);
    const eval::OracleOptions& o = ro.options;
    const auto set =
        data::FrameSet::Open(a->dataset, o.layout, o.source_frames, o.resolution_m_per_px);
    const std::string cache = a->cache.empty() ? DefaultDesdfCache(a->dataset) : a->cache;
    const auto r = eval::EvaluateOracleTracking(
        set, a->split, o, cache,
        a->figure.empty() ? nullptr : eval::ProbabilityMapRecorder(a->figure, *steps));
    nlohmann::json j = eval::TrackingResultJson(r);
    std::string label = LabelOracleResult(o, &j);
    eval::AddOdometry(o, &j, &label);
    j["dataset"] = a->dataset;
    j["split"] = a->split;
    j["traj_len"] = o.traj_len;
    j["likelihood_ms_per_frame"] = r.likelihood_ms_per_frame;
    j["filter_ms_per_frame"] = r.filter_ms_per_frame;
    // The filter alone (Bayes update, motion update, estimate): the rate a tracker runs at once
    // its likelihoods are given.
    const double filter_fps = r.filter_ms_per_frame > 0 ? 1e3 / r.filter_ms_per_frame : 0.0;
    j["filter_frames_per_second"] = filter_fps;
    for (const auto& [k, v] : r.localizer_stats) j[k] = v;
    const std::string table =
        eval::TrackingTableHeader() + eval::TrackingTableRow(label, r.metrics);
    spdlog::info(
        "track-oracle: {} pieces, likelihood {:.2f} ms/frame, filter {:.2f} ms/frame ({:.0f} "
        "frames/s)",
        r.metrics.n, r.likelihood_ms_per_frame, r.filter_ms_per_frame, filter_fps);
    if (!a->figure.empty()) spdlog::info("track-oracle: probability map written to {}", a->figure);
    EmitResults(a->out, a->table, a->json, j, table, ro.config);
    return 0;
  };
}

}  // namespace floc::cli
