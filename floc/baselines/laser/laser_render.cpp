#include "floc/baselines/laser/laser_render.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "floc/core/error.h"

namespace floc::baselines::laser {

namespace {

constexpr double kTwoPi = 2 * M_PI;

// Fine bin of a world angle (radians), the convention of VisiblePoints.
int64_t FineBin(double angle, const RenderOptions& o) {
  const double d = kTwoPi / o.render_bins;
  double a = std::fmod(angle + M_PI / o.ring_bins, kTwoPi);
  if (a < 0) a += kTwoPi;
  return std::min<int64_t>(static_cast<int64_t>(std::floor(a / d)), o.render_bins - 1);
}

}  // namespace

FloorPoints ToTensors(const std::vector<geometry::BoundaryPoint>& points) {
  std::vector<float> xy, n;
  xy.reserve(points.size() * 2);
  n.reserve(points.size() * 2);
  for (const auto& p : points) {
    xy.insert(xy.end(), {static_cast<float>(p.x_m), static_cast<float>(p.y_m)});
    n.insert(n.end(), {static_cast<float>(p.nx), static_cast<float>(p.ny)});
  }
  const int64_t N = static_cast<int64_t>(points.size());
  return {torch::tensor(xy).view({N, 2}), torch::tensor(n).view({N, 2})};
}

FloorPoints Rotate(const FloorPoints& p, double a) {
  const torch::Tensor r =
      torch::tensor({std::cos(a), -std::sin(a), std::sin(a), std::cos(a)}, torch::kFloat)
          .view({2, 2});
  return {p.xy.matmul(r.t()), p.normals.matmul(r.t())};
}

torch::Tensor PointFeatures(const FloorPoints& p) {
  const torch::Tensor lo = std::get<0>(p.xy.min(0)), hi = std::get<0>(p.xy.max(0));
  const torch::Tensor xy = (p.xy - (lo + hi) / 2) / 5.0;
  return torch::cat({xy, torch::zeros({p.size(), 1}), p.normals}, 1);
}

Visibility VisiblePoints(const FloorPoints& points, const torch::Tensor& positions,
                         const RenderOptions& o) {
  FLOC_CHECK(o.render_bins % o.ring_bins == 0, "render_bins must be a multiple of ring_bins");
  torch::NoGradGuard ng;
  const int64_t M = positions.size(0), N = points.size(), Vr = o.render_bins;
  const torch::Tensor rel = points.xy.unsqueeze(0) - positions.unsqueeze(1);  // [M, N, 2]
  const torch::Tensor dx = rel.select(2, 0), dy = rel.select(2, 1);
  const torch::Tensor dist = torch::sqrt(dx * dx + dy * dy);
  const double d = kTwoPi / Vr;
  torch::Tensor a = torch::remainder(torch::atan2(dy, dx) + M_PI / o.ring_bins, kTwoPi);
  torch::Tensor bin = torch::clamp(torch::floor(a / d), 0, Vr - 1).to(torch::kLong);
  // A point at the position itself has no direction: it goes to a discarded extra bin.
  bin = torch::where(dist < 1e-6, torch::full_like(bin, Vr), bin);
  const float inf = std::numeric_limits<float>::infinity();
  const torch::Tensor min_d =
      torch::full({M, Vr + 1}, inf).scatter_reduce(1, bin, dist, "amin", /*include_self=*/true);
  // The smallest point index among the nearest (ties are broken the same way in the plain loop).
  const torch::Tensor is_min = dist == min_d.gather(1, bin);
  const torch::Tensor n_idx = torch::arange(N, torch::kFloat).expand({M, N});
  const float none = static_cast<float>(N);
  const torch::Tensor cand = torch::where(is_min, n_idx, torch::full_like(n_idx, none));
  const torch::Tensor idx_f =
      torch::full({M, Vr + 1}, none).scatter_reduce(1, bin, cand, "amin", true).slice(1, 0, Vr);
  const torch::Tensor empty = idx_f >= none;
  const torch::Tensor index =
      torch::where(empty, torch::full_like(idx_f, -1), idx_f).to(torch::kLong);
  const torch::Tensor safe = index.clamp_min(0);
  const torch::Tensor distance =
      torch::where(empty, torch::zeros_like(idx_f), min_d.slice(1, 0, Vr));
  // Incidence: cosine between the reversed ray (point -> position) and the point's normal.
  const torch::Tensor p = points.xy.index_select(0, safe.flatten()).view({M, Vr, 2});
  const torch::Tensor n = points.normals.index_select(0, safe.flatten()).view({M, Vr, 2});
  const torch::Tensor back = positions.unsqueeze(1) - p;
  const torch::Tensor cosi = (back * n).sum(2) / torch::clamp_min(distance, 1e-6);
  return {index, distance, torch::where(empty, torch::zeros_like(cosi), cosi.clamp(-1.0, 1.0))};
}

Visibility VisiblePointsPlain(const FloorPoints& points, const torch::Tensor& positions,
                              const RenderOptions& o) {
  const int64_t M = positions.size(0), N = points.size(), Vr = o.render_bins;
  const auto q = positions.accessor<float, 2>();
  const auto xy = points.xy.accessor<float, 2>();
  const auto nr = points.normals.accessor<float, 2>();
  torch::Tensor index = torch::full({M, Vr}, -1, torch::kLong);
  torch::Tensor distance = torch::zeros({M, Vr}), cosi = torch::zeros({M, Vr});
  auto ia = index.accessor<int64_t, 2>();
  auto da = distance.accessor<float, 2>();
  auto ca = cosi.accessor<float, 2>();
  for (int64_t m = 0; m < M; ++m) {
    for (int64_t i = 0; i < N; ++i) {
      const float dx = xy[i][0] - q[m][0], dy = xy[i][1] - q[m][1];
      const float dist = std::sqrt(dx * dx + dy * dy);
      if (dist < 1e-6f) continue;
      // The same float arithmetic as the tensor path for the bin.
      const double ang = std::atan2(static_cast<double>(dy), static_cast<double>(dx));
      const int64_t j = FineBin(ang, o);
      if (ia[m][j] >= 0 && da[m][j] <= dist) continue;
      ia[m][j] = i;
      da[m][j] = dist;
      ca[m][j] = std::clamp((-dx * nr[i][0] - dy * nr[i][1]) / dist, -1.0f, 1.0f);
    }
  }
  return {index, distance, cosi};
}

Rings RenderRings(const torch::Tensor& codebook, const Visibility& vis, const RenderOptions& o) {
  const int64_t M = vis.index.size(0), Vr = vis.index.size(1), G = o.angle_codes,
                H = o.distance_codes, C = G + H, D = codebook.size(2);
  FLOC_CHECK(codebook.size(1) == C, "codebook has G + H codes per point");
  const torch::Tensor empty = vis.index < 0;
  const torch::Tensor point = vis.index.clamp_min(0);
  // Ray length -> position among the H anchors on [0, max_distance_m].
  const torch::Tensor th = torch::clamp(vis.distance / o.max_distance_m, 0.0, 1.0) * (H - 1);
  const torch::Tensor h0 = torch::clamp(torch::floor(th), 0, H - 2).to(torch::kLong);
  const torch::Tensor wh = (th - h0.to(torch::kFloat)).unsqueeze(-1);
  // Incidence angle in [0, pi] -> position among the G anchors.
  const torch::Tensor tg = torch::acos(vis.cos_incidence.clamp(-1.0, 1.0)) / M_PI * (G - 1);
  const torch::Tensor g0 = torch::clamp(torch::floor(tg), 0, G - 2).to(torch::kLong);
  const torch::Tensor wg = (tg - g0.to(torch::kFloat)).unsqueeze(-1);
  const torch::Tensor flat = codebook.reshape({-1, D});
  auto rows = [&](const torch::Tensor& code) {
    return flat.index_select(0, (point * C + code).flatten()).view({M, Vr, D});
  };
  torch::Tensor f =
      (1 - wh) * rows(G + h0) + wh * rows(G + h0 + 1) + (1 - wg) * rows(g0) + wg * rows(g0 + 1);
  const torch::Tensor keep = (~empty).to(torch::kFloat).unsqueeze(-1);
  f = f * keep;
  const int64_t V = o.ring_bins, per = Vr / V;
  const torch::Tensor sum = f.view({M, V, per, D}).sum(2);
  const torch::Tensor count = keep.view({M, V, per}).sum(2);
  return {sum / count.clamp_min(1.0).unsqueeze(-1), count > 0};
}

Rings RotateRings(const Rings& world, const torch::Tensor& yaw) {
  const int64_t M = world.descriptors.size(0), V = world.descriptors.size(1),
                D = world.descriptors.size(2);
  // Bin k of the view reads world bin b = k + yaw V / (2 pi).
  const torch::Tensor shift = torch::remainder(yaw.to(torch::kFloat) * (V / kTwoPi), V);  // [M]
  const torch::Tensor b = torch::arange(V, torch::kFloat).unsqueeze(0) + shift.unsqueeze(1);
  const torch::Tensor b0f = torch::floor(b);
  const torch::Tensor w = (b - b0f).unsqueeze(-1);                     // [M, V, 1]
  const torch::Tensor b0 = torch::remainder(b0f.to(torch::kLong), V);  // [M, V]
  const torch::Tensor b1 = torch::remainder(b0 + 1, V);
  const torch::Tensor d0 = world.descriptors.gather(1, b0.unsqueeze(-1).expand({M, V, D}));
  const torch::Tensor d1 = world.descriptors.gather(1, b1.unsqueeze(-1).expand({M, V, D}));
  const torch::Tensor v0 = world.valid.gather(1, b0), v1 = world.valid.gather(1, b1);
  const torch::Tensor ws = w.squeeze(-1);
  const torch::Tensor valid = (v0 | (ws > 1 - 1e-6)) & (v1 | (ws < 1e-6));
  return {(1 - w) * d0 + w * d1, valid};
}

std::vector<int> ColumnBins(int columns, double f_w, int V) {
  std::vector<int> bins(static_cast<size_t>(columns));
  for (int c = 0; c < columns; ++c) {
    const double a = std::atan(((columns - 1) / 2.0 - c) / (columns * f_w));
    int k = static_cast<int>(std::lround(a / (kTwoPi / V)));
    bins[static_cast<size_t>(c)] = ((k % V) + V) % V;
  }
  return bins;
}

torch::Tensor ColumnAssignment(int columns, double f_w, int V, torch::Tensor* valid) {
  const std::vector<int> bins = ColumnBins(columns, f_w, V);
  torch::Tensor a = torch::zeros({V, columns});
  auto aa = a.accessor<float, 2>();
  for (int c = 0; c < columns; ++c) aa[bins[static_cast<size_t>(c)]][c] = 1.0f;
  const torch::Tensor count = a.sum(1, /*keepdim=*/true);
  if (valid) *valid = count.squeeze(1) > 0;
  return a / count.clamp_min(1.0);
}

torch::Tensor RingScores(const torch::Tensor& image, const torch::Tensor& image_valid,
                         const Rings& views) {
  const torch::Tensor a = torch::nn::functional::normalize(
      image, torch::nn::functional::NormalizeFuncOptions().dim(-1).eps(1e-8));
  const torch::Tensor b = torch::nn::functional::normalize(
      views.descriptors, torch::nn::functional::NormalizeFuncOptions().dim(-1).eps(1e-8));
  const torch::Tensor cosv = (a.unsqueeze(1) * b).sum(-1);  // [B, Q, V]
  const torch::Tensor m = (views.valid & image_valid.view({1, 1, -1})).to(torch::kFloat);
  return (cosv * m).sum(-1) / m.sum(-1).clamp_min(1.0);
}

}  // namespace floc::baselines::laser
