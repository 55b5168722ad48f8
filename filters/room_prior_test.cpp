#include "filters/room_prior.h"

#include <catch2/catch.hpp>
#include <cmath>

#include "filters/likelihood.h"
#include "filters/localizer.h"
#include "floc/core/error.h"
#include "floc/geometry/camera.h"
#include "floc/geometry/desdf.h"
#include "floc/geometry/floorplan.h"

using namespace floc::filters;
using floc::geometry::Pose2;

namespace {

// Two closed 2.9 x 2.9 m rooms of the same shape stacked along y (the upper one first in row-major
// order, so that a tie between them goes to it), types `upper` and `lower` (ids), 0.01 m/px.
struct TwinRooms {
  floc::geometry::Floorplan fp;
  std::vector<uint8_t> room_px;  // [rows, cols] type id, 0 on the walls and outside
  floc::geometry::Desdf desdf;
  std::vector<uint8_t> cells;  // type id of each DESDF cell (its centre pixel)
};

TwinRooms MakeTwinRooms(uint8_t upper, uint8_t lower) {
  // Walls 10 px thick at rows 20, 320 and 620, columns 20 and 310: interiors 290 x 290 px,
  // 300 px (30 DESDF cells) apart, so that the two rooms fall on the cell grid alike.
  const int cols = 340, rows = 650, wall = 10;
  std::vector<uint8_t> v(static_cast<size_t>(rows) * cols, 255);
  TwinRooms t;
  t.room_px.assign(v.size(), 0);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const bool left = c >= 20 && c < 20 + wall, right = c >= 310 && c < 310 + wall;
      const bool horizontal = (r >= 20 && r < 20 + wall) || (r >= 320 && r < 320 + wall) ||
                              (r >= 620 && r < 620 + wall);
      const bool inside_x = c >= 20 && c < 320, inside_y = r >= 20 && r < 630;
      const size_t i = static_cast<size_t>(r) * cols + c;
      // A 0.4 x 0.6 m pillar at the same place in each room makes the rooms asymmetric (a bare
      // rectangle looks the same turned by 180 degrees).
      const int rr = (r - 30) % 300, cc = c - 30;
      const bool pillar = r >= 30 && r < 620 && rr >= 180 && rr < 240 && cc >= 210 && cc < 250;
      if (inside_x && inside_y && (left || right || horizontal || pillar)) {
        v[i] = 0;
      } else if (inside_x && inside_y) {
        t.room_px[i] = r < 320 ? upper : lower;
      }
    }
  t.fp = floc::geometry::Floorplan(rows, cols, v, 0.01);
  floc::geometry::DesdfOptions d;
  d.threads = 1;
  t.desdf = floc::geometry::ComputeDesdf(t.fp, d);
  const auto& D = t.desdf;
  t.cells.assign(static_cast<size_t>(D.rows) * D.cols, 0);
  for (int r = 0; r < D.rows; ++r)
    for (int c = 0; c < D.cols; ++c) {
      const int row = static_cast<int>(D.CellYToRow(r)), col = static_cast<int>(D.CellXToCol(c));
      if (t.fp.InBounds(row, col))
        t.cells[static_cast<size_t>(r) * D.cols + c] =
            t.room_px[static_cast<size_t>(row) * cols + col];
    }
  return t;
}

LikelihoodVolume Likelihood(const TwinRooms& t, const Pose2& p) {
  const floc::geometry::RayOptions ro;
  const auto depth = floc::geometry::ColumnDepths(t.fp, p, 40, ro.f_w, 10.0);
  const auto rays = floc::geometry::RaysFromColumnDepths(depth.data(), 40, ro);
  LikelihoodOptions lo;
  lo.threads = 1;
  LikelihoodVolume v;
  const auto& D = t.desdf;
  ComputeLikelihood(D.values.data(), D.rows, D.cols, D.orientations, rays.data(),
                    static_cast<int>(rays.size()), lo, &v);
  return v;
}

// Position error (m) of the single-frame histogram estimate from `v`, and the type id of the
// estimate's cell in `*type`.
double ErrorM(const TwinRooms& t, const LikelihoodVolume& v, const Pose2& p, int* type) {
  const auto& D = t.desdf;
  const auto loc = MakeLocalizer({}, {D.rows, D.cols, D.orientations, D.cell_size_m}, {});
  loc->Reset(0);
  loc->Update(v);
  const CellPose e = loc->Estimate();
  *type = t.cells[static_cast<size_t>(std::lround(e.y_cell)) * D.cols +
                  static_cast<size_t>(std::lround(e.x_cell))];
  const double x = D.ColToCellX(t.fp.WorldToCol(p.x_m)), y = D.RowToCellY(t.fp.WorldToRow(p.y_m));
  return std::hypot(e.x_cell - x, e.y_cell - y) * D.cell_size_m;
}

std::vector<float> OneHot(int id, int types) {
  std::vector<float> p(static_cast<size_t>(types), 0.0f);
  p[static_cast<size_t>(id)] = 1.0f;
  return p;
}

// Poses in the lower room (whose twin above wins every tie without the prior).
std::vector<Pose2> LowerRoomPoses(const TwinRooms& t) {
  std::vector<Pose2> poses;
  for (double x : {-0.9, -0.2, 0.5})
    for (double y : {0.6, 1.3, 2.0})
      for (double yaw : {0.3, 1.9, -2.4}) poses.push_back({x + 0.03, y + 0.03, yaw});
  for (const auto& p : poses) REQUIRE(t.fp.IsFreeWorld(p.x_m, p.y_m));
  return poses;
}

int Hits(const std::vector<double>& errors) {
  int n = 0;
  for (double e : errors) n += e < 1.0;
  return n;
}

}  // namespace

TEST_CASE("the room prior with the true type never lowers the oracle's recall on twin rooms",
          "[filters][room_prior]") {
  const TwinRooms t = MakeTwinRooms(3, 5);
  std::vector<double> plain, prior;
  int twin_plain = 0, twin_prior = 0;  // estimates in the other room of the same shape
  for (const Pose2& p : LowerRoomPoses(t)) {
    LikelihoodVolume v = Likelihood(t, p);
    int type = 0;
    plain.push_back(ErrorM(t, v, p, &type));
    twin_plain += type == 3;
    const int row = static_cast<int>(t.fp.WorldToRow(p.y_m)),
              col = static_cast<int>(t.fp.WorldToCol(p.x_m));
    const int truth = t.room_px[static_cast<size_t>(row) * t.fp.cols() + col];
    REQUIRE(truth == 5);
    REQUIRE(ApplyRoomPrior(t.cells, OneHot(truth, 8), {0.1, 1.0}, &v));
    prior.push_back(ErrorM(t, v, p, &type));
    twin_prior += type == 3;
    // Frame by frame, not only on average.
    CHECK((prior.back() < 1.0 || plain.back() >= 1.0));
  }
  // The geometry alone confuses the twins (the one above wins the ties); the type resolves it.
  CHECK(twin_plain > 0);
  CHECK(twin_prior == 0);
  CHECK(Hits(prior) > Hits(plain));
}

TEST_CASE("the room prior on a floor of one room type gives exactly the result without it",
          "[filters][room_prior]") {
  const TwinRooms t = MakeTwinRooms(4, 4);
  // A confused classifier: most of its mass on types this floor does not have.
  std::vector<float> p = {0.0f, 0.3f, 0.2f, 0.1f, 0.15f, 0.25f, 0.0f, 0.0f};
  for (const Pose2& pose : LowerRoomPoses(t)) {
    const LikelihoodVolume plain = Likelihood(t, pose);
    LikelihoodVolume v = plain;
    ApplyRoomPrior(t.cells, p, {0.05, 2.0}, &v);
    CHECK(v.prob == plain.prob);
    CHECK(v.prob_2d == plain.prob_2d);
    CHECK(v.argmax_o == plain.argmax_o);
  }
}

TEST_CASE("the room prior with eps = 1 is the identity", "[filters][room_prior]") {
  const TwinRooms t = MakeTwinRooms(3, 5);
  const Pose2 pose{0.1, 1.1, 0.7};
  const LikelihoodVolume plain = Likelihood(t, pose);
  LikelihoodVolume v = plain;
  CHECK_FALSE(ApplyRoomPrior(t.cells, OneHot(5, 8), {1.0, 3.0}, &v));
  CHECK(v.prob == plain.prob);
  CHECK(v.prob_2d == plain.prob_2d);
}

TEST_CASE("room prior factors follow (eps + (1 - eps) q)^beta over the floor's types",
          "[filters][room_prior]") {
  const std::vector<uint8_t> present = {0, 1, 1, 0};
  // p over ids 0..3; id 3 is not on the floor, so q = p / (0.2 + 0.6) on ids 1, 2.
  const std::vector<float> f = RoomPriorFactors({0.5f, 0.2f, 0.6f, 0.2f}, present, {0.2, 2.0});
  REQUIRE(f.size() == 4);
  CHECK(f[0] == 1.0f);
  CHECK(f[1] == Approx(std::pow(0.2 + 0.8 * 0.25, 2.0)));
  CHECK(f[2] == Approx(std::pow(0.2 + 0.8 * 0.75, 2.0)));
  CHECK(f[3] == 1.0f);
  // No mass on the floor's types: no evidence.
  CHECK(RoomPriorFactors({0.0f, 0.0f, 0.0f, 1.0f}, present, {0.2, 1.0}).empty());
  CHECK_THROWS_WITH(RoomPriorFactors({0.0f, NAN, 0.0f, 1.0f}, present, {0.2, 1.0}),
                    Catch::Matchers::Contains("type 1"));
  CHECK(PresentRoomTypes({0, 2, 2, 7, 1}, 4) == std::vector<uint8_t>{0, 1, 1, 0});
}
