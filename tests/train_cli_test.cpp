// The floc executable's training paths end to end: data-parallel training over c10d Gloo (two
// ranks against one process, a killed rank) and the train / eval / track flags going through
// the config. They start the executable, so they live here, not in floc/train's unit tests.
// LibTorch pulls in glog, whose CHECK macro would shadow Catch's: Catch comes last.
#include <fmt/format.h>
#include <sys/wait.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "floc/core/config.h"
#include "floc/core/file_io.h"
#include "floc/data/text_io.h"
#include "floc/models/observation_model.h"
#include "tests/testing.h"
#include "tests/train_set.h"
#undef CHECK
#include <catch2/catch.hpp>

using Catch::Matchers::Contains;
using namespace floc;

namespace {

// Runs a shell command line; returns its exit status.
int Shell(const std::string& cmd) {
  const int s = std::system(("bash -c '" + cmd + "'").c_str());
  return WIFEXITED(s) ? WEXITSTATUS(s) : 128;
}

std::string TrainArgs(const std::string& out, int batch) {
  return fmt::format(
      "train --config {}/experiments/models/tiny_mono.yaml --out {} --threads 1 --set "
      "dataset.path={} "
      "--set train.freeze_batchnorm=true --set train.val_recall=false --set train.epochs=2 "
      "--set dataset.max_train_samples=8 --set dataset.max_val_samples=2 --set train.batch_size={}",
      FLOC_SOURCE_DIR, out, testing::TinyTrainSet(), batch);
}

}  // namespace

TEST_CASE("data parallel: 2 ranks with batch B equal 1 process with batch 2B (c10d Gloo, loopback)",
          "[slow]") {
  const std::string dir = testing::TempDir("ddp");
  const int port = 20000 + static_cast<int>(std::hash<std::string>{}(dir) % 20000);
  // 8 samples, global batch 4: 2 steps per epoch, 2 epochs -> K = 4 optimizer steps.
  const std::string two = dir + "/two", one = dir + "/one", bin = FLOC_BINARY;
  const std::string env = fmt::format("WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT={}", port);
  REQUIRE(Shell(fmt::format("{0} RANK=0 {1} {2} > {3}/r0.log 2>&1 & a=$!; {0} RANK=1 {1} {2} > "
                            "{3}/r1.log 2>&1 & b=$!; "
                            "wait $a && wait $b",
                            env, bin, TrainArgs(two, 2), dir)) == 0);
  REQUIRE(Shell(fmt::format("{} {} > {}/one.log 2>&1", bin, TrainArgs(one, 4), dir)) == 0);
  const auto a = models::LoadCheckpoint(one + "/last.pt").model,
             b = models::LoadCheckpoint(two + "/last.pt").model;
  REQUIRE(a.size() == b.size());
  std::vector<torch::Tensor> diffs;
  for (const auto& [k, t] : a) {
    REQUIRE(b.count(k));
    if (!t.is_floating_point()) continue;
    diffs.push_back((t - b.at(k)).abs().flatten().to(torch::kDouble));
  }
  const torch::Tensor d = torch::cat(diffs);
  // The gradients agree to rounding (the losses below to 1e-5), but Adam divides by sqrt(v): on
  // a coordinate whose gradient is ~0, rounding alone moves it by up to lr per step. A wrong
  // reduction (a missing shard) moves nearly every coordinate by a good part of lr per step. So
  // the typical coordinate must agree to 1 % of lr (1e-3), and all but 0.1 % of them to 5 % of
  // the largest possible movement, lr x 4 steps. Measured at 9647e84 (channels-last trunks,
  // whose oneDNN kernels round otherwise at batch 2 than at 4): median 5e-8, 156 of 896,800
  // coordinates beyond 2e-4, the largest 1.4e-3.
  const double median = d.median().item<double>(),
               beyond = (d > 0.05 * 1e-3 * 4).to(torch::kDouble).mean().item<double>();
  INFO("median parameter difference " << median << ", fraction beyond 2e-4 " << beyond
                                      << ", largest " << d.max().item<double>());
  CHECK(median < 0.01 * 1e-3);
  CHECK(beyond < 1e-3);
  // The per-epoch training losses (all-reduced over the ranks) agree too.
  std::istringstream la(ReadFile(one + "/metrics.jsonl")), lb(ReadFile(two + "/metrics.jsonl"));
  std::string x, y;
  int epochs = 0;
  while (std::getline(la, x) && std::getline(lb, y)) {
    CHECK(nlohmann::json::parse(x)["train_loss"].get<double>() ==
          Approx(nlohmann::json::parse(y)["train_loss"].get<double>()).epsilon(1e-5));
    ++epochs;
  }
  CHECK(epochs == 2);
}

TEST_CASE("data parallel: killing one rank makes the other exit non-zero within 60 s naming it",
          "[slow]") {
  const std::string dir = testing::TempDir("ddp_kill");
  const int port = 20000 + static_cast<int>(std::hash<std::string>{}(dir) % 20000);
  const std::string env = fmt::format("WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT={}", port);
  const std::string args = TrainArgs(dir + "/run", 2) + " --set train.epochs=1000";
  const int rc = Shell(fmt::format(
      "{0} RANK=0 {1} {2} > {3}/r0.log 2>&1 & a=$!; {0} RANK=1 {1} {2} > {3}/r1.log 2>&1 & b=$!; "
      "for i in $(seq 600); do grep -q \"epoch 0 of 1000\" {3}/r0.log && break; sleep 0.1; done; "
      "kill -9 $b; t0=$(date +%s); wait $a; rc=$?; echo $rc $(( $(date +%s) - t0 )) > {3}/result",
      env, FLOC_BINARY, args, dir));
  (void)rc;
  const std::string result = ReadFile(dir + "/result"), log = ReadFile(dir + "/r0.log");
  INFO(result << "\n" << log.substr(log.size() > 2000 ? log.size() - 2000 : 0));
  int code = 0, seconds = 0;
  REQUIRE(std::sscanf(result.c_str(), "%d %d", &code, &seconds) == 2);
  CHECK(code != 0);
  CHECK(seconds < 60);
  CHECK_THAT(log, Contains("lost rank 1"));
}

TEST_CASE(
    "floc train/eval/track: flags go through the config, checked, and config.yaml is what ran",
    "[train]") {
  const std::string dir = testing::TempDir("flags");
  const std::string run = dir + "/run", bin = FLOC_BINARY;
  REQUIRE(Shell(fmt::format("{} {} --set train.epochs=1 --set dataset.max_train_samples=3 > "
                            "{}/train.log 2>&1",
                            bin, TrainArgs(run, 3), dir)) == 0);
  // --threads 1 is recorded as it ran (it was written as the config's value before).
  const YAML::Node ran = YAML::LoadFile(run + "/config.yaml");
  CHECK(ran["train"]["threads"].as<int>() == 1);
  CHECK(ran["dataset"]["path"].as<std::string>() == testing::TinyTrainSet());
  const std::string eval =
      fmt::format("{} eval --config {}/config.yaml --checkpoint {}/last.pt ", bin, run, run);
  const std::string log = dir + "/out.log";
  // MCL runs (on the single-frame model's rays of every view), and says so.
  REQUIRE(Shell(eval + "--set localization.method=mcl --json > " + dir + "/mcl.json 2>" + log) ==
          0);
  const auto mcl = nlohmann::json::parse(ReadFile(dir + "/mcl.json"));
  CHECK(mcl["localizer"] == "mcl");
  CHECK_THAT(mcl["method"].get<std::string>(), Contains("+ MCL (4 views)"));
  CHECK(mcl.contains("mcl_reinitializations"));
  // A multi-view model has no rays for the earlier views of a chunk: refused, naming the key.
  CHECK(Shell(eval + "--set model.type=mv --set localization.method=mcl --out " + dir +
              "/r.json > " + log + " 2>&1") == 1);
  CHECK_THAT(ReadFile(log), Contains("--set localization.method=mcl") &&
                                Contains("key 'localization.method'") &&
                                Contains("single-frame model"));
  CHECK_FALSE(FileExists(dir + "/r.json"));
  // --dump-columns: one row per test frame and column, whose |pred - gt| averages to the l1_m of
  // the result, with each frame's localization error.
  REQUIRE(Shell(eval + "--dump-columns " + dir + "/cols.csv --json > " + dir + "/e.json 2>" +
                log) == 0);
  {
    const auto e = nlohmann::json::parse(ReadFile(dir + "/e.json"));
    const auto lines = data::ReadLines(dir + "/cols.csv");
    REQUIRE(lines.size() == 1 + e["n"].get<size_t>() * e["columns"].get<size_t>());
    CHECK(lines[0] == "frame,scene,chunk,column,pred_m,gt_m,error_m,yaw_error_deg");
    double l1 = 0;
    for (size_t i = 1; i < lines.size(); ++i) {
      std::vector<std::string> f;
      std::stringstream ss(lines[i]);
      for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
      REQUIRE(f.size() == 8);
      l1 += std::abs(std::stod(f[4]) - std::stod(f[5]));
    }
    CHECK(l1 / static_cast<double>(lines.size() - 1) ==
          Approx(e["l1_m"].get<double>()).margin(2e-4));
  }
  // The multi-view diagnostic needs source views.
  CHECK(Shell(eval + "--sources-at-reference > " + log + " 2>&1") == 1);
  CHECK_THAT(ReadFile(log), Contains("has no source views"));
  // A key the dataset decides is refused naming what decides it.
  CHECK(Shell(eval + "--set localization.resolution_m_per_px=0.02 > " + log + " 2>&1") == 1);
  CHECK_THAT(ReadFile(log), Contains("set by dataset.resolution_m_per_px"));
  // --traj-len takes the loader's range check (it used to score 2 frames of a 5-frame piece).
  const std::string traj =
      std::filesystem::path(testing::TinyTrainSet()).parent_path().string() + "/synth_t";
  CHECK(Shell(fmt::format("{} track --config {}/config.yaml --checkpoint {}/last.pt --dataset {} "
                          "--traj-len 5 > {} 2>&1",
                          bin, run, run, traj, log)) == 1);
  CHECK_THAT(ReadFile(log), Contains("--traj-len 5") && Contains("localization.traj_len"));
  CHECK(Shell(fmt::format("{} track --config {}/config.yaml --checkpoint {}/last.pt --dataset {} "
                          "--threads -2 > {} 2>&1",
                          bin, run, run, traj, log)) == 1);
  CHECK_THAT(ReadFile(log), Contains("--threads -2") && Contains("train.threads"));
  // A tracking result carries its model's convergence, as an evaluation does (Table 2's flag).
  REQUIRE(Shell(fmt::format("{} track --config {}/config.yaml --checkpoint {}/last.pt --dataset {} "
                            "--max-scenes 1 --traj-len 13 --json > {}/track.json 2>{}",
                            bin, run, run, traj, dir, log)) == 0);
  const auto track = nlohmann::json::parse(ReadFile(dir + "/track.json"));
  const auto summary = nlohmann::json::parse(ReadFile(run + "/summary.json"));
  REQUIRE(track.contains("converged"));
  CHECK(track["converged"] == summary["converged"]);
  CHECK(track["epochs_run"] == summary["epochs_run"]);
  CHECK(summary["precision"] == "fp32");  // train.precision, as the run trained
}

TEST_CASE("results record the hash of the config that ran: eval --constant-depth --dataset X",
          "[train]") {
  const std::string dir = testing::TempDir("provenance"), bin = FLOC_BINARY;
  const std::string cfg = fmt::format("{}/experiments/models/tiny_mono.yaml", FLOC_SOURCE_DIR);
  const std::string set = testing::TinyTrainSet();
  // --constant-depth reads the training split of the config's own dataset as well: the result's
  // hash must still be that of the config with --dataset applied, which is what ran.
  REQUIRE(Shell(fmt::format("{} eval --config {} --set dataset.path={} --constant-depth --split "
                            "test --dataset {} --threads 1 --out {}/c.json > {}/c.log 2>&1",
                            bin, cfg, set, set, dir, dir)) == 0);
  const auto r = nlohmann::json::parse(ReadFile(dir + "/c.json"));
  REQUIRE(Shell(fmt::format("{} config-hash --config {} --set dataset.path={} --set "
                            "dataset.path={} --set train.threads=1 > {}/h.txt",
                            bin, cfg, set, set, dir)) == 0);
  std::string want = ReadFile(dir + "/h.txt");
  want.erase(want.find_last_not_of("\n") + 1);
  CHECK(r["provenance"]["config_hash"] == want);
  // Without --dataset the config differs, and so does the hash.
  REQUIRE(Shell(fmt::format("{} config-hash --config {} --set dataset.path={} > {}/h0.txt", bin,
                            cfg, set, dir)) == 0);
  CHECK(r["provenance"]["config_hash"] != ReadFile(dir + "/h0.txt").substr(0, 16));
}

TEST_CASE("room classifier: labels from the map, its p(t | I) as the room prior in eval and track",
          "[train]") {
  const std::string dir = testing::TempDir("room_cls"), bin = FLOC_BINARY;
  const std::string set = testing::TinyTrainSet();
  const std::string traj = std::filesystem::path(set).parent_path().string() + "/synth_t";
  const std::string run = dir + "/run";
  REQUIRE(Shell(fmt::format("{} {} > {}/train.log 2>&1", bin, TrainArgs(run, 4), dir)) == 0);
  const std::string fit = fmt::format(
      "{} room-classifier --config {}/experiments/room_classifier/linear.yaml --dataset {} "
      "--threads 1 --set encoder.config={}/config.yaml --set encoder.checkpoint={}/best.pt "
      "--set classifier.steps=30",
      bin, FLOC_SOURCE_DIR, set, run, run);
  REQUIRE(Shell(fit + " --out " + dir + "/lin > " + dir + "/lin.log 2>&1") == 0);
  const auto lin = nlohmann::json::parse(ReadFile(dir + "/lin/summary.json"));
  const size_t types = lin["types"].size();
  CHECK(types >= 2);
  CHECK(lin["train"]["n"].get<int>() > 0);
  CHECK(lin["test"]["accuracy"].get<double>() >= 0.0);
  CHECK(lin["test"]["accuracy"].get<double>() <= 1.0);
  // The confusion matrix: a row per test type, as many columns, summing to the test frames.
  int total = 0;
  for (const auto& row : lin["test"]["confusion"]) {
    CHECK(row.size() == lin["test"]["confusion"].size());
    for (const auto& v : row) total += v.get<int>();
  }
  CHECK(total == lin["test"]["n"].get<int>());
  CHECK(std::filesystem::exists(dir + "/lin/classifier.pt"));
  // The clusters kind (the room discriminator's mapping) on the same trunk.
  REQUIRE(Shell(fit +
                " --set classifier.kind=clusters --set classifier.width=160 --set "
                "classifier.min_cluster_size=2 --out " +
                dir + "/cl > " + dir + "/cl.log 2>&1") == 0);
  CHECK(nlohmann::json::parse(ReadFile(dir + "/cl/summary.json"))["clusters"].get<int>() >= 1);
  // eval and track with the classifier's evidence.
  const std::string prior =
      " --set localization.room_prior.source=classifier --set localization.room_prior.classifier=";
  for (const std::string c : {"lin", "cl"}) {
    REQUIRE(
        Shell(fmt::format("{} eval --config {}/config.yaml --checkpoint {}/best.pt --split test "
                          "--threads 1 {}{}/{} --out {}/e_{}.json > {}/e.log 2>&1",
                          bin, run, run, prior, dir, c, dir, c, dir)) == 0);
    const auto e = nlohmann::json::parse(ReadFile(dir + "/e_" + c + ".json"));
    CHECK_THAT(e["method"].get<std::string>(), Contains("room prior (classifier)"));
    CHECK(e["room_prior_frames"].get<double>() > 0);
    CHECK(e["room_prior"]["classifier"] == dir + "/" + c);
  }
  REQUIRE(Shell(fmt::format("{} track --config {}/config.yaml --checkpoint {}/best.pt --split test "
                            "--dataset {} --traj-len 20 --threads 1 {}{}/lin --out {}/t.json > "
                            "{}/t.log 2>&1",
                            bin, run, run, traj, prior, dir, dir, dir)) == 0);
  CHECK(nlohmann::json::parse(ReadFile(dir + "/t.json"))["room_prior_frames"].get<double>() > 0);
  // Errors: no classifier there; the oracle (no images); a classifier path without the source.
  const std::string out = dir + "/bad.json";
  auto fails = [&](const std::string& args, const std::string& message) {
    const std::string log = dir + "/bad.log";
    CHECK(Shell(fmt::format("{} {} > {} 2>&1", bin, args, log)) == 1);
    CHECK_THAT(ReadFile(log), Contains(message));
    CHECK_FALSE(std::filesystem::exists(out));
  };
  fails(fmt::format("eval --config {}/config.yaml --checkpoint {}/best.pt --split test {}{}/none "
                    "--out {}",
                    run, run, prior, dir, out),
        "not a room classifier");
  fails(fmt::format("eval-oracle --dataset {} --split test --set room_prior.source=classifier "
                    "--set room_prior.classifier={}/lin --out {}",
                    set, dir, out),
        "classifier needs images");
  fails(fmt::format("eval --config {}/config.yaml --checkpoint {}/best.pt --split test --set "
                    "localization.room_prior.classifier={}/lin --out {}",
                    run, run, dir, out),
        "read only with source: classifier");
  fails(fmt::format("room-classifier --config {}/experiments/room_classifier/clusters.yaml "
                    "--dataset {} --set encoder.path={}/none.pt --out {}/c2",
                    FLOC_SOURCE_DIR, set, dir, dir),
        "none.pt");
  CHECK_FALSE(std::filesystem::exists(dir + "/c2"));
}
