#pragma once
// Where a camera or robot can go: a grid of cells whose centres have clearance, geodesic
// (8-connected Dijkstra) distances and shortest paths on it, and pose samplers for chunks and
// long trajectories.
#include <cstdint>
#include <random>
#include <vector>

#include "floc/geometry/floorplan.h"
#include "floc/geometry/pose.h"

namespace floc::synth {

// Distance to the nearest blocked pixel, in metres, per map pixel (OpenCV distance transform).
std::vector<float> ClearanceMap(const geometry::Floorplan& floorplan);

class NavGrid {
 public:
  // Cells of cell_m whose centre has at least radius_m clearance.
  NavGrid(const geometry::Floorplan& floorplan, const std::vector<float>& clearance_m,
          double cell_m, double radius_m);
  int rows() const { return rows_; }
  int cols() const { return cols_; }
  double cell_m() const { return cell_m_; }
  bool Ok(int cell) const { return ok_[cell] != 0; }
  const std::vector<int>& free_cells() const { return free_; }
  int CellAt(double x_m, double y_m) const;  // -1 outside or not free
  std::pair<double, double> Centre(int cell) const;
  // Geodesic distance in metres from `start` to every cell (infinity where unreachable).
  std::vector<float> Distances(int start) const;
  // Cells from start to goal along the Dijkstra tree (empty when unreachable).
  std::vector<int> Path(int start, int goal) const;

 private:
  int rows_, cols_;
  double cell_m_, x0_, y0_;  // world position of cell (0, 0)'s corner
  std::vector<uint8_t> ok_;
  std::vector<int> free_;
};

struct ChunkOptions {
  int views = 4;                // L + 1
  bool general_motion = false;  // synth_g: in-place turns as well as forward steps
  double min_clearance_m = 0.25;
  // Each forward step is uniform in [step_min_m, step_max_m]: the views' baseline, hence the
  // parallax the multi-view net's cost volume can use.
  double step_min_m = 0.15, step_max_m = 0.35;
};
// `chunks` chunks of `views` poses each, every pose with clearance.
std::vector<geometry::Pose2> SampleChunks(const geometry::Floorplan& floorplan,
                                          const std::vector<float>& clearance_m, int chunks,
                                          const ChunkOptions& options, std::mt19937_64& rng);

struct TrajectoryOptions {
  double step_m = 0.15;        // forward motion per frame
  double max_turn_rad = 0.25;  // rotation per frame; larger turns happen in place
  double min_clearance_m = 0.3;
};
// A smooth trajectory of `frames` poses through the free space: shortest paths between random
// goals, followed with bounded speed and turn rate.
std::vector<geometry::Pose2> SampleTrajectory(const geometry::Floorplan& floorplan,
                                              const std::vector<float>& clearance_m, int frames,
                                              const TrajectoryOptions& options,
                                              std::mt19937_64& rng);

}  // namespace floc::synth
