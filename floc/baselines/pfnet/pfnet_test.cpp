// PF-net re-implementation: the map patch geometry on a toy map, the locally connected layer
// against a plain loop, soft resampling, the transition against geometry::RelativePose, the
// loss on hand-computed states, and a killed and resumed training against an uninterrupted one.
// LibTorch pulls in glog, whose CHECK macro would shadow Catch's: Catch comes last.
#include <ATen/CPUGeneratorImpl.h>

#include <cmath>

#include "floc/baselines/pfnet/pfnet_filter.h"
#include "floc/baselines/pfnet/pfnet_model.h"
#include "floc/baselines/pfnet/pfnet_run.h"
#include "floc/core/config.h"
#include "floc/core/file_io.h"
#include "floc/data/text_io.h"
#include "floc/geometry/floorplan.h"
#include "floc/geometry/pose.h"
#include "tests/testing.h"
#include "tests/train_set.h"
#undef CHECK
#include <catch2/catch.hpp>

using Catch::Matchers::Contains;
using namespace floc::baselines::pfnet;

namespace {

// 4 x 4 m at 0.01 m/px (origin at the centre), walls on the border and an L: a vertical wall at
// x = 1.5 m (all rows) and a horizontal one at y = 1.0 m for x < 1.5 m.
floc::geometry::Floorplan LMap() {
  const int n = 400;
  std::vector<uint8_t> v(n * n, 255);
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      const bool border = r == 0 || c == 0 || r == n - 1 || c == n - 1;
      if (border || c == 350 || (r == 300 && c < 350)) v[r * n + c] = 0;
    }
  }
  return floc::geometry::Floorplan(n, n, v, 0.01);
}

float At(const torch::Tensor& patch, int r, int c) { return patch[0][0][r][c].item<float>(); }

namespace F = torch::nn::functional;

torch::Tensor PlainConvs(torch::nn::ModuleList& convs, const torch::Tensor& x) {
  std::vector<torch::Tensor> outs;
  for (const auto& c : *convs) outs.push_back(c->as<torch::nn::Conv2d>()->forward(x));
  return torch::cat(outs, 1);
}

// TensorFlow's layer_norm written out: statistics over C x H x W, then scale and offset.
torch::Tensor PlainLayerNorm(const torch::Tensor& x, const torch::Tensor& g,
                             const torch::Tensor& b) {
  const torch::Tensor n =
      F::layer_norm(x, F::LayerNormFuncOptions({x.size(1), x.size(2), x.size(3)}).eps(1e-5));
  return n * g.view({1, -1, 1, 1}) + b.view({1, -1, 1, 1});
}

torch::Tensor PlainPool(const torch::Tensor& x, int k, int s) {
  return F::max_pool2d(x, F::MaxPool2dFuncOptions(k).stride(s).padding(k / 2));
}

// The two CNNs of BASELINES.md section 3 in their plain form, against which the model's
// (fused layer norm, channels-last pooling, merged second map convolution) is checked.
torch::Tensor PlainMapFeatures(PfNetObservationModel& m, const torch::Tensor& local) {
  torch::Tensor x =
      torch::relu(PlainLayerNorm(PlainConvs(m->map_convs, local), m->map_gamma, m->map_beta));
  return torch::relu(PlainConvs(m->map_convs2, PlainPool(x, 3, 2)));
}

torch::Tensor PlainImageFeatures(PfNetObservationModel& m, const torch::Tensor& images) {
  torch::Tensor x = PlainPool(PlainConvs(m->obs_convs, images), 3, 2);
  x = torch::relu(PlainLayerNorm(x, m->obs_gamma, m->obs_beta));
  return torch::relu(PlainPool(m->obs_conv2->forward(x), 3, 2));
}

// Layer-norm parameters away from their initial ones and 0, some negative.
void RandomizeNorms(PfNetObservationModel& m) {
  torch::NoGradGuard ng;
  for (torch::Tensor* t : {&m->map_gamma, &m->map_beta, &m->obs_gamma, &m->obs_beta})
    t->uniform_(-1.5, 1.5);
}

}  // namespace

TEST_CASE("pfnet: the map patch at a pose shows the L-shaped walls ahead, left and right",
          "[pfnet]") {
  const CoarseMap map = MakeCoarseMap(LMap(), 0.16);
  REQUIRE(map.factor == 16);
  REQUIRE(map.map.sizes() == torch::IntArrayRef({1, 1, 25, 25}));
  // Any wall pixel makes its 0.16 m cell a wall (0); free cells are 2.
  CHECK(map.map[0][0][10][10].item<float>() == 2.0f);
  CHECK(map.map[0][0][10][21].item<float>() == 0.0f);  // x = 1.5 m lies in cell 21
  CHECK(map.map[0][0][18][10].item<float>() == 0.0f);  // y = 1.0 m lies in cell 18
  CHECK(map.map[0][0][18][23].item<float>() == 2.0f);  // the horizontal wall stops at x = 1.5

  // Patch row r is (28 - r - 0.5) cells ahead, column c (c + 0.5 - 14) cells to the right;
  // a cell is 0.16 m. Bilinear samples half a cell from a wall read 1.
  SECTION("facing +x: the vertical wall 1.44 m ahead, the horizontal one 0.96 m to the left") {
    const torch::Tensor p = LocalMaps(map, torch::tensor({{0.f, 0.f, 0.f}}), 28);
    REQUIRE(p.sizes() == torch::IntArrayRef({1, 1, 28, 28}));
    CHECK(At(p, 22, 13) == Approx(2.0).margin(1e-4));  // 0.88 m ahead: free
    CHECK(std::min(At(p, 18, 13), At(p, 19, 13)) <= 1.0f + 1e-4f);
    CHECK(std::min(At(p, 22, 7), At(p, 22, 8)) <= 1.0f + 1e-4f);  // left: y = +0.96
    CHECK(At(p, 22, 20) == Approx(2.0).margin(1e-4));             // right: y = -1.04, free
    CHECK(At(p, 2, 13) == Approx(0.0).margin(1e-4));  // 4.1 m ahead: outside the map, a wall
  }
  SECTION("facing +y: the horizontal wall 0.96 m ahead, the vertical one 1.44 m to the right") {
    const torch::Tensor p = LocalMaps(map, torch::tensor({{0.f, 0.f, float(M_PI / 2)}}), 28);
    CHECK(std::min(At(p, 21, 13), At(p, 22, 13)) <= 1.0f + 1e-4f);
    CHECK(At(p, 25, 13) == Approx(2.0).margin(1e-4));               // 0.4 m ahead: free
    CHECK(std::min(At(p, 25, 22), At(p, 25, 23)) <= 1.0f + 1e-4f);  // right: x = +1.44
    CHECK(At(p, 25, 5) == Approx(2.0).margin(1e-4));                // left: x = -1.36, free
  }
  SECTION("a map cell that is not a whole number of pixels is refused") {
    CHECK_THROWS_WITH(MakeCoarseMap(LMap(), 0.155),
                      Catch::Contains("not a whole number of map pixels"));
  }
}

TEST_CASE("pfnet: the locally connected layer equals a plain loop, and splits by channels",
          "[pfnet]") {
  torch::manual_seed(1);
  const int N = 2, C = 3, O = 2, k = 3, H = 4, W = 5, p = k / 2;
  LocallyConnected2d lc(C, O, k, H, W);
  const torch::Tensor x = torch::randn({N, C, H, W});
  const torch::Tensor y = lc->forward(x);
  REQUIRE(y.sizes() == torch::IntArrayRef({N, O, H, W}));
  auto xa = x.accessor<float, 4>();
  auto wa = lc->weight.accessor<float, 3>();
  auto ba = lc->bias.accessor<float, 2>();
  double worst = 0;
  for (int n = 0; n < N; ++n) {
    for (int o = 0; o < O; ++o) {
      for (int h = 0; h < H; ++h) {
        for (int w = 0; w < W; ++w) {
          double sum = ba[h * W + w][o];
          for (int c = 0; c < C; ++c) {
            for (int i = 0; i < k; ++i) {
              for (int j = 0; j < k; ++j) {
                const int hh = h + i - p, ww = w + j - p;
                if (hh < 0 || ww < 0 || hh >= H || ww >= W) continue;  // zero padding
                sum += xa[n][c][hh][ww] * wa[h * W + w][c * k * k + i * k + j][o];
              }
            }
          }
          worst = std::max(worst, std::abs(sum - y[n][o][h][w].item<double>()));
        }
      }
    }
  }
  CHECK(worst < 1e-5);
  // By linearity: channel blocks computed apart and summed with the bias.
  const torch::Tensor split =
      lc->Partial(x.narrow(1, 0, 1), 0) + lc->Partial(x.narrow(1, 1, 2), 1) + lc->BiasMap();
  CHECK((split - y).abs().max().item<double>() < 1e-5);
  // The evaluation's position-major form of the same blocks: [H * W, N, Cout].
  torch::NoGradGuard ng;
  for (const auto& [first, count] : {std::pair{0, 1}, std::pair{1, 2}, std::pair{0, 3}}) {
    const torch::Tensor part = lc->Partial(x.narrow(1, first, count), first);
    const torch::Tensor by_position =
        lc->PartialByPosition(x.narrow(1, first, count), lc->WeightByOffset(first, count));
    REQUIRE(by_position.sizes() == torch::IntArrayRef({H * W, N, O}));
    CHECK((by_position.permute({1, 2, 0}).reshape(part.sizes()) - part).abs().max().item<double>() <
          1e-5);
  }
  // The kernel's fixed-size path (8 outputs, PF-net's joint layers), with a 5 x 5 window.
  LocallyConnected2d lc8(4, 8, 5, 6, 7);
  const torch::Tensor x8 = torch::randn({3, 4, 6, 7});
  const torch::Tensor part8 = lc8->Partial(x8.narrow(1, 1, 3), 1);
  const torch::Tensor by_position8 =
      lc8->PartialByPosition(x8.narrow(1, 1, 3), lc8->WeightByOffset(1, 3));
  CHECK(
      (by_position8.permute({1, 2, 0}).reshape(part8.sizes()) - part8).abs().max().item<double>() <
      1e-5);
}

TEST_CASE(
    "pfnet: the observation model scores each particle, and its split joint layers equal "
    "the layers on the concatenation",
    "[pfnet]") {
  torch::manual_seed(2);
  PfNetObservationModel m;
  RandomizeNorms(m);
  const CoarseMap map = MakeCoarseMap(LMap(), 0.16);
  const int B = 2, K = 3;
  const torch::Tensor images = torch::rand({B, 3, 56, 56}) * 2 - 1;
  const torch::Tensor particles = torch::rand({B * K, 3}) - 0.5;
  const torch::Tensor local = LocalMaps(map, particles, 28);
  const torch::Tensor feat = m->ImageFeatures(images);
  REQUIRE(feat.sizes() == torch::IntArrayRef({B, 16, 14, 14}));
  const torch::Tensor lik = m->forward(feat, local, K);
  REQUIRE(lik.sizes() == torch::IntArrayRef({B, K}));
  // The plain form: the observation features copied to every particle, one concatenation.
  const torch::Tensor obs =
      feat.unsqueeze(1).expand({B, K, 16, 14, 14}).reshape({B * K, 16, 14, 14});
  CHECK((PlainImageFeatures(m, images) - feat).abs().max().item<double>() < 1e-5);
  const torch::Tensor map_feat = PlainMapFeatures(m, local);
  CHECK((m->MapFeatures(local) - map_feat).abs().max().item<double>() < 1e-5);
  const torch::Tensor joint = torch::cat({map_feat, obs}, 1);
  torch::Tensor x =
      torch::relu(torch::cat({m->joint3->forward(joint), m->joint5->forward(joint)}, 1));
  x = torch::nn::functional::max_pool2d(
      x, torch::nn::functional::MaxPool2dFuncOptions(3).stride(3).padding(1));
  const torch::Tensor plain = m->score->forward(x.flatten(1)).view({B, K});
  CHECK((plain - lik).abs().max().item<double>() < 1e-4);
  // Gradients reach both branches.
  lik.sum().backward();
  CHECK(m->joint5->weight.grad().abs().sum().item<double>() > 0);
  CHECK(m->obs_conv2->weight.grad().abs().sum().item<double>() > 0);
}

TEST_CASE(
    "pfnet: without autograd the particles are scored in chunks and the joint layers by "
    "position, with the same scores",
    "[pfnet]") {
  torch::manual_seed(8);
  PfNetObservationModel m;
  RandomizeNorms(m);
  const CoarseMap map = MakeCoarseMap(LMap(), 0.16);
  const int B = 2, K = 70;  // 140 particles: three chunks of at most 64
  const torch::Tensor feat = m->ImageFeatures(torch::rand({B, 3, 56, 56}) * 2 - 1).detach();
  const torch::Tensor local = LocalMaps(map, torch::rand({B * K, 3}) - 0.5, 28);
  const torch::Tensor whole = m->forward(feat, local, K).detach();  // autograd on: one pass
  torch::NoGradGuard ng;
  const torch::Tensor chunked = m->forward(feat, local, K);
  REQUIRE(chunked.sizes() == torch::IntArrayRef({B, K}));
  CHECK((whole - chunked).abs().max().item<double>() < 1e-5);
}

TEST_CASE("pfnet: soft resampling: alpha 1 leaves uniform weights, alpha 0 keeps the weights",
          "[pfnet]") {
  auto gen = at::make_generator<at::CPUGeneratorImpl>(7);
  const torch::Tensor particles = torch::arange(12, torch::kFloat).reshape({1, 4, 3});
  SECTION("alpha = 1: a particle of weight ~1 is drawn K times, weights uniform") {
    const ParticleState s{particles, torch::tensor({{-30.f, 0.f, -30.f, -30.f}})};
    const ParticleState r = SoftResample(s, 1.0, gen);
    CHECK(torch::allclose(r.log_weights.exp(), torch::full({1, 4}, 0.25f), 1e-6, 1e-6));
    for (int k = 0; k < 4; ++k) CHECK(r.particles[0][k][0].item<float>() == 3.0f);
  }
  SECTION("alpha = 0: drawn uniformly, each keeps its weight (renormalized)") {
    const torch::Tensor w = torch::tensor({{0.1f, 0.2f, 0.3f, 0.4f}});
    const ParticleState r = SoftResample({particles, w.log()}, 0.0, gen);
    const torch::Tensor drawn = r.particles.index({0, torch::indexing::Slice(), 0}) / 3;  // index
    const torch::Tensor expect = w[0].index({drawn.to(torch::kLong)});
    CHECK(torch::allclose(r.log_weights.exp()[0], expect / expect.sum(), 1e-5, 1e-6));
  }
  CHECK_THROWS(SoftResample({particles, torch::zeros({1, 4})}, 1.5));
}

TEST_CASE("pfnet: the transition applies odometry in the robot frame", "[pfnet]") {
  // Without noise, a particle at `a` moved by RelativePose(a, b) lands on b.
  const floc::geometry::Pose2 a{1.0, 2.0, 0.3}, b{0.4, 2.9, -2.8};
  const floc::geometry::Pose2 rel = floc::geometry::RelativePose(a, b);
  const torch::Tensor p = torch::tensor({a.x_m, a.y_m, a.yaw_rad}, torch::kDouble).view({1, 1, 3});
  const torch::Tensor odom =
      torch::tensor({rel.x_m, rel.y_m, rel.yaw_rad}, torch::kDouble).view({1, 3});
  const torch::Tensor q = Transition(p, odom, 0.0, 0.0);
  CHECK(q[0][0][0].item<double>() == Approx(b.x_m).margin(1e-9));
  CHECK(q[0][0][1].item<double>() == Approx(b.y_m).margin(1e-9));
  CHECK(q[0][0][2].item<double>() == Approx(b.yaw_rad).margin(1e-9));
  // With noise, the spread is the configured one (in the robot frame).
  auto gen = at::make_generator<at::CPUGeneratorImpl>(3);
  const torch::Tensor many = torch::zeros({1, 20000, 3});
  const torch::Tensor moved = Transition(many, torch::zeros({1, 3}), 0.04, 0.1, gen);
  CHECK(moved.index({0, torch::indexing::Slice(), 0}).std().item<double>() ==
        Approx(0.04).epsilon(0.03));
  CHECK(moved.index({0, torch::indexing::Slice(), 2}).std().item<double>() ==
        Approx(0.1).epsilon(0.03));
}

TEST_CASE("pfnet: the loss of hand-computed states, with a wrapped yaw error", "[pfnet]") {
  // Step 1: particles (0, 0, 0.1) and (2, 0, -0.3) with weights 0.25 / 0.75, truth (1, 1, 0):
  // mean xy (1.5, 0), |.|^2 = 1.25; yaw errors 0.1, -0.3 -> mean -0.2, squared 0.04.
  // Step 2: one particle at the truth's position, yaw 3.1 against truth -3.1: the error wraps
  // to 6.2 - 2 pi.
  const torch::Tensor particles =
      torch::tensor({0.0, 0.0, 0.1, 2.0, 0.0, -0.3, 5.0, 5.0, 3.1, 5.0, 5.0, 3.1}, torch::kDouble)
          .view({2, 1, 2, 3});
  const torch::Tensor log_w =
      torch::tensor({0.25, 0.75, 0.5, 0.5}, torch::kDouble).log().view({2, 1, 2});
  const torch::Tensor truth =
      torch::tensor({1.0, 1.0, 0.0, 5.0, 5.0, -3.1}, torch::kDouble).view({2, 1, 3});
  const PfNetLoss l = ComputePfNetLoss(particles, log_w, truth);
  const double wrapped = 6.2 - 2 * M_PI;
  CHECK(l.position.item<double>() == Approx((1.25 + 0.0) / 2).margin(1e-12));
  CHECK(l.orientation.item<double>() == Approx((0.04 + wrapped * wrapped) / 2).margin(1e-12));
  CHECK(l.total.item<double>() ==
        Approx(l.position.item<double>() + 0.36 * l.orientation.item<double>()).margin(1e-12));
  // The estimate: weighted mean position and circular-mean yaw.
  const torch::Tensor e = EstimatePose({particles[1], log_w[1]});
  CHECK(e[0][0].item<double>() == Approx(5.0));
  CHECK(e[0][2].item<double>() == Approx(3.1).margin(1e-9));
}

TEST_CASE("pfnet: tracking initialization spreads K particles around the truth", "[pfnet]") {
  auto gen = at::make_generator<at::CPUGeneratorImpl>(5);
  const ParticleState s = TrackingInit(torch::tensor({{1.0f, -1.0f, 3.0f}}), 5000, 0.3, 0.5, gen);
  REQUIRE(s.particles.sizes() == torch::IntArrayRef({1, 5000, 3}));
  CHECK(s.particles.index({0, torch::indexing::Slice(), 0}).mean().item<double>() ==
        Approx(1.0).margin(0.02));
  CHECK(s.particles.index({0, torch::indexing::Slice(), 1}).std().item<double>() ==
        Approx(0.3).epsilon(0.05));
  CHECK(s.particles.index({0, torch::indexing::Slice(), 2}).max().item<double>() < M_PI);
  CHECK(torch::allclose(s.log_weights.exp().sum(-1), torch::ones({1}), 1e-5, 1e-5));
}

TEST_CASE("pfnet: with uniform weights the loss is the tracking spread over K", "[pfnet]") {
  // The level that training reports as val_loss_uniform: the weighted mean of K particles drawn
  // around the truth with uniform weights misses it by 2 std_m^2 / K (m^2) in expectation, and
  // its yaw by std_rad^2 / K (rad^2).
  auto gen = at::make_generator<at::CPUGeneratorImpl>(9);
  const int64_t B = 4000, K = 30;
  const double std_m = 0.3, std_rad = 30 * M_PI / 180;
  torch::Tensor truth = torch::zeros({B, 3});
  truth.index_put_({torch::indexing::Slice(), 2}, 1.0);
  const ParticleState s = TrackingInit(truth, K, std_m, std_rad, gen);
  const PfNetLoss l =
      ComputePfNetLoss(s.particles.unsqueeze(0), s.log_weights.unsqueeze(0), truth.unsqueeze(0));
  CHECK(l.position.item<double>() == Approx(2 * std_m * std_m / K).epsilon(0.05));
  CHECK(l.orientation.item<double>() == Approx(std_rad * std_rad / K).epsilon(0.05));
  CHECK(l.total.item<double>() ==
        Approx(l.position.item<double>() + 0.36 * l.orientation.item<double>()));
}

TEST_CASE("pfnet: a killed and resumed training ends with the weights of an uninterrupted run",
          "[pfnet]") {
  const std::string cfg = floc::testing::TempDir("pfnet_cfg") + "/pfnet.yaml";
  floc::WriteFileAtomic(cfg, "dataset: {path: " + floc::testing::TinyTrainSet() +
                                 ", max_train_chunks: 4, max_val_chunks: 2}\n"
                                 "train: {epochs: 3, batch_size: 2, particles: 8, lr: 0.001, "
                                 "lr_decay_epochs: 1, seed: 3, log_every: 100}\n");
  const PfNetRunOptions full = LoadPfNetRunOptions(floc::ConfigNode::LoadFile(cfg, {}));
  PfNetRunOptions first = full;
  first.epochs = 1;  // "killed" after its first epoch: only its checkpoint is there
  const std::string a = floc::testing::TempDir("pfnet_a"), b = floc::testing::TempDir("pfnet_b");
  const floc::RunSummary sa = TrainPfNet(full, a, "cfg", false);
  TrainPfNet(first, b, "cfg", false);
  const floc::RunSummary sb = TrainPfNet(full, b, "cfg", true);
  CHECK(sb.epochs_run == 3);
  CHECK(sb.best_epoch == sa.best_epoch);
  CHECK(sb.best_val_loss == sa.best_val_loss);
  CHECK(sb.last_val_loss == sa.last_val_loss);
  // The images-ignored level: the same fixed validation draws every epoch, so one value.
  const double uniform = sa.extra.at("val_loss_uniform").get<double>();
  CHECK(std::isfinite(uniform));
  CHECK(sb.extra.at("val_loss_uniform").get<double>() == uniform);
  const floc::data::CsvRows log = floc::data::ReadCsv(a + "/metrics.csv");
  const int col = floc::data::CsvColumn(log, "val_loss_uniform", a);
  REQUIRE(log.rows.size() == 3);
  for (const auto& [line, fields] : log.rows)
    CHECK(std::stod(fields[static_cast<size_t>(col)]) == Approx(uniform));
  int compared = 0;
  CHECK(floc::testing::MaxWeightDifference(a + "/last.pt", b + "/last.pt", &compared) == 0.0);
  CHECK(compared > 10);
  // The same losses epoch by epoch (the last column is the wall time).
  CHECK(floc::testing::MetricsWithoutTimings(a + "/metrics.csv", 1) ==
        floc::testing::MetricsWithoutTimings(b + "/metrics.csv", 1));
  REQUIRE_THROWS_WITH(TrainPfNet(full, a, "cfg", false), Contains("holds a run already"));
  REQUIRE_THROWS_WITH(TrainPfNet(full, floc::testing::TempDir("pfnet_c"), "cfg", true),
                      Contains("nothing to resume"));
}
