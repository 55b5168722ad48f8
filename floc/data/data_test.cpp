#include <catch2/catch.hpp>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/dataset.h"
#include "floc/data/rooms.h"
#include "floc/data/text_io.h"
#include "floc/geometry/camera.h"
#include "floc/synth/builtin_scene.h"
#include "tests/testing.h"

using namespace floc::data;
using Catch::Matchers::Contains;
using floc::WriteFileAtomic;
using floc::synth::BuiltinSetOptions;
using floc::synth::WriteBuiltinSets;

TEST_CASE("poses.txt: values, a missing column and a non-number name file and line", "[data]") {
  const std::string dir = floc::testing::TempDir("poses");
  WriteFileAtomic(dir + "/ok.txt", "1 2 0.5\n-3.5 4e-1 3.14 \n\n");
  const auto p = LoadPoses(dir + "/ok.txt");
  REQUIRE(p.size() == 2);
  CHECK(p[1].x_m == -3.5);
  CHECK(p[1].y_m == Approx(0.4));
  WriteFileAtomic(dir + "/short.txt", "1 2 0.5\n1 2\n");
  REQUIRE_THROWS_WITH(LoadPoses(dir + "/short.txt"),
                      Contains("short.txt:2") && Contains("expected 3"));
  WriteFileAtomic(dir + "/word.txt", "1 2 0.5\n1 x2 0\n");
  REQUIRE_THROWS_WITH(LoadPoses(dir + "/word.txt"),
                      Contains("word.txt:2") && Contains("'x2' is not a number"));
  REQUIRE_THROWS_WITH(LoadPoses(dir + "/missing.txt"),
                      Contains("missing.txt") && Contains("not found"));
}

TEST_CASE("depthN.txt: wrong length and NaN name file and line", "[data]") {
  const std::string dir = floc::testing::TempDir("depth");
  WriteFileAtomic(dir + "/d.txt", "1 2 3 4 \n5 6 7 8\n");
  CHECK(LoadDepths(dir + "/d.txt", 4).size() == 2);
  REQUIRE_THROWS_WITH(LoadDepths(dir + "/d.txt", 5),
                      Contains("d.txt:1") && Contains("expected 5 depths, got 4"));
  WriteFileAtomic(dir + "/nan.txt", "1 2 3 4\n5 nan 7 8\n");
  REQUIRE_THROWS_WITH(LoadDepths(dir + "/nan.txt", 4),
                      Contains("nan.txt:2") && Contains("not finite"));
}

namespace {

// One small floor: builtin_f with 3 chunks, builtin_t with 30 frames.
std::vector<std::string> SmallSets(const std::string& tag) {
  BuiltinSetOptions o;
  o.num_scenes = 1;
  o.chunks_per_scene = 3;
  o.trajectory_frames = 30;
  o.width_m = 5;
  o.height_m = 4;
  return WriteBuiltinSets(floc::testing::TempDir(tag), o);
}

}  // namespace

TEST_CASE("split.yaml: a listed scene that does not exist, and unknown keys", "[data]") {
  const auto sets = SmallSets("split");
  const std::string root = sets[0] + "/..";
  const auto ok = FrameSet::Open(sets[0]);
  CHECK(ok.layout() == SetLayout::kChunks);
  CHECK(FrameSet::Open(sets[1]).layout() == SetLayout::kTrajectory);
  CHECK(ok.split().test.size() == 1);
  CHECK(ok.camera().from_file);

  WriteFileAtomic(sets[0] + "/split.yaml", "train: []\nval: []\ntest: [scene_000, scene_999]\n");
  REQUIRE_THROWS_WITH(FrameSet::Open(sets[0]), Contains("scene_999") && Contains("does not exist"));
  WriteFileAtomic(sets[0] + "/split.yaml", "train: []\ntset: [scene_000]\n");
  REQUIRE_THROWS_WITH(FrameSet::Open(sets[0]),
                      Contains("unknown key 'tset'") && Contains("did you mean 'test'"));
  REQUIRE_THROWS_WITH(FrameSet::Open(root + "/nope"), Contains("not found"));
}

TEST_CASE("scene: depth lines must match the poses, chunks must be whole", "[data]") {
  const auto sets = SmallSets("scene");
  const auto set = FrameSet::Open(sets[0]);
  const auto s = set.LoadScene("scene_000", 40);
  CHECK(s.poses.size() == 12);
  CHECK(s.depths.size() == 12);
  const std::string d = set.SceneDir("scene_000");
  WriteFileAtomic(d + "/depth40.txt",
                  floc::ReadFile(d + "/depth40.txt") + std::string(40 * 2, ' ') + "1\n");
  REQUIRE_THROWS_WITH(set.LoadScene("scene_000", 40), Contains("depth40.txt:13"));
  WriteFileAtomic(d + "/poses.txt", floc::ReadFile(d + "/poses.txt") + "0 0 0\n");
  REQUIRE_THROWS_WITH(set.LoadScene("scene_000", 0), Contains("whole number of 4-view chunks"));
}

TEST_CASE("builtin sets: deterministic, poses in free space, depths agree with the map", "[data]") {
  BuiltinSetOptions o;
  o.num_scenes = 1;
  o.chunks_per_scene = 5;
  o.trajectory_frames = 60;
  const std::string a = floc::testing::TempDir("b1"), b = floc::testing::TempDir("b2");
  const auto sa = WriteBuiltinSets(a, o);
  WriteBuiltinSets(b, o);
  CHECK(floc::ReadFile(sa[0] + "/scene_000/poses.txt") ==
        floc::ReadFile(b + "/builtin_f/scene_000/poses.txt"));
  CHECK(floc::ReadFile(sa[1] + "/scene_000/map.png") ==
        floc::ReadFile(b + "/builtin_t/scene_000/map.png"));
  for (const auto& set_dir : sa) {
    const auto set = FrameSet::Open(set_dir);
    const auto s = set.LoadScene("scene_000", 160);
    const auto fp = floc::geometry::Floorplan::LoadPng(set.MapPath("scene_000"), 0.01);
    for (size_t i = 0; i < s.poses.size(); ++i) {
      REQUIRE(fp.IsFreeWorld(s.poses[i].x_m, s.poses[i].y_m));
      const auto d = floc::geometry::ColumnDepths(fp, s.poses[i], 160, 3.0 / 8.0, 15.0);
      for (int c = 0; c < 160; c += 31) REQUIRE(s.depths[i][c] == Approx(d[c]).margin(2e-6));
    }
  }
}

TEST_CASE("Structured3D scene: five values per pose line", "[data]") {
  const std::string dir = floc::testing::TempDir("s3d");
  WriteFileAtomic(dir + "/poses_map.txt", "100 200 0.5 0.01 -0.02\n101 201 0.6 0 0\n");
  floc::geometry::Floorplan(10, 10, std::vector<uint8_t>(100, 255), 0.02).SavePng(dir + "/map.png");
  WriteFileAtomic(dir + "/depth40.txt", std::string("1 ") + std::string() + "\n");
  const auto s = LoadS3dScene(dir, 0);
  REQUIRE(s.frames.size() == 2);
  CHECK(s.frames[0].pitch_rad == Approx(-0.02));
  WriteFileAtomic(dir + "/poses_map.txt", "100 200 0.5\n");
  REQUIRE_THROWS_WITH(LoadS3dScene(dir, 0), Contains("poses_map.txt:1") && Contains("expected 5"));
}

TEST_CASE("rooms.png and rooms.yaml: round trip, and bad tables or images name the file",
          "[data]") {
  const std::string dir = floc::testing::TempDir("rooms");
  CHECK_FALSE(HasRoomRaster(dir));
  CHECK_THROWS_WITH(LoadRoomRaster(dir), Contains("no rooms.png") && Contains(dir));
  RoomRaster r;
  r.rows = 2;
  r.cols = 3;
  r.ids = {0, 1, 1, 2, 2, 0};
  r.names = {{1, "bedroom"}, {2, "kitchen"}, {4, "storage"}};
  SaveRoomRaster(dir, r);
  REQUIRE(HasRoomRaster(dir));
  const RoomRaster back = LoadRoomRaster(dir, 2, 3);
  CHECK(back.ids == r.ids);
  CHECK(back.names == r.names);
  CHECK(back.NumIds() == 5);
  CHECK(back.IdAt(1, 0) == 2);
  CHECK(back.IdAt(5, 0) == 0);
  CHECK_THROWS_WITH(LoadRoomRaster(dir, 3, 3), Contains("rooms.png") && Contains("map.png"));
  const std::string yaml = dir + "/rooms.yaml";
  WriteFileAtomic(yaml, "types:\n  1: bedroom\n  300: kitchen\n");
  CHECK_THROWS_WITH(LoadRoomRaster(dir), Contains("rooms.yaml:3") && Contains("1..255"));
  WriteFileAtomic(yaml, "types:\n  1: bedroom\n  2: bedroom\n");
  CHECK_THROWS_WITH(LoadRoomRaster(dir), Contains("rooms.yaml") && Contains("named twice"));
  WriteFileAtomic(yaml, "types:\n  1: bedroom\n");
  CHECK_THROWS_WITH(LoadRoomRaster(dir), Contains("id 2 occurs in the image"));
  WriteFileAtomic(yaml, "types:\n  1: bedroom\n  2: kitchen\ncolours: {}\n");
  CHECK_THROWS_WITH(LoadRoomRaster(dir), Contains("colours"));
}
