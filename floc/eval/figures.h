#pragma once
// Pictures a person looks at: likelihood and posterior maps over the floorplan with the
// ground truth (green) and the estimate (red) drawn as arrows.
#include <string>
#include <vector>

#include "filters/likelihood.h"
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

// Side-by-side panels (likelihood | posterior), each the map at cell resolution scaled up,
// walls dark, probability as a colour map. Written atomically.
void WriteProbabilityMapPng(const std::string& path, const ProbabilityMapFigure& figure);

}  // namespace floc::eval
