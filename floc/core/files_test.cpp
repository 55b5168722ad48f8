#include <catch2/catch.hpp>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/json_file.h"
#include "floc/core/seed_name.h"
#include "tests/testing.h"

TEST_CASE("json file: read whole, and a missing or malformed file is an error naming it",
          "[json]") {
  const std::string dir = floc::testing::TempDir("json_file");
  floc::WriteFileAtomic(dir + "/ok.json", "{\"n\": 3, \"x\": [1.5]}");
  const nlohmann::json j = floc::ReadJsonFile(dir + "/ok.json");
  CHECK(j["n"] == 3);
  CHECK(j["x"][0] == 1.5);
  floc::WriteFileAtomic(dir + "/bad.json", "{\"n\": 3,");
  CHECK_THROWS_WITH(floc::ReadJsonFile(dir + "/bad.json"),
                    Catch::Contains(dir + "/bad.json: not JSON"));
  CHECK_THROWS_AS(floc::ReadJsonFile(dir + "/bad.json"), floc::Error);
  CHECK_THROWS_WITH(floc::ReadJsonFile(dir + "/none.json"),
                    Catch::Equals(dir + "/none.json: no such file"));
}

TEST_CASE("seed names: name@k for seed k > 0, parsed back, and a bad seed is an error", "[seed]") {
  CHECK(floc::SeededName("ours_s", 0) == "ours_s");
  CHECK(floc::SeededName("ours_s", 2) == "ours_s@2");
  CHECK(floc::SeedTag(0).empty());
  CHECK(floc::SeedTag(11) == "@11");
  for (int seed : {0, 1, 12}) {
    const floc::SeededRun r = floc::ParseSeededName(floc::SeededName("f3loc_m", seed), "x");
    CHECK(r.name == "f3loc_m");
    CHECK(r.seed == seed);
  }
  for (const char* bad : {"a@", "a@x", "a@-1", "a@0", "a@01", "a@1@2", "a@99999999999"})
    CHECK_THROWS_WITH(floc::ParseSeededName(bad, "runs/m/" + std::string(bad)),
                      Catch::StartsWith("runs/m/" + std::string(bad) + ": the seed"));
}
