// floc figure-history / figure-compare / figure-curves: pictures from result files.
//   figure-history: Figure 3, recall versus accuracy threshold after 1, 5, 10, 20 frames of
//     history, from the history_errors_m of `floc track` / `track-oracle` JSON files.
//   figure-compare: PNGs side by side under labels (Figures 1 and 5: F3Loc's probability maps
//     beside Ours for the same trajectory).
//   figure-curves: the training curves of learned rows (the plateau behind `converged`).
//   figure-bands: lines with interval bands from a CSV (x, series, mean, low, high), e.g. R@1 m
//     against layout.repetition.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <nlohmann/json.hpp>

#include "floc/cli/commands.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/json_file.h"
#include "floc/eval/figures.h"

namespace floc::cli {

Runner AddFigureHistoryCommand(CLI::App& app) {
  auto tracks = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto max_t = std::make_shared<double>(2.0);
  app.add_option("--track", *tracks, "Tracking result JSON (floc track --out), one per method")
      ->required();
  app.add_option("--out", *out, "PNG to write")->required();
  app.add_option("--max-threshold", *max_t, "Largest accuracy threshold on the x axis (m)")
      ->check(CLI::Range(0.01, 100.0));
  return [tracks, out, max_t]() {
    std::vector<eval::HistoryCurves> curves;
    for (const std::string& path : *tracks) {
      const nlohmann::json j = ReadJsonFile(path);
      if (!j.contains("history_frames") || !j.contains("history_errors_m")) {
        throw Error(fmt::format(
            "{}: no history_frames / history_errors_m (written by floc track and track-oracle)",
            path));
      }
      eval::HistoryCurves c;
      c.method = j.value("method", path);
      for (const auto& h : j["history_frames"]) {
        c.history.push_back(h.get<int>());
        const auto& e = j["history_errors_m"][std::to_string(c.history.back())];
        c.errors.push_back(e.get<std::vector<double>>());
      }
      if (c.history.empty())
        throw Error(fmt::format("{}: history_frames is empty (pieces too short)", path));
      curves.push_back(std::move(c));
    }
    eval::WriteHistoryRecallPng(*out, curves, *max_t);
    spdlog::info("figure-history: {} method(s), history {} -> {}", curves.size(),
                 fmt::join(curves[0].history, ", "), *out);
    return 0;
  };
}

Runner AddFigureCompareCommand(CLI::App& app) {
  auto images = std::make_shared<std::vector<std::string>>();
  auto labels = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  app.add_option("--image", *images, "PNG, one per column")->required();
  app.add_option("--label", *labels, "Label above each image, in the same order")->required();
  app.add_option("--out", *out, "PNG to write")->required();
  return [images, labels, out]() {
    if (images->size() != labels->size()) {
      throw Error(
          fmt::format("figure-compare: {} --image but {} --label", images->size(), labels->size()));
    }
    eval::WriteSideBySidePng(*out, *images, *labels);
    spdlog::info("figure-compare: {} images -> {}", images->size(), *out);
    return 0;
  };
}

Runner AddFigureCurvesCommand(CLI::App& app) {
  auto runs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto columns = std::make_shared<int>(4);
  app.add_option("--run", *runs,
                 "Training run folder (metrics.csv, summary.json); <row>@k is seed k of <row>")
      ->required();
  app.add_option("--out", *out, "PNG to write")->required();
  app.add_option("--columns", *columns, "Panels across")->check(CLI::Range(1, 64));
  return [runs, out, columns]() {
    const auto rows = eval::LoadTrainingCurves(*runs);
    eval::WriteTrainingCurvesPng(*out, rows, *columns);
    spdlog::info("figure-curves: {} row(s) from {} run folder(s) -> {}", rows.size(), runs->size(),
                 *out);
    return 0;
  };
}

Runner AddFigureBandsCommand(CLI::App& app) {
  struct Args {
    std::string csv, out, title, x_label = "x", y_label = "%";
  };
  auto a = std::make_shared<Args>();
  app.add_option("--csv", a->csv, "CSV with columns x, series, mean, low, high (fractions)")
      ->required();
  app.add_option("--out", a->out, "PNG to write")->required();
  app.add_option("--title", a->title, "Title above the plot");
  app.add_option("--x-label", a->x_label, "Label of the x axis");
  app.add_option("--y-label", a->y_label, "Label of the y axis");
  return [a]() {
    const auto series = eval::LoadBandSeriesCsv(a->csv);
    eval::WriteBandPlotPng(a->out, a->title, a->x_label, a->y_label, series);
    spdlog::info("figure-bands: {} series -> {}", series.size(), a->out);
    return 0;
  };
}

}  // namespace floc::cli
