#pragma once
// Pictures a person looks at: likelihood and posterior maps over the floorplan with the
// ground truth (green) and the estimate (red) drawn as arrows.
#include <limits>
#include <string>
#include <vector>

#include "filters/likelihood.h"
#include "floc/eval/oracle.h"
#include "floc/geometry/desdf.h"
#include "floc/geometry/floorplan.h"

namespace floc::eval {

struct ProbabilityMapFigure {
  const geometry::Desdf* desdf = nullptr;
  const geometry::Floorplan* floorplan = nullptr;
  std::vector<float> likelihood_2d;  // [rows, cols] (max over orientation); may be empty
  std::vector<float> posterior;      // [rows, cols, O] or [rows, cols]; may be empty
  filters::CellPose truth, estimate;
  std::string title;
};

// [rows, cols, O] -> [rows, cols], the maximum over orientation; [rows, cols] is returned as is.
std::vector<float> MaxOverOrientation2d(const std::vector<float>& values, int rows, int cols);

// Side-by-side panels (likelihood | posterior), each the map at cell resolution scaled up,
// walls dark, probability as a colour map. Written atomically.
void WriteProbabilityMapPng(const std::string& path, const ProbabilityMapFigure& figure);
// One such row per figure (e.g. the steps of one trajectory), top to bottom.
void WriteProbabilityMapPng(const std::string& path, const std::vector<ProbabilityMapFigure>& rows);

// Figure 3: recall (fraction of pieces with position error < threshold) versus the threshold,
// one panel per history length, one curve per method with its 95 % band.
struct HistoryCurves {
  std::string method;
  std::vector<int> history;  // frames of history, e.g. 1, 5, 10, 20
  // errors[s][k]: training seed s's pieces' position errors (m) after history[k] frames; every
  // seed has the same pieces in the same order (one entry for a row without seeds, the oracle).
  std::vector<std::vector<std::vector<double>>> errors;
  std::vector<int> floor;  // per piece: its test floor, in [0, floors); empty: one per piece
  size_t pieces() const { return errors.empty() || errors[0].empty() ? 0 : errors[0][0].size(); }
};
// Recall at each threshold after history[k] frames: the mean over seeds, and the 95 % percentile
// band of a bootstrap that resamples test floors with replacement (all pieces of a drawn floor,
// which keeps the correlation of one floor's pieces) and, independently, seeds, as the tables'
// comparisons do. Deterministic for a given rng_seed.
struct RecallCurve {
  std::vector<double> threshold, mean, low, high;
};
RecallCurve HistoryRecall(const HistoryCurves& c, size_t k, const std::vector<double>& thresholds,
                          int resamples = 1000, uint64_t rng_seed = 0);
// Checks that every method has the same history lengths and consistent seeds and floors.
void CheckHistoryCurves(const std::vector<HistoryCurves>& methods);
void WriteHistoryRecallPng(const std::string& path, const std::vector<HistoryCurves>& methods,
                           double max_threshold_m);
// The curves of the figure as CSV (method,history,threshold_m,mean,low,high,seeds,pieces,floors)
// at thresholds 0, 0.05, ... max_threshold_m. Written atomically.
void WriteHistoryRecallCsv(const std::string& path, const std::vector<HistoryCurves>& methods,
                           double max_threshold_m);

// PNG images side by side (top-aligned, white padding), each under its label. Errors name the
// file that cannot be read.
void WriteSideBySidePng(const std::string& path, const std::vector<std::string>& images,
                        const std::vector<std::string>& labels);

// Training curves of learned rows: one panel per row (a run folder's name up to '@', e.g.
// models/f3loc_s and models/f3loc_s@1 are seeds 0 and 1 of f3loc_s), each seed's validation loss
// (thick) and training loss (thin) per epoch, with a dot at the epoch whose weights it kept, and
// the no-image level where the log has one.
struct TrainingRun {
  int seed = 0;
  std::vector<double> train_loss, val_loss;  // one per epoch run (NaN where not logged)
  int best_epoch = 0;                        // from 0, an index into the losses
  bool converged = false;
  // The validation loss of a model that ignores the images (PF-net's val_loss_uniform: uniform
  // particle weights), drawn as a grey line; NaN where the log has none.
  double no_image_loss = std::numeric_limits<double>::quiet_NaN();
};
struct TrainingCurves {
  std::string name;     // the row, e.g. f3loc_s
  std::string best_by;  // the metric that picked best_epoch (summary.json's best_metric_name)
  std::vector<TrainingRun> runs;  // by seed
};
// Reads each folder's metrics.csv (columns train_loss and val_loss, a row per epoch run) and
// summary.json (best_epoch, converged, epochs_run); rows in the order they first appear. Errors
// name the file: a missing file or column, a best epoch outside the log, a seed given twice.
std::vector<TrainingCurves> LoadTrainingCurves(const std::vector<std::string>& run_dirs);
// A grid of `columns` panels across. Written atomically.
void WriteTrainingCurvesPng(const std::string& path, const std::vector<TrainingCurves>& rows,
                            int columns);

// A line per series over a numeric x axis with its interval as a band (e.g. R@1 m against
// layout.repetition, with the seeds' spread or a Wilson interval); y in [0, 1] drawn in %.
struct BandSeries {
  std::string name;
  std::vector<double> x, mean, low, high;  // one entry per point, x ascending
};
// The y axis of a band plot: [lo, hi] in steps of `step` (1, 2 or 5 times a power of ten), the
// smallest such range in [0, 1] that holds every value, with at most 8 steps.
struct BandAxis {
  double lo = 0, hi = 1, step = 0.2;
};
BandAxis BandPlotAxis(double min_value, double max_value);
// Series named "A on B" share a colour per A and a line style per B (solid for the first B,
// dashed for the second, dotted for the third, then round again), so that a method's sets read
// as one family; other names get a colour each, solid. log_x spaces x by its logarithm (every x
// must be > 0), e.g. for fractions 1/8 ... 1.
void WriteBandPlotPng(const std::string& path, const std::string& title, const std::string& x_label,
                      const std::string& y_label, const std::vector<BandSeries>& series,
                      bool log_x = false);
// Reads the series from a CSV with columns x, series, mean, low, high (fractions), one row per
// point; errors name the file and line (a non-number, low > mean or mean > high, a point given
// twice).
std::vector<BandSeries> LoadBandSeriesCsv(const std::string& path);

// A tracking observer that draws the first tracked piece: likelihood (the frame's prior) and
// posterior after each of `steps` filter updates (one row each; a step past the piece is
// dropped) and at the piece's last frame, written to `path` when that piece ends. It draws only
// localizers that keep a belief volume (the histogram filter; not MCL).
TrackingObserver ProbabilityMapRecorder(const std::string& path, std::vector<int> steps);

}  // namespace floc::eval
