#pragma once
// CPU pinhole renderer for synthetic scenes: walls (full height, openings at doors), floor,
// ceiling and furniture boxes, with procedural materials, simple diffuse shading, a per-room
// light tint and optional pixel noise. Without roll and pitch every image column is one 2-D ray
// (walls are vertical), which is what makes it fast; with roll or pitch each pixel casts its own.
#include <cstdint>
#include <string>
#include <vector>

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

// Per-pixel ground truth rendered with the image on request: the depth along the optical axis
// (the camera-frame forward coordinate of the surface a pixel sees, millimetres, 0 when it is
// beyond 65.535 m) and the class of that surface (SurfaceClassNames()).
struct RenderTargets {
  int rows = 0, cols = 0;
  std::vector<uint16_t> depth_mm;  // rows * cols, row-major
  std::vector<uint8_t> classes;    // rows * cols
};
// Class ids: 0 none, 1 wall, 2 floor, 3 ceiling, then one per furniture kind (FurnitureKinds()).
const std::vector<std::string>& SurfaceClassNames();
// The id of a class name; throws floc::Error for a name that is not one.
uint8_t SurfaceClassId(const std::string& name);

// BGR image (OpenCV order, as PNGs are written); `targets`, when given, gets the depth and
// classes of the same pixels.
Image8 Render(const Scene& scene, const geometry::Pose2& pose, const CameraModel& camera,
              const RenderOptions& options = {}, RenderTargets* targets = nullptr);

}  // namespace floc::synth
