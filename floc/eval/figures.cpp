#include "floc/eval/figures.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/json_file.h"
#include "floc/core/seed_name.h"
#include "floc/data/text_io.h"

namespace floc::eval {
namespace {

constexpr int kScale = 4;

// Min-max normalized; `gamma` < 1 stretches the low end so that secondary modes stay visible.
cv::Mat Panel(const ProbabilityMapFigure& f, const std::vector<float>& p2d,
              const std::string& label, float gamma) {
  const auto& d = *f.desdf;
  cv::Mat gray(d.rows, d.cols, CV_8UC1);
  const auto [lo_it, hi_it] = std::minmax_element(p2d.begin(), p2d.end());
  const float lo = *lo_it, span = *hi_it - *lo_it;
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) {
      const float v =
          span > 0 ? std::pow((p2d[static_cast<size_t>(r) * d.cols + c] - lo) / span, gamma) : 0.f;
      gray.at<uint8_t>(r, c) = static_cast<uint8_t>(std::clamp(v, 0.f, 1.f) * 255);
    }
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_TURBO);
  // Walls from the floorplan, sampled at each cell's pixel.
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) {
      const int row = static_cast<int>(d.CellYToRow(r)), col = static_cast<int>(d.CellXToCol(c));
      if (f.floorplan->InBounds(row, col) && !f.floorplan->IsFree(row, col)) {
        colour.at<cv::Vec3b>(r, c) = cv::Vec3b(40, 40, 40);
      }
    }
  cv::Mat big;
  cv::resize(colour, big, cv::Size(d.cols * kScale, d.rows * kScale), 0, 0, cv::INTER_NEAREST);
  auto arrow = [&](const filters::CellPose& p, cv::Scalar col) {
    const cv::Point2d a((p.x_cell + 0.5) * kScale, (p.y_cell + 0.5) * kScale);
    const cv::Point2d b = a + cv::Point2d(std::cos(p.yaw_rad), std::sin(p.yaw_rad)) * 6.0 * kScale;
    cv::arrowedLine(big, a, b, col, 2, cv::LINE_AA, 0, 0.3);
    cv::circle(big, a, 3, col, cv::FILLED, cv::LINE_AA);
  };
  arrow(f.truth, cv::Scalar(0, 220, 0));
  arrow(f.estimate, cv::Scalar(0, 0, 255));
  cv::putText(big, label, cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return big;
}

cv::Mat ProbabilityRow(const ProbabilityMapFigure& f) {
  FLOC_CHECK(f.desdf && f.floorplan, "figure: desdf and floorplan are required");
  std::vector<cv::Mat> panels;
  if (!f.likelihood_2d.empty())
    panels.push_back(Panel(f, MaxOverOrientation2d(f.likelihood_2d, f.desdf->rows, f.desdf->cols),
                           "likelihood", 1.0f));
  if (!f.posterior.empty())
    panels.push_back(Panel(f, MaxOverOrientation2d(f.posterior, f.desdf->rows, f.desdf->cols),
                           "posterior", 0.5f));
  if (panels.empty()) throw Error("figure: nothing to draw");
  cv::Mat row;
  cv::hconcat(panels, row);
  // Two lines above the panels: the title, then the legend (they fit maps of 100 cells across).
  cv::Mat canvas(row.rows + 40, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  row.copyTo(canvas(cv::Rect(0, 40, row.cols, row.rows)));
  cv::putText(canvas, f.title, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(canvas, "green: truth, red: estimate", cv::Point(6, 34), cv::FONT_HERSHEY_SIMPLEX,
              0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  return canvas;
}

void WritePng(const std::string& path, const cv::Mat& img) {
  std::vector<uint8_t> buf;
  if (!cv::imencode(".png", img, buf)) throw Error(path + ": PNG encoding failed");
  WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

// Pads to width x height with white on the right and below.
cv::Mat PadTo(const cv::Mat& m, int width, int height) {
  cv::Mat out(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  m.copyTo(out(cv::Rect(0, 0, m.cols, m.rows)));
  return out;
}

// A column of a per-epoch log (RunLog's CSV) as numbers; an empty cell (RunLog's NaN) as NaN.
std::vector<double> LogColumn(const data::CsvRows& csv, const std::string& column,
                              const std::string& path) {
  const int c = data::CsvColumn(csv, column, path);
  std::vector<double> out;
  for (const auto& [line, fields] : csv.rows) {
    const std::string& cell = fields[static_cast<size_t>(c)];
    out.push_back(cell.empty() ? std::numeric_limits<double>::quiet_NaN()
                               : data::ParseFiniteField(
                                     cell, fmt::format("{}:{}: column '{}'", path, line, column)));
  }
  return out;
}

}  // namespace

std::vector<float> MaxOverOrientation2d(const std::vector<float>& v, int rows, int cols) {
  const size_t cells = static_cast<size_t>(rows) * cols;
  if (v.size() == cells) return v;
  FLOC_CHECK(!v.empty() && v.size() % cells == 0,
             "figure: probability map does not match the desdf grid");
  const size_t O = v.size() / cells;
  std::vector<float> out(cells);
  for (size_t i = 0; i < cells; ++i)
    out[i] = *std::max_element(v.begin() + i * O, v.begin() + (i + 1) * O);
  return out;
}

void WriteProbabilityMapPng(const std::string& path, const ProbabilityMapFigure& f) {
  WritePng(path, ProbabilityRow(f));
}

void WriteProbabilityMapPng(const std::string& path,
                            const std::vector<ProbabilityMapFigure>& figures) {
  if (figures.empty()) throw Error("figure: no rows to draw");
  std::vector<cv::Mat> rows;
  int width = 0;
  for (const auto& f : figures) {
    rows.push_back(ProbabilityRow(f));
    width = std::max(width, rows.back().cols);
  }
  for (auto& r : rows) r = PadTo(r, width, r.rows);
  cv::Mat all;
  cv::vconcat(rows, all);
  WritePng(path, all);
}

void CheckHistoryCurves(const std::vector<HistoryCurves>& methods) {
  if (methods.empty()) throw Error("figure: no methods to draw");
  const std::vector<int>& hist = methods[0].history;
  for (const auto& m : methods) {
    if (m.history != hist)
      throw Error(fmt::format("figure: method {} has other history lengths than {}", m.method,
                              methods[0].method));
    if (m.errors.empty()) throw Error(fmt::format("figure: method {} has no seeds", m.method));
    for (const auto& seed : m.errors) {
      if (seed.size() != hist.size())
        throw Error(
            fmt::format("figure: method {}: a seed without every history length", m.method));
      for (const auto& e : seed)
        if (e.size() != m.pieces())
          throw Error(fmt::format("figure: method {}: its seeds have other pieces", m.method));
    }
    if (!m.floor.empty() && m.floor.size() != m.pieces())
      throw Error(fmt::format("figure: method {}: {} floors given for {} pieces", m.method,
                              m.floor.size(), m.pieces()));
  }
}

RecallCurve HistoryRecall(const HistoryCurves& c, size_t k, const std::vector<double>& thresholds,
                          int resamples, uint64_t rng_seed) {
  const size_t S = c.errors.size(), T = thresholds.size(), n = c.pieces();
  FLOC_CHECK(S > 0 && k < c.history.size() && n > 0, "HistoryRecall: no pieces");
  std::vector<int> floor = c.floor;
  if (floor.empty()) {
    floor.resize(n);
    for (size_t i = 0; i < n; ++i) floor[i] = static_cast<int>(i);
  }
  const int F = *std::max_element(floor.begin(), floor.end()) + 1;
  // hits[s][f][t]: seed s's pieces of floor f with error < thresholds[t]; size[f]: pieces.
  std::vector<std::vector<std::vector<double>>> hits(
      S, std::vector<std::vector<double>>(F, std::vector<double>(T, 0.0)));
  std::vector<double> size(F, 0.0);
  for (size_t i = 0; i < n; ++i) size[floor[i]] += 1;
  for (size_t s = 0; s < S; ++s)
    for (size_t i = 0; i < n; ++i)
      for (size_t t = 0; t < T; ++t)
        if (c.errors[s][k][i] < thresholds[t]) hits[s][floor[i]][t] += 1;
  auto recall = [&](const std::vector<int>& floors, const std::vector<size_t>& seeds, size_t t) {
    double h = 0, total = 0;
    for (size_t s : seeds)
      for (int f : floors) h += hits[s][f][t];
    for (int f : floors) total += size[f];
    return total > 0 ? h / (total * seeds.size()) : 0.0;
  };
  std::vector<int> all_floors;
  for (int f = 0; f < F; ++f)
    if (size[f] > 0) all_floors.push_back(f);
  std::vector<size_t> all_seeds(S);
  for (size_t s = 0; s < S; ++s) all_seeds[s] = s;
  RecallCurve r;
  r.threshold = thresholds;
  for (size_t t = 0; t < T; ++t) r.mean.push_back(recall(all_floors, all_seeds, t));
  std::mt19937_64 rng(rng_seed);
  std::vector<std::vector<double>> draws(T);
  std::vector<int> floors(all_floors.size());
  std::vector<size_t> seeds(S);
  for (int b = 0; b < resamples; ++b) {
    for (auto& f : floors) f = all_floors[rng() % all_floors.size()];
    for (auto& s : seeds) s = rng() % S;
    for (size_t t = 0; t < T; ++t) draws[t].push_back(recall(floors, seeds, t));
  }
  for (size_t t = 0; t < T; ++t) {
    std::vector<double>& d = draws[t];
    std::sort(d.begin(), d.end());
    const auto at = [&](double q) {
      return d.empty() ? r.mean[t] : d[static_cast<size_t>(q * (d.size() - 1) + 0.5)];
    };
    r.low.push_back(std::min(at(0.025), r.mean[t]));
    r.high.push_back(std::max(at(0.975), r.mean[t]));
  }
  return r;
}

namespace {

std::vector<double> ThresholdGrid(double max_t, int steps) {
  std::vector<double> t;
  for (int s = 0; s <= steps; ++s) t.push_back(max_t * s / steps);
  return t;
}

std::string HistoryLabel(const HistoryCurves& m) {
  return m.errors.size() > 1
             ? fmt::format("{} ({} pieces, {} seeds)", m.method, m.pieces(), m.errors.size())
             : fmt::format("{} ({} pieces)", m.method, m.pieces());
}

}  // namespace

void WriteHistoryRecallCsv(const std::string& path, const std::vector<HistoryCurves>& methods,
                           double max_t) {
  CheckHistoryCurves(methods);
  const std::vector<double> grid =
      ThresholdGrid(max_t, static_cast<int>(std::lround(max_t / 0.05)));
  std::string csv = "method,history,threshold_m,mean,low,high,seeds,pieces,floors\n";
  for (const auto& m : methods) {
    const int floors = m.floor.empty() ? static_cast<int>(m.pieces())
                                       : *std::max_element(m.floor.begin(), m.floor.end()) + 1;
    for (size_t k = 0; k < m.history.size(); ++k) {
      const RecallCurve r = HistoryRecall(m, k, grid);
      for (size_t t = 0; t < grid.size(); ++t)
        csv += fmt::format("\"{}\",{},{:.2f},{:.4f},{:.4f},{:.4f},{},{},{}\n", m.method,
                           m.history[k], grid[t], r.mean[t], r.low[t], r.high[t], m.errors.size(),
                           m.pieces(), floors);
    }
  }
  WriteFileAtomic(path, csv);
}

void WriteHistoryRecallPng(const std::string& path, const std::vector<HistoryCurves>& methods,
                           double max_t) {
  CheckHistoryCurves(methods);
  const std::vector<int>& hist = methods[0].history;
  const cv::Scalar colours[] = {{200, 80, 0},   {0, 120, 230}, {40, 160, 40},
                                {160, 40, 160}, {0, 0, 0},     {120, 120, 0}};
  const int pw = 300, ph = 240, l = 44, r = 10, t = 26, b = 36;
  const std::vector<double> grid = ThresholdGrid(max_t, 100);
  std::vector<cv::Mat> panels;
  for (size_t k = 0; k < hist.size(); ++k) {
    cv::Mat img(ph, pw, CV_8UC3, cv::Scalar(255, 255, 255));
    auto px = [&](double v) { return static_cast<int>(l + v / max_t * (pw - l - r)); };
    auto py = [&](double v) { return static_cast<int>(ph - b - v * (ph - t - b)); };
    for (int g = 0; g <= 4; ++g) {
      cv::line(img, {l, py(g / 4.0)}, {pw - r, py(g / 4.0)}, {225, 225, 225}, 1);
      cv::putText(img, fmt::format("{:.2f}", g / 4.0), {4, py(g / 4.0) + 4},
                  cv::FONT_HERSHEY_SIMPLEX, 0.35, {0, 0, 0}, 1, cv::LINE_AA);
      cv::putText(img, fmt::format("{:.1f}", max_t * g / 4), {px(max_t * g / 4) - 8, ph - b + 14},
                  cv::FONT_HERSHEY_SIMPLEX, 0.35, {0, 0, 0}, 1, cv::LINE_AA);
    }
    cv::rectangle(img, {l, t}, {pw - r, ph - b}, {0, 0, 0}, 1);
    cv::putText(img, fmt::format("{} frame{} of history", hist[k], hist[k] == 1 ? "" : "s"),
                {l, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(img, "accuracy threshold (m)", {pw / 2 - 60, ph - 8}, cv::FONT_HERSHEY_SIMPLEX,
                0.38, {0, 0, 0}, 1, cv::LINE_AA);
    for (size_t m = 0; m < methods.size(); ++m) {
      const RecallCurve rc = HistoryRecall(methods[m], k, grid);
      const cv::Scalar c = colours[m % 6];
      std::vector<cv::Point> band;
      for (size_t i = 0; i < grid.size(); ++i) band.emplace_back(px(grid[i]), py(rc.high[i]));
      for (size_t i = grid.size(); i-- > 0;) band.emplace_back(px(grid[i]), py(rc.low[i]));
      cv::Mat layer = img.clone();
      cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{band}, c, cv::LINE_AA);
      cv::addWeighted(layer, 0.15, img, 0.85, 0, img);
      for (size_t i = 1; i < grid.size(); ++i)
        cv::line(img, {px(grid[i - 1]), py(rc.mean[i - 1])}, {px(grid[i]), py(rc.mean[i])}, c, 2,
                 cv::LINE_AA);
    }
    panels.push_back(img);
  }
  cv::Mat row;
  cv::hconcat(panels, row);
  // Header: the title, then the legend wrapped to the figure's width.
  std::vector<std::pair<cv::Point, size_t>> items;
  int x = 8, line = 1;
  for (size_t m = 0; m < methods.size(); ++m) {
    const std::string label = HistoryLabel(methods[m]);
    const int w =
        36 + cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, nullptr).width + 18;
    if (x + w > row.cols && x > 8) {
      x = 8;
      ++line;
    }
    items.push_back({{x, 18 + 22 * line}, m});
    x += w;
  }
  const int header = 26 + 22 * line;
  cv::Mat canvas(row.rows + header, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  row.copyTo(canvas(cv::Rect(0, header, row.cols, row.rows)));
  cv::putText(canvas,
              "tracking: recall (share of pieces with position error < threshold) vs accuracy "
              "threshold, per history length; bands: 95 % bootstrap over test floors and seeds",
              {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  for (const auto& [p, m] : items) {
    cv::line(canvas, {p.x, p.y - 4}, {p.x + 28, p.y - 4}, colours[m % 6], 3, cv::LINE_AA);
    cv::putText(canvas, HistoryLabel(methods[m]), {p.x + 36, p.y}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                {0, 0, 0}, 1, cv::LINE_AA);
  }
  WritePng(path, canvas);
}

void WriteSideBySidePng(const std::string& path, const std::vector<std::string>& images,
                        const std::vector<std::string>& labels) {
  if (images.empty() || images.size() != labels.size())
    throw Error("figure: give one label per image");
  std::vector<cv::Mat> cols;
  int height = 0;
  for (size_t i = 0; i < images.size(); ++i) {
    const cv::Mat m = cv::imread(images[i], cv::IMREAD_COLOR);
    if (m.empty()) throw Error(fmt::format("{}: cannot read the image", images[i]));
    cv::Mat c(m.rows + 30, m.cols + 8, CV_8UC3, cv::Scalar(255, 255, 255));
    m.copyTo(c(cv::Rect(4, 30, m.cols, m.rows)));
    cv::putText(c, labels[i], {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.65, {0, 0, 0}, 2, cv::LINE_AA);
    height = std::max(height, c.rows);
    cols.push_back(c);
  }
  for (auto& c : cols) c = PadTo(c, c.cols, height);
  cv::Mat all;
  cv::hconcat(cols, all);
  WritePng(path, all);
}

std::vector<TrainingCurves> LoadTrainingCurves(const std::vector<std::string>& run_dirs) {
  std::vector<TrainingCurves> rows;
  std::map<std::string, size_t> index;
  for (std::string dir : run_dirs) {
    while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
    const std::string base = dir.substr(dir.find_last_of('/') + 1);
    const SeededRun seeded = ParseSeededName(base, dir);
    const std::string& name = seeded.name;
    const int seed = seeded.seed;
    const std::string log_path = dir + "/metrics.csv";
    const data::CsvRows log = data::ReadCsv(log_path);
    const std::string summary_path = dir + "/summary.json";
    const nlohmann::json summary = ReadJsonFile(summary_path);
    for (const char* key : {"best_epoch", "converged", "epochs_run"}) {
      if (!summary.contains(key)) throw Error(fmt::format("{}: no '{}'", summary_path, key));
    }
    TrainingRun run;
    run.seed = seed;
    run.train_loss = LogColumn(log, "train_loss", log_path);
    run.val_loss = LogColumn(log, "val_loss", log_path);
    if (data::OptionalCsvColumn(log, "val_loss_uniform") >= 0) {
      for (double v : LogColumn(log, "val_loss_uniform", log_path))
        if (std::isfinite(v)) run.no_image_loss = v;
    }
    run.best_epoch = summary["best_epoch"].get<int>();
    run.converged = summary["converged"].get<bool>();
    // The log has a row per epoch run, and the row index is the epoch here (every trainer counts
    // its epoch column from 0; older PF-net and LASER logs in the archive count from 1, which the
    // row index does not read).
    const int epochs = summary["epochs_run"].get<int>();
    if (epochs != static_cast<int>(run.val_loss.size())) {
      throw Error(fmt::format("{}: {} rows, but {} says {} epochs were run", log_path,
                              run.val_loss.size(), summary_path, epochs));
    }
    if (run.best_epoch < 0 || run.best_epoch >= epochs) {
      throw Error(fmt::format("{}: best_epoch {} is outside the {} epochs run", summary_path,
                              run.best_epoch, epochs));
    }
    auto [it, fresh] = index.emplace(name, rows.size());
    if (fresh) {
      rows.push_back({name, summary.value("best_metric_name", std::string("-val_loss")), {}});
    }
    TrainingCurves& row = rows[it->second];
    for (const TrainingRun& r : row.runs) {
      if (r.seed == seed)
        throw Error(fmt::format("{}: seed {} of {} is given twice", dir, seed, name));
    }
    row.runs.push_back(std::move(run));
    std::sort(row.runs.begin(), row.runs.end(),
              [](const TrainingRun& a, const TrainingRun& b) { return a.seed < b.seed; });
  }
  return rows;
}

void WriteTrainingCurvesPng(const std::string& path, const std::vector<TrainingCurves>& rows,
                            int columns) {
  if (rows.empty()) throw Error("figure: no training runs to draw");
  FLOC_CHECK(columns > 0, "figure: columns must be positive");
  // Seeds 0, 1, 2, ...: blue, orange, green, purple, then grey.
  const cv::Scalar colours[] = {{200, 80, 0}, {0, 120, 230}, {40, 160, 40}, {160, 40, 160}};
  auto colour = [&](int seed) { return seed < 4 ? colours[seed] : cv::Scalar(120, 120, 120); };
  const int pw = 300, ph = 230, l = 48, r = 10, t = 40, b = 34;
  std::vector<cv::Mat> panels;
  for (const TrainingCurves& row : rows) {
    cv::Mat img(ph, pw, CV_8UC3, cv::Scalar(255, 255, 255));
    size_t epochs = 1;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const TrainingRun& run : row.runs) {
      epochs = std::max(epochs, run.val_loss.size());
      for (const auto* v : {&run.train_loss, &run.val_loss})
        for (double x : *v)
          if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
      if (std::isfinite(run.no_image_loss))
        lo = std::min(lo, run.no_image_loss), hi = std::max(hi, run.no_image_loss);
    }
    if (!std::isfinite(lo)) lo = 0, hi = 1;
    if (hi - lo < 1e-9) hi = lo + 1e-3;
    const double pad = 0.05 * (hi - lo);
    lo -= pad;
    hi += pad;
    // Epochs from 1 on the x axis.
    auto px = [&](double e) {
      return static_cast<int>(l + (epochs > 1 ? (e - 1) / (epochs - 1) : 0.5) * (pw - l - r));
    };
    auto py = [&](double v) {
      return static_cast<int>(ph - b - (v - lo) / (hi - lo) * (ph - t - b));
    };
    for (int g = 0; g <= 4; ++g) {
      const double v = lo + (hi - lo) * g / 4;
      cv::line(img, {l, py(v)}, {pw - r, py(v)}, {225, 225, 225}, 1);
      cv::putText(img, fmt::format("{:.3g}", v), {2, py(v) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.33,
                  {0, 0, 0}, 1, cv::LINE_AA);
    }
    const size_t step = std::max<size_t>(1, (epochs + 7) / 8);
    for (size_t e = 1; e <= epochs; e += step) {
      cv::putText(img, std::to_string(e), {px(static_cast<double>(e)) - 4, ph - b + 14},
                  cv::FONT_HERSHEY_SIMPLEX, 0.35, {0, 0, 0}, 1, cv::LINE_AA);
    }
    cv::rectangle(img, {l, t}, {pw - r, ph - b}, {0, 0, 0}, 1);
    int converged = 0;
    bool no_image = false;
    for (const TrainingRun& run : row.runs) {
      if (!std::isfinite(run.no_image_loss)) continue;
      cv::line(img, {l, py(run.no_image_loss)}, {pw - r, py(run.no_image_loss)}, {150, 150, 150}, 1,
               cv::LINE_AA);
      no_image = true;
    }
    if (no_image) {
      cv::putText(img, "grey: images ignored", {l + 4, ph - b - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.33,
                  {110, 110, 110}, 1, cv::LINE_AA);
    }
    for (const TrainingRun& run : row.runs) {
      converged += run.converged ? 1 : 0;
      auto curve = [&](const std::vector<double>& v, int thickness) {
        for (size_t e = 1; e < v.size(); ++e) {
          if (!std::isfinite(v[e - 1]) || !std::isfinite(v[e])) continue;
          cv::line(img, {px(static_cast<double>(e)), py(v[e - 1])},
                   {px(static_cast<double>(e + 1)), py(v[e])}, colour(run.seed), thickness,
                   cv::LINE_AA);
        }
      };
      curve(run.train_loss, 1);
      curve(run.val_loss, 2);
      const double best = run.val_loss[static_cast<size_t>(run.best_epoch)];
      if (std::isfinite(best))
        cv::circle(img, {px(run.best_epoch + 1.0), py(best)}, 4, colour(run.seed), cv::FILLED,
                   cv::LINE_AA);
    }
    cv::putText(img, row.name, {l, 15}, cv::FONT_HERSHEY_SIMPLEX, 0.48, {0, 0, 0}, 1, cv::LINE_AA);
    // best_metric_name: "-val_loss" kept the lowest val_loss, "val_recall_1m" the highest recall.
    const std::string kept =
        row.best_by.rfind('-', 0) == 0 ? "min " + row.best_by.substr(1) : "max " + row.best_by;
    cv::putText(img,
                fmt::format("{} seed{}, {} converged; dot: {}", row.runs.size(),
                            row.runs.size() == 1 ? "" : "s", converged, kept),
                {l, 32}, cv::FONT_HERSHEY_SIMPLEX, 0.33, {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(img, "epoch", {pw / 2 - 10, ph - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.38, {0, 0, 0}, 1,
                cv::LINE_AA);
    panels.push_back(img);
  }
  const int cols = std::min<int>(columns, static_cast<int>(panels.size()));
  while (panels.size() % cols != 0) panels.emplace_back(ph, pw, CV_8UC3, cv::Scalar(255, 255, 255));
  std::vector<cv::Mat> lines;
  for (size_t i = 0; i < panels.size(); i += cols) {
    cv::Mat line;
    cv::hconcat(std::vector<cv::Mat>(panels.begin() + i, panels.begin() + i + cols), line);
    lines.push_back(line);
  }
  cv::Mat grid;
  cv::vconcat(lines, grid);
  const int header = 48;
  cv::Mat canvas(grid.rows + header, std::max(grid.cols, 960), CV_8UC3, cv::Scalar(255, 255, 255));
  grid.copyTo(canvas(cv::Rect(0, header, grid.cols, grid.rows)));
  cv::putText(canvas,
              "training curves: validation loss (thick) and training loss (thin) per epoch; a dot "
              "marks the epoch whose weights were kept",
              {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  // The legend: the seeds drawn, one entry per colour (seeds from 4 on share the grey one).
  std::set<int> drawn;
  for (const TrainingCurves& row : rows)
    for (const TrainingRun& run : row.runs) drawn.insert(std::min(run.seed, 4));
  int x = 8;
  for (int seed : drawn) {
    cv::line(canvas, {x, 36}, {x + 24, 36}, colour(seed), 3, cv::LINE_AA);
    cv::putText(canvas, seed < 4 ? fmt::format("seed {}", seed) : std::string("seed 4+"),
                {x + 30, 40}, cv::FONT_HERSHEY_SIMPLEX, 0.42, {0, 0, 0}, 1, cv::LINE_AA);
    x += 100;
  }
  WritePng(path, canvas);
}

TrackingObserver ProbabilityMapRecorder(const std::string& path, std::vector<int> steps) {
  struct State {
    std::vector<ProbabilityMapFigure> rows;
    bool done = false;
  };
  auto state = std::make_shared<State>();
  return [path, steps = std::move(steps), state](const TrackingStep& s) {
    const std::vector<float>* belief = s.localizer.Belief();
    if (state->done || belief == nullptr) return;
    if (!s.last && std::find(steps.begin(), steps.end(), s.history) == steps.end()) return;
    const geometry::Desdf& d = s.maps.desdf;
    ProbabilityMapFigure fig;
    fig.desdf = &d;
    fig.floorplan = &s.maps.floorplan;
    fig.likelihood_2d = s.likelihood.prob_2d;
    // Kept as [rows, cols]: a row per step must not hold the whole belief.
    fig.posterior = MaxOverOrientation2d(*belief, d.rows, d.cols);
    fig.truth = s.truth;
    fig.estimate = s.estimate;
    fig.title = fmt::format("{} piece {}, {} frame{}: error {:.2f} m", s.scene, s.piece, s.history,
                            s.history == 1 ? "" : "s", s.error_m);
    state->rows.push_back(std::move(fig));
    if (s.last) {
      // The rows point into the maps, which live only while this piece is evaluated.
      WriteProbabilityMapPng(path, state->rows);
      state->rows.clear();
      state->done = true;
    }
  };
}

BandAxis BandPlotAxis(double min_value, double max_value) {
  FLOC_CHECK(std::isfinite(min_value) && std::isfinite(max_value) && min_value <= max_value,
             "a band plot's values are finite, the smallest first");
  const double lo = std::clamp(min_value, 0.0, 1.0), hi = std::clamp(max_value, 0.0, 1.0);
  for (const double step : {0.01, 0.02, 0.05, 0.1, 0.2}) {
    BandAxis a;
    a.step = step;
    a.lo = std::floor(lo / step + 1e-9) * step;
    a.hi = std::min(1.0, std::ceil(hi / step - 1e-9) * step);
    if (a.hi - a.lo < step * 0.5) {  // one value: widen the range by a step inside [0, 1]
      if (a.lo > 0)
        a.lo -= step;
      else
        a.hi += step;
    }
    if (std::round((a.hi - a.lo) / step) <= 8) return a;
  }
  return {};  // [0, 1] in steps of 0.2 holds anything
}

namespace {

// A segment in one of three styles: solid, dashed, dotted (OpenCV draws only solid lines).
void StyledLine(cv::Mat* img, cv::Point a, cv::Point b, const cv::Scalar& colour, int style) {
  const double len = std::hypot(b.x - a.x, b.y - a.y);
  if (style % 3 == 0 || len < 1) {
    cv::line(*img, a, b, colour, 2, cv::LINE_AA);
    return;
  }
  const double on = style % 3 == 1 ? 9 : 3, off = style % 3 == 1 ? 6 : 4;
  auto at = [&](double d) {
    return cv::Point(cvRound(a.x + (b.x - a.x) * d / len), cvRound(a.y + (b.y - a.y) * d / len));
  };
  for (double d = 0; d < len; d += on + off)
    cv::line(*img, at(d), at(std::min(len, d + on)), colour, 2, cv::LINE_AA);
}

}  // namespace

void WriteBandPlotPng(const std::string& path, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<BandSeries>& series,
                      bool log_x) {
  if (series.empty()) throw Error(fmt::format("{}: no series to draw", path));
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series) {
    FLOC_CHECK(!s.x.empty() && s.x.size() == s.mean.size() && s.x.size() == s.low.size() &&
                   s.x.size() == s.high.size(),
               "a band series has one mean, low and high per x");
    if (log_x && s.x.front() <= 0)
      throw Error(fmt::format("{}: series '{}' has x = {:g}; a logarithmic x axis needs x > 0",
                              path, s.name, s.x.front()));
    x0 = std::min(x0, s.x.front());
    x1 = std::max(x1, s.x.back());
    y0 = std::min(y0, *std::min_element(s.low.begin(), s.low.end()));
    y1 = std::max(y1, *std::max_element(s.high.begin(), s.high.end()));
  }
  auto xv = [&](double v) { return log_x ? std::log(v) : v; };
  double xs0 = xv(x0), xs1 = xv(x1);
  if (xs1 <= xs0) xs1 = xs0 + 1;
  const BandAxis axis = BandPlotAxis(y0, y1);
  // A colour per family (the name before " on "), a line style per member (the name after it).
  std::map<std::string, int> family_of, member_of;
  std::vector<std::pair<int, int>> look;
  for (const auto& s : series) {
    const size_t on = s.name.rfind(" on ");
    const std::string family = on == std::string::npos ? s.name : s.name.substr(0, on);
    const std::string member = on == std::string::npos ? "" : s.name.substr(on + 4);
    const int f = family_of.emplace(family, static_cast<int>(family_of.size())).first->second;
    const int m = member.empty()
                      ? 0
                      : member_of.emplace(member, static_cast<int>(member_of.size())).first->second;
    look.emplace_back(f, m);
  }
  // Ten distinguishable colours (BGR), in the order of matplotlib's "tab10".
  const cv::Scalar colours[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                                {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127},
                                {34, 189, 188},  {207, 190, 23}};
  const int w = 680, h = 400, l = 56, r = 28, t = 56, b = 50, legend = 20 * series.size() + 8;
  cv::Mat img(h + static_cast<int>(legend), w, CV_8UC3, cv::Scalar(255, 255, 255));
  const int pad = 14;  // the first and last points stand clear of the frame
  auto px = [&](double v) {
    return static_cast<int>(l + pad + (xv(v) - xs0) / (xs1 - xs0) * (w - l - r - 2 * pad));
  };
  auto py = [&](double v) {
    const double u = (std::clamp(v, axis.lo, axis.hi) - axis.lo) / (axis.hi - axis.lo);
    return static_cast<int>(h - b - u * (h - t - b));
  };
  const int steps = static_cast<int>(std::round((axis.hi - axis.lo) / axis.step));
  for (int g = 0; g <= steps; ++g) {
    const double v = axis.lo + g * axis.step;
    cv::line(img, {l, py(v)}, {w - r, py(v)}, {225, 225, 225}, 1);
    cv::putText(img, fmt::format("{:g}", std::round(v * 1000) / 10), {20, py(v) + 4},
                cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
  }
  std::vector<double> ticks;
  for (const auto& s : series) ticks.insert(ticks.end(), s.x.begin(), s.x.end());
  std::sort(ticks.begin(), ticks.end());
  ticks.erase(std::unique(ticks.begin(), ticks.end()), ticks.end());
  for (double x : ticks)
    cv::putText(img, fmt::format("{:g}", x), {px(x) - 8, h - b + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                {0, 0, 0}, 1, cv::LINE_AA);
  cv::rectangle(img, {l, t}, {w - r, h - b}, {0, 0, 0}, 1);
  cv::putText(img, title, {8, 22}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, log_x ? x_label + " (log scale)" : x_label, {w / 2 - 60, h - 14},
              cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, y_label, {4, t - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
  for (size_t k = 0; k < series.size(); ++k) {
    const BandSeries& s = series[k];
    const cv::Scalar c = colours[look[k].first % 10];
    const int style = look[k].second;
    // The band: the polygon of the upper bounds left to right, then the lower ones back.
    std::vector<cv::Point> band;
    for (size_t i = 0; i < s.x.size(); ++i) band.emplace_back(px(s.x[i]), py(s.high[i]));
    for (size_t i = s.x.size(); i-- > 0;) band.emplace_back(px(s.x[i]), py(s.low[i]));
    cv::Mat layer = img.clone();
    cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{band}, c, cv::LINE_AA);
    cv::addWeighted(layer, 0.15, img, 0.85, 0, img);
    for (size_t i = 0; i < s.x.size(); ++i) {
      const cv::Point p(px(s.x[i]), py(s.mean[i]));
      cv::circle(img, p, 3, c, cv::FILLED, cv::LINE_AA);
      if (i > 0) StyledLine(&img, {px(s.x[i - 1]), py(s.mean[i - 1])}, p, c, style);
    }
    const int y = h + 14 + 20 * static_cast<int>(k);
    StyledLine(&img, {l, y - 4}, {l + 30, y - 4}, c, style);
    cv::putText(img, s.name, {l + 38, y}, cv::FONT_HERSHEY_SIMPLEX, 0.42, {0, 0, 0}, 1,
                cv::LINE_AA);
  }
  std::vector<uint8_t> buf;
  if (!cv::imencode(".png", img, buf)) throw Error(fmt::format("{}: PNG encoding failed", path));
  WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

std::vector<BandSeries> LoadBandSeriesCsv(const std::string& path) {
  const data::CsvRows csv = data::ReadCsv(path);
  const int cx = data::CsvColumn(csv, "x", path), cs = data::CsvColumn(csv, "series", path),
            cm = data::CsvColumn(csv, "mean", path), cl = data::CsvColumn(csv, "low", path),
            ch = data::CsvColumn(csv, "high", path);
  std::vector<BandSeries> out;
  std::map<std::string, std::map<double, std::array<double, 3>>> points;
  std::vector<std::string> order;
  for (const auto& [line, f] : csv.rows) {
    const std::string where = fmt::format("{}:{}", path, line);
    const double x = data::ParseFiniteField(f[cx], where), m = data::ParseFiniteField(f[cm], where),
                 lo = data::ParseFiniteField(f[cl], where),
                 hi = data::ParseFiniteField(f[ch], where);
    if (!(lo <= m && m <= hi))
      throw Error(fmt::format("{}: low {} <= mean {} <= high {} does not hold", where, lo, m, hi));
    if (!points.count(f[cs])) order.push_back(f[cs]);
    if (!points[f[cs]].emplace(x, std::array<double, 3>{m, lo, hi}).second)
      throw Error(fmt::format("{}: series '{}' has x = {:g} twice", where, f[cs], x));
  }
  if (order.empty()) throw Error(fmt::format("{}: no data line", path));
  for (const auto& name : order) {
    BandSeries s;
    s.name = name;
    for (const auto& [x, v] : points[name]) {
      s.x.push_back(x);
      s.mean.push_back(v[0]);
      s.low.push_back(v[1]);
      s.high.push_back(v[2]);
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace floc::eval
