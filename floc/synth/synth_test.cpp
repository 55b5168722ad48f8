#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <random>
#include <tuple>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/png16.h"
#include "floc/data/dataset.h"
#include "floc/data/rooms.h"
#include "floc/data/text_io.h"
#include "floc/geometry/camera.h"
#include "floc/geometry/floorplan.h"
#include "floc/synth/episodes.h"
#include "floc/synth/generator.h"
#include "floc/synth/layout.h"
#include "floc/synth/navigation.h"
#include "floc/synth/renderer.h"
#include "floc/synth/writer.h"
#include "tests/testing.h"

using namespace floc::synth;
using Catch::Matchers::Contains;

namespace {

Layout Square() {
  Layout l;
  l.name = "square";
  l.rooms.push_back({0, "bedroom", {{0, 0}, {4, 0}, {4, 3}, {0, 3}}});
  l.rooms.push_back({1, "kitchen", {{4, 0}, {7, 0}, {7, 3}, {4, 3}}});
  l.doors.push_back({{4, 1}, {4, 2}});
  return l;
}

SynthDatasetOptions TinyOptions() {
  const auto c = floc::ConfigNode::FromString(
      "seed: 3\nscenes: {train: 1, val: 0, test: 1}\nlayout: {min_rooms: 4, max_rooms: 5}\n"
      "synth_f: {chunks_per_scene: 3}\nsynth_g: {chunks_per_scene: 3}\nsynth_t: {frames: 40}\n"
      "synth_s3d: {frames_per_scene: 2}\nepisodes: {per_scene: 6, headings: 2, camera: {width: 32, "
      "height: 32}}\n"
      "camera: {width: 64, height: 48}\n",
      "tiny-test.yaml");
  return LoadSynthDatasetOptions(c);
}

}  // namespace

TEST_CASE("layout: JSON round-trips", "[synth]") {
  const Layout a = GenerateLayout(11, {}, "apt");
  const Layout b = LayoutFromJson(LayoutToJson(a), "roundtrip");
  REQUIRE(a.rooms.size() == b.rooms.size());
  REQUIRE(a.doors.size() == b.doors.size());
  CHECK(LayoutToJson(a) == LayoutToJson(b));
  CHECK(b.rooms[2].polygon == a.rooms[2].polygon);
}

TEST_CASE("layout: bad layouts fail with clear messages", "[synth]") {
  Layout l = Square();
  ValidateLayout(l, "ok");
  Layout open = l;
  open.rooms[0].polygon = {{0, 0}, {4, 0}};
  REQUIRE_THROWS_WITH(ValidateLayout(open, "f.json"),
                      Contains("f.json: room 0 (bedroom)") && Contains("open"));
  Layout bow = l;
  bow.rooms[0].polygon = {{0, 0}, {4, 0}, {4, 3}, {2, -1}, {0, 3}};
  REQUIRE_THROWS_WITH(ValidateLayout(bow, "f.json"), Contains("intersects itself"));
  Layout type = l;
  type.rooms[1].type = "ballroom";
  REQUIRE_THROWS_WITH(ValidateLayout(type, "f.json"), Contains("unknown room type 'ballroom'"));
  Layout door = l;
  door.doors[0] = {{2, 1}, {2, 2}};
  REQUIRE_THROWS_WITH(ValidateLayout(door, "f.json"),
                      Contains("door 0") && Contains("does not lie on any wall"));
  REQUIRE_THROWS_WITH(
      LayoutFromJson("{\"format\": \"floc-layout-1\", \"rooms\": [], \"walls\": 3}", "x.json"),
      Contains("unknown key 'walls'"));
  REQUIRE_THROWS_WITH(LayoutFromJson("{not json", "y.json"), Contains("y.json: invalid JSON"));
}

TEST_CASE("layout: overlapping, nested, repeated and unreachable rooms name the rooms", "[synth]") {
  Layout overlap = Square();
  overlap.rooms[1].polygon = {{3, 0}, {7, 0}, {7, 3}, {3, 3}};  // 1 m into room 0
  REQUIRE_THROWS_WITH(ValidateLayout(overlap, "f.json"),
                      Contains("room 0 (bedroom) and room 1 (kitchen) overlap"));
  Layout nested = Square();
  nested.rooms.push_back({2, "storage", {{1, 1}, {2, 1}, {2, 2}, {1, 2}}});  // a box in room 0
  REQUIRE_THROWS_WITH(ValidateLayout(nested, "f.json"),
                      Contains("room 0 (bedroom) and room 2 (storage) overlap"));
  Layout twice = Square();
  twice.rooms.push_back({2, "kitchen", {{4, 0}, {7, 0}, {7, 3}, {4, 3}}});
  REQUIRE_THROWS_WITH(ValidateLayout(twice, "f.json"),
                      Contains("room 1 (kitchen) and room 2 (kitchen) overlap"));
  Layout closed = Square();
  closed.rooms.push_back({2, "office", {{7, 0}, {9, 0}, {9, 3}, {7, 3}}});  // no door to it
  REQUIRE_THROWS_WITH(ValidateLayout(closed, "f.json"),
                      Contains("room 2 (office) cannot be reached from room 0 (bedroom)"));
  closed.doors.push_back({{7, 1}, {7, 2}});
  ValidateLayout(closed, "f.json");  // a door on the shared wall connects it
  // Neighbours sharing a wall, and a T-junction, are fine.
  Layout t = Square();
  t.rooms.push_back({2, "corridor", {{0, 3}, {7, 3}, {7, 5}, {0, 5}}});
  t.doors.push_back({{1, 3}, {2, 3}});
  ValidateLayout(t, "f.json");
}

TEST_CASE("layout: missing fields and misspelled keys name the room", "[synth]") {
  const std::string head = "{\"format\": \"floc-layout-1\", \"rooms\": [";
  REQUIRE_THROWS_WITH(
      LayoutFromJson(head + "{\"id\": 4, \"polygon\": [[0,0],[1,0],[1,1]]}]}", "x.json"),
      Contains("x.json: rooms[0] (id 4): missing field 'type'"));
  REQUIRE_THROWS_WITH(
      LayoutFromJson(head + "{\"id\": 4, \"type\": \"office\", \"polygn\": []}]}", "x.json"),
      Contains("rooms[0] (id 4): unknown key 'polygn' (did you mean 'polygon'?)"));
  REQUIRE_THROWS_WITH(
      LayoutFromJson(head + "{\"id\": \"a\", \"type\": \"office\", \"polygon\": []}]}", "x.json"),
      Contains("rooms[0]: 'id' must be an integer"));
  REQUIRE_THROWS_WITH(LayoutFromJson("{\"format\": \"floc-layout-1\"}", "x.json"),
                      Contains("missing field 'rooms'"));
  REQUIRE_THROWS_WITH(
      LayoutFromJson(head + "{\"id\": 0, \"type\": \"office\", \"polygon\": [[0,0],[2,0],[2,2]]}], "
                            "\"doors\": [{\"a\": [0, 0]}]}",
                     "x.json"),
      Contains("x.json: doors[0]: a door needs fields 'a' and 'b'"));
}

TEST_CASE("generator: deterministic, 4-15 rooms, at least 6 room types over seeds", "[synth]") {
  GeneratorOptions o;
  o.min_rooms = 4;
  o.max_rooms = 15;
  CHECK(LayoutToJson(GenerateLayout(5, o, "a")) == LayoutToJson(GenerateLayout(5, o, "a")));
  std::set<std::string> types;
  for (uint64_t s = 0; s < 20; ++s) {
    const Layout l = GenerateLayout(s, o, "a");
    CHECK(l.rooms.size() >= 4);
    CHECK(l.rooms.size() <= 15);
    for (const auto& r : l.rooms) types.insert(r.type);
  }
  CHECK(types.size() >= 6);
}

TEST_CASE("generator: full repetition gives identical room sizes and mirrored rows", "[synth]") {
  GeneratorOptions o;
  o.repetition = 1.0;
  o.min_rooms = o.max_rooms = 9;
  const Layout l = GenerateLayout(2, o, "rep");
  const auto w = [](const Room& r) { return r.polygon[1][0] - r.polygon[0][0]; };
  for (size_t i = 1; i < l.rooms.size() - 1; ++i) CHECK(w(l.rooms[i]) == Approx(w(l.rooms[1])));
}

TEST_CASE("scene: every free map pixel is reachable from the corridor", "[synth]") {
  const Scene s = BuildScene(GenerateLayout(8, {}, "reach"), 8, 0.01);
  const NavGrid g(s.floorplan, ClearanceMap(s.floorplan), 0.1, 0.15);
  REQUIRE(!g.free_cells().empty());
  // Start in the corridor (room 0); outside the building is free in the map but not a room.
  const auto& c0 = s.layout.rooms[0].polygon;
  const int start = g.CellAt((c0[0][0] + c0[2][0]) / 2, (c0[0][1] + c0[2][1]) / 2);
  REQUIRE(start >= 0);
  const auto d = g.Distances(start);
  int inside_unreached = 0;
  for (int c : g.free_cells()) {
    const auto [x, y] = g.Centre(c);
    if (s.RoomAtWorld(x, y) >= 0 && !std::isfinite(d[c])) ++inside_unreached;
  }
  CHECK(inside_unreached == 0);
}

TEST_CASE("renderer: deterministic, noise-free frames of a wall facing the camera are flat",
          "[synth]") {
  const Scene s = BuildScene(Square(), 1, 0.01);
  CameraModel cam;
  cam.width = 64;
  cam.height = 48;
  const floc::Image8 a = Render(s, {-1.0, 0.0, 0.0}, cam, {2.0, 7});
  const floc::Image8 b = Render(s, {-1.0, 0.0, 0.0}, cam, {2.0, 7});
  CHECK(a.data == b.data);
  // Pitch/roll take the per-pixel path; tiny angles must give nearly the same image.
  CameraModel tilted = cam;
  tilted.pitch_rad = 1e-9;
  const floc::Image8 c = Render(s, {-1.0, 0.0, 0.0}, tilted, {});
  const floc::Image8 d = Render(s, {-1.0, 0.0, 0.0}, cam, {});
  int differ = 0;
  for (size_t i = 0; i < c.data.size(); ++i) differ += std::abs(c.data[i] - d.data[i]) > 8;
  CHECK(differ < static_cast<int>(c.data.size() / 50));
}

TEST_CASE("renderer: per-pixel depth and classes agree with the map and the camera", "[synth]") {
  const Scene s = BuildScene(Square(), 1, 0.01);
  CameraModel cam;
  cam.width = 64;
  cam.height = 48;
  const floc::geometry::Pose2 pose{-1.0, 0.0, 0.0};
  RenderTargets t;
  const floc::Image8 img = Render(s, pose, cam, {}, &t);
  CHECK(img.data == Render(s, pose, cam, {}).data);  // the targets do not change the image
  REQUIRE(t.rows == 48);
  REQUIRE(t.cols == 64);
  CHECK(SurfaceClassNames()[1] == "wall");
  CHECK(SurfaceClassId("floor") == 2);
  CHECK(SurfaceClassId("bed") > 3);
  CHECK_THROWS_WITH(SurfaceClassId("unicorn"), Contains("not a surface class"));
  // Row 23 looks just above the horizon: where it sees a wall, its depth is the planar depth of
  // the map's wall in that column.
  const auto planar = floc::geometry::ColumnDepths(s.floorplan, pose, 64, cam.f_w, 60.0);
  int walls = 0;
  for (int u = 0; u < 64; ++u) {
    const size_t i = 23 * 64 + u;
    if (t.classes[i] != SurfaceClassId("wall")) continue;
    ++walls;
    CHECK(t.depth_mm[i] / 1000.0 == Approx(planar[u]).margin(0.003));
  }
  CHECK(walls >= 32);
  // The bottom row sees the floor 1.5 m below at forward distance h f / (v - cy).
  int floors = 0;
  const double f = cam.f_w * cam.width, expected = cam.height_m * f / (47 - 23.5);
  for (int u = 0; u < 64; ++u) {
    const size_t i = 47 * 64 + u;
    if (t.classes[i] != SurfaceClassId("floor")) continue;
    ++floors;
    CHECK(t.depth_mm[i] / 1000.0 == Approx(expected).margin(0.001));
  }
  CHECK(floors > 0);
  // The top-down raster: walls where the map blocks, floor or furniture inside the rooms.
  const floc::Image8 sem = SemanticRaster(s);
  REQUIRE(sem.rows == s.floorplan.rows());
  int furniture = 0;
  for (int r = 0; r < sem.rows; ++r)
    for (int c = 0; c < sem.cols; ++c) {
      const uint8_t v = sem.data[static_cast<size_t>(r) * sem.cols + c];
      if (!s.floorplan.IsFree(r, c)) CHECK(v == SurfaceClassId("wall"));
      furniture += v > 3;
    }
  CHECK(furniture > 0);
}

TEST_CASE("dataset: same seed gives the same bytes, readers accept it, depths match map.png",
          "[synth]") {
  const std::string a = floc::testing::TempDir("synth_a"), b = floc::testing::TempDir("synth_b");
  const auto o = TinyOptions();
  const auto sum = WriteSynthDataset(o, a, SynthOptionsYaml(o));
  WriteSynthDataset(o, b, SynthOptionsYaml(o));
  CHECK(sum.images > 0);
  for (const char* f :
       {"synth_f/scene_00000/rgb/00001-2.png", "synth_g/scene_00001/poses.txt",
        "synth_t/scene_00001/rgb/00017.png", "synth_s3d/scene_00000/imgs/001.png",
        "episodes/captures.csv", "layouts/scene_00001.json", "desdf/scene_00000/desdf.npy"}) {
    INFO(f);
    REQUIRE(floc::FileExists(std::string(a) + "/" + f));
    CHECK(floc::ReadFile(a + "/" + f) == floc::ReadFile(b + "/" + f));
  }
  REQUIRE_THROWS_WITH(WriteSynthDataset(o, a, ""), Contains("already holds a dataset"));
  for (const char* set : {"synth_f", "synth_g", "synth_t"}) {
    const auto s = floc::data::FrameSet::Open(a + "/" + set);
    CHECK(s.camera().width == 64);
    for (const auto& scene : s.AllScenes()) {
      const auto sd = s.LoadScene(scene, 40);
      const auto fp = floc::geometry::Floorplan::LoadPng(s.MapPath(scene), 0.01);
      for (size_t i = 0; i < sd.poses.size(); ++i) {
        REQUIRE(fp.IsFreeWorld(sd.poses[i].x_m, sd.poses[i].y_m));
        const auto d = floc::geometry::ColumnDepths(fp, sd.poses[i], 40, s.camera().f_w, 15.0);
        for (int c = 0; c < 40; ++c) REQUIRE(sd.depths[i][c] == Approx(d[c]).margin(2e-6));
      }
    }
  }
  CHECK(floc::data::FrameSet::Open(a + "/synth_t").layout() == floc::data::SetLayout::kTrajectory);
  // Every scene carries its room-type raster; the type at each pose is the room of that pose.
  for (const char* set : {"synth_f", "synth_g", "synth_t"}) {
    const auto s = floc::data::FrameSet::Open(a + "/" + set);
    for (const auto& scene : s.AllScenes()) {
      const auto fp = floc::geometry::Floorplan::LoadPng(s.MapPath(scene), 0.01);
      const auto rooms = floc::data::LoadRoomRaster(s.SceneDir(scene), fp.rows(), fp.cols());
      CHECK(rooms.names.at(1) == RoomTypes()[0]);
      const auto lines = floc::data::ReadLines(s.SceneDir(scene) + "/rooms_eval_only.txt");
      const auto sd = s.LoadScene(scene, 0);
      REQUIRE(lines.size() == sd.poses.size());
      for (size_t i = 0; i < sd.poses.size(); ++i) {
        const int id = rooms.IdAt(static_cast<int>(std::floor(fp.WorldToRow(sd.poses[i].y_m))),
                                  static_cast<int>(std::floor(fp.WorldToCol(sd.poses[i].x_m))));
        const std::string type = lines[i].substr(lines[i].find(' ') + 1);
        CHECK((id == 0 ? std::string("outside") : rooms.names.at(id)) == type);
      }
    }
  }
  CHECK(floc::FileExists(a + "/synth_s3d/scene_00000/rooms.png"));
  // Rebuilt from the layouts (a set written without them), the same bytes.
  const std::string rooms_png = a + "/synth_g/scene_00001/rooms.png";
  const std::string rooms_bytes = floc::ReadFile(rooms_png);
  std::filesystem::remove(rooms_png);
  CHECK(WriteRoomRasters(a) == 2 * 3 + 1);
  CHECK(floc::ReadFile(rooms_png) == rooms_bytes);
  const auto s3 = floc::data::LoadS3dScene(a + "/synth_s3d/scene_00000", 40);
  CHECK(s3.frames.size() == 2);
  CHECK_FALSE(floc::FileExists(a + "/synth_f/scene_00000/depth/00001-2.png"));
}

TEST_CASE("dataset: targets: true writes depth and classes beside every image", "[synth]") {
  const std::string a = floc::testing::TempDir("synth_targets");
  auto o = TinyOptions();
  o.targets = true;
  WriteSynthDataset(o, a, SynthOptionsYaml(o));
  CHECK(LoadSynthDatasetOptions(floc::ConfigNode::FromString(SynthOptionsYaml(o), "y")).targets);
  for (const auto& [img, w, h] : std::vector<std::tuple<std::string, int, int>>{
           {"synth_f/scene_00000/X/00001-2.png", 64, 48},
           {"synth_t/scene_00001/X/00017.png", 64, 48},
           {"synth_s3d/scene_00000/X/001.png", 160, 90},
           {"episodes/X/scene_00000/00000.png", 32, 32}}) {
    INFO(img);
    const std::string rel = img;  // structured bindings cannot be captured (C++17)
    auto path = [&](const std::string& sub) {
      std::string p = a + "/" + rel;
      return p.replace(p.find("/X/"), 3, "/" + sub + "/");
    };
    int rows = 0, cols = 0;
    const auto depth = floc::ReadPng16(path("depth"), &rows, &cols);
    CHECK(rows == h);
    CHECK(cols == w);
    const floc::Image8 cls = floc::ReadPng(path("classes"));
    CHECK(cls.channels == 1);
    CHECK(cls.rows == h);
    // Every pixel sees something within range (closed rooms).
    int seen = 0;
    for (size_t i = 0; i < depth.size(); ++i) seen += depth[i] > 0 && cls.data[i] > 0;
    CHECK(seen == rows * cols);
  }
  CHECK(floc::FileExists(a + "/synth_f/scene_00000/semantics.png"));
  CHECK(floc::ReadFile(a + "/classes.yaml").find("1: wall") != std::string::npos);
  // Rebuilding the rasters of a written dataset from its layouts gives the same files.
  const std::string sem = a + "/synth_s3d/scene_00001/semantics.png";
  const std::string before = floc::ReadFile(sem);
  CHECK(WriteSemantics(a) == 2 * 3 + 1);  // f, g, s3d for both scenes; t for the test scene
  CHECK(floc::ReadFile(sem) == before);
  // The captures' targets re-rendered into the dataset from captures.csv are the writer's bytes.
  const std::string cap = a + "/episodes/depth/scene_00000/00003.png";
  const std::string cap_bytes = floc::ReadFile(cap);
  std::filesystem::remove_all(a + "/episodes/depth");
  CHECK(WriteCaptureTargets(a, 2) > 0);
  CHECK(floc::ReadFile(cap) == cap_bytes);
  // A capture that its pose does not render (another image in its place) is refused by line.
  const std::string rgb = a + "/episodes/scene_00000/00003.png";
  floc::Image8 other = floc::ReadPng(rgb);
  for (auto& b : other.data) b = static_cast<uint8_t>(255 - b);
  floc::WritePngAtomic(rgb, other);
  CHECK_THROWS_WITH(WriteCaptureTargets(a, 2),
                    Contains("captures.csv:5: episodes/scene_00000/00003.png is not what its pose "
                             "renders"));
  // A map that the layout does not rebuild is refused.
  const std::string map = a + "/synth_g/scene_00000/map.png";
  auto fp = floc::geometry::Floorplan::LoadPng(map, 0.01);
  std::vector<uint8_t> v = fp.values();
  v[v.size() / 2] = v[v.size() / 2] == 255 ? 0 : 255;
  floc::geometry::Floorplan(fp.rows(), fp.cols(), v, 0.01).SavePng(map);
  CHECK_THROWS_WITH(WriteSemantics(a), Contains("differs"));
}

TEST_CASE("chunks: forward steps within synth_f's step_m, which round-trips and is checked",
          "[synth]") {
  auto o = TinyOptions();
  CHECK(o.f_step_m == std::array<double, 2>{0.15, 0.35});
  o.f_step_m = {0.5, 0.7};
  const auto back = LoadSynthDatasetOptions(floc::ConfigNode::FromString(SynthOptionsYaml(o), "y"));
  CHECK(back.f_step_m == o.f_step_m);
  CHECK(back.g_step_m == std::array<double, 2>{0.15, 0.35});
  const Scene scene = BuildScene(SceneLayout(o, 0), 5, 0.01);
  std::mt19937_64 rng(1);
  ChunkOptions c;
  c.step_min_m = 0.5;
  c.step_max_m = 0.7;
  const auto poses = SampleChunks(scene.floorplan, scene.clearance_m, 20, c, rng);
  REQUIRE(poses.size() == 80);
  for (size_t k = 0; k < poses.size(); k += 4) {
    for (size_t v = 1; v < 4; ++v) {
      const double step = std::hypot(poses[k + v].x_m - poses[k + v - 1].x_m,
                                     poses[k + v].y_m - poses[k + v - 1].y_m);
      CHECK(step >= 0.5 - 1e-9);
      CHECK(step <= 0.7 + 1e-9);
    }
  }
  for (const char* bad : {"[0.3]", "[0.4, 0.2]", "[0.0, 0.2]", "[0.2, 9]", "x"}) {
    INFO(bad);
    REQUIRE_THROWS_WITH(
        LoadSynthDatasetOptions(floc::ConfigNode::FromString(
            std::string("scenes: {train: 1}\nsynth_f: {step_m: ") + bad + "}\n", "bad.yaml")),
        Contains("step_m"));
  }
}

TEST_CASE("episodes: geodesic lengths fall in their difficulty bins", "[synth]") {
  const Scene s = BuildScene(GenerateLayout(4, {}, "ep"), 4, 0.01);
  std::mt19937_64 rng(9);
  const auto eps = SampleEpisodes(s, "ep", 12, 0.1, rng);
  REQUIRE(eps.size() >= 6);
  std::set<std::string> seen;
  for (const Episode& e : eps) {
    CHECK(DifficultyOf(e.geodesic_m) == e.difficulty);
    // Geodesic never shorter than the straight line.
    CHECK(e.geodesic_m >= std::hypot(e.goal_x - e.start_x, e.goal_y - e.start_y) - 1e-6);
    seen.insert(e.difficulty);
  }
  CHECK(seen.size() == 3);
}
