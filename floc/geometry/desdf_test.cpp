#include "floc/geometry/desdf.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "tests/testing.h"

using namespace floc::geometry;
using Catch::Matchers::Contains;

namespace {

// Random walls (segments of blocked pixels) inside a bordered map.
Floorplan RandomMap(int rows, int cols, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<uint8_t> v(static_cast<size_t>(rows) * cols, 255);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (r < 3 || c < 3 || r >= rows - 3 || c >= cols - 3) v[r * cols + c] = 0;
  std::uniform_int_distribution<int> ur(0, rows - 1), uc(0, cols - 1), ul(5, 60);
  for (int k = 0; k < 25; ++k) {
    const int r = ur(rng), c = uc(rng), len = ul(rng);
    const bool horizontal = rng() & 1;
    for (int i = 0; i < len; ++i) {
      const int rr = horizontal ? r : r + i, cc = horizontal ? c + i : c;
      if (rr < rows && cc < cols) v[rr * cols + cc] = static_cast<uint8_t>(rng() % 200);
    }
  }
  return Floorplan(rows, cols, v, 0.01);
}

}  // namespace

TEST_CASE("desdf: fast step tables equal one raycast per ray", "[desdf]") {
  for (uint64_t seed : {1, 2, 3}) {
    const Floorplan fp = RandomMap(157, 211, seed);
    GridView g{fp.values().data(), fp.rows(), fp.cols(), fp.cols()};
    DesdfOptions o;
    o.max_range_m = 1.5;
    const Desdf fast = ComputeDesdfOnGrid(g, 0.01, 10, o);
    const Desdf plain = ComputeDesdfOnGridPlain(g, 0.01, 10, o);
    REQUIRE(fast.values.size() == plain.values.size());
    int differ = 0;
    for (size_t i = 0; i < fast.values.size(); ++i)
      differ += std::fabs(fast.values[i] - plain.values[i]) > 1e-5;
    CHECK(differ == 0);
  }
}

TEST_CASE("desdf: threads do not change the result", "[desdf]") {
  const Floorplan fp = RandomMap(120, 140, 9);
  DesdfOptions one, many;
  one.threads = 1;
  many.threads = 4;
  CHECK(ComputeDesdf(fp, one).values == ComputeDesdf(fp, many).values);
}

TEST_CASE("desdf: crop to the blocked bounding box, offsets rounded to the stride", "[desdf]") {
  std::vector<uint8_t> v(200 * 300, 255);
  for (int r = 47; r <= 151; ++r)
    for (int c = 23; c <= 260; ++c)
      if (r == 47 || r == 151 || c == 23 || c == 260) v[r * 300 + c] = 0;
  const Floorplan fp(200, 300, v, 0.01);
  const CropBox b = BlockedCrop(fp, 10);
  CHECK(b.l == 20);
  CHECK(b.t == 40);
  CHECK(b.r == 270);
  CHECK(b.b == 160);
  const Desdf d = ComputeDesdf(fp, {});
  CHECK(d.rows == 12);
  CHECK(d.cols == 25);
  CHECK(d.l_px == 20);
  CHECK(d.t_px == 40);
  // Cell (5, 10) sits at pixel (90, 120): the wall row 151 is entered at 151.0 -> 0.61 m (o = 9).
  CHECK(d.at(5, 10, 9) == Approx(0.61).margin(1e-5));
  CHECK(d.at(5, 10, 0) == Approx((260 - 120) * 0.01).margin(1e-5));
}

TEST_CASE("desdf: cache is reused, and recomputed when the map changes", "[desdf]") {
  const std::string dir = floc::testing::TempDir("desdf_cache");
  Floorplan fp = RandomMap(100, 120, 4);
  bool recomputed = false;
  const Desdf a = LoadOrComputeDesdf(fp, {}, dir, &recomputed);
  CHECK(recomputed);
  CHECK(floc::FileExists(dir + "/desdf.npy"));
  CHECK(floc::FileExists(dir + "/desdf.yaml"));
  const Desdf b = LoadOrComputeDesdf(fp, {}, dir, &recomputed);
  CHECK_FALSE(recomputed);
  CHECK(a.values == b.values);
  CHECK(a.l_px == b.l_px);
  // One new wall pixel: the checksum differs and the cache must not be used.
  std::vector<uint8_t> v = fp.values();
  for (int c = 20; c < 60; ++c) v[50 * 120 + c] = 0;
  const Floorplan changed(100, 120, v, 0.01);
  const Desdf c = LoadOrComputeDesdf(changed, {}, dir, &recomputed);
  CHECK(recomputed);
  CHECK(c.values == ComputeDesdf(changed, {}).values);
  CHECK(c.values != a.values);
  // Other options also invalidate.
  DesdfOptions o;
  o.orientations = 24;
  const Desdf e = LoadOrComputeDesdf(changed, o, dir, &recomputed);
  CHECK(recomputed);
  CHECK(e.orientations == 24);
}

TEST_CASE("desdf: a map without walls and a fractional stride are errors", "[desdf]") {
  const Floorplan open(50, 50, std::vector<uint8_t>(2500, 255), 0.01);
  REQUIRE_THROWS_WITH(ComputeDesdf(open, {}), Contains("no wall pixel"));
  DesdfOptions o;
  o.cell_size_m = 0.105;
  REQUIRE_THROWS_WITH(ComputeDesdf(RandomMap(50, 50, 1), o), Contains("whole number"));
}
