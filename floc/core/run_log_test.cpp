#include "floc/core/run_log.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <sstream>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/plateau.h"
#include "tests/testing.h"

using floc::RunLog;

TEST_CASE("run log: the JSONL line and the CSV row come from one column list", "[run_log]") {
  const std::string stem = floc::testing::TempDir("run_log") + "/metrics";
  {
    const RunLog log(stem, {"epoch", "loss", "acc"}, RunLog::Mode::kFresh);
    log.Append({{"epoch", 1}, {"loss", 0.5}, {"acc", std::numeric_limits<double>::quiet_NaN()}});
    log.Append({{"epoch", 2}, {"loss", 0.25}});
    // A key outside the list is a bug in the caller.
    CHECK_THROWS_AS(log.Append({{"epoch", 3}, {"los", 1.0}}), floc::InternalError);
  }
  CHECK(floc::ReadFile(stem + ".csv") == "epoch,loss,acc\n1,0.5,\n2,0.25,\n");
  std::istringstream lines(floc::ReadFile(stem + ".jsonl"));
  std::string first, second, extra;
  REQUIRE(std::getline(lines, first));
  REQUIRE(std::getline(lines, second));
  CHECK_FALSE(std::getline(lines, extra));
  const auto j = nlohmann::json::parse(first);
  CHECK(j["epoch"] == 1);
  CHECK(j["acc"].is_null());
  CHECK(nlohmann::json::parse(second)["acc"].is_null());
  // Resume appends below the header; a fresh log starts over.
  RunLog(stem, {"epoch", "loss", "acc"}, RunLog::Mode::kResume).Append({{"epoch", 3}});
  CHECK(floc::ReadFile(stem + ".csv") == "epoch,loss,acc\n1,0.5,\n2,0.25,\n3,,\n");
  RunLog(stem, {"epoch"}, RunLog::Mode::kFresh).Append({{"epoch", 9}});
  CHECK(floc::ReadFile(stem + ".csv") == "epoch\n9\n");
  CHECK(floc::ReadFile(stem + ".jsonl") == "{\"epoch\":9}\n");
}

TEST_CASE("run log: the validation-loss plateau stops and converges by patience and min_delta",
          "[run_log]") {
  floc::ValLossPlateau p;
  CHECK(p.Record(0, 1.00, 0.01));         // the first epoch always improves
  CHECK(p.Record(1, 0.95, 0.01));         // 5 % better
  CHECK_FALSE(p.Record(2, 0.945, 0.01));  // 0.5 %: not more than min_delta
  CHECK(p.best == Approx(0.95));
  CHECK(p.best_epoch == 1);
  CHECK_FALSE(p.ShouldStop(2));
  CHECK(p.ShouldStop(1));
  CHECK_FALSE(p.Converged(2));
  CHECK_FALSE(p.Record(3, 0.96, 0.01));
  CHECK(p.EpochsWithoutImprovement() == 2);
  CHECK(p.ShouldStop(2));
  CHECK(p.Converged(2));
  CHECK_FALSE(p.ShouldStop(0));  // patience 0: never stops early
  CHECK(p.Converged(0));         // ... and converged after one epoch without improvement
  CHECK(p.Record(4, 0.5, 0.01));
  CHECK_FALSE(p.Converged(0));
}

TEST_CASE("run log: the convergence text says whether the loss improved, plateaued or got worse",
          "[run_log]") {
  using Catch::Matchers::Contains;
  floc::ValLossPlateau p;
  CHECK_THAT(p.ConvergenceText(3, 0), Contains("no epoch ran"));
  p.Record(0, 1.603, 0.01);
  CHECK_THAT(p.ConvergenceText(3, 1.603), Contains("still improving"));
  // The case a user met: the loss went up after the best epoch, fewer epochs than patience.
  p.Record(1, 1.909, 0.01);
  const std::string worse = p.ConvergenceText(3, 1.909);
  CHECK_THAT(worse, Contains("NOT converged") && Contains("got worse after epoch 0") &&
                        Contains("1.6030 -> 1.9090") && Contains("patience 3"));
  CHECK_THAT(worse, !Contains("still improving"));
  floc::ValLossPlateau flat;
  flat.Record(0, 1.0, 0.01);
  flat.Record(1, 0.995, 0.01);
  CHECK_THAT(flat.ConvergenceText(3, 0.995), Contains("plateaued after epoch 0"));
  flat.Record(2, 0.999, 0.01);
  flat.Record(3, 0.998, 0.01);
  CHECK(flat.Converged(3));
  CHECK_THAT(flat.ConvergenceText(3, 0.998),
             Contains("converged") && Contains("3 epochs after epoch 0"));
}
