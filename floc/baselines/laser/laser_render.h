#pragma once
// LASER's latent space rendering (Min et al., CVPR 2022), re-implemented from the paper: from a
// floor's boundary points, each with a rendering codebook (G incidence-angle codes and H
// ray-length codes of size D, from the PointNet), the ring of V view-direction descriptors seen
// from a position. Visibility first: for each of Vr fine angular bins, the nearest point in it
// (a scatter "amin" over the points, then gathers of only Vr points: the same output as
// rendering every point and keeping the nearest, with memory M * N instead of M * N * D); its
// descriptor interpolated from its codebook by ray length (H anchors on [0, max_distance_m]) and
// incidence angle (G anchors on [0, pi]); the Vr bins average-pooled to V. Rings are in the world
// frame (bin k centred on world angle 2 pi k / V, counter-clockwise); a pose's view is the ring
// rotated by its yaw (RotateRings), so rotations are circular shifts. No code was copied (the
// public code is CC BY-NC-ND).
#include <torch/torch.h>

#include <vector>

#include "floc/geometry/boundary.h"

namespace floc::baselines::laser {

struct RenderOptions {
  int angle_codes = 8;     // G
  int distance_codes = 8;  // H
  double max_distance_m = 10.0;
  int ring_bins = 16;    // V
  int render_bins = 64;  // Vr, a multiple of V
};

// Points as tensors: xy [N, 2], normals [N, 2] (float).
struct FloorPoints {
  torch::Tensor xy, normals;
  int64_t size() const { return xy.defined() ? xy.size(0) : 0; }
};
FloorPoints ToTensors(const std::vector<geometry::BoundaryPoint>& points);
// The same points rotated by `angle_rad` about the origin (global rotation augmentation).
FloorPoints Rotate(const FloorPoints& p, double angle_rad);
// PointNet input [N, 5]: xy centred on the points' bounding box and divided by 5, a zero height,
// the normal (LASER's layout without the door / window flags).
torch::Tensor PointFeatures(const FloorPoints& p);

// The nearest point of each fine bin seen from each position: index [M, Vr] (long, -1 for an
// empty bin), distance [M, Vr] and cosine of the incidence angle (between the reversed ray and
// the point's normal) [M, Vr]. Fine bin j covers world angles [j d - pi / V, (j + 1) d - pi / V),
// d = 2 pi / Vr, so that V consecutive groups of Vr / V bins centre ring bin k on 2 pi k / V.
struct Visibility {
  torch::Tensor index, distance, cos_incidence;
};
Visibility VisiblePoints(const FloorPoints& points, const torch::Tensor& positions,
                         const RenderOptions& o);
// Plain loops over positions, points and bins: the reference for tests.
Visibility VisiblePointsPlain(const FloorPoints& points, const torch::Tensor& positions,
                              const RenderOptions& o);

struct Rings {
  torch::Tensor descriptors;  // [M, V, D]
  torch::Tensor valid;        // [M, V] bool: some point seen in the bin
};
// codebook [N, G + H, D] (angle codes first): differentiable in the codebook.
Rings RenderRings(const torch::Tensor& codebook, const Visibility& vis, const RenderOptions& o);

// The view of a pose from its world ring: bin k of the result is the world ring at angle
// yaw + 2 pi k / V, linearly interpolated between the two nearest bins (circularly); a bin is
// valid when the bins it reads with a positive weight are. yaw [M] radians.
Rings RotateRings(const Rings& world, const torch::Tensor& yaw);

// The ring bin (0..V-1, counter-clockwise from the optical axis) of each of `columns` feature
// columns of a pinhole image with focal / width f_w: LASER's persp2equir assignment.
std::vector<int> ColumnBins(int columns, double f_w, int ring_bins);
// [V, columns] averaging matrix of those bins (each used row sums to 1) and the bins' mask [V].
torch::Tensor ColumnAssignment(int columns, double f_w, int ring_bins, torch::Tensor* valid);

// Mean cosine similarity over the bins valid in both: image rings [B, V, D] (mask [V]) against
// rendered views [B, Q, V, D] (valid [B, Q, V]) -> [B, Q].
torch::Tensor RingScores(const torch::Tensor& image, const torch::Tensor& image_valid,
                         const Rings& views);

}  // namespace floc::baselines::laser
