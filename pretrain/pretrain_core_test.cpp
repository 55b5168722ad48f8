// The torch-free parts of the pre-training: constraint rules, refined distances, the kNN graph
// (fast against plain), InfoMap on planted clusters, cluster quality, lambda calibration,
// cleaning, and the collection reader's errors.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/geometry/camera.h"
#include "floc/synth/generator.h"
#include "floc/synth/renderer.h"
#include "floc/synth/scene.h"
#include "pretrain/cleaning.h"
#include "pretrain/clustering.h"
#include "pretrain/collection.h"
#include "pretrain/constraints.h"
#include "pretrain/correspondence.h"
#include "tests/testing.h"

using Catch::Matchers::Contains;
using namespace floc;
using namespace floc::pretrain;

namespace {

ImageMeta Meta(int scene, int episode, int position, Difficulty d) {
  ImageMeta m;
  m.scene = scene;
  m.episode = episode;
  m.position = position;
  m.difficulty = d;
  return m;
}

Embeddings RandomEmbeddings(int n, int d, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> g;
  Embeddings f(n, d);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < d; ++k) f(i, k) = g(rng);
    f.row(i).normalize();
  }
  return f;
}

}  // namespace

TEST_CASE("constraint rules: each rule and their precedence") {
  const auto E = Difficulty::kEasy, M = Difficulty::kMedium, H = Difficulty::kHard;
  // Rule 1: different scenes, even when every other field agrees.
  CHECK(ConstraintValue(Meta(0, 3, 7, E), Meta(1, 3, 7, E)) == -1.0f);
  // Rule 2: same capture position (and so the same episode), before the difficulty rules.
  CHECK(ConstraintValue(Meta(0, 3, 7, E), Meta(0, 3, 7, E)) == 1.0f);
  CHECK(ConstraintValue(Meta(0, 3, 7, H), Meta(0, 3, 7, H)) == 1.0f);
  // Rule 3: same episode, both easy, other position.
  CHECK(ConstraintValue(Meta(0, 3, 7, E), Meta(0, 3, 8, E)) == 0.5f);
  // Rule 4: same episode, both hard.
  CHECK(ConstraintValue(Meta(0, 3, 7, H), Meta(0, 3, 8, H)) == -0.5f);
  // Otherwise 0: medium episodes, other episodes of the same scene, mixed difficulties.
  CHECK(ConstraintValue(Meta(0, 3, 7, M), Meta(0, 3, 8, M)) == 0.0f);
  CHECK(ConstraintValue(Meta(0, 3, 7, E), Meta(0, 4, 9, E)) == 0.0f);
  CHECK(ConstraintValue(Meta(0, 3, 7, E), Meta(0, 3, 8, H)) == 0.0f);
}

TEST_CASE("refined distance on a tiny example equals D - lambda M by hand") {
  Embeddings f(3, 2);
  f << 1, 0, 0, 1, std::sqrt(0.5f), std::sqrt(0.5f);
  const std::vector<ImageMeta> meta = {Meta(0, 0, 0, Difficulty::kEasy),
                                       Meta(0, 0, 1, Difficulty::kEasy),
                                       Meta(1, 1, 2, Difficulty::kHard)};
  const Eigen::MatrixXf r = RefinedDistanceDense(f, meta, 0.25);
  // (0,1): cos 0, D 1, M +0.5 (same easy episode) -> 0.875; (0,2): cos .7071, D .2929, M -1 ->
  // .5429.
  CHECK(r(0, 1) == Approx(1.0 - 0.25 * 0.5).margin(1e-6));
  CHECK(r(0, 2) == Approx(1.0 - std::sqrt(0.5) + 0.25).margin(1e-6));
  CHECK(r(1, 2) == Approx(1.0 - std::sqrt(0.5) + 0.25).margin(1e-6));
  CHECK(r(2, 2) == Approx(0.0 - 0.25).margin(1e-6));  // same position with itself: M = +1
  CHECK(r(1, 0) == Approx(r(0, 1)).margin(1e-7));
}

TEST_CASE("blocked kNN under R equals the kNN of the dense R") {
  const int n = 300;
  const Embeddings f = RandomEmbeddings(n, 16, 3);
  std::vector<ImageMeta> meta(n);
  for (int i = 0; i < n; ++i)
    meta[i] = Meta(i % 3, i / 10, i / 5, static_cast<Difficulty>((i / 10) % 3));
  for (double lambda : {0.0, 0.4}) {
    KnnOptions o;
    o.k = 7;
    o.lambda = lambda;
    o.min_similarity = -10.0f;
    o.block_rows = 37;  // blocks that do not divide n
    const SparseGraph fast = RefinedKnn(f, meta, o);
    const SparseGraph plain = KnnFromDense(RefinedDistanceDense(f, meta, lambda), o);
    REQUIRE(fast.edges() == plain.edges());
    for (size_t e = 0; e < fast.edges(); ++e) {
      REQUIRE(fast.src[e] == plain.src[e]);
      REQUIRE(fast.dst[e] == plain.dst[e]);
      REQUIRE(fast.weight[e] == Approx(plain.weight[e]).margin(1e-5));
    }
  }
}

TEST_CASE(
    "refinement moves neighbours: a different-scene twin drops out, a same-position image comes "
    "in") {
  // 3 is 1's twin in scene 1, so that 1's own nearest neighbour stays in its scene.
  Embeddings f(4, 2);
  f << 1, 0, 0.99f, std::sqrt(1 - 0.99f * 0.99f), 0.9f, std::sqrt(1 - 0.81f), 0.99f,
      std::sqrt(1 - 0.99f * 0.99f);
  const std::vector<ImageMeta> meta = {
      Meta(0, 0, 0, Difficulty::kMedium), Meta(1, 1, 1, Difficulty::kMedium),
      Meta(0, 0, 0, Difficulty::kMedium), Meta(1, 1, 1, Difficulty::kMedium)};
  KnnOptions o;
  o.k = 1;
  o.min_similarity = -10.0f;
  const SparseGraph plain = RefinedKnn(f, meta, o);  // 0's nearest is 1 (cos .99)
  REQUIRE(plain.edges() >= 1);
  CHECK(plain.src[0] == 0);
  CHECK(plain.dst[0] == 1);
  o.lambda = 0.5;
  const SparseGraph refined =
      RefinedKnn(f, meta, o);  // now 2 (same position), and 1 is pushed away
  bool has02 = false, has01 = false;
  for (size_t e = 0; e < refined.edges(); ++e) {
    has02 |= refined.src[e] == 0 && refined.dst[e] == 2;
    has01 |= refined.src[e] == 0 && refined.dst[e] == 1;
  }
  CHECK(has02);
  CHECK_FALSE(has01);
}

TEST_CASE("InfoMap recovers planted clusters and marks small ones as outliers") {
  // 6 dense groups of 12 with weak links between consecutive groups, plus 2 isolated pairs.
  SparseGraph g;
  const int groups = 6, size = 12;
  g.nodes = groups * size + 4;
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<float> u(0.6f, 1.0f);
  auto add = [&](int a, int b, float w) {
    g.src.push_back(std::min(a, b));
    g.dst.push_back(std::max(a, b));
    g.weight.push_back(w);
  };
  for (int c = 0; c < groups; ++c) {
    for (int i = 0; i < size; ++i) {
      for (int j = i + 1; j < size; ++j) add(c * size + i, c * size + j, u(rng));
    }
    add(c * size, ((c + 1) % groups) * size + 1, 0.05f);
  }
  add(groups * size, groups * size + 1, 1.0f);
  add(groups * size + 2, groups * size + 3, 1.0f);
  ClusterOptions o;
  o.min_cluster_size = 4;
  const Clustering c = InfoMapClusters(g, o);
  CHECK(c.clusters == groups);
  CHECK(c.outliers == 4);
  std::vector<int> truth(g.nodes, -1);
  for (int i = 0; i < groups * size; ++i) truth[i] = i / size;
  const ClusterQuality q = EvaluateClusters(c.labels, truth);
  CHECK(q.purity == Approx(1.0));
  CHECK(q.nmi == Approx(1.0));
  for (int i = groups * size; i < g.nodes; ++i) CHECK(c.labels[i] == -1);
  // Same seed, same partition.
  CHECK(InfoMapClusters(g, o).labels == c.labels);
}

TEST_CASE("cluster purity and NMI equal a hand computation") {
  // Clusters {0,0,1} and {1,1}: purity (2 + 2) / 5.
  const std::vector<int> labels = {0, 0, 0, 1, 1, -1}, rooms = {5, 5, 6, 6, 6, 5};
  const ClusterQuality q = EvaluateClusters(labels, rooms);
  CHECK(q.images == 5);
  CHECK(q.purity == Approx(0.8));
  // MI = sum p(l,r) log(p(l,r) / p(l) p(r)); H(L) = H(R) = H(3/5, 2/5).
  const double p = 0.2, mi = 2 * p * std::log(2 * p / (0.6 * 0.4)) + p * std::log(p / (0.6 * 0.6)) +
                             2 * p * std::log(2 * p / (0.4 * 0.6));
  const double h = -(0.6 * std::log(0.6) + 0.4 * std::log(0.4));
  CHECK(q.nmi == Approx(mi / h).epsilon(1e-9));
  CHECK(EvaluateClusters({0, 1, 2}, {7, 7, 7}).purity == Approx(1.0));
}

TEST_CASE("lambda calibration: constraints that predict the clusters get a positive lambda") {
  // Two scenes with identical appearance: appearance alone cannot separate them, the scene
  // constraint (-1 across scenes) can, so the fitted lambda is positive and large.
  const int n = 200;
  Embeddings f = RandomEmbeddings(n, 8, 9);
  std::vector<ImageMeta> meta(n);
  std::vector<int> labels(n);
  for (int i = 0; i < n; ++i) {
    meta[i] = Meta(i % 2, i, i, Difficulty::kMedium);
    labels[i] = i % 2;
  }
  for (int i = 0; i < n; ++i) f.row(i) = f.row(i % 20);  // appearance repeats every 20 images
  KnnOptions o;
  o.k = 10;
  o.min_similarity = -10.0f;
  const SparseGraph g = RefinedKnn(f, meta, o);
  const LambdaFit fit = FitLambda(f, meta, labels, g, 1.0);
  REQUIRE(fit.ok);
  CHECK(fit.lambda > 0.5);
  // Labels unrelated to the scenes: no reason for refinement.
  for (int i = 0; i < n; ++i) labels[i] = (i / 2) % 2;
  const LambdaFit none = FitLambda(f, meta, labels, g, 1.0);
  CHECK((!none.ok || none.lambda < 0.1));
}

TEST_CASE("cleaning rejects a flat image and keeps a textured one") {
  CleaningOptions o;
  const cv::Mat flat(96, 96, CV_8UC3, cv::Scalar(120, 130, 140));
  CHECK(CountSegments(flat, o) == 1);
  cv::Mat textured(96, 96, CV_8UC3, cv::Scalar(200, 200, 200));
  std::mt19937_64 rng(2);
  std::uniform_int_distribution<int> c(0, 255);
  for (int by = 0; by < 4; ++by) {
    for (int bx = 0; bx < 4; ++bx) {
      cv::rectangle(textured, cv::Rect(bx * 24, by * 24, 24, 24),
                    cv::Scalar(c(rng), c(rng), c(rng)), cv::FILLED);
    }
  }
  CHECK(CountSegments(textured, o) >= o.min_segments);
  // Through the collection: one blank and one textured capture.
  const std::string dir = testing::TempDir("clean");
  cv::imwrite(dir + "/a.png", flat);
  cv::imwrite(dir + "/b.png", textured);
  WriteFileAtomic(dir + "/captures.csv",
                  "image,scene,episode,difficulty,position,position_id,heading,x,y,yaw\n"
                  "a.png,s0,0,easy,start,0,0,0,0,0\nb.png,s0,0,easy,start,0,1,0,0,0\n");
  CollectionOptions co;
  co.episodes_dir = dir;
  const Collection col = ReadCollection(co);
  const CleaningResult r = CleanCollection(col, o);
  CHECK(r.dropped == 1);
  CHECK_FALSE(r.keep[0]);
  CHECK(r.keep[1]);
  WriteCleaningSheet(dir + "/sheet.png", col, r);
  CHECK(FileExists(dir + "/sheet.png"));
}

TEST_CASE("collection: ids, training scenes only, and clear errors for bad metadata") {
  const std::string dir = testing::TempDir("collect");
  const cv::Mat img(8, 8, CV_8UC3, cv::Scalar(1, 2, 3));
  for (const char* n : {"a.png", "b.png", "c.png"}) cv::imwrite(dir + "/" + n, img);
  const std::string head = "image,scene,episode,difficulty,position,position_id,heading,x,y,yaw\n";
  WriteFileAtomic(dir + "/captures.csv",
                  head +
                      "a.png,s0,0,hard,start,0,0,0,0,0\nb.png,s0,0,hard,goal,1,0,0,0,0\n"
                      "c.png,s1,0,easy,start,0,0,0,0,0\n");
  WriteFileAtomic(dir + "/split.yaml", "train: [s0]\nval: [s1]\ntest: []\n");
  CollectionOptions o;
  o.episodes_dir = dir;
  const Collection all = ReadCollection(o);
  REQUIRE(all.size() == 3);
  CHECK(all.meta[0].episode == all.meta[1].episode);
  CHECK(all.meta[0].position != all.meta[1].position);
  CHECK(all.meta[2].episode != all.meta[0].episode);  // episode 0 of another scene
  CHECK(all.meta[2].position != all.meta[0].position);
  REQUIRE(all.poses.size() == 3);  // x, y, yaw: the capture poses (for depth_align)
  o.split_file = dir + "/split.yaml";
  const Collection train = ReadCollection(o);
  CHECK(train.size() == 2);
  CHECK(train.poses.size() == 2);
  CHECK(Subset(all, {false, true, true}).poses.size() == 2);
  o.split_file.clear();
  // Poses are optional, but all three columns or none; present ones must be numbers.
  WriteFileAtomic(dir + "/captures.csv",
                  "image,scene,episode,difficulty,position_id\na.png,s0,0,hard,0\n");
  CHECK(ReadCollection(o).poses.empty());
  WriteFileAtomic(dir + "/captures.csv",
                  "image,scene,episode,difficulty,position_id,x,y\na.png,s0,0,hard,0,1,2\n");
  CHECK_THROWS_WITH(ReadCollection(o), Contains("x, y, yaw"));
  WriteFileAtomic(dir + "/captures.csv", head + "a.png,s0,0,hard,start,0,0,0,nan,0\n");
  CHECK_THROWS_WITH(ReadCollection(o),
                    Contains("captures.csv:2 (y)") && Contains("not a finite number"));

  WriteFileAtomic(dir + "/captures.csv",
                  head + "a.png,s0,0,hard,start,0,0,0,0,0\nb.png,s0,1,tricky,start,1,0,0,0,0\n");
  CHECK_THROWS_WITH(ReadCollection(o),
                    Contains("captures.csv:3") && Contains("unknown difficulty 'tricky'"));
  WriteFileAtomic(
      dir + "/captures.csv",
      head + "a.png,s0,0,hard,start,0,0,0,0,0\nmissing.png,s0,1,easy,start,1,0,0,0,0\n");
  CHECK_THROWS_WITH(ReadCollection(o),
                    Contains("captures.csv:3") && Contains("missing.png does not exist"));
  WriteFileAtomic(dir + "/captures.csv", head + "a.png,s0,zero,hard,start,0,0,0,0,0\n");
  CHECK_THROWS_WITH(ReadCollection(o), Contains("captures.csv:2") && Contains("not an integer"));
  WriteFileAtomic(dir + "/captures.csv", "image,scene\na.png,s0\n");
  CHECK_THROWS_WITH(ReadCollection(o), Contains("no column 'episode'"));
  o.episodes_dir = dir + "/nowhere";
  CHECK_THROWS_WITH(ReadCollection(o), Contains("no such file"));
}

TEST_CASE("correspondence: a pixel under known relative poses lands where geometry says") {
  using floc::geometry::Pose2;
  using floc::pretrain::CameraPoint;
  const floc::pretrain::ViewCamera cam{128, 128, 0.5};  // f = 64 px, centre 63.5
  // The centre pixel at 3 m, seen from 1 m further along the optical axis: centre, 2 m.
  CameraPoint q = floc::pretrain::MoveToView(floc::pretrain::Unproject(cam, 63.5, 63.5, 3.0),
                                             Pose2{0, 0, 0}, Pose2{1, 0, 0});
  CHECK(q.fwd == Approx(2.0));
  CHECK(q.left == Approx(0.0).margin(1e-12));
  double u = 0, v = 0;
  REQUIRE(floc::pretrain::Project(cam, q, &u, &v));
  CHECK(u == Approx(63.5));
  CHECK(v == Approx(63.5));
  // From 1 m to the left (+y at yaw 0) the point is 1 m to the right: u = cx + f / 3.
  q = floc::pretrain::MoveToView(floc::pretrain::Unproject(cam, 63.5, 63.5, 3.0), Pose2{0, 0, 0},
                                 Pose2{0, 1, 0});
  REQUIRE(floc::pretrain::Project(cam, q, &u, &v));
  CHECK(u == Approx(63.5 + 64.0 / 3.0));
  // A camera turned by 90 degrees at the same place does not see it (it is beside it).
  q = floc::pretrain::MoveToView(floc::pretrain::Unproject(cam, 63.5, 63.5, 3.0), Pose2{0, 0, 0},
                                 Pose2{0, 0, M_PI / 2});
  CHECK_FALSE(floc::pretrain::Project(cam, q, &u, &v));
  // Rows: 1 m above the axis at 2 m ahead is f / 2 pixels above the centre.
  const CameraPoint up = floc::pretrain::Unproject(cam, 63.5, 63.5 - 32.0, 2.0);
  CHECK(up.up == Approx(1.0));
}

TEST_CASE("correspondence: matches of a rendered pair reproject within a pixel and see one class") {
  using floc::geometry::Pose2;
  const floc::synth::Scene s =
      floc::synth::BuildScene(floc::synth::GenerateLayout(5, {}, "corr"), 5, 0.01);
  floc::synth::CameraModel cam;
  cam.width = 128;
  cam.height = 128;
  cam.f_w = 0.5;
  // Two free poses of one floor a few decimetres apart, turned a little.
  Pose2 a{0, 0, 0};
  bool found = false;
  for (int r = 0; r < s.floorplan.rows() && !found; r += 7)
    for (int c = 0; c < s.floorplan.cols() && !found; c += 7) {
      const double x = s.floorplan.ColToWorld(c), y = s.floorplan.RowToWorld(r);
      auto clear = [&](double px, double py) {
        const int cc = static_cast<int>(s.floorplan.WorldToCol(px)),
                  rr = static_cast<int>(s.floorplan.WorldToRow(py));
        return s.RoomAtWorld(px, py) >= 0 && s.floorplan.InBounds(rr, cc) &&
               s.clearance_m[static_cast<size_t>(rr) * s.floorplan.cols() + cc] > 0.3;
      };
      if (!clear(x, y) || !clear(x + 0.4, y + 0.1)) continue;
      if (floc::geometry::ColumnDepths(s.floorplan, {x, y, 0.3}, 8, 0.5, 20.0)[4] < 2.0) continue;
      a = {x, y, 0.3};
      found = true;
    }
  REQUIRE(found);
  const Pose2 b{a.x_m + 0.4, a.y_m + 0.1, 0.45};
  floc::synth::RenderTargets ta, tb;
  floc::synth::Render(s, a, cam, {}, &ta);
  floc::synth::Render(s, b, cam, {}, &tb);
  const floc::pretrain::ViewCamera vc{128, 128, 0.5};
  const auto ga = floc::pretrain::SampleDepth(ta.depth_mm, 128, 128, 4);
  const auto gb = floc::pretrain::SampleDepth(tb.depth_mm, 128, 128, 4);
  CHECK(ga.rows == 32);
  CHECK(ga.U(0) == 2);
  const auto m = floc::pretrain::Correspondences(vc, a, ga, b, gb, {});
  REQUIRE(m.size() > 300);  // most of a's view is in b's
  int close = 0, same = 0;
  for (const auto& k : m) {
    const int r = k.sample / ga.cols, c = k.sample % ga.cols;
    // b's full-resolution pixel there, unprojected with its own depth and moved back to a.
    const int ub = std::clamp(static_cast<int>(std::lround(k.u)), 0, 127);
    const int vb = std::clamp(static_cast<int>(std::lround(k.v)), 0, 127);
    const double d = tb.depth_mm[static_cast<size_t>(vb) * 128 + ub] / 1000.0;
    double u = 0, v = 0;
    REQUIRE(floc::pretrain::Project(
        vc, floc::pretrain::MoveToView(floc::pretrain::Unproject(vc, ub, vb, d), b, a), &u, &v));
    close += std::hypot(u - ga.U(c), v - ga.V(r)) <= 1.0;
    same += ta.classes[static_cast<size_t>(ga.V(r)) * 128 + ga.U(c)] ==
            tb.classes[static_cast<size_t>(vb) * 128 + ub];
  }
  CHECK(close >= 0.95 * m.size());
  CHECK(same >= 0.97 * m.size());
  // A view turned away sees none of them.
  const auto away =
      floc::pretrain::Correspondences(vc, a, ga, {a.x_m, a.y_m, a.yaw_rad + M_PI}, gb, {});
  CHECK(away.empty());
}

TEST_CASE("voxel box: a voxel's centre round-trips through a view and grid_sample coordinates") {
  using floc::geometry::Pose2;
  using floc::pretrain::CameraPoint;
  const floc::pretrain::VoxelBox box{8, 6, 4, 2.0, -1.0, 1.0};
  REQUIRE(box.Count() == 192);
  // Voxel (x 5, y 1, z 3): forward -2 + 5.5 * 0.5, left -2 + 1.5 * 4 / 6, up -1 + 3.5 * 0.5.
  const int64_t index = (3 * 6 + 1) * 8 + 5;
  const CameraPoint c = box.Centre(index);
  CHECK(c.fwd == Approx(0.75));
  CHECK(c.left == Approx(-1.0));
  CHECK(c.up == Approx(0.75));
  CHECK(box.Contains(c));
  CHECK_FALSE(box.Contains({2.5, 0, 0}));
  CHECK_FALSE(box.Contains({0, 0, 1.2}));
  const auto n = box.Normalized(c);
  CHECK(n[0] == Approx((5 + 0.5) / 8 * 2 - 1));
  CHECK(n[1] == Approx((1 + 0.5) / 6 * 2 - 1));
  CHECK(n[2] == Approx((3 + 0.5) / 4 * 2 - 1));
  // Into a view turned 30 degrees left at (0.1, -0.2), projected, unprojected at its depth,
  // and back: the centre again.
  const floc::pretrain::ViewCamera cam{64, 48, 0.5};
  const Pose2 box_pose{0, 0, 0}, view{0.1, -0.2, M_PI / 6};
  const CameraPoint q = floc::pretrain::MoveToView(c, box_pose, view);
  double u = 0, v = 0;
  REQUIRE(floc::pretrain::Project(cam, q, &u, &v));
  const CameraPoint back =
      floc::pretrain::MoveToView(floc::pretrain::Unproject(cam, u, v, q.fwd), view, box_pose);
  CHECK(back.fwd == Approx(c.fwd));
  CHECK(back.left == Approx(c.left));
  CHECK(back.up == Approx(c.up));
}
