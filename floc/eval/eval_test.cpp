#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/dataset.h"
#include "floc/eval/figures.h"
#include "floc/eval/frame_localizer.h"
#include "floc/eval/image_localizer.h"
#include "floc/eval/metrics.h"
#include "floc/eval/oracle.h"
#include "floc/eval/report.h"
#include "floc/eval/stats.h"
#include "floc/geometry/pose.h"
#include "floc/synth/builtin_scene.h"
#include "floc/synth/layout.h"
#include "floc/synth/navigation.h"
#include "floc/synth/scene.h"
#include "floc/synth/writer.h"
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

TEST_CASE("oracle options: Validate holds the rules between fields, the loaders name the line",
          "[eval]") {
  OracleOptions o;
  CHECK(Validate(o).empty());
  o.source_frames = 3;
  o.traj_len = 12;
  REQUIRE(Validate(o).size() == 1);
  CHECK(Validate(o)[0].key == "traj_len");
  CHECK_THAT(Validate(o)[0].message, Catch::Matchers::Contains("source_frames + 9 = 12"));
  o.traj_len = 13;
  CHECK(Validate(o).empty());
  o.room_prior.source = "classifier";
  REQUIRE(Validate(o).size() == 1);
  CHECK(Validate(o)[0].key == "room_prior.classifier");
  // A dotted key is reported at its own line of the file.
  const auto c =
      floc::ConfigNode::FromString("traj_len: 50\nroom_prior:\n  source: classifier\n", "o.yaml");
  CHECK_THROWS_WITH(LoadOracleOptions(c),
                    Catch::Matchers::Contains("o.yaml:3: key 'room_prior.classifier'"));
}

TEST_CASE(
    "oracle options: a baseline scorer's localization refuses the classifier source and "
    "takes its run's resolution and threads",
    "[eval]") {
  const auto c = floc::ConfigNode::FromString("room_prior: {source: classifier, classifier: c}\n",
                                              "pfnet.yaml");
  CHECK_THROWS_WITH(LoadScorerLocalizationOptions(c, "PF-net", 0.01, 2),
                    Catch::Matchers::Contains("room_prior.source") &&
                        Catch::Matchers::Contains("PF-net scores poses without"));
  const auto t = floc::ConfigNode::FromString("traj_len: 12\n", "laser.yaml");
  CHECK_THROWS_WITH(LoadScorerLocalizationOptions(t, "LASER", 0.01, 2),
                    Catch::Matchers::Contains("laser.yaml:1: key 'traj_len' must exceed"));
  const OracleOptions o = LoadScorerLocalizationOptions(
      floc::ConfigNode::FromString("room_prior: {source: truth}\n", "l.yaml"), "LASER", 0.02, 3);
  CHECK(o.resolution_m_per_px == 0.02);
  CHECK(o.threads == 3);
  CHECK(o.room_prior.on());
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
  o.depth_source = OracleOptions::DepthSource::kMap;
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
  // Noisy odometry: the same draws on every run (they depend on seed, scene and piece alone),
  // other draws with another seed, and errors that differ from the exact odometry's.
  OracleOptions noisy = to;
  noisy.odometry.noise = "gaussian";
  const auto n1 = EvaluateOracleTracking(t, "test", noisy, root + "/cache_t");
  const auto n2 = EvaluateOracleTracking(t, "test", noisy, root + "/cache_t");
  CHECK(n1.piece_errors_m == n2.piece_errors_m);
  CHECK(n1.piece_errors_m != tr.piece_errors_m);
  noisy.odometry.seed = 1;
  CHECK(EvaluateOracleTracking(t, "test", noisy, root + "/cache_t").piece_errors_m !=
        n1.piece_errors_m);
  // The result's keys beyond the paper's: success after k updates, updates to convergence.
  const nlohmann::json j = TrackingResultJson(n1);
  for (const char* k : {"success_0.2m_after_5", "success_0.5m_after_10", "success_1.0m_after_20"})
    CHECK(j.contains(k));
  CHECK(j["frames_to_convergence"]["pieces"] == 2);
  CHECK(j["frames_to_convergence"]["threshold_m"] == 0.5);
}

TEST_CASE("odometry: exact without noise and Gaussian noise with the configured sigmas", "[eval]") {
  const floc::geometry::Pose2 a{1.0, 2.0, 0.3}, b{1.15, 2.02, 0.35};
  OracleOptions::Odometry o;
  std::mt19937_64 rng(5);
  const auto exact = OdometryMotion(o, a, b, rng);
  const auto rel = floc::geometry::RelativePose(a, b);
  CHECK(exact.x_m == rel.x_m);
  CHECK(exact.y_m == rel.y_m);
  CHECK(exact.yaw_rad == rel.yaw_rad);
  o.noise = "gaussian";
  const double st = o.trans_frac * std::hypot(rel.x_m, rel.y_m) + o.trans_m;
  const double sy = o.yaw_frac * std::fabs(rel.yaw_rad) + o.yaw_rad;
  double sx = 0, sxx = 0, syy = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const auto m = OdometryMotion(o, a, b, rng);
    sx += m.x_m - rel.x_m;
    sxx += (m.x_m - rel.x_m) * (m.x_m - rel.x_m);
    syy += (m.yaw_rad - rel.yaw_rad) * (m.yaw_rad - rel.yaw_rad);
  }
  CHECK(std::fabs(sx / n) < 4 * st / std::sqrt(n));  // zero mean
  CHECK(std::sqrt(sxx / n) == Approx(st).epsilon(0.03));
  CHECK(std::sqrt(syy / n) == Approx(sy).epsilon(0.03));
}

namespace {

// A localizer that reads the answer off the frame's pose (to exercise the loop): it records
// what it was shown.
class TruthLocalizer final : public ImageLocalizer {
 public:
  void UseScene(const SceneMaps& maps) override { maps_ = &maps; }
  void Begin(uint64_t episode) override {
    episodes.push_back(episode);
    observed.push_back(0);
  }
  floc::filters::CellPose Observe(const ObservedFrame& f) override {
    ++observed.back();
    images.push_back(f.image_path);
    return TruthCell(maps_->desdf, maps_->floorplan, f.scene.poses[f.index]);
  }
  void Move(const floc::geometry::Pose2&, const floc::geometry::Pose2&) override { ++moves; }
  std::map<std::string, double> Stats() const override { return {{"toy_moves", moves}}; }
  std::vector<uint64_t> episodes;
  std::vector<int> observed;
  int moves = 0;
  std::vector<std::string> images;

 private:
  const SceneMaps* maps_ = nullptr;
};

}  // namespace

TEST_CASE("image localizers: one evaluation loop for learned and ray localizers", "[eval]") {
  const std::string root = floc::testing::TempDir("image_localizer");
  floc::synth::BuiltinSetOptions bo;
  bo.num_scenes = 1;
  bo.chunks_per_scene = 6;
  bo.trajectory_frames = 30;
  const auto sets = floc::synth::WriteBuiltinSets(root, bo);
  const auto f = floc::data::FrameSet::Open(sets[0]);
  OracleOptions o;
  TruthLocalizer truth;
  const auto r = EvaluateImageLocalizer(truth, f, "test", o, root + "/cache", 2);
  CHECK(r.metrics.n == 6);
  CHECK(r.metrics.recall_0_1m == 1.0);  // it knows the answer
  CHECK(truth.episodes == std::vector<uint64_t>{0, 1, 2, 3, 4, 5});
  CHECK(truth.observed == std::vector<int>(6, 2));  // the last 2 views of each chunk
  CHECK(truth.moves == 6);                          // one odometry step between them
  const std::string scene = f.split().test.front();
  REQUIRE(truth.images.size() == 12);
  CHECK(truth.images[0] == f.ChunkImagePath(scene, 0, f.source_frames() - 1));
  CHECK(truth.images[11] == f.ChunkImagePath(scene, 5, f.source_frames()));
  CHECK(r.localizer_stats.at("toy_moves") == 6);
  // The ray pipeline through the same loop is the oracle's evaluation.
  RayFrameLocalizer rays(o, f.camera().f_w);
  const auto a = EvaluateImageLocalizer(rays, f, "test", o, root + "/cache", 1);
  const auto b = EvaluateOracleObservation(f, "test", o, root + "/cache");
  REQUIRE(a.frames.size() == b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) CHECK(a.frames[i].error_m == b.frames[i].error_m);
  CHECK(rays.likelihood_ms_per_frame() > 0);
  CHECK(b.likelihood_ms_per_frame > 0);
  const auto t = floc::data::FrameSet::Open(sets[1]);
  REQUIRE_THROWS_AS(EvaluateImageLocalizer(truth, t, "test", o, root + "/c", 1), floc::Error);
}

TEST_CASE("stats: seed summary, Wilson interval and McNemar's exact test by hand", "[eval]") {
  const SeedSummary s = SummarizeSeeds({0.1, 0.2, 0.3});
  CHECK(s.seeds == 3);
  CHECK(s.mean == Approx(0.2));
  CHECK(s.std == Approx(0.1));
  CHECK(s.min == Approx(0.1));
  CHECK(s.max == Approx(0.3));
  CHECK(SummarizeSeeds({0.4}).std == 0);
  // 29 of 240 (F3Loc_s's R@1m on 47c06ef's bench): [8.5, 16.8] %.
  const Interval w = WilsonInterval(29, 240);
  CHECK(w.low == Approx(0.0855).margin(5e-4));
  CHECK(w.high == Approx(0.1686).margin(5e-4));
  CHECK(WilsonInterval(0, 10).low == 0);
  // b = 1, c = 6: p = 2 * (1 + 7) / 2^7 = 0.125; all discordant one way, 10: 2 / 1024.
  CHECK(McNemarExactP(1, 6) == Approx(0.125));
  CHECK(McNemarExactP(10, 0) == Approx(2.0 / 1024));
  CHECK(McNemarExactP(0, 0) == 1.0);
  CHECK(McNemarExactP(5, 5) == 1.0);
  // A large n stays finite (log-space sum).
  CHECK(McNemarExactP(1000, 1100) == Approx(0.0308).margin(0.003));
}

TEST_CASE("stats: the paired bootstrap against a plain enumeration", "[eval]") {
  // Two floors of 3 items; A beats B on floor 0 only. With one seed each, every bootstrap draw
  // of two floors is (0,0), (0,1) or (1,1): differences 2/3, 1/3 and 0.
  PairedOutcomes p;
  p.a = {{1, 1, 1, 0, 0, 1}};
  p.b = {{0, 0, 1, 0, 0, 1}};
  p.floor = {0, 0, 0, 1, 1, 1};
  p.floors = 2;
  const Comparison c = CompareRows(p, 4000, 7);
  CHECK(c.diff == Approx(2.0 / 6));
  CHECK(c.ci_low == Approx(0.0).margin(1e-12));
  CHECK(c.ci_high == Approx(2.0 / 3));
  CHECK(c.only_a == 2);
  CHECK(c.only_b == 0);
  CHECK(c.p_mcnemar == Approx(0.5));
  CHECK_FALSE(c.Outside());
  // Identical rows: a zero difference with a zero-width interval; deterministic per seed.
  p.b = p.a;
  const Comparison same = CompareRows(p, 500, 1);
  CHECK(same.diff == 0);
  CHECK(same.ci_low == 0);
  CHECK(same.ci_high == 0);
  CHECK(same.p_mcnemar == 1.0);
  // Seeds are resampled too: A's seeds differ, so the interval widens beyond one seed's.
  p.a = {{1, 1, 1, 1, 1, 1}, {0, 0, 0, 0, 0, 0}};
  p.b = {{1, 1, 1, 0, 0, 0}};
  const Comparison seeds = CompareRows(p, 2000, 3);
  CHECK(seeds.diff == Approx(0.0));
  CHECK(seeds.ci_low < -0.4);
  CHECK(seeds.ci_high > 0.4);
  const Comparison again = CompareRows(p, 2000, 3);
  CHECK(again.ci_low == seeds.ci_low);
  // Mismatched outcome counts fail.
  p.b = {{1, 0}};
  CHECK_THROWS_AS(CompareRows(p), floc::InternalError);
}

TEST_CASE("training curves: run folders group into rows by seed, and bad logs are refused",
          "[eval]") {
  const std::string dir = floc::testing::TempDir("training_curves");
  auto run = [&](const std::string& name, const std::string& csv, const std::string& summary) {
    floc::MakeDirs(dir + "/" + name);
    floc::WriteFileAtomic(dir + "/" + name + "/metrics.csv", csv);
    floc::WriteFileAtomic(dir + "/" + name + "/summary.json", summary);
    return dir + "/" + name;
  };
  // Seed 1 is given before seed 0; the baselines' logs count epochs from 1.
  const std::string a1 =
      run("a@1",
          "epoch,train_loss,val_loss,val_loss_uniform\n1,0.9,0.8,0.75\n2,0.5,0.6,"
          "0.75\n3,0.4,0.7,0.75\n",
          R"({"best_epoch": 1, "converged": true, "epochs_run": 3,
                                 "best_metric_name": "-val_loss"})");
  const std::string b = run("b", "epoch,lr,train_loss,val_loss\n0,1e-3,0.3,\n",
                            R"({"best_epoch": 0, "converged": false, "epochs_run": 1})");
  const std::string a0 = run("a", "epoch,train_loss,val_loss\n0,1.0,0.9\n1,0.7,0.65\n",
                             R"({"best_epoch": 1, "converged": false, "epochs_run": 2})");
  const auto rows = floc::eval::LoadTrainingCurves({a1, b + "/", a0});
  REQUIRE(rows.size() == 2);
  CHECK(rows[0].name == "a");
  CHECK(rows[0].best_by == "-val_loss");
  REQUIRE(rows[0].runs.size() == 2);
  CHECK(rows[0].runs[0].seed == 0);
  CHECK(rows[0].runs[0].val_loss == std::vector<double>{0.9, 0.65});
  CHECK_FALSE(rows[0].runs[0].converged);
  CHECK(rows[0].runs[1].seed == 1);
  CHECK(rows[0].runs[1].best_epoch == 1);
  CHECK(rows[0].runs[1].train_loss == std::vector<double>{0.9, 0.5, 0.4});
  CHECK(rows[0].runs[1].no_image_loss == 0.75);  // PF-net's uniform-weight level
  CHECK(std::isnan(rows[0].runs[0].no_image_loss));
  CHECK(rows[1].name == "b");
  CHECK(rows[1].best_by == "-val_loss");  // the default: the lowest val loss
  CHECK(std::isnan(rows[1].runs[0].val_loss[0]));
  const std::string png = dir + "/curves.png";
  floc::eval::WriteTrainingCurvesPng(png, rows, 4);
  const floc::Image8 img = floc::ReadPng(png);
  CHECK(img.cols == 960);  // two panels of 300 px, widened to the header's text
  CHECK(img.rows == 48 + 230);

  CHECK_THROWS_WITH(floc::eval::LoadTrainingCurves({a0, a0}),
                    Catch::Contains("seed 0 of a is given twice"));
  const std::string rows_off =
      run("c", "epoch,train_loss,val_loss\n0,1,1\n", R"({"best_epoch": 0, "converged": true,
          "epochs_run": 2})");
  CHECK_THROWS_WITH(floc::eval::LoadTrainingCurves({rows_off}), Catch::Contains("2 epochs"));
  const std::string best_off =
      run("d", "epoch,train_loss,val_loss\n0,1,1\n", R"({"best_epoch": 1, "converged": true,
          "epochs_run": 1})");
  CHECK_THROWS_WITH(floc::eval::LoadTrainingCurves({best_off}),
                    Catch::Contains("best_epoch 1 is outside"));
  const std::string no_val = run("e", "epoch,loss\n0,1\n", R"({"best_epoch": 0,
          "converged": true, "epochs_run": 1})");
  CHECK_THROWS_WITH(floc::eval::LoadTrainingCurves({no_val}),
                    Catch::Contains("no column 'train_loss'"));
  const std::string text = run("g", "epoch,train_loss,val_loss\n0,1,x1\n", R"({"best_epoch": 0,
          "converged": true, "epochs_run": 1})");
  CHECK_THROWS_WITH(
      floc::eval::LoadTrainingCurves({text}),
      Catch::Contains("metrics.csv:2: column 'val_loss': 'x1' is not a finite number"));
  const std::string bad_seed = run("f@x", "epoch,train_loss,val_loss\n0,1,1\n", "{}");
  CHECK_THROWS_WITH(floc::eval::LoadTrainingCurves({bad_seed}),
                    Catch::Contains("the seed 'x' after '@' is not a number"));
  CHECK_THROWS_WITH(floc::eval::LoadTrainingCurves({dir + "/none"}),
                    Catch::Contains("no such file"));
}

namespace {

// A corridor of type `corridor` with two rooms of the same shape above it, each with its door at
// the same place, of types `left` and `right`, rendered into a one-scene Gibson-layout set (chunks
// of 4 views).
std::string TwinRoomSet(const std::string& tag, const std::string& corridor,
                        const std::string& left, const std::string& right) {
  floc::synth::Layout l;
  l.name = "twins";
  l.rooms.push_back({0, corridor, {{0, 0}, {8, 0}, {8, 1.4}, {0, 1.4}}});
  l.rooms.push_back({1, left, {{0, 1.4}, {4, 1.4}, {4, 4.6}, {0, 4.6}}});
  l.rooms.push_back({2, right, {{4, 1.4}, {8, 1.4}, {8, 4.6}, {4, 4.6}}});
  l.doors.push_back({{1.6, 1.4}, {2.4, 1.4}});
  l.doors.push_back({{5.6, 1.4}, {6.4, 1.4}});
  const floc::synth::Scene scene = floc::synth::BuildScene(l, 5, 0.01);
  floc::synth::CameraModel cam;
  cam.width = 32;
  cam.height = 24;
  std::mt19937_64 rng(11);
  const auto poses = floc::synth::SampleChunks(scene.floorplan, scene.clearance_m, 24, {}, rng);
  const std::string dir = floc::testing::TempDir(tag);
  floc::synth::WriteGibsonScene(dir + "/twins", scene, poses, 4, cam, 0.0, 1, 1);
  floc::WriteFileAtomic(dir + "/split.yaml", "train: []\nval: []\ntest:\n  - twins\n");
  floc::WriteFileAtomic(dir + "/camera.yaml", "F_W: 0.375\nwidth: 32\nheight: 24\n");
  return dir;
}

}  // namespace

TEST_CASE("oracle + room prior (true type): on twin rooms of two types at least the recall without",
          "[eval][room_prior]") {
  const std::string dir = TwinRoomSet("twins_typed", "corridor", "bedroom", "kitchen");
  const auto set = floc::data::FrameSet::Open(dir, "chunks");
  OracleOptions o;
  o.threads = 1;
  const std::string cache = floc::testing::TempDir("twins_cache");
  const ObservationResult plain = EvaluateOracleObservation(set, "test", o, cache);
  o.room_prior.source = "truth";
  o.room_prior.options = {0.1, 1.0};
  const ObservationResult prior = EvaluateOracleObservation(set, "test", o, cache);
  REQUIRE(prior.metrics.n == plain.metrics.n);
  CHECK(prior.metrics.recall_1m >= plain.metrics.recall_1m);
  CHECK(prior.metrics.recall_0_5m >= plain.metrics.recall_0_5m);
  // Every frame whose true pose lies in a room got the evidence.
  CHECK(prior.localizer_stats.at("room_prior_frames") > 0);
  // The same floor with one type everywhere: the prior changes nothing, frame by frame.
  const std::string same = TwinRoomSet("twins_same", "office", "office", "office");
  const auto same_set = floc::data::FrameSet::Open(same, "chunks");
  OracleOptions off;
  off.threads = 1;
  const auto a = EvaluateOracleObservation(same_set, "test", off, cache + "_same");
  const auto b = EvaluateOracleObservation(same_set, "test", o, cache + "_same");
  REQUIRE(a.frames.size() == b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i) CHECK(a.frames[i].error_m == b.frames[i].error_m);
  // Without rooms.png the prior is an error naming the scene; off, the set reads as before.
  std::filesystem::remove(same + "/twins/rooms.png");
  CHECK_THROWS_WITH(
      EvaluateOracleObservation(same_set, "test", o, cache + "_same"),
      Catch::Matchers::Contains("twins") && Catch::Matchers::Contains("no rooms.png"));
  CHECK(EvaluateOracleObservation(same_set, "test", off, cache + "_same").metrics.n == a.metrics.n);
}

TEST_CASE(
    "room prior, classifier source: a one-hot classifier at the true type is the truth source",
    "[eval][room_prior]") {
  const std::string dir = TwinRoomSet("twins_cls", "corridor", "bedroom", "kitchen");
  const auto set = floc::data::FrameSet::Open(dir, "chunks");
  OracleOptions truth, cls;
  truth.threads = cls.threads = 1;
  truth.room_prior.source = "truth";
  cls.room_prior.source = "classifier";
  truth.room_prior.options = cls.room_prior.options = {0.1, 1.0};
  const std::string cache = floc::testing::TempDir("twins_cls_cache");
  const SceneMaps maps = LoadSceneMaps(set.MapPath("twins"), "twins", cls, cache);
  FrameLocalizer a(truth, set.camera().f_w), b(cls, set.camera().f_w);
  a.UseMaps(maps);
  b.UseMaps(maps);
  // The classifier's types in another order than the scene's ids, with one the floor lacks.
  const std::vector<std::string> types = {"office", "kitchen", "corridor", "bedroom"};
  const auto data = set.LoadScene("twins", 0);
  const std::vector<float> rays(static_cast<size_t>(truth.rays.num_rays), 1.5f);
  int compared = 0;
  for (size_t i = 0; i < data.poses.size(); i += 4) {
    const auto& p = data.poses[i];
    const int id = RoomIdAt(maps.rooms, maps.floorplan, p);
    if (id == 0) continue;
    std::vector<float> probs(types.size(), 0.0f);
    probs[std::find(types.begin(), types.end(), maps.rooms.names.at(id)) - types.begin()] = 1.0f;
    a.Begin(i);
    b.Begin(i);
    a.SetTruePose(p);
    b.SetTruePose(p);
    b.SetRoomTypeProbs(probs, types);
    a.ObserveRays(rays);
    b.ObserveRays(rays);
    INFO("frame " << i << " (" << maps.rooms.names.at(id) << ")");
    CHECK(a.likelihood().prob == b.likelihood().prob);
    ++compared;
  }
  CHECK(compared > 5);
  CHECK(a.Stats().at("room_prior_frames") == b.Stats().at("room_prior_frames"));
  // All mass on a type the floor lacks: no evidence, the volume without the prior.
  OracleOptions plain;
  plain.threads = 1;
  FrameLocalizer c(cls, set.camera().f_w), d(plain, set.camera().f_w);
  c.UseMaps(maps);
  d.UseMaps(maps);
  c.Begin(0);
  d.Begin(0);
  c.SetTruePose(data.poses[0]);
  c.SetRoomTypeProbs({1.0f, 0.0f, 0.0f, 0.0f}, types);
  c.ObserveRays(rays);
  d.ObserveRays(rays);
  CHECK(c.likelihood().prob == d.likelihood().prob);
  CHECK(c.Stats().at("room_prior_frames") == 0);
}

TEST_CASE("oracle options: the classifier source needs its folder, and only it reads one",
          "[eval][room_prior]") {
  const auto a = floc::ConfigNode::FromString("room_prior: {source: classifier}\n", "o.yaml");
  CHECK_THROWS_WITH(LoadOracleOptions(a), Catch::Matchers::Contains("room_prior.classifier") &&
                                              Catch::Matchers::Contains("is required"));
  const auto b =
      floc::ConfigNode::FromString("room_prior: {source: truth, classifier: c}\n", "o.yaml");
  CHECK_THROWS_WITH(LoadOracleOptions(b), Catch::Matchers::Contains("read only with source"));
  const auto c =
      floc::ConfigNode::FromString("room_prior: {source: classifier, classifier: c}\n", "o.yaml");
  CHECK(LoadOracleOptions(c).room_prior.classifier == "c");
}

TEST_CASE("oracle options: the room prior's keys are range-checked", "[eval][room_prior]") {
  const auto c = floc::ConfigNode::FromString("room_prior:\n  source: truth\n  eps: 0\n", "o.yaml");
  CHECK_THROWS_WITH(LoadOracleOptions(c), Catch::Matchers::Contains("room_prior.eps"));
  const auto d = floc::ConfigNode::FromString("room_prior:\n  source: labels\n", "o.yaml");
  CHECK_THROWS_WITH(LoadOracleOptions(d), Catch::Matchers::Contains("room_prior.source"));
  const auto e = floc::ConfigNode::FromString("room_prior: {source: truth, beta: 2}\n", "o.yaml");
  const OracleOptions o = LoadOracleOptions(e);
  CHECK(o.room_prior.on());
  CHECK(o.room_prior.options.beta == 2.0);
  CHECK(o.room_prior.options.eps == 0.1);
}

TEST_CASE("band plots: series from a CSV, and bad lines name the file and line", "[eval]") {
  const std::string dir = floc::testing::TempDir("bands");
  const std::string csv = dir + "/r.csv";
  floc::WriteFileAtomic(csv,
                        "x,series,mean,low,high\n1,oracle,0.5,0.4,0.6\n0,oracle,0.7,0.6,0.8\n"
                        "0,prior,0.9,0.85,0.95\n");
  const auto s = LoadBandSeriesCsv(csv);
  REQUIRE(s.size() == 2);
  CHECK(s[0].name == "oracle");
  CHECK(s[0].x == std::vector<double>{0, 1});  // sorted by x
  CHECK(s[0].mean == std::vector<double>{0.7, 0.5});
  WriteBandPlotPng(dir + "/r.png", "t", "repetition", "R@1 m (%)", s);
  CHECK(floc::ReadPng(dir + "/r.png").cols > 0);
  floc::WriteFileAtomic(csv, "x,series,mean,low,high\n0,a,0.5,0.6,0.7\n");
  CHECK_THROWS_WITH(LoadBandSeriesCsv(csv), Catch::Matchers::Contains("r.csv:2"));
  floc::WriteFileAtomic(csv, "x,series,mean,low,high\n0,a,0.5,0.4,0.7\n0,a,0.5,0.4,0.7\n");
  CHECK_THROWS_WITH(LoadBandSeriesCsv(csv),
                    Catch::Matchers::Contains("r.csv:3") && Catch::Matchers::Contains("twice"));
  floc::WriteFileAtomic(csv, "x,series,mean,low\n0,a,0.5,0.4\n");
  CHECK_THROWS_WITH(LoadBandSeriesCsv(csv), Catch::Matchers::Contains("high"));
  // A logarithmic x axis: x = 0 has no logarithm, and nothing is written.
  CHECK_THROWS_WITH(WriteBandPlotPng(dir + "/l.png", "t", "x", "%", s, true),
                    Catch::Matchers::Contains("x = 0") && Catch::Matchers::Contains("oracle"));
  CHECK_FALSE(std::filesystem::exists(dir + "/l.png"));
  floc::WriteFileAtomic(csv,
                        "x,series,mean,low,high\n0.125,a on f,0.2,0.1,0.3\n1,a on f,0.3,0.2,"
                        "0.4\n0.125,a on g,0.2,0.1,0.3\n1,b on f,0.3,0.25,0.35\n");
  WriteBandPlotPng(dir + "/l.png", "t", "fraction", "%", LoadBandSeriesCsv(csv), true);
  CHECK(floc::ReadPng(dir + "/l.png").cols > 0);
}

TEST_CASE("band plots: the y axis is the smallest round range in [0, 1] that holds the values",
          "[eval]") {
  auto same = [](const BandAxis& a, double lo, double hi, double step) {
    return std::abs(a.lo - lo) < 1e-12 && std::abs(a.hi - hi) < 1e-12 &&
           std::abs(a.step - step) < 1e-12;
  };
  CHECK(same(BandPlotAxis(0.11, 0.45), 0.1, 0.45, 0.05));
  CHECK(same(BandPlotAxis(0.233, 0.287), 0.23, 0.29, 0.01));
  CHECK(same(BandPlotAxis(0.0, 1.0), 0.0, 1.0, 0.2));
  CHECK(same(BandPlotAxis(-0.3, 1.4), 0.0, 1.0, 0.2));   // intervals past [0, 1] are cut
  CHECK(same(BandPlotAxis(0.5, 0.5), 0.49, 0.5, 0.01));  // one value: a step below it
  CHECK(same(BandPlotAxis(0.0, 0.0), 0.0, 0.01, 0.01));
  for (double lo = 0; lo <= 1; lo += 0.07)
    for (double hi = lo; hi <= 1; hi += 0.05) {
      const BandAxis a = BandPlotAxis(lo, hi);
      CHECK(a.lo <= lo + 1e-12);
      CHECK(a.hi >= hi - 1e-12);
      CHECK(std::round((a.hi - a.lo) / a.step) <= 8);
      CHECK(a.lo >= 0);
      CHECK(a.hi <= 1 + 1e-12);
    }
  CHECK_THROWS(BandPlotAxis(0.5, 0.4));
}

TEST_CASE("figure 3 bands: seed-mean recall, a floor bootstrap that is tight where floors agree",
          "[eval]") {
  using floc::eval::HistoryCurves;
  // 4 pieces on 2 floors, history lengths 1 and 10; two seeds.
  HistoryCurves c;
  c.method = "M";
  c.history = {1, 10};
  c.floor = {0, 0, 1, 1};
  c.errors = {{{0.1, 3.0, 0.1, 3.0}, {0.1, 0.1, 0.1, 0.1}},   // seed 0
              {{0.1, 0.1, 3.0, 3.0}, {0.1, 0.1, 0.1, 3.0}}};  // seed 1
  floc::eval::CheckHistoryCurves({c});
  const std::vector<double> th = {0.05, 0.5, 5.0};
  const floc::eval::RecallCurve h1 = floc::eval::HistoryRecall(c, 0, th, 500, 3);
  CHECK(h1.mean == std::vector<double>{0.0, 0.5, 1.0});
  // Every resample's recall at 0.05 m and 5 m is 0 and 1: the band is the mean there.
  CHECK(h1.low[0] == 0.0);
  CHECK(h1.high[0] == 0.0);
  CHECK(h1.low[2] == 1.0);
  CHECK(h1.high[2] == 1.0);
  // At 0.5 m the floors and seeds disagree (floor 0: 1/2 and 1, floor 1: 1/2 and 0).
  CHECK(h1.low[1] < 0.5);
  CHECK(h1.high[1] > 0.5);
  CHECK(h1.low[1] >= 0.0);
  CHECK(h1.high[1] <= 1.0);
  const floc::eval::RecallCurve h10 = floc::eval::HistoryRecall(c, 1, th, 500, 3);
  CHECK(h10.mean[1] == Approx(7.0 / 8));
  // Deterministic for a seed.
  CHECK(floc::eval::HistoryRecall(c, 0, th, 500, 3).low == h1.low);
  // A seed with other pieces is refused.
  HistoryCurves bad = c;
  bad.errors[1][0].pop_back();
  CHECK_THROWS_WITH(floc::eval::CheckHistoryCurves({bad}), Catch::Contains("other pieces"));
}
