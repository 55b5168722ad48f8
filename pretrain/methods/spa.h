#pragma once
// An SPA-style pre-training (Zhu et al., ICLR 2025, "3D spatial awareness") for Table 6
// (../shared/docs/BASELINES.md, section 9). SPA masks half of a ViT's input patches, lifts the
// features of 8 posed views into a voxel volume, decodes it to a signed distance field, colour
// and semantics, and renders them along sampled rays (NeuS) against the views' RGB, depth and a
// RADIO teacher's features. Here, on the CPU and without a teacher:
//   - a window is the captures of one position (4 headings, the ECL-style windows); 50 % of
//     each image's patches are blanked before the encoder;
//   - dense features (the encoder's trunk + the light FPN decoder of pri3d.h, stride 4) are
//     lifted into a voxel box around the position (in the first view's frame) by projecting
//     each voxel centre into every view and averaging the bilinear samples of the views that
//     see it (an LSS-like unprojection instead of SPA's deformable attention), plus the
//     fraction of views that see it;
//   - a 3-D conv head turns the volume into a density and a colour per voxel;
//   - rays through depth samples of every view that land inside the box are rendered by
//     density volume rendering (stratified samples along the ray; no importance sampling, no
//     SDF) to a depth and a colour: loss = 10 RGB L1 + 1 depth L1 (SPA's weights of those terms).
// Only the encoder is kept. Needs the captures' per-pixel depth (episodes/depth/: floc synth
// targets) and poses. Log columns: depth_l1 (metres) and rgb_l1 (0..1) of the rendered rays.
#include <memory>
#include <vector>

#include "pretrain/method.h"

namespace floc {
class ConfigNode;
}

namespace floc::pretrain {

struct SpaOptions {
  int feature_dim = 32;                    // decoder channels lifted into the voxels (SPA: 64)
  int volume_hidden = 32;                  // 3-D conv width
  int window = 4;                          // captures per window: the headings of one position
  int voxels_xy = 32;                      // cells along forward and left (SPA: 128)
  int voxels_z = 8;                        // cells along up (SPA: 32)
  double half_extent_m = 4.0;              // the box: forward and left in [-h, h]
  double up_min_m = -1.6, up_max_m = 1.3;  // and up (camera frame; the camera at 0)
  int rays = 128;                          // rendered rays per view (SPA: 512)
  int samples = 32;                        // samples per ray (SPA: 72 + 24 importance samples)
  double near_m = 0.1;          // first sample depth; the last at the box's farthest reach
  double density_scale = 10.0;  // density = scale * softplus(head) per metre
  double mask_ratio = 0.5;      // fraction of input patches blanked (SPA: 0.5)
  int mask_patch = 8;           // patch side in input pixels (SPA: 16 at 224)
  double rgb_weight = 10.0, depth_weight = 1.0;  // SPA's weights of its RGB and depth terms
  int depth_step = 4;  // full-resolution pixels between the depth samples (ray candidates)
};
// The `spa:` section: the keys above.
SpaOptions LoadSpaOptions(const ConfigNode& section);
std::shared_ptr<const MethodSpec> LoadSpa(const ConfigNode& section, const PretrainOptions& common);

// Density volume rendering (NeRF's quadrature) of rays sampled at increasing depths t [R, S]
// with densities sigma [R, S] (per metre, >= 0) and colours rgb [R, S, 3]: sample i's opacity
// is 1 - exp(-sigma_i (t_{i+1} - t_i)) (the last sample's interval ends at `far`), its weight
// that opacity times the transmittance before it. depth [R]: the weighted sample depths plus
// the remaining transmittance times `far`; color [R, 3]: the weighted colours (black beyond).
struct Rendered {
  torch::Tensor depth, color, weights;  // weights [R, S]
};
Rendered VolumeRender(const torch::Tensor& sigma, const torch::Tensor& rgb, const torch::Tensor& t,
                      double far);

// Lifting, for P windows of V views: the mean over a window's views of their features
// [P, V, C, h, w] sampled at grid [P, V, N, 2] (grid_sample coordinates of the window's N points
// in each view) where seen [P, V, N] (bool), and the fraction of its views that see each point:
// [P, C + 1, N]. A point no view sees gets zeros.
torch::Tensor LiftToPoints(const torch::Tensor& features, const torch::Tensor& grid,
                           const torch::Tensor& seen);

// Blanks (sets to 0) a random `ratio` of each image's patch x patch squares (rounded to a
// whole number of patches per image; edge patches may be smaller): x [B, C, H, W].
torch::Tensor MaskPatches(const torch::Tensor& x, int patch, double ratio, std::mt19937_64& rng);

}  // namespace floc::pretrain
