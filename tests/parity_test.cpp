// Parity with the F3Loc reference (tests/golden/f3loc): raycast DESDF, rays from depths,
// localize, transit and relative poses.
#include <catch2/catch.hpp>
#include <cmath>

#include "filters/histogram_filter.h"
#include "filters/likelihood.h"
#include "floc/geometry/camera.h"
#include "floc/geometry/desdf.h"
#include "floc/geometry/pose.h"
#include "tests/golden.h"

using floc::testing::GoldenTensor;
using floc::testing::LoadGolden;

namespace {

// Largest |a - b| / (|b| + atol); 1e-5 relative is the bar.
double MaxRelError(const std::vector<float>& a, const std::vector<double>& b, double atol) {
  REQUIRE(a.size() == b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i)
    worst = std::max(worst, std::fabs(a[i] - b[i]) / (std::fabs(b[i]) + atol));
  return worst;
}

}  // namespace

TEST_CASE("raycast_desdf.pt: fast and plain DESDF equal the reference within one map pixel",
          "[parity]") {
  auto g = LoadGolden("raycast_desdf.pt");
  const auto& occ = g.at("occ");
  REQUIRE(occ.shape == std::vector<int64_t>{150, 200});
  std::vector<uint8_t> values(occ.values.begin(), occ.values.end());
  const double res = g.at("original_resolution").Scalar();
  const int stride = static_cast<int>(std::lround(g.at("resolution").Scalar() / res));
  floc::geometry::DesdfOptions opt;
  opt.orientations = static_cast<int>(g.at("orn_slice").Scalar());
  opt.max_range_m = g.at("max_dist").Scalar();
  floc::geometry::GridView grid{values.data(), 150, 200, 200};
  const auto fast = floc::geometry::ComputeDesdfOnGrid(grid, res, stride, opt);
  const auto plain = floc::geometry::ComputeDesdfOnGridPlain(grid, res, stride, opt);
  const auto& ref = g.at("desdf");
  REQUIRE(ref.shape == std::vector<int64_t>{fast.rows, fast.cols, fast.orientations});
  int exact = 0, within_px = 0;
  double worst = 0;
  for (size_t i = 0; i < ref.values.size(); ++i) {
    const double e = std::fabs(fast.values[i] - ref.values[i]);
    worst = std::max(worst, e);
    exact += e < 1e-5;
    within_px += e <= res + 1e-6;
    REQUIRE(plain.values[i] == Approx(fast.values[i]).margin(1e-5));
  }
  INFO("exact " << exact << " / " << ref.values.size() << ", worst " << worst << " m");
  CHECK(within_px == static_cast<int>(ref.values.size()));
  CHECK(exact >= static_cast<int>(0.999 * ref.values.size()));
}

TEST_CASE("rays_from_depth.pt: 11 rays from 40 and 160 column depths", "[parity]") {
  auto g = LoadGolden("rays_from_depth.pt");
  for (const char* n : {"40", "160"}) {
    const auto& d = g.at(std::string("d") + n);
    const auto& r = g.at(std::string("rays") + n);
    const int rows = static_cast<int>(d.shape[0]), w = static_cast<int>(d.shape[1]);
    const auto df = d.AsFloat();
    std::vector<float> all;
    for (int i = 0; i < rows; ++i) {
      const auto rays = floc::geometry::RaysFromColumnDepths(df.data() + i * w, w, {});
      all.insert(all.end(), rays.begin(), rays.end());
    }
    CHECK(MaxRelError(all, r.values, 1e-12) < 1e-5);
  }
}

TEST_CASE("localize.pt: likelihood volume, 2-D map, orientations and pose", "[parity]") {
  auto g = LoadGolden("localize.pt");
  const auto& desdf = g.at("desdf");
  const int rows = static_cast<int>(desdf.shape[0]), cols = static_cast<int>(desdf.shape[1]),
            O = static_cast<int>(desdf.shape[2]);
  const auto d = desdf.AsFloat();
  const auto rays = g.at("rays").AsFloat();
  floc::filters::LikelihoodVolume fast, plain;
  floc::filters::ComputeLikelihood(d.data(), rows, cols, O, rays.data(), 11, {}, &fast);
  floc::filters::ComputeLikelihoodPlain(d.data(), rows, cols, O, rays.data(), 11, 40.0, &plain);
  CHECK(MaxRelError(fast.prob, g.at("prob_vol").values, 1e-30) < 1e-5);
  CHECK(MaxRelError(plain.prob, g.at("prob_vol").values, 1e-30) < 1e-5);
  CHECK(MaxRelError(fast.prob_2d, g.at("prob_dist").values, 1e-30) < 1e-5);
  const auto& orn = g.at("orientations").values;
  for (size_t i = 0; i < orn.size(); ++i) REQUIRE(fast.argmax_o[i] == static_cast<int>(orn[i]));
  const auto pose =
      floc::filters::ArgmaxPose(fast.prob_2d.data(), fast.argmax_o.data(), rows, cols, O);
  const auto& pred = g.at("pred").values;
  CHECK(pose.x_cell == pred[0]);
  CHECK(pose.y_cell == pred[1]);
  CHECK(pose.yaw_rad == Approx(pred[2]).epsilon(1e-6));
}

TEST_CASE("transit_eval.pt and transit_default.pt: one motion update", "[parity]") {
  for (const char* name : {"transit_eval.pt", "transit_default.pt"}) {
    INFO(name);
    auto g = LoadGolden(name);
    const auto& in = g.at("prob_in");
    const int rows = static_cast<int>(in.shape[0]), cols = static_cast<int>(in.shape[1]),
              O = static_cast<int>(in.shape[2]);
    floc::filters::MotionModelOptions o;
    o.sigma_yaw_rad = g.at("sig_o").Scalar();
    o.sigma_x_m = g.at("sig_x").Scalar();
    o.sigma_y_m = g.at("sig_y").Scalar();
    o.trans_kernel_size = static_cast<int>(g.at("tsize").Scalar());
    o.rot_kernel_size = static_cast<int>(g.at("rsize").Scalar());
    o.cell_size_m = g.at("resolution").Scalar();
    const auto& t = g.at("transition").values;
    const floc::geometry::Pose2 motion{t[0], t[1], t[2]};
    const auto fin = in.AsFloat();
    std::vector<float> fast(fin.size()), plain(fin.size());
    floc::filters::MotionUpdate(fin.data(), rows, cols, O, motion, o, fast.data());
    floc::filters::MotionUpdatePlain(fin.data(), rows, cols, O, motion, o, plain.data());
    const auto& ref = g.at("prob_out").values;
    double mx = 0;
    for (double v : ref) mx = std::max(mx, std::fabs(v));
    // Relative to each value, with a floor far below the volume's scale (1e-9 of its max).
    CHECK(MaxRelError(fast, ref, 1e-9 * mx) < 1e-5);
    CHECK(MaxRelError(plain, ref, 1e-9 * mx) < 1e-5);
  }
}

TEST_CASE("poses.pt: relative poses and reference-to-source column projection", "[parity]") {
  auto g = LoadGolden("poses.pt");
  const auto& ref = g.at("ref_pose").values;
  const auto& src = g.at("src_pose").values;
  const auto& rel = g.at("rel_pose").values;
  const auto& p_ref = g.at("p_ref").values;
  const auto& w_src = g.at("w_src_W16").values;
  const int N = 4, L = 3, P = 16;
  for (int n = 0; n < N; ++n) {
    const floc::geometry::Pose2 r{ref[n * 3], ref[n * 3 + 1], ref[n * 3 + 2]};
    for (int l = 0; l < L; ++l) {
      const double* s = &src[(n * L + l) * 3];
      const auto rp = floc::geometry::RelativePose(r, {s[0], s[1], s[2]});
      const double* e = &rel[(n * L + l) * 3];
      CHECK(rp.x_m == Approx(e[0]).epsilon(1e-5).margin(1e-6));
      CHECK(rp.y_m == Approx(e[1]).epsilon(1e-5).margin(1e-6));
      CHECK(rp.yaw_rad == Approx(e[2]).epsilon(1e-5).margin(1e-6));
    }
    // w_src for the first source view of each sample (the reference projects ref -> src[0]).
    const floc::geometry::Pose2 s0{src[n * L * 3], src[n * L * 3 + 1], src[n * L * 3 + 2]};
    for (int p = 0; p < P; ++p) {
      const double w = p_ref[(n * P + p) * 2], d = p_ref[(n * P + p) * 2 + 1];
      const double got = floc::geometry::ProjectColumnToSource(r, s0, w, d, P, 3.0 / 8.0);
      CHECK(got == Approx(w_src[n * P + p]).epsilon(1e-4).margin(1e-4));
    }
  }
}
