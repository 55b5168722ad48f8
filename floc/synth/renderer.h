#pragma once
// CPU pinhole renderer for synthetic scenes: walls (full height, openings at doors), floor,
// ceiling and furniture boxes, with procedural materials, simple diffuse shading, a per-room
// light tint and optional pixel noise. Without roll and pitch every image column is one 2-D ray
// (walls are vertical), which is what makes it fast; with roll or pitch each pixel casts its own.
#include <cstdint>

#include "floc/core/file_io.h"
#include "floc/geometry/pose.h"
#include "floc/synth/scene.h"

namespace floc {
class ConfigNode;
}

namespace floc::synth {

struct CameraModel {
  int width = 160, height = 120;
  double f_w = 3.0 / 8.0;  // focal length / width (square pixels, principal point centred)
  double height_m = 1.5;   // camera height above the floor
  double pitch_rad = 0.0;  // positive looks up
  double roll_rad = 0.0;   // positive rolls counter-clockwise as seen from behind
};
// F_W from a horizontal field of view.
double FwFromFovDeg(double fov_deg);

struct RenderOptions {
  double noise_sigma = 0.0;  // Gaussian pixel noise, in 0..255 units
  uint64_t seed = 0;         // noise seed
};

// BGR image (OpenCV order, as PNGs are written).
Image8 Render(const Scene& scene, const geometry::Pose2& pose, const CameraModel& camera,
              const RenderOptions& options = {});

}  // namespace floc::synth
