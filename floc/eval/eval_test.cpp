#include <catch2/catch.hpp>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/eval/metrics.h"
#include "floc/eval/oracle.h"
#include "floc/eval/report.h"
#include "floc/synth/builtin_scene.h"
#include "tests/testing.h"

using namespace floc::eval;

TEST_CASE("recall: strict thresholds and the 30 deg condition, by hand", "[eval]") {
  const auto m = ComputeRecall({0.05, 0.1, 0.4, 0.99, 1.0, 3.0}, {5, 5, 40, 10, 0, 0});
  CHECK(m.n == 6);
  CHECK(m.recall_0_1m == Approx(1.0 / 6));
  CHECK(m.recall_0_5m == Approx(3.0 / 6));
  CHECK(m.recall_1m == Approx(4.0 / 6));
  CHECK(m.recall_1m_30deg == Approx(3.0 / 6));
}

TEST_CASE("yaw error wraps around", "[eval]") {
  CHECK(YawErrorDeg(0.1, 2 * M_PI - 0.1) == Approx(0.2 * 180 / M_PI));
  CHECK(YawErrorDeg(M_PI, 0) == Approx(180));
}

TEST_CASE("tracking metrics: success uses every last error, RMSE(S) only successes", "[eval]") {
  std::vector<PieceErrors> p(3);
  p[0].last_errors_m = std::vector<double>(10, 0.1);
  p[1].last_errors_m = std::vector<double>(10, 0.4);
  p[2].last_errors_m = std::vector<double>(10, 0.1);
  p[2].last_errors_m[9] = 2.0;
  const auto m = ComputeTrackingMetrics(p);
  CHECK(m.success_1m == Approx(2.0 / 3));
  CHECK(m.success_0_5m == Approx(2.0 / 3));
  CHECK(m.success_0_2m == Approx(1.0 / 3));
  REQUIRE(m.rmse_s_m.has_value());
  CHECK(*m.rmse_s_m == Approx(0.25));
  const double r2 = std::sqrt((9 * 0.01 + 4.0) / 10);
  CHECK(m.rmse_a_m == Approx((0.1 + 0.4 + r2) / 3));
  const auto none = ComputeTrackingMetrics({p[2]});
  CHECK_FALSE(none.rmse_s_m.has_value());
  CHECK(TrackingJson(none)["rmse_s_m"].is_null());
}

TEST_CASE("oracle options: unknown nested keys are rejected with their path", "[eval]") {
  const auto c = floc::ConfigNode::FromString("likelihood:\n  lamda: 30\n", "oracle.yaml");
  REQUIRE_THROWS_WITH(LoadOracleOptions(c), Catch::Matchers::Contains("likelihood.lamda") &&
                                                Catch::Matchers::Contains("did you mean 'lambda'"));
  const auto d = floc::ConfigNode::FromString("traj_len: 5\n", "oracle.yaml");
  REQUIRE_THROWS_WITH(LoadOracleOptions(d), Catch::Matchers::Contains("traj_len"));
}

TEST_CASE("oracle: map-cast and file depths agree, and tracking localizes on the builtin floor",
          "[eval]") {
  const std::string root = floc::testing::TempDir("oracle");
  floc::synth::BuiltinSetOptions bo;
  bo.num_scenes = 1;
  bo.chunks_per_scene = 30;
  bo.trajectory_frames = 200;
  const auto sets = floc::synth::WriteBuiltinSets(root, bo);
  OracleOptions o;
  const auto f = floc::data::FrameSet::Open(sets[0]);
  const auto from_file = EvaluateOracleObservation(f, "test", o, root + "/cache");
  o.depth_source = "map";
  const auto from_map = EvaluateOracleObservation(f, "test", o, root + "/cache");
  CHECK(from_file.metrics.n == 30);
  CHECK(from_file.metrics.recall_1m == Approx(from_map.metrics.recall_1m));
  CHECK(from_file.metrics.recall_1m > 0.1);
  const auto t = floc::data::FrameSet::Open(sets[1]);
  OracleOptions to;
  const auto tr = EvaluateOracleTracking(t, "test", to, root + "/cache_t");
  CHECK(tr.metrics.n == 2);
  CHECK(tr.metrics.success_1m >= 0.5);
  // Chunked sets cannot be tracked and vice versa.
  REQUIRE_THROWS_AS(EvaluateOracleTracking(f, "test", to, root + "/c"), floc::Error);
  REQUIRE_THROWS_AS(EvaluateOracleObservation(t, "test", to, root + "/c"), floc::Error);
}
