#include <catch2/catch.hpp>
#include <filesystem>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/dataset.h"
#include "floc/data/rooms.h"
#include "floc/data/s3d_rooms.h"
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

// tests/fixtures/structured3d/annotation_3d.json, made by hand in Structured3D's format (mm,
// shifted by (-1234, 567) so that the 0.5 m rounding of the grid matters): a 3 x 2 m bedroom, a
// 2 x 2 m bathroom beside it, an undefined 2 x 1 m room below the bedroom, a door floor in their
// shared wall, a window floor reaching 4 m outside (not part of the grid), an outer wall and a
// ceiling plane (neither drawn). At 0.1 m/px the grid spans x -1.5 .. 4.0 m, y 0.5 .. 4.0 m.
TEST_CASE("Structured3D annotation_3d.json: room polygons on the viewmap grid and bad files named",
          "[data]") {
  const std::string fixture =
      std::string(FLOC_SOURCE_DIR) + "/tests/fixtures/structured3d/annotation_3d.json";
  const RoomRaster r = S3dRoomRaster(fixture, 0.1);
  CHECK(r.cols == 55);
  CHECK(r.rows == 35);
  const auto id = [&r](const std::string& name) {
    for (const auto& [i, n] : r.names)
      if (n == name) return i;
    return -1;
  };
  REQUIRE(r.names.size() == S3dRoomTypes().size());
  CHECK(id("living_room") == 1);
  CHECK(r.IdAt(10, 15) == id("bedroom"));   // x 0.0 m, y 1.5 m
  CHECK(r.IdAt(10, 42) == id("bathroom"));  // x 2.7 m
  CHECK(r.IdAt(25, 10) == 0);               // the undefined room
  CHECK(r.IdAt(12, 32) == 0);               // the door in the shared wall
  CHECK(r.IdAt(32, 45) == 0);               // outside every room
  CHECK(r.IdAt(5, 54) == 0);                // under the window: not drawn
  CHECK(r.IdAt(0, 2) == id("bedroom"));     // the bedroom's corner at pixel (2.66, 0.67)
  CHECK(r.IdAt(0, 1) == 0);
  // At F3Loc's 0.02 m/px the grid is 5x finer; a map.png of another size is refused.
  CHECK(S3dRoomRaster(fixture, 0.02, 175, 275).rows == 175);
  CHECK_THROWS_WITH(S3dRoomRaster(fixture, 0.02, 175, 274),
                    Contains(fixture) && Contains("275 x 175") && Contains("274 x 175"));

  // A scene folder without rooms.png reads its annotation; rooms.png, when present, wins.
  const std::string dir = floc::testing::TempDir("s3d_rooms");
  std::filesystem::copy_file(fixture, dir + "/annotation_3d.json");
  REQUIRE(HasRoomRaster(dir));
  CHECK(LoadRoomRaster(dir, 35, 55, 0.1).ids == r.ids);
  CHECK_THROWS_WITH(LoadRoomRaster(dir, 35, 56, 0.1), Contains("annotation_3d.json"));
  RoomRaster tiny;
  tiny.rows = tiny.cols = 1;
  tiny.ids = {1};
  tiny.names = {{1, "bedroom"}};
  SaveRoomRaster(dir, tiny);
  CHECK(LoadRoomRaster(dir, 1, 1, 0.1).ids == tiny.ids);

  // Bad files name the file and the entry.
  const std::string text = floc::ReadFile(fixture);
  const std::string bad = dir + "/bad.json";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    REQUIRE(at != std::string::npos);
    WriteFileAtomic(bad, t.replace(at, from.size(), to));
  };
  WriteFileAtomic(bad, text.substr(0, text.size() / 2));
  CHECK_THROWS_WITH(S3dRoomRaster(bad, 0.1), Contains(bad) && Contains("not valid JSON"));
  with("\"bathroom\"", "\"ballroom\"");
  CHECK_THROWS_WITH(S3dRoomRaster(bad, 0.1), Contains(bad) && Contains("unknown semantic type "
                                                                       "'ballroom'"));
  with("\"planeID\":[1]", "\"planeID\":[70]");
  CHECK_THROWS_WITH(S3dRoomRaster(bad, 0.1),
                    Contains("semantics[1].planeID[0] = 70") && Contains("below 7"));
  with("\"semantics\"", "\"semantic\"");
  CHECK_THROWS_WITH(S3dRoomRaster(bad, 0.1), Contains("has no 'semantics'"));
  with("\"coordinate\":[1766,567,0.0]", "\"coordinate\":[1766]");
  CHECK_THROWS_WITH(S3dRoomRaster(bad, 0.1), Contains("junctions[1].coordinate"));
  // The bathroom's floor without its last line: the loop does not close.
  with("[0,0,0,0,1,1,1,1,0", "[0,0,0,0,1,1,1,0,0");
  CHECK_THROWS_WITH(S3dRoomRaster(bad, 0.1),
                    Contains("semantics[1] (plane 1)") && Contains("do not close"));
  CHECK_THROWS_WITH(S3dRoomRaster(dir + "/none.json", 0.1), Contains("none.json"));
}
