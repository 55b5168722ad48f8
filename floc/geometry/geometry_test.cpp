#include <catch2/catch.hpp>
#include <cmath>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/geometry/boundary.h"
#include "floc/geometry/camera.h"
#include "floc/geometry/floorplan.h"
#include "floc/geometry/pose.h"
#include "floc/geometry/raycast.h"
#include "tests/testing.h"

using namespace floc::geometry;
using Catch::Matchers::Contains;

namespace {

// A closed box room: walls one pixel thick on the border of a rows x cols map.
Floorplan Box(int rows, int cols, double res) {
  std::vector<uint8_t> v(static_cast<size_t>(rows) * cols, 255);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (r == 0 || c == 0 || r == rows - 1 || c == cols - 1) v[r * cols + c] = 0;
  return Floorplan(rows, cols, v, res);
}

}  // namespace

TEST_CASE("pose: WrapAngle maps to -pi..pi like a floored modulo", "[geometry]") {
  CHECK(WrapAngle(0.0) == Approx(0.0));
  CHECK(WrapAngle(M_PI) == Approx(-M_PI));
  CHECK(WrapAngle(-M_PI) == Approx(-M_PI));
  CHECK(WrapAngle(3 * M_PI / 2) == Approx(-M_PI / 2));
  CHECK(WrapAngle(-7.0) == Approx(-7.0 + 2 * M_PI));
}

TEST_CASE("pose: RelativePose is the motion in the reference frame", "[geometry]") {
  const Pose2 a{1.0, 2.0, M_PI / 2}, b{1.0, 3.0, M_PI};
  const Pose2 r = RelativePose(a, b);
  CHECK(r.x_m == Approx(1.0));  // one metre straight ahead
  CHECK(r.y_m == Approx(0.0).margin(1e-12));
  CHECK(r.yaw_rad == Approx(M_PI / 2));
}

TEST_CASE("raycast: axis and diagonal rays hit the reference's pixel", "[geometry]") {
  const Floorplan box = Box(50, 80, 0.01);
  GridView g{box.values().data(), 50, 80, 80};
  // From pixel (10, 10): the right wall is column 79 (entered at 79.0: 69 px).
  CHECK(CastRayPx(g, 10, 10, 0.0, 1000) == Approx(69.0));
  // Leftwards the wall pixel 0 is tested at its far edge 0.0: 10 px.
  CHECK(CastRayPx(g, 10, 10, M_PI, 1000) == Approx(10.0));
  CHECK(CastRayPx(g, 10, 10, M_PI / 2, 1000) == Approx(39.0));
  CHECK(CastRayPx(g, 10, 10, 3 * M_PI / 2, 1000) == Approx(10.0));
  // 45 deg toward +row +col: enters row 49 at (49, 49): 39 sqrt(2).
  CHECK(CastRayPx(g, 10, 10, M_PI / 4, 1000) == Approx(39 * std::sqrt(2.0)).epsilon(1e-9));
  // Capped by max range.
  CHECK(CastRayPx(g, 10, 10, 0.0, 20) == Approx(20.0));
}

TEST_CASE("raycast: a ray leaving an open map returns max range", "[geometry]") {
  std::vector<uint8_t> v(100, 255);
  GridView g{v.data(), 10, 10, 10};
  CHECK(CastRayPx(g, 5, 5, 0.3, 500) == 500);
}

TEST_CASE("camera: column angles are symmetric and left-positive", "[geometry]") {
  const auto a = ColumnAnglesRad(40, 3.0 / 8.0);
  CHECK(a.front() > 0);
  CHECK(a.front() == Approx(-a.back()));
  CHECK(a.front() == Approx(std::atan(19.5 / 15.0)));
}

TEST_CASE("camera: column depths are planar depths to the facing wall", "[geometry]") {
  // 4 x 3 m room at 0.01 m/px, camera at the centre looking along +x: the wall at column 399
  // is entered at x = 399 - 200 = 1.99 m ahead; planar depth is the same for every column
  // that hits that wall.
  const Floorplan box = Box(300, 400, 0.01);
  const auto d = ColumnDepths(box, {0.0, 0.0, 0.0}, 40, 3.0 / 8.0, 15.0);
  for (int i = 12; i < 28; ++i) CHECK(d[i] == Approx(1.99).margin(0.011));
}

TEST_CASE("camera: rays from constant depth are depth / cos(angle)", "[geometry]") {
  std::vector<float> d(40, 2.0f);
  const auto rays = RaysFromColumnDepths(d.data(), 40, {});
  REQUIRE(rays.size() == 11);
  for (int i = 0; i < 11; ++i)
    CHECK(rays[i] == Approx(2.0 / std::cos((i - 5) * 10 * M_PI / 180)).epsilon(1e-6));
}

TEST_CASE("camera: rays outside the image are an error, not NaN", "[geometry]") {
  std::vector<float> d(40, 2.0f);
  RayOptions o;
  o.f_w = 0.6;  // a narrow camera: the outer rays fall outside the image
  REQUIRE_THROWS_WITH(RaysFromColumnDepths(d.data(), 40, o), Contains("outside the image"));
  d[20] = std::nanf("");
  REQUIRE_THROWS_WITH(RaysFromColumnDepths(d.data(), 40, {}), Contains("not finite"));
}

TEST_CASE("floorplan: world <-> pixel with the origin at the image centre", "[geometry]") {
  const Floorplan box = Box(300, 400, 0.01);
  CHECK(box.WorldToCol(0.0) == 200.0);
  CHECK(box.WorldToRow(0.5) == 200.0);
  CHECK(box.ColToWorld(box.WorldToCol(1.234)) == Approx(1.234));
  CHECK(box.IsFreeWorld(0.0, 0.0));
  CHECK_FALSE(box.IsFreeWorld(-2.0, 0.0));
  CHECK_FALSE(box.IsFreeWorld(10.0, 0.0));
}

TEST_CASE("floorplan: missing, corrupt and wall-only maps fail naming the file", "[geometry]") {
  const std::string dir = floc::testing::TempDir("fp");
  REQUIRE_THROWS_WITH(Floorplan::LoadPng(dir + "/none.png", 0.01),
                      Contains("none.png") && Contains("not found"));
  floc::WriteFileAtomic(dir + "/bad.png", "\x89PNG garbage");
  REQUIRE_THROWS_WITH(Floorplan::LoadPng(dir + "/bad.png", 0.01),
                      Contains("bad.png") && Contains("decode"));
  Floorplan(10, 10, std::vector<uint8_t>(100, 0), 0.01).SavePng(dir + "/walls.png");
  REQUIRE_THROWS_WITH(Floorplan::LoadPng(dir + "/walls.png", 0.01), Contains("no free pixel"));
}

TEST_CASE("floorplan: checksum changes with one pixel", "[geometry]") {
  Floorplan a = Box(30, 30, 0.01);
  std::vector<uint8_t> v = a.values();
  v[15 * 30 + 15] = 0;
  Floorplan b(30, 30, v, 0.01);
  CHECK(a.Checksum() != b.Checksum());
  CHECK(a.Checksum() == Box(30, 30, 0.01).Checksum());
}

TEST_CASE("rays at the image border take the edge column, and beyond it they are refused") {
  // Structured3D: 9 rays 10 deg apart over an 80 deg FOV end exactly at the border.
  RayOptions o;
  o.num_rays = 9;
  o.f_w = 1.0 / (2.0 * std::tan(40.0 * M_PI / 180.0));
  std::vector<float> d(40);
  for (int i = 0; i < 40; ++i) d[i] = 1.0f + 0.1f * i;
  const auto rays = RaysFromColumnDepths(d.data(), 40, o);
  REQUIRE(rays.size() == 9);
  CHECK(rays[0] == Approx(d[0] / std::cos(40.0 * M_PI / 180.0)));
  CHECK(rays[8] == Approx(d[39] / std::cos(40.0 * M_PI / 180.0)));
  o.num_rays = 11;  // 50 deg: a whole column outside; the message gives the fix
  CHECK_THROWS_WITH(RaysFromColumnDepths(d.data(), 40, o),
                    Contains("falls outside the image") && Contains("(80 deg wide)") &&
                        Contains("experiments/oracle/s3d.yaml"));
}

TEST_CASE("boundary: points sit on walls, normals point into free space, both faces kept",
          "[geometry]") {
  // A 50 x 80 box at 0.01 m/px with a 3-pixel inner wall at columns 40-42 down from the top.
  Floorplan box = Box(50, 80, 0.01);
  std::vector<uint8_t> v = box.values();
  for (int r = 0; r < 30; ++r)
    for (int c = 40; c <= 42; ++c) v[r * 80 + c] = 0;
  const Floorplan fp(50, 80, v, 0.01);
  const auto pts = ExtractBoundaryPoints(fp, {0.1, 3});
  REQUIRE(pts.size() > 20);
  int left_face = 0, right_face = 0;
  for (const auto& p : pts) {
    CHECK(std::hypot(p.nx, p.ny) == Approx(1.0));
    const double col = fp.WorldToCol(p.x_m), row = fp.WorldToRow(p.y_m);
    // Two pixels along the normal is free; one pixel against it (or a 4-neighbour) is a wall.
    const int fc = static_cast<int>(std::floor(col + 2 * p.nx)),
              fr = static_cast<int>(std::floor(row + 2 * p.ny));
    CHECK(fp.IsFree(fr, fc));
    const int r = static_cast<int>(std::floor(row)), c = static_cast<int>(std::floor(col));
    CHECK(fp.IsFree(r, c));
    const bool wall_next = !fp.IsFree(r - 1, c) || !fp.IsFree(r + 1, c) || !fp.IsFree(r, c - 1) ||
                           !fp.IsFree(r, c + 1);
    CHECK(wall_next);
    if (row > 2 && row < 28 && std::abs(col - 39.5) < 0.6 && p.nx < -0.9) ++left_face;
    if (row > 2 && row < 28 && std::abs(col - 43.5) < 0.6 && p.nx > 0.9) ++right_face;
  }
  // 0.26 m of wall on each face at 0.1 m spacing.
  CHECK(left_face >= 2);
  CHECK(right_face >= 2);
  // A top-wall point of the box faces down the rows (+y).
  bool top = false;
  for (const auto& p : pts)
    if (fp.WorldToRow(p.y_m) < 2 && fp.WorldToCol(p.x_m) > 5 && fp.WorldToCol(p.x_m) < 35) {
      CHECK(p.ny > 0.9);
      top = true;
    }
  CHECK(top);
  CHECK_THROWS_WITH(
      ExtractBoundaryPoints(Floorplan(4, 4, std::vector<uint8_t>(16, 255), 0.01), {0.1, 3}),
      Contains("no wall boundary"));
}
