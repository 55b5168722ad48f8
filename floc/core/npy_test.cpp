#include "floc/core/npy.h"

#include <catch2/catch.hpp>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "tests/testing.h"

TEST_CASE("npy: float32, float64, int64 and uint8 round-trip", "[npy]") {
  const std::string dir = floc::testing::TempDir("npy");
  std::vector<float> f = {1.5f, -2.f, 3.25f, 4.f, 5.f, 6.f};
  floc::WriteNpy(dir + "/f.npy", {2, 3}, f);
  auto a = floc::ReadNpy(dir + "/f.npy");
  REQUIRE(a.type == floc::NpyType::kFloat32);
  REQUIRE(a.shape == std::vector<int64_t>{2, 3});
  REQUIRE(a.ToFloat32() == f);

  std::vector<double> d = {0.1, 0.2, 0.3};
  floc::WriteNpy(dir + "/d.npy", floc::NpyType::kFloat64, {3}, d.data());
  auto b = floc::ReadNpy(dir + "/d.npy");
  REQUIRE(b.type == floc::NpyType::kFloat64);
  REQUIRE(b.data<double>()[2] == 0.3);

  std::vector<int64_t> i = {7, -9};
  floc::WriteNpy(dir + "/i.npy", floc::NpyType::kInt64, {2, 1}, i.data());
  REQUIRE(floc::ReadNpy(dir + "/i.npy").data<int64_t>()[1] == -9);

  std::vector<uint8_t> u = {0, 255, 3, 4};
  floc::WriteNpy(dir + "/u.npy", floc::NpyType::kUint8, {4}, u.data());
  auto c = floc::ReadNpy(dir + "/u.npy");
  REQUIRE(c.shape == std::vector<int64_t>{4});
  REQUIRE(c.data<uint8_t>()[1] == 255);
}

TEST_CASE("npy: header is 64-byte aligned as numpy writes it", "[npy]") {
  const std::string dir = floc::testing::TempDir("npy");
  floc::WriteNpy(dir + "/f.npy", {5}, std::vector<float>(5, 1.f));
  const std::string raw = floc::ReadFile(dir + "/f.npy");
  const size_t header = raw.size() - 20;  // 5 float32 values follow the header
  REQUIRE(header % 64 == 0);
  REQUIRE(raw[header - 1] == '\n');
  REQUIRE(raw.substr(0, 6) == "\x93NUMPY");
}

TEST_CASE("npy: truncated and foreign files fail with the path", "[npy]") {
  const std::string dir = floc::testing::TempDir("npy");
  floc::WriteNpy(dir + "/f.npy", {100}, std::vector<float>(100, 1.f));
  std::string raw = floc::ReadFile(dir + "/f.npy");
  floc::WriteFileAtomic(dir + "/t.npy", raw.substr(0, raw.size() - 10));
  REQUIRE_THROWS_WITH(floc::ReadNpy(dir + "/t.npy"), Catch::Matchers::Contains("truncated"));
  floc::WriteFileAtomic(dir + "/x.npy", "hello world, not numpy");
  REQUIRE_THROWS_WITH(floc::ReadNpy(dir + "/x.npy"), Catch::Matchers::Contains("x.npy"));
}
