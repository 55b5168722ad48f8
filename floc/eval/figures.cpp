#include "floc/eval/figures.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floc/core/error.h"
#include "floc/core/file_io.h"

namespace floc::eval {
namespace {

constexpr int kScale = 4;

// Min-max normalized; `gamma` < 1 stretches the low end so that secondary modes stay visible.
cv::Mat Panel(const ProbabilityMapFigure& f, const std::vector<float>& p2d, const std::string& label,
              float gamma) {
  const auto& d = *f.desdf;
  cv::Mat gray(d.rows, d.cols, CV_8UC1);
  const auto [lo_it, hi_it] = std::minmax_element(p2d.begin(), p2d.end());
  const float lo = *lo_it, span = *hi_it - *lo_it;
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c) {
      const float v = span > 0 ? std::pow((p2d[static_cast<size_t>(r) * d.cols + c] - lo) / span, gamma) : 0.f;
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
  cv::putText(big, label, cv::Point(6, 18), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return big;
}

std::vector<float> To2d(const std::vector<float>& v, int rows, int cols) {
  const size_t cells = static_cast<size_t>(rows) * cols;
  if (v.size() == cells) return v;
  if (v.empty() || v.size() % cells != 0) throw Error("figure: probability map does not match the desdf grid");
  const size_t O = v.size() / cells;
  std::vector<float> out(cells);
  for (size_t i = 0; i < cells; ++i) out[i] = *std::max_element(v.begin() + i * O, v.begin() + (i + 1) * O);
  return out;
}

}  // namespace

void WriteProbabilityMapPng(const std::string& path, const ProbabilityMapFigure& f) {
  if (!f.desdf || !f.floorplan) throw Error("figure: desdf and floorplan are required");
  std::vector<cv::Mat> panels;
  if (!f.likelihood_2d.empty()) panels.push_back(Panel(f, To2d(f.likelihood_2d, f.desdf->rows, f.desdf->cols), "likelihood", 1.0f));
  if (!f.posterior.empty()) panels.push_back(Panel(f, To2d(f.posterior, f.desdf->rows, f.desdf->cols), "posterior", 0.5f));
  if (panels.empty()) throw Error("figure: nothing to draw");
  cv::Mat row;
  cv::hconcat(panels, row);
  cv::Mat canvas(row.rows + 28, row.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  row.copyTo(canvas(cv::Rect(0, 28, row.cols, row.rows)));
  cv::putText(canvas, f.title + "   green: truth, red: estimate", cv::Point(6, 19), cv::FONT_HERSHEY_SIMPLEX, 0.5,
              cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  std::vector<uint8_t> buf;
  if (!cv::imencode(".png", canvas, buf)) throw Error(path + ": PNG encoding failed");
  WriteFileAtomic(path, std::string(buf.begin(), buf.end()));
}

}  // namespace floc::eval
