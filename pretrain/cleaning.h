#pragma once
// Data cleaning: an image with too few object segments is "blank" (the camera faces a wall)
// and is dropped. The paper counts Segment-Anything masks; here a deterministic unsupervised
// segmentation stands in for SAM (OpenCV contrib ximgproc graph-based segmentation,
// Felzenszwalb & Huttenlocher), counting segments whose area is at least a fraction of the image.
#include <string>
#include <vector>

#include "pretrain/collection.h"

namespace cv {
class Mat;
}

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

struct CleaningOptions {
  bool enabled = true;
  double sigma = 0.5;              // graph segmentation: Gaussian smoothing
  double k = 300;                  // graph segmentation: scale of the merge threshold
  int min_size = 20;               // graph segmentation: smallest segment it outputs (pixels)
  double min_segment_area = 0.01;  // a segment counts when it covers this fraction of the image
  int min_segments = 3;            // fewer counted segments: blank
  int threads = 0;                 // 0: all cores
};
CleaningOptions LoadCleaningOptions(const ConfigNode& node);

// Segments of an 8-bit BGR image covering at least min_segment_area of it.
int CountSegments(const cv::Mat& bgr, const CleaningOptions& options);

struct CleaningResult {
  std::vector<bool> keep;
  std::vector<int> segments;  // counted segments per image
  int dropped = 0;
};
// Runs over every image of the collection (all kept when cleaning is disabled).
CleaningResult CleanCollection(const Collection& c, const CleaningOptions& options);

// A contact sheet: up to `per_row` dropped images (top rows) and as many kept ones, each
// labelled with its segment count. Written atomically as PNG.
void WriteCleaningSheet(const std::string& path, const Collection& c, const CleaningResult& r,
                        int per_row = 12);

}  // namespace floc::pretrain
