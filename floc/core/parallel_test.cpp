#include "floc/core/parallel.h"

#include <catch2/catch.hpp>
#include <vector>

#include "floc/core/error.h"

TEST_CASE("ParallelFor visits every index once, on any thread count", "[core]") {
  for (int threads : {1, 2, 4}) {
    std::vector<int> hits(1000, 0);
    floc::ParallelFor(
        static_cast<int64_t>(hits.size()), threads, [&](int64_t i) { ++hits[i]; }, 7);
    for (size_t i = 0; i < hits.size(); ++i) REQUIRE(hits[i] == 1);
  }
}

TEST_CASE("ParallelFor rethrows the first exception after the loop, keeping its type", "[core]") {
  const auto body = [](int64_t i) {
    if (i == 37) throw floc::Error("item 37: cannot write");
  };
  REQUIRE_THROWS_AS(floc::ParallelFor(100, 2, body), floc::Error);
  REQUIRE_THROWS_WITH(floc::ParallelFor(100, 2, body), "item 37: cannot write");
  // A bug stays a bug: not reported as bad input.
  REQUIRE_THROWS_AS(floc::ParallelFor(10, 2, [](int64_t) { FLOC_CHECK(false, "contract"); }),
                    floc::InternalError);
}

TEST_CASE("FLOC_CHECK names the condition, the file and the message", "[core]") {
  REQUIRE_NOTHROW([] { FLOC_CHECK(1 + 1 == 2, ""); }());
  REQUIRE_THROWS_WITH([] { FLOC_CHECK(1 + 1 == 3, "arithmetic"); }(),
                      Catch::Contains("parallel_test.cpp") &&
                          Catch::Contains("check '1 + 1 == 3' failed: arithmetic"));
}
