#include "pretrain/cleaning.h"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/segmentation.hpp>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/parallel.h"
#include "floc/core/progress.h"

namespace floc::pretrain {

CleaningOptions LoadCleaningOptions(const ConfigNode& n) {
  CleaningOptions o;
  o.enabled = n.Get<bool>("enabled", o.enabled);
  o.sigma = n.GetDouble("sigma", o.sigma, 0.0, 10.0);
  o.k = n.GetDouble("k", o.k, 1.0, 1e6);
  o.min_size = n.GetInt("min_size", o.min_size, 1, 1000000);
  o.min_segment_area = n.GetDouble("min_segment_area", o.min_segment_area, 0.0, 1.0);
  o.min_segments = n.GetInt("min_segments", o.min_segments, 0, 100000);
  o.threads = n.GetInt("threads", o.threads, 0, 1024);
  n.Finish();
  return o;
}

int CountSegments(const cv::Mat& bgr, const CleaningOptions& o) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw Error("CountSegments: needs an 8-bit 3-channel image");
  auto seg = cv::ximgproc::segmentation::createGraphSegmentation(o.sigma, static_cast<float>(o.k),
                                                                 o.min_size);
  cv::Mat labels;
  seg->processImage(bgr, labels);
  double lo = 0, hi = 0;
  cv::minMaxLoc(labels, &lo, &hi);
  std::vector<int> area(static_cast<size_t>(hi) + 1, 0);
  for (int y = 0; y < labels.rows; ++y) {
    const int* row = labels.ptr<int>(y);
    for (int x = 0; x < labels.cols; ++x) ++area[row[x]];
  }
  const double min_px = o.min_segment_area * labels.total();
  int count = 0;
  for (int a : area) count += a > 0 && a >= min_px;
  return count;
}

CleaningResult CleanCollection(const Collection& c, const CleaningOptions& o) {
  CleaningResult r;
  const int n = static_cast<int>(c.size());
  r.keep.assign(n, true);
  r.segments.assign(n, -1);
  if (!o.enabled) return r;
  Progress progress("clean", n);
  // r.keep is a vector<bool>, whose elements share bytes: written after the loop.
  ParallelFor(
      n, o.threads,
      [&](int64_t i) {
        const cv::Mat img = cv::imread(c.ImagePath(i), cv::IMREAD_COLOR);
        if (img.empty()) throw Error(fmt::format("{}: cannot read the image", c.ImagePath(i)));
        r.segments[i] = CountSegments(img, o);
#pragma omp critical
        progress.Tick();
      },
      16);
  progress.Done();
  for (int i = 0; i < n; ++i) r.keep[i] = r.segments[i] >= o.min_segments;
  for (int i = 0; i < n; ++i) r.dropped += !r.keep[i];
  return r;
}

void WriteCleaningSheet(const std::string& path, const Collection& c, const CleaningResult& r,
                        int per_row) {
  std::vector<int> dropped, kept;
  // Evenly spread examples, so the sheet shows the whole range rather than the first scene.
  std::vector<int> all_d, all_k;
  for (size_t i = 0; i < c.size(); ++i) (r.keep[i] ? all_k : all_d).push_back(static_cast<int>(i));
  auto spread = [per_row](const std::vector<int>& v, std::vector<int>* out) {
    const int m = std::min<int>(per_row, static_cast<int>(v.size()));
    for (int k = 0; k < m; ++k) out->push_back(v[static_cast<size_t>(k) * v.size() / m]);
  };
  spread(all_d, &dropped);
  spread(all_k, &kept);
  const int tile = 96, label_h = 16;
  cv::Mat sheet(2 * (tile + label_h) + 2 * 20, per_row * tile, CV_8UC3, cv::Scalar(255, 255, 255));
  auto row = [&](const std::vector<int>& ids, int y0, const std::string& title) {
    cv::putText(sheet, title, {4, y0 + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
                cv::LINE_AA);
    for (size_t k = 0; k < ids.size(); ++k) {
      cv::Mat img = cv::imread(c.ImagePath(ids[k]), cv::IMREAD_COLOR), small;
      if (img.empty()) continue;
      cv::resize(img, small, {tile, tile}, 0, 0, cv::INTER_AREA);
      small.copyTo(sheet(cv::Rect(static_cast<int>(k) * tile, y0 + 20, tile, tile)));
      cv::putText(sheet, fmt::format("{} seg", r.segments[ids[k]]),
                  {static_cast<int>(k) * tile + 4, y0 + 20 + tile + 12}, cv::FONT_HERSHEY_SIMPLEX,
                  0.4, {0, 0, 0}, 1, cv::LINE_AA);
    }
  };
  row(dropped, 0, fmt::format("dropped (blank): {} of {}", r.dropped, c.size()));
  row(kept, tile + label_h + 20, fmt::format("kept: {}", c.size() - r.dropped));
  std::vector<uchar> png;
  cv::imencode(".png", sheet, png);
  WriteFileAtomic(path, std::string(png.begin(), png.end()));
}

}  // namespace floc::pretrain
