// LASER re-implementation: visibility against a plain loop and on a toy room, rotation as a
// circular shift of the ring, the persp2equir bins of a 106 deg camera, the triplet losses on
// hand-made vectors, the grid scorer against RotateRings + RingScores, and the refinement
// correction, and a killed and resumed training against an uninterrupted one. LibTorch pulls in
// glog, whose CHECK macro would shadow Catch's: Catch comes last.
#include <cmath>

#include "floc/baselines/laser/laser_model.h"
#include "floc/baselines/laser/laser_render.h"
#include "floc/baselines/laser/laser_run.h"
#include "floc/core/config.h"
#include "floc/core/file_io.h"
#include "floc/geometry/boundary.h"
#include "floc/geometry/floorplan.h"
#include "tests/testing.h"
#include "tests/train_set.h"
#undef CHECK
#include <catch2/catch.hpp>

using Catch::Matchers::Contains;
using namespace floc::baselines::laser;

namespace {

// A square room, 4 x 4 m inside walls 0.2 m thick, centred on the origin at 0.01 m/px.
floc::geometry::Floorplan Room() {
  const int n = 440;
  std::vector<uint8_t> v(n * n, 255);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c)
      if (r < 20 || c < 20 || r >= n - 20 || c >= n - 20) v[r * n + c] = 0;
  return floc::geometry::Floorplan(n, n, v, 0.01);
}

RenderOptions Small() {
  RenderOptions o;
  o.angle_codes = 4;
  o.distance_codes = 5;
  o.ring_bins = 8;
  o.render_bins = 32;
  return o;
}

}  // namespace

TEST_CASE("laser: visibility keeps the nearest point of each bin, as a plain loop does",
          "[laser]") {
  torch::manual_seed(3);
  const FloorPoints pts{
      torch::rand({300, 2}) * 8 - 4,
      torch::nn::functional::normalize(torch::randn({300, 2}),
                                       torch::nn::functional::NormalizeFuncOptions().dim(1))};
  const torch::Tensor pos = torch::rand({25, 2}) * 6 - 3;
  const RenderOptions o = Small();
  const Visibility fast = VisiblePoints(pts, pos, o), plain = VisiblePointsPlain(pts, pos, o);
  CHECK(torch::equal(fast.index, plain.index));
  CHECK(torch::allclose(fast.distance, plain.distance, 1e-5, 1e-6));
  CHECK(torch::allclose(fast.cos_incidence, plain.cos_incidence, 1e-4, 1e-5));
}

TEST_CASE("laser: on a square room the centre sees each wall's nearest face point head-on",
          "[laser]") {
  const auto fp = Room();
  const auto bp = floc::geometry::ExtractBoundaryPoints(fp, {0.1, 3});
  const FloorPoints pts = ToTensors(bp);
  RenderOptions o = Small();
  const Visibility v = VisiblePoints(pts, torch::zeros({1, 2}), o);
  // Every bin sees a wall (a closed room), at 2.0 m to 2.83 m (the inner faces at +-2.0 m).
  CHECK((v.index >= 0).all().item<bool>());
  CHECK(v.distance.min().item<float>() > 1.95f);
  CHECK(v.distance.max().item<float>() < 2.9f);
  // Fine bin 1 holds the angles [-pi / V + 2 pi / Vr, -pi / V + 4 pi / Vr) = [-11.25, 0) deg: its
  // nearest point is on the east wall at about 0 deg, seen head-on (the reversed ray along the
  // normal, which points back into the room).
  const int64_t i1 = v.index[0][1].item<int64_t>();
  CHECK(pts.xy[i1][0].item<float>() == Approx(1.995).margin(0.01));
  CHECK(v.distance[0][1].item<float>() == Approx(2.0).margin(0.02));
  CHECK(v.cos_incidence[0][1].item<float>() > 0.99f);
  // A position 1 m east of the centre sees that wall 1 m away.
  const Visibility w = VisiblePoints(pts, torch::tensor({{1.0f, 0.0f}}), o);
  CHECK(w.distance[0][1].item<float>() == Approx(1.0).margin(0.02));
}

TEST_CASE("laser: rotating the floor about the position shifts the ring by whole bins", "[laser]") {
  torch::manual_seed(5);
  const RenderOptions o = Small();  // V = 8, Vr = 32
  const int64_t N = 200, C = o.angle_codes + o.distance_codes, D = 6;
  const FloorPoints pts{
      torch::rand({N, 2}) * 8 - 4,
      torch::nn::functional::normalize(torch::randn({N, 2}),
                                       torch::nn::functional::NormalizeFuncOptions().dim(1))};
  const torch::Tensor code = torch::randn({N, C, D});
  const torch::Tensor at = torch::zeros({1, 2});
  const Rings base = RenderRings(code, VisiblePoints(pts, at, o), o);
  for (int k : {1, 3}) {
    const double a = 2 * M_PI * k / o.ring_bins;
    const Rings turned = RenderRings(code, VisiblePoints(Rotate(pts, a), at, o), o);
    // World bin b + k of the turned floor is bin b of the original.
    CHECK(torch::allclose(turned.descriptors.roll(-k, 1), base.descriptors, 1e-4, 1e-5));
    CHECK(torch::equal(turned.valid.roll(-k, 1), base.valid));
    // The view at yaw a of the turned floor is the view at yaw 0 of the original.
    const Rings view = RotateRings(turned, torch::tensor({static_cast<float>(a)}));
    CHECK(torch::allclose(view.descriptors, base.descriptors, 1e-4, 1e-5));
  }
  // Half a bin interpolates the two neighbours.
  const Rings half = RotateRings(base, torch::tensor({static_cast<float>(M_PI / o.ring_bins)}));
  CHECK(torch::allclose(half.descriptors[0][2],
                        (base.descriptors[0][2] + base.descriptors[0][3]) / 2, 1e-4, 1e-5));
}

TEST_CASE("laser: persp2equir puts a 106 deg camera's columns into the 5 bins it spans",
          "[laser]") {
  // F_W 0.375 (synth_f / g and Gibson): half FOV 53 deg; ResNet layer4 of 160 px: 5 columns.
  CHECK(ColumnBins(5, 0.375, 16) == std::vector<int>{2, 1, 0, 15, 14});
  torch::Tensor valid;
  const torch::Tensor a = ColumnAssignment(40, 0.375, 16, &valid);
  // 40 columns span bins -2..2 (53 deg < 2.5 bins of 22.5 deg), each used row averaging.
  CHECK(valid.sum().item<int64_t>() == 5);
  CHECK(valid[0].item<bool>());
  CHECK_FALSE(valid[8].item<bool>());
  CHECK(torch::allclose(a.sum(1).masked_select(valid), torch::ones({5})));
}

TEST_CASE("laser: triplet losses on hand-made rings", "[laser]") {
  // One image, two bins in view of V = 4, D = 2.
  const torch::Tensor iv = torch::tensor({true, true, false, false});
  const torch::Tensor img =
      torch::tensor({{1.0f, 0.0f}, {0.0f, 1.0f}, {0.f, 0.f}, {0.f, 0.f}}).view({1, 4, 2});
  const Rings pos{img.clone(), torch::ones({1, 4}, torch::kBool)};
  // Negative: bin 0 orthogonal to the image (d = 1), bin 1 equal (d = 0).
  const torch::Tensor nd =
      torch::tensor({{0.0f, 1.0f}, {0.0f, 1.0f}, {1.f, 0.f}, {1.f, 0.f}}).view({1, 1, 4, 2});
  const Rings neg{nd, torch::ones({1, 1, 4}, torch::kBool)};
  const TripletTerms t = TripletLosses(img, iv, pos, neg, 0.5);
  // Per bin: d(a, p) = 0; bin 0: relu(0 - 1 + 0.5) = 0; bin 1: relu(0 - 0 + 0.5) = 0.5; mean 0.25.
  CHECK(t.per_bin.item<float>() == Approx(0.25));
  // Averaged: a = p = (1, 1) / sqrt 2, n = (0, 1): d(a, n) = 1 - 1 / sqrt 2.
  CHECK(t.averaged.item<float>() == Approx(0.5 - (1 - 1 / std::sqrt(2.0))));
  // A negative equal to the positive costs the margin.
  const TripletTerms same = TripletLosses(img, iv, pos, {img.unsqueeze(1), neg.valid}, 0.5);
  CHECK(same.per_bin.item<float>() == Approx(0.5));
}

namespace {

// The scorer against its plain definition: rotate every grid ring by each yaw (RotateRings) and
// score it (RingScores).
void CheckScoreGrid(int64_t M, int64_t V, int64_t D, int64_t O, const torch::Tensor& image_valid,
                    double grid_valid_fraction) {
  SceneRings s;
  s.grid.descriptors = torch::nn::functional::normalize(
      torch::randn({M, V, D}), torch::nn::functional::NormalizeFuncOptions().dim(-1));
  s.grid.valid = torch::rand({M, V}) < grid_valid_fraction;
  s.grid.descriptors = s.grid.descriptors * s.grid.valid.unsqueeze(-1).to(torch::kFloat);
  s.cross = (s.grid.descriptors * s.grid.descriptors.roll(-1, 1)).sum(-1);
  ImageRing img;
  img.valid = image_valid;
  img.ring = torch::nn::functional::normalize(
                 torch::randn({V, D}), torch::nn::functional::NormalizeFuncOptions().dim(-1)) *
             img.valid.unsqueeze(-1).to(torch::kFloat);
  const torch::Tensor fast = ScoreGrid(s, img, static_cast<int>(O));
  REQUIRE(fast.sizes() == torch::IntArrayRef({M, O}));
  for (int64_t o = 0; o < O; ++o) {
    const Rings view = RotateRings(s.grid, torch::full({M}, 2 * M_PI * o / O));
    const torch::Tensor plain = RingScores(img.ring.unsqueeze(0).expand({M, V, D}), img.valid,
                                           {view.descriptors.unsqueeze(1), view.valid.unsqueeze(1)})
                                    .squeeze(1);
    INFO("orientation " << o);
    CHECK(torch::allclose(fast.select(1, o), plain, 1e-4, 1e-5));
  }
}

}  // namespace

TEST_CASE("laser: the grid scorer at the bench's shape equals rotating and scoring", "[laser]") {
  torch::manual_seed(12);
  // 64 ring bins, 36 yaws (V / O not an integer: every yaw interpolates), a 16-bin field of view
  // that wraps past bin 0, a third of the grid bins invalid; several thread blocks of cells.
  const int64_t V = 64;
  torch::Tensor valid = torch::zeros({V}, torch::kBool);
  for (int64_t b = 56; b < 72; ++b) valid[b % V] = true;
  CheckScoreGrid(300, V, 16, 36, valid, 0.67);
}

TEST_CASE("laser: the grid scorer equals rotating every ring and scoring it", "[laser]") {
  torch::manual_seed(11);
  CheckScoreGrid(30, 8, 5, 12, torch::tensor({true, true, false, false, false, false, true, false}),
                 0.8);
}

TEST_CASE("laser: a correction applied in the hypothesis' frame reaches the truth", "[laser]") {
  const torch::Tensor hyp = torch::tensor({{1.0f, 2.0f, static_cast<float>(M_PI / 2)}});
  // The truth 0.5 m ahead and 0.2 m to the left, turned by 0.1 rad.
  const torch::Tensor delta = torch::tensor({{0.5f, 0.2f, 0.1f}});
  const torch::Tensor p = ApplyCorrection(hyp, delta);
  CHECK(p[0][0].item<float>() == Approx(0.8));
  CHECK(p[0][1].item<float>() == Approx(2.5));
  CHECK(p[0][2].item<float>() == Approx(M_PI / 2 + 0.1));
  CHECK(RefineLoss(delta.unsqueeze(0), delta.unsqueeze(0)).item<float>() == Approx(0.0));
  // Translation squared plus absolute wrapped yaw: (0.3^2 + 0) + |2 pi - 0.1 wrapped| = 0.09 + 0.1.
  const torch::Tensor off =
      torch::tensor({{{0.8f, 0.2f, static_cast<float>(0.1 + 2 * M_PI - 0.1)}}});
  CHECK(RefineLoss(off, delta.unsqueeze(0)).item<float>() == Approx(0.09 + 0.1).margin(1e-5));
}

TEST_CASE("laser: the networks give codebooks, rings and corrections of the right shapes",
          "[laser]") {
  LaserOptions o;
  o.render = Small();
  o.descriptor_dim = 16;
  o.point_width = 32;
  LaserNet net(o);
  const auto bp = floc::geometry::ExtractBoundaryPoints(Room(), {0.1, 3});
  const FloorPoints pts = ToTensors(bp);
  const torch::Tensor code = net->pointnet(PointFeatures(pts));
  CHECK(code.sizes() == torch::IntArrayRef({pts.size(), 9, 16}));
  torch::Tensor valid;
  const int64_t w = net->image->OutputColumns(160, 120);
  CHECK(w == 5);
  const torch::Tensor a = ColumnAssignment(static_cast<int>(w), 0.375, 8, &valid);
  const torch::Tensor ring = net->image(torch::randn({2, 3, 120, 160}), a);
  CHECK(ring.sizes() == torch::IntArrayRef({2, 8, 16}));
  // Bins outside the field of view are zero.
  CHECK(ring.index_select(1, torch::nonzero(~valid).flatten()).abs().max().item<float>() == 0.0f);
  const Rings world =
      RenderRings(code, VisiblePoints(pts, torch::zeros({2, 2}), o.render), o.render);
  const torch::Tensor d = net->refiner(ring, valid, world.descriptors);
  CHECK(d.sizes() == torch::IntArrayRef({2, 3}));
}

TEST_CASE("laser: a killed and resumed training ends with the weights of an uninterrupted run",
          "[laser]") {
  const std::string cfg = floc::testing::TempDir("laser_cfg") + "/laser.yaml";
  floc::WriteFileAtomic(
      cfg, "dataset: {path: " + floc::testing::TinyTrainSet() +
               ", max_train_images: 8, max_val_images: 4}\n"
               "images: {width: 160, height: 120}\n"
               "model: {descriptor_dim: 8, ring_bins: 8, render_bins: 32, point_width: 16, "
               "max_points: 128, trunk: {depth: 18, last_layer: 2}}\n"
               "train: {epochs: 3, floors_per_batch: 2, images_per_floor: 2, negatives: 6, "
               "refine_poses: 2, seed: 3, log_every: 100}\n");
  const LaserRunOptions full = LoadLaserRunOptions(floc::ConfigNode::LoadFile(cfg, {}));
  LaserRunOptions first = full;
  first.epochs = 1;  // "killed" after its first epoch: only its checkpoint is there
  const std::string a = floc::testing::TempDir("laser_a"), b = floc::testing::TempDir("laser_b");
  const floc::RunSummary sa = TrainLaser(full, a, "cfg", false);
  TrainLaser(first, b, "cfg", false);
  const floc::RunSummary sb = TrainLaser(full, b, "cfg", true);
  CHECK(sb.epochs_run == 3);
  CHECK(sb.extra.at("steps") == sa.extra.at("steps"));
  CHECK(sb.best_epoch == sa.best_epoch);
  CHECK(sb.best_val_loss == sa.best_val_loss);
  CHECK(sb.extra.at("last_val_rank1") == sa.extra.at("last_val_rank1"));
  int compared = 0;
  CHECK(floc::testing::MaxWeightDifference(a + "/last.pt", b + "/last.pt", &compared) == 0.0);
  CHECK(compared > 10);
  // The same losses epoch by epoch (the last three columns are timings).
  CHECK(floc::testing::MetricsWithoutTimings(a + "/metrics.csv", 3) ==
        floc::testing::MetricsWithoutTimings(b + "/metrics.csv", 3));
  REQUIRE_THROWS_WITH(TrainLaser(full, a, "cfg", false), Contains("holds a run already"));
}
