#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <numeric>
#include <random>

#include "filters/histogram_filter.h"
#include "filters/likelihood.h"
#include "filters/localizer.h"
#include "filters/mcl.h"
#include "filters/packet_span.h"
#include "floc/core/error.h"

using namespace floc::filters;
using floc::geometry::Pose2;

namespace {

std::vector<float> RandomVolume(int rows, int cols, int O, uint64_t seed, float lo, float hi) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  std::vector<float> v(static_cast<size_t>(rows) * cols * O);
  for (auto& x : v) x = u(rng);
  return v;
}

double MaxRel(const std::vector<float>& a, const std::vector<float>& b, double floor) {
  double w = 0;
  for (size_t i = 0; i < a.size(); ++i)
    w = std::max(w, std::fabs(a[i] - b[i]) / (std::fabs(b[i]) + floor));
  return w;
}

}  // namespace

TEST_CASE("likelihood: fast path equals plain loops (O = 36 and a generic O)", "[likelihood]") {
  for (int O : {36, 24}) {
    for (int V : {11, 7}) {
      INFO("O " << O << " V " << V);
      const auto desdf = RandomVolume(13, 17, O, 5 + O + V, 0.1f, 10.f);
      const auto rays = RandomVolume(1, 1, V, 99, 0.2f, 6.f);
      LikelihoodVolume fast, plain;
      ComputeLikelihood(desdf.data(), 13, 17, O, rays.data(), V, {}, &fast);
      ComputeLikelihoodPlain(desdf.data(), 13, 17, O, rays.data(), V, 40.0, &plain);
      CHECK(MaxRel(fast.prob, plain.prob, 1e-30) < 1e-5);
      CHECK(fast.argmax_o == plain.argmax_o);
    }
  }
}

// The packet spans against plain loops at lengths that end on every tail of the packet chain
// (16 / 8 / 4 lanes and scalars), with ties and a maximum in the tail.
template <int N>
void CheckSpan() {
  INFO("N " << N);
  auto x = RandomVolume(1, 1, N + 12, 40 + N, -2.f, 2.f);
  const auto w = RandomVolume(1, 1, N, 80 + N, 0.f, 1.f);
  for (int i = 0; i < N; i += 3) x[i] = std::round(x[i]);  // ties
  simd::Regs<simd::Packet, N> acc;
  acc.Zero();
  acc.Fma(w.data(), x.data());
  acc.Fma(0.5f, x.data() + 1);
  acc.AbsDiffAdd(x.data() + 2, 0.25f);
  std::vector<float> got(N), sum(N, 1.f);
  acc.Store(got.data());
  simd::Span<N>::Add(sum.data(), x.data());
  for (int i = 0; i < N; ++i) {
    const float want = ((0.f + w[i] * x[i]) + 0.5f * x[i + 1]) + std::fabs(x[i + 2] - 0.25f);
    CHECK(got[i] == Approx(want).margin(1e-6));
    CHECK(sum[i] == 1.f + x[i]);
  }
  for (int shift : {0, 5}) {
    std::vector<float> v(x.begin() + shift, x.begin() + shift + N);
    if (shift == 5) v[N - 1] = 9.f;  // the maximum in the last lane
    const float m = *std::max_element(v.begin(), v.end());
    const int first = static_cast<int>(std::max_element(v.begin(), v.end()) - v.begin());
    CHECK(simd::Span<N>::Max(v.data()) == m);
    CHECK(simd::Span<N>::FirstIndexOf(v.data(), m) == first);
    CHECK(simd::Span<N>::FirstIndexOf(v.data(), 100.f) == simd::Span<N>::kNone);
  }
}

TEST_CASE("likelihood: the same cells give the same bits wherever they lie in memory",
          "[likelihood]") {
  // Every row of the DESDF holds the same cells, so every row of the volume must hold the same
  // floats; rows start at offsets of cols * O floats, so with cols = 1..3 and O = 36 or 7 they
  // start at every alignment to the packet size.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(0.1f, 6.0f);
  for (int O : {36, 7}) {
    for (int cols = 1; cols <= 3; ++cols) {
      const int rows = 8, V = std::min(O, 11);
      std::vector<float> row(static_cast<size_t>(cols) * O), desdf, rays(V);
      for (float& x : row) x = u(rng);
      for (float& x : rays) x = u(rng);
      for (int r = 0; r < rows; ++r) desdf.insert(desdf.end(), row.begin(), row.end());
      floc::filters::LikelihoodVolume vol;
      floc::filters::ComputeLikelihood(desdf.data(), rows, cols, O, rays.data(), V, {40.0, 1},
                                       &vol);
      const size_t n = row.size();
      for (int r = 1; r < rows; ++r) {
        INFO("O " << O << " cols " << cols << " row " << r);
        CHECK(std::equal(vol.prob.begin(), vol.prob.begin() + n, vol.prob.begin() + r * n));
      }
    }
  }
}

TEST_CASE("packet spans equal plain loops at every tail length", "[likelihood]") {
  CheckSpan<1>();
  CheckSpan<3>();
  CheckSpan<4>();
  CheckSpan<7>();
  CheckSpan<8>();
  CheckSpan<13>();
  CheckSpan<16>();
  CheckSpan<20>();
  CheckSpan<29>();
  CheckSpan<36>();
  CheckSpan<37>();
}

TEST_CASE("argmax over orientation: the first maximum on ties, O = 36 and a generic O",
          "[likelihood]") {
  for (int O : {36, 24}) {
    INFO("O " << O);
    auto vol = RandomVolume(4, 5, O, 17 + O, 0.f, 1.f);
    // Cell 0: all equal (first = 0); cell 1: two equal maxima (first = 3); cell 7: the maximum
    // only in the last orientation; the winning cell is 7.
    std::fill(vol.begin(), vol.begin() + O, 0.5f);
    vol[O + 3] = vol[O + O - 2] = 1.5f;
    vol[7 * O + O - 1] = 2.f;
    const CellPose p = ArgmaxPoseOfVolume(vol.data(), 4, 5, O);
    CHECK(p.x_cell == 2);
    CHECK(p.y_cell == 1);
    CHECK(p.yaw_rad == Approx((O - 1) * 2 * M_PI / O));
    vol[7 * O + O - 1] = 0.f;
    const CellPose q = ArgmaxPoseOfVolume(vol.data(), 4, 5, O);
    CHECK(q.x_cell == 1);
    CHECK(q.y_cell == 0);
    CHECK(q.yaw_rad == Approx(3 * 2 * M_PI / O));
  }
}

TEST_CASE("likelihood: a cell whose DESDF equals the rays scores 1 at the right orientation",
          "[likelihood]") {
  const int O = 36, V = 11;
  auto desdf = RandomVolume(5, 6, O, 1, 3.f, 9.f);
  std::vector<float> rays(V);
  // Rays left to right are clockwise; the reference orientation o = 7 looks at desdf bin 7 in
  // the middle, bins 7 - 5 .. 7 + 5 counter-clockwise = rays reversed.
  for (int v = 0; v < V; ++v) rays[V - 1 - v] = desdf[(2 * 6 + 4) * O + (7 + v - V / 2 + O) % O];
  LikelihoodVolume out;
  ComputeLikelihood(desdf.data(), 5, 6, O, rays.data(), V, {}, &out);
  const CellPose p = ArgmaxPose(out.prob_2d.data(), out.argmax_o.data(), 5, 6, O);
  CHECK(p.x_cell == 4);
  CHECK(p.y_cell == 2);
  CHECK(p.yaw_rad == Approx(7 * 2 * M_PI / O));
  CHECK(p.score == Approx(1.0f));
}

TEST_CASE("likelihood: NaN rays are rejected", "[likelihood]") {
  const auto desdf = RandomVolume(3, 3, 36, 1, 1.f, 2.f);
  std::vector<float> rays(11, 1.f);
  rays[3] = std::nanf("");
  LikelihoodVolume out;
  REQUIRE_THROWS_AS(ComputeLikelihood(desdf.data(), 3, 3, 36, rays.data(), 11, {}, &out),
                    floc::Error);
}

TEST_CASE("motion update: fast separable path equals the full 2-D kernels", "[histogram]") {
  struct Case {
    int O;
    MotionModelOptions opt;
    Pose2 motion;
  };
  MotionModelOptions def, eval = TrackingMotionOptions();
  for (const Case& c : {Case{36, def, {0.13, -0.04, 0.2}}, Case{36, eval, {-0.2, 0.1, -0.3}},
                        Case{20, eval, {0.05, 0.3, 0.05}}, Case{36, eval, {0.0, 0.0, 0.0}}}) {
    for (int threads : {1, 3}) {
      MotionModelOptions o = c.opt;
      o.threads = threads;
      const auto in = RandomVolume(11, 14, c.O, c.O + threads, 0.f, 1.f);
      std::vector<float> fast(in.size()), plain(in.size());
      MotionUpdate(in.data(), 11, 14, c.O, c.motion, o, fast.data());
      MotionUpdatePlain(in.data(), 11, 14, c.O, c.motion, o, plain.data());
      CHECK(MaxRel(fast, plain, 1e-12) < 1e-5);
      const double s = std::accumulate(fast.begin(), fast.end(), 0.0);
      CHECK(s == Approx(1.0).epsilon(1e-5));
    }
  }
}

TEST_CASE("motion update: mass moves along the motion rotated into the map frame", "[histogram]") {
  const int rows = 21, cols = 21, O = 36;
  std::vector<float> in(static_cast<size_t>(rows) * cols * O, 0.f), out(in.size());
  in[(10 * cols + 10) * O + 9] = 1.f;  // at (10, 10) facing +y (bin 9 = 90 deg)
  MotionUpdate(in.data(), rows, cols, O, {0.2, 0.0, 0.0}, TrackingMotionOptions(), out.data());
  const CellPose p = ArgmaxPoseOfVolume(out.data(), rows, cols, O);
  CHECK(p.x_cell == 10);
  CHECK(p.y_cell == 12);  // 0.2 m forward along +y = 2 cells down the rows
  CHECK(p.yaw_rad == Approx(M_PI / 2));
}

// A soak test (11 s here): [slow], run by CI and scripts/test.sh --slow.
TEST_CASE("histogram filter: 2,000 steps stay normalized, finite and on track",
          "[histogram][slow]") {
  const int rows = 30, cols = 30, O = 36;
  HistogramFilter f(rows, cols, O, TrackingMotionOptions());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> noise(0.f, 0.05f);
  std::vector<float> like(static_cast<size_t>(rows) * cols * O);
  // The robot circles: 0.1 m forward, 10 deg left per step. The likelihood is sharp at the
  // true pose (exp(-d^2)) on top of a noisy floor, so the belief must follow it for 2,000 steps.
  double x = 15, y = 10, yaw = 0;
  int off_track = 0;
  for (int step = 0; step < 2000; ++step) {
    const int to = static_cast<int>(std::lround(yaw / (2 * M_PI) * O)) % O;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        for (int o = 0; o < O; ++o) {
          const double d2 = (r - y) * (r - y) + (c - x) * (c - x);
          const int dof = std::min((o - to + O) % O, (to - o + O) % O);
          like[(static_cast<size_t>(r) * cols + c) * O + o] =
              static_cast<float>(1e-30 + std::exp(-d2 - dof) + noise(rng) * 1e-3);
        }
    f.Update(like.data());
    const CellPose e = f.Estimate();
    off_track += std::hypot(e.x_cell - x, e.y_cell - y) > 1.5;
    const double dyaw = 10 * M_PI / 180;
    f.Predict({0.1, 0.0, dyaw});
    x += std::cos(yaw);
    y += std::sin(yaw);
    yaw = std::fmod(yaw + dyaw, 2 * M_PI);
  }
  const auto& b = f.belief();
  const double s = std::accumulate(b.begin(), b.end(), 0.0);
  CHECK(s == Approx(1.0).epsilon(1e-4));
  CHECK(std::all_of(b.begin(), b.end(), [](float v) { return std::isfinite(v) && v >= 0; }));
  CHECK(off_track < 20);
}

TEST_CASE("histogram filter: an all-zero likelihood is an error, not a silent uniform",
          "[histogram]") {
  HistogramFilter f(4, 4, 36, {});
  std::vector<float> zero(4 * 4 * 36, 0.f);
  REQUIRE_THROWS_WITH(f.Update(zero.data()), Catch::Matchers::Contains("no finite positive mass"));
}

TEST_CASE("motion update: bad kernel sizes and non-finite motion are errors", "[histogram]") {
  MotionModelOptions o;
  o.trans_kernel_size = 4;
  std::vector<float> v(4 * 4 * 36, 1.f), out(v.size());
  REQUIRE_THROWS_AS(MotionUpdate(v.data(), 4, 4, 36, {0, 0, 0}, o, out.data()), floc::Error);
  REQUIRE_THROWS_AS(MotionUpdate(v.data(), 4, 4, 36, {NAN, 0, 0}, {}, out.data()), floc::Error);
}

TEST_CASE("mcl: same seed gives the same particles, and it converges on a unique peak", "[mcl]") {
  const int rows = 20, cols = 25, O = 36;
  LikelihoodVolume like;
  like.rows = rows;
  like.cols = cols;
  like.orientations = O;
  like.prob.assign(static_cast<size_t>(rows) * cols * O, 0.f);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      for (int o = 0; o < O; ++o) {
        const double d2 = (r - 12.0) * (r - 12.0) + (c - 7.0) * (c - 7.0);
        const int dof = std::min(std::abs(o - 9), O - std::abs(o - 9));
        like.prob[(static_cast<size_t>(r) * cols + c) * O + o] =
            static_cast<float>(std::exp(-d2 / 4 - dof) + 1e-3);
      }
  MclOptions opt;
  opt.num_particles = 4000;
  opt.seed = 42;
  std::vector<uint8_t> free_cells(static_cast<size_t>(rows) * cols, 1);
  MonteCarloLocalizer a(rows, cols, O, 0.1, free_cells, opt),
      b(rows, cols, O, 0.1, free_cells, opt);
  for (int step = 0; step < 3; ++step) {
    a.Update(like);
    b.Update(like);
    a.Predict({0.0, 0.0, 0.0});
    b.Predict({0.0, 0.0, 0.0});
  }
  a.Update(like);
  b.Update(like);
  REQUIRE(a.particles().size() == 4000);
  CHECK(a.particles()[17].x_cell == b.particles()[17].x_cell);
  const CellPose e = a.Estimate();
  CHECK(e.x_cell == Approx(7.0).margin(0.7));
  CHECK(e.y_cell == Approx(12.0).margin(0.7));
  CHECK(e.yaw_rad == Approx(M_PI / 2).margin(0.2));
  CHECK(a.reinitializations() == 0);
}

TEST_CASE("mcl: a map with no free cell is an error", "[mcl]") {
  REQUIRE_THROWS_AS(MonteCarloLocalizer(3, 3, 36, 0.1, std::vector<uint8_t>(9, 0), {}),
                    floc::Error);
}

namespace {

// A likelihood volume with its max over orientation filled in, as ComputeLikelihood leaves it.
LikelihoodVolume VolumeOf(std::vector<float> prob, int rows, int cols, int O) {
  LikelihoodVolume v;
  v.rows = rows;
  v.cols = cols;
  v.orientations = O;
  v.prob = std::move(prob);
  v.prob_2d.resize(static_cast<size_t>(rows) * cols);
  v.argmax_o.resize(v.prob_2d.size());
  for (size_t i = 0; i < v.prob_2d.size(); ++i) {
    const float* p = v.prob.data() + i * O;
    const int best = static_cast<int>(std::max_element(p, p + O) - p);
    v.prob_2d[i] = p[best];
    v.argmax_o[i] = best;
  }
  return v;
}

void CheckSamePose(const CellPose& a, const CellPose& b) {
  CHECK(a.x_cell == b.x_cell);
  CHECK(a.y_cell == b.y_cell);
  CHECK(a.yaw_rad == b.yaw_rad);
}

}  // namespace

TEST_CASE("localizer: histogram and MCL behind the interface equal the filters driven by hand",
          "[localizer]") {
  const int rows = 12, cols = 15, O = 36;
  const GridSpec grid{rows, cols, O, 0.1};
  const LikelihoodVolume a = VolumeOf(RandomVolume(rows, cols, O, 3, 0.01f, 1.0f), rows, cols, O),
                         b = VolumeOf(RandomVolume(rows, cols, O, 4, 0.01f, 1.0f), rows, cols, O);
  const Pose2 motion{0.2, -0.1, 0.3};
  LocalizerOptions opt;
  opt.motion = TrackingMotionOptions();
  opt.motion.threads = 1;
  // Histogram: one update from the uniform prior is the likelihood's own argmax (F3Loc's
  // single-frame path); after a prediction it is the filter's.
  const auto h = MakeLocalizer(opt, grid, {});
  h->Reset(0);
  h->Update(a);
  CheckSamePose(h->Estimate(), ArgmaxPose(a.prob_2d.data(), a.argmax_o.data(), rows, cols, O));
  REQUIRE(h->Belief() != nullptr);
  h->Predict(motion);
  h->Update(b);
  MotionModelOptions mo = opt.motion;
  mo.cell_size_m = grid.cell_size_m;
  HistogramFilter hf(rows, cols, O, mo);
  hf.ResetUniform();
  hf.Update(a.prob.data());
  hf.Predict(motion);
  hf.Update(b.prob.data());
  CheckSamePose(h->Estimate(), hf.Estimate());
  CHECK(*h->Belief() == hf.belief());
  h->Reset(1);  // a new episode starts from the uniform prior again
  h->Update(b);
  CheckSamePose(h->Estimate(), ArgmaxPose(b.prob_2d.data(), b.argmax_o.data(), rows, cols, O));

  // MCL: episode e is a fresh particle set seeded with seed + e.
  opt.method = "mcl";
  opt.mcl.num_particles = 500;
  opt.mcl.seed = 7;
  const std::vector<uint8_t> free_cells(static_cast<size_t>(rows) * cols, 1);
  const auto m = MakeLocalizer(opt, grid, free_cells);
  CHECK(m->Belief() == nullptr);
  m->Reset(3);
  m->Update(a);
  m->Predict(motion);
  m->Update(b);
  MclOptions mcl = opt.mcl;
  mcl.seed = 10;
  MonteCarloLocalizer manual(rows, cols, O, grid.cell_size_m, free_cells, mcl);
  manual.Update(a);
  manual.Predict(motion);
  manual.Update(b);
  CheckSamePose(m->Estimate(), manual.Estimate());
  CHECK(m->Stats().at("mcl_reinitializations") == 0);
  CHECK(FindLocalizer("mcl").needs_free_cells);
  CHECK(FindLocalizer("mcl").multi_frame);
  CHECK_FALSE(FindLocalizer("histogram").needs_free_cells);
  CHECK_FALSE(FindLocalizer("histogram").multi_frame);
  CHECK(LocalizerNames() == std::vector<std::string>{"histogram", "mcl"});
  REQUIRE_THROWS_WITH(FindLocalizer("particles", "cfg.yaml:3: key 'method'"),
                      Catch::Matchers::Contains("particles") &&
                          Catch::Matchers::Contains("cfg.yaml:3") &&
                          Catch::Matchers::Contains("histogram, mcl"));
}
