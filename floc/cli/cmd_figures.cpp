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

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>

#include "floc/cli/commands.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/json_file.h"
#include "floc/eval/figures.h"

namespace floc::cli {

namespace {

// A result's row: its path without the seed tag ("track_x@2.json" and "track_x.json" are seeds
// 2 and 0 of one row, as reproduce.sh names them).
std::string SeedFamily(const std::string& path) {
  static const std::regex tag("@[0-9]+(\\.json)$");
  return std::regex_replace(path, tag, "$1");
}

// One tracking result's history errors and the floor of each piece, into the curves of its row
// (results whose paths differ only by the seed tag are its seeds; they must hold the same pieces).
void AddHistoryResult(const std::string& path, std::vector<eval::HistoryCurves>* curves,
                      std::vector<std::string>* families) {
  const nlohmann::json j = ReadJsonFile(path);
  if (!j.contains("history_frames") || !j.contains("history_errors_m")) {
    throw Error(fmt::format(
        "{}: no history_frames / history_errors_m (written by floc track and track-oracle)", path));
  }
  const std::string method = j.value("method", path);
  std::vector<int> history;
  std::vector<std::vector<double>> errors;
  for (const auto& h : j["history_frames"]) {
    history.push_back(h.get<int>());
    errors.push_back(
        j["history_errors_m"][std::to_string(history.back())].get<std::vector<double>>());
  }
  if (history.empty())
    throw Error(fmt::format("{}: history_frames is empty (pieces too short)", path));
  std::vector<int> floor;
  if (j.contains("pieces") && j["pieces"].contains("scene")) {
    std::map<std::string, int> ids;
    for (const auto& s : j["pieces"]["scene"])
      floor.push_back(
          ids.emplace(s.get<std::string>(), static_cast<int>(ids.size())).first->second);
    if (floor.size() != errors[0].size())
      throw Error(fmt::format("{}: {} pieces.scene entries for {} pieces", path, floor.size(),
                              errors[0].size()));
  }
  const std::string family = SeedFamily(path);
  for (size_t i = 0; i < curves->size(); ++i) {
    if ((*families)[i] != family) continue;
    eval::HistoryCurves& c = (*curves)[i];
    if (c.history != history || c.floor != floor || c.pieces() != errors[0].size())
      throw Error(
          fmt::format("{}: another seed of {} with other pieces or history lengths", path, family));
    c.errors.push_back(std::move(errors));
    return;
  }
  curves->push_back({method, history, {std::move(errors)}, floor});
  families->push_back(family);
}

}  // namespace

Runner AddFigureHistoryCommand(CLI::App& app) {
  auto tracks = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  auto max_t = std::make_shared<double>(2.0);
  app.add_option(
         "--track", *tracks,
         "Tracking result JSON (floc track --out); NAME@k.json is seed k of NAME.json's row")
      ->required();
  app.add_option("--out", *out, "PNG to write")->required();
  app.add_option("--csv", *csv, "CSV of the curves and bands (default: --out with .csv)");
  app.add_option("--max-threshold", *max_t, "Largest accuracy threshold on the x axis (m)")
      ->check(CLI::Range(0.01, 100.0));
  return [tracks, out, csv, max_t]() {
    std::vector<eval::HistoryCurves> curves;
    std::vector<std::string> families;
    for (const std::string& path : *tracks) AddHistoryResult(path, &curves, &families);
    // Rows of one method name (the oracle with exact and with noisy odometry) say their file.
    std::map<std::string, int> uses;
    for (const auto& c : curves) ++uses[c.method];
    for (size_t i = 0; i < curves.size(); ++i)
      if (uses[curves[i].method] > 1)
        curves[i].method += " [" + std::filesystem::path(families[i]).stem().string() + "]";
    eval::WriteHistoryRecallPng(*out, curves, *max_t);
    const std::string csv_path = !csv->empty() ? *csv : out->substr(0, out->rfind('.')) + ".csv";
    eval::WriteHistoryRecallCsv(csv_path, curves, *max_t);
    spdlog::info("figure-history: {} method(s), history {} -> {} and {}", curves.size(),
                 fmt::join(curves[0].history, ", "), *out, csv_path);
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
    bool log_x = false;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--csv", a->csv, "CSV with columns x, series, mean, low, high (fractions)")
      ->required();
  app.add_option("--out", a->out, "PNG to write")->required();
  app.add_option("--title", a->title, "Title above the plot");
  app.add_option("--x-label", a->x_label, "Label of the x axis");
  app.add_option("--y-label", a->y_label, "Label of the y axis");
  app.add_flag("--log-x", a->log_x, "Space the x axis by the logarithm of x (every x > 0)");
  return [a]() {
    const auto series = eval::LoadBandSeriesCsv(a->csv);
    eval::WriteBandPlotPng(a->out, a->title, a->x_label, a->y_label, series, a->log_x);
    spdlog::info("figure-bands: {} series -> {}", series.size(), a->out);
    return 0;
  };
}

}  // namespace floc::cli
