// End-to-end tests of the floc executable: the JSON contracts outside scripts rely on, and bad
// input failing with one clear message, a non-zero exit and nothing written.
#include <fmt/format.h>
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>

#include "floc/core/file_io.h"
#include "floc/synth/builtin_scene.h"
#include "tests/testing.h"

using Catch::Matchers::Contains;
using floc::FileExists;
using floc::ReadFile;
using floc::WriteFileAtomic;

namespace {

struct Result {
  int exit_code;
  std::string output;  // stdout (and stderr when merged)
};

// Runs a shell command line, capturing its stdout.
Result RunShell(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  std::string out;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof(buf), p)) > 0) out.append(buf, n);
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128, out};
}

Result Run(const std::string& args, bool merge_stderr = true) {
  return RunShell(std::string(FLOC_BINARY) + " " + args +
                  (merge_stderr ? " 2>&1" : " 2>/dev/null"));
}

// A fresh small builtin dataset; returns the chunked set folder.
std::string MakeSet(const std::string& tag) {
  const std::string root = floc::testing::TempDir(tag);
  floc::synth::BuiltinSetOptions o;
  o.num_scenes = 1;
  o.chunks_per_scene = 4;
  o.trajectory_frames = 120;
  o.width_m = 6;
  o.height_m = 5;
  floc::synth::WriteBuiltinSets(root, o);
  return root + "/builtin_f";
}

// Runs eval-oracle expecting failure: exit 1, the message, no results file.
void ExpectFailure(const std::string& set, const std::string& extra, const std::string& message) {
  const std::string out = set + "/../results.json";
  const Result r = Run("eval-oracle --dataset " + set + " --out " + out + " --cache " + set +
                       "/../cache " + extra);
  INFO(r.output);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains(message));
  CHECK_FALSE(FileExists(out));
}

}  // namespace

TEST_CASE("eval-oracle: --json and --out carry the contract keys", "[cli]") {
  const std::string set = MakeSet("cli_ok");
  const Result r = Run("eval-oracle --dataset " + set + " --split test --json --out " + set +
                           "/../r.json --cache " + set + "/../cache",
                       false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  for (const char* k : {"n", "recall_0.1m", "recall_0.5m", "recall_1m", "recall_1m_30deg"}) {
    REQUIRE(j.contains(k));
  }
  CHECK(j["n"] == 4);
  CHECK(j["recall_1m"].get<double>() >= 0.0);
  CHECK(j["recall_1m"].get<double>() <= 1.0);
  CHECK(nlohmann::json::parse(ReadFile(set + "/../r.json")) == j);
  // Every result says which build and config made it.
  REQUIRE(j.contains("provenance"));
  CHECK(j["provenance"]["git_commit"].get<std::string>().size() >= 7);
  CHECK(j["provenance"]["config_hash"].get<std::string>().size() == 16);
  // The DESDF cache lives where it was told, never inside the dataset.
  CHECK(FileExists(set + "/../cache/scene_000/desdf.npy"));
  CHECK(floc::testing::CountEntries(set + "/scene_000") == 4);
}

TEST_CASE("track-oracle: tracking keys and a probability-map PNG", "[cli]") {
  const std::string set = MakeSet("cli_track");
  const std::string t = set + "/../builtin_t";
  const Result r = Run("track-oracle --dataset " + t + " --json --cache " + t +
                           "/../cache --figure " + t + "/../fig.png",
                       false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  for (const char* k :
       {"n", "success_1.0m", "success_0.5m", "success_0.3m", "success_0.2m", "rmse_s_m", "rmse_a_m",
        "filter_ms_per_frame", "filter_frames_per_second"}) {
    REQUIRE(j.contains(k));
  }
  CHECK(j["n"] == 1);
  CHECK(j["filter_frames_per_second"].get<double>() ==
        Approx(1e3 / j["filter_ms_per_frame"].get<double>()));
  CHECK(FileExists(t + "/../fig.png"));
}

TEST_CASE("bad input: missing, corrupt and wall-only map.png", "[cli]") {
  const std::string set = MakeSet("cli_map");
  const std::string map = set + "/scene_000/map.png";
  const std::string good = ReadFile(map);
  std::remove(map.c_str());
  ExpectFailure(set, "", "has no map.png");
  WriteFileAtomic(map, "not a png at all");
  ExpectFailure(set, "", "cannot decode image");
  floc::geometry::Floorplan(20, 20, std::vector<uint8_t>(400, 0), 0.01).SavePng(map);
  ExpectFailure(set, "", "no free pixel");
  WriteFileAtomic(map, good);
}

TEST_CASE("bad input: poses with a missing column or a non-number, NaN and short depth lines",
          "[cli]") {
  const std::string set = MakeSet("cli_text");
  const std::string poses = set + "/scene_000/poses.txt", depth = set + "/scene_000/depth40.txt";
  const std::string good_poses = ReadFile(poses), good_depth = ReadFile(depth);
  WriteFileAtomic(poses, "0 0\n" + good_poses.substr(good_poses.find('\n') + 1));
  ExpectFailure(set, "", "poses.txt:1: expected 3 values");
  WriteFileAtomic(poses, "0 0 zero\n" + good_poses.substr(good_poses.find('\n') + 1));
  ExpectFailure(set, "", "poses.txt:1: 'zero' is not a number");
  WriteFileAtomic(poses, good_poses);
  WriteFileAtomic(depth, "nan" + good_depth.substr(good_depth.find(' ')));
  ExpectFailure(set, "", "depth40.txt:1: value 1 is not finite");
  WriteFileAtomic(depth, "1 2 3\n" + good_depth.substr(good_depth.find('\n') + 1));
  ExpectFailure(set, "", "depth40.txt:1: expected 40 depths, got 3");
}

TEST_CASE("bad input: a pose outside its floorplan names poses.txt and its line, writes nothing",
          "[cli]") {
  const std::string set = MakeSet("cli_far");
  const std::string poses = set + "/scene_000/poses.txt";
  std::string text = ReadFile(poses);
  const size_t second = text.find('\n') + 1;
  text = text.substr(0, second) + "1e30 0 0" + text.substr(text.find('\n', second));
  WriteFileAtomic(poses, text);
  ExpectFailure(set, "", "scene_000/poses.txt:2: pose (1e+30, 0) m is outside the floorplan");
}

TEST_CASE("bad input: oracle keys that something else decides are refused, naming what does",
          "[cli]") {
  const std::string set = MakeSet("cli_decided");
  const std::string cfg = set + "/../oracle.yaml";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"threads: 1\nlikelihood:\n  threads: 3\n",
       "oracle.yaml:3: key 'likelihood.threads' is not a setting here: threads are set by the "
       "top-level `threads` key"},
      {"motion: {threads: 7}\n", "key 'motion.threads' is not a setting here"},
      {"desdf: {threads: 2}\n", "key 'desdf.threads' is not a setting here"},
      {"motion:\n  cell_size_m: 0.5\n",
       "oracle.yaml:2: key 'motion.cell_size_m' is not a setting here: the grid is the DESDF's "
       "(set desdf.cell_size_m)"},
      {"rays: {f_w: 0.9}\n",
       "key 'rays.f_w' is not a setting here: the focal length is set by "
       "the dataset's camera.yaml (F_W)"},
  };
  for (const auto& [yaml, message] : cases) {
    WriteFileAtomic(cfg, yaml);
    ExpectFailure(set, "--config " + cfg, message);
  }
}

TEST_CASE("oracle flags go through the config: checked as keys, the message names the flag",
          "[cli]") {
  const std::string set = MakeSet("cli_flags");
  const std::string t = set + "/../builtin_t";
  Result r = Run("track-oracle --dataset " + t + " --traj-len 5 --cache " + t + "/../cache");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("--traj-len 5") && Contains("key 'traj_len' must exceed"));
  ExpectFailure(set, "--method particles", "--method particles");
  ExpectFailure(set, "--threads -1", "--threads -1");
  ExpectFailure(set, "--set likelihood.lambda=-2", "--set likelihood.lambda=-2");
  // MCL is a different localizer: its results are its own, and named.
  r = Run("eval-oracle --dataset " + set + " --json --method mcl --cache " + set + "/../cache",
          false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  CHECK(j["method"] == "oracle-mcl");
  CHECK(j.contains("mcl_reinitializations"));
}

TEST_CASE("bad input: split.yaml naming a missing scene, and a missing dataset", "[cli]") {
  const std::string set = MakeSet("cli_split");
  WriteFileAtomic(set + "/split.yaml", "train: []\nval: []\ntest: [scene_000, scene_404]\n");
  ExpectFailure(set, "", "scene 'scene_404' is listed");
  const Result r = Run("eval-oracle --dataset /nonexistent/gibson_f --out /tmp/never.json");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("/nonexistent/gibson_f: dataset folder not found"));
}

TEST_CASE("bad input: unknown and misspelled YAML keys name key, file and line", "[cli]") {
  const std::string set = MakeSet("cli_yaml");
  const std::string cfg = set + "/../oracle.yaml";
  WriteFileAtomic(cfg, "method: histogram\nlikelihood:\n  lamda: 40\n");
  ExpectFailure(set, "--config " + cfg,
                "oracle.yaml:3: unknown key 'likelihood.lamda' (did you mean 'lambda'?)");
  WriteFileAtomic(cfg, "frobnicate: 1\n");
  ExpectFailure(set, "--config " + cfg, "oracle.yaml:1: unknown key 'frobnicate'");
  WriteFileAtomic(cfg, "desdf:\n  orientations: -3\n");
  ExpectFailure(set, "--config " + cfg, "key 'desdf.orientations' must be in [1, 3600] (got -3)");
}

TEST_CASE("desdf: a cached DESDF is reused, and recomputed when its map changes", "[cli]") {
  const std::string set = MakeSet("cli_desdf");
  const std::string map = set + "/scene_000/map.png", out = set + "/../desdf_out";
  Result r = Run("desdf --map " + map + " --out " + out);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("computed"));
  r = Run("desdf --map " + map + " --out " + out);
  CHECK_THAT(r.output, Contains("loaded from cache"));
  auto fp = floc::geometry::Floorplan::LoadPng(map, 0.01);
  std::vector<uint8_t> v = fp.values();
  for (int c = 100; c < 200; ++c) v[static_cast<size_t>(150) * fp.cols() + c] = 0;
  floc::geometry::Floorplan(fp.rows(), fp.cols(), v, 0.01).SavePng(map);
  r = Run("desdf --map " + map + " --out " + out);
  CHECK_THAT(r.output, Contains("map changed"));
  CHECK_THAT(r.output, Contains("computed"));
}

TEST_CASE("bench-core --json prints the documented keys", "[cli]") {
  const Result r = Run("bench-core --threads 1 --repeats 1 --json", false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  for (const char* k : {"desdf_us_per_ray", "likelihood_ms", "motion_update_ms", "threads",
                        "desdf_cells", "likelihood_gbps", "likelihood_gflops", "motion_update_gbps",
                        "motion_update_gflops", "machine_copy_gbps", "machine_fma_gflops"}) {
    REQUIRE(j.contains(k));
  }
  CHECK(j["threads"] == 1);
  // The counts follow from the grid: 250 x 200 cells x 36 orientations, 11 rays.
  const double elems = 250.0 * 200 * 36;
  CHECK(j["likelihood_flops"].get<double>() == Approx(elems * 34));
  CHECK(j["likelihood_bytes"].get<double>() == Approx(elems * 8 + 250.0 * 200 * 8));
  CHECK(j["motion_update_flops"].get<double>() == Approx(elems * 2 * (2 * 7 + 7)));
  // Achieved rates are below the limits measured in the same run.
  CHECK(j["likelihood_fraction_of_fma_peak"].get<double>() < 1.0);
  CHECK(j["motion_update_fraction_of_bandwidth"].get<double>() < 1.0);
  // A negative thread count is refused, not replaced by the defaults.
  CHECK(Run("bench-core --threads -3", false).exit_code != 0);
}

TEST_CASE("bench-models --json: a training step broken down and set against the roofline",
          "[cli]") {
  const Result r = Run("bench-models --threads 1 --repeats 1 --cpu-only --profile 3 --json", false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  for (const char* k : {"threads", "busy_cores_at_start", "matmul_2048_gflops", "fma_peak_gflops",
                        "conv3x3_gflops", "decode_ms_per_image_cpu", "mono_forward_ms_cpu"}) {
    REQUIRE(j.contains(k));
  }
  for (const char* net : {"mono_cpu", "mv_cpu"}) {
    INFO(net);
    const auto& n = j[net];
    for (const char* k :
         {"forward_gflop", "train_forward_ms", "train_backward_ms", "train_optimizer_ms",
          "train_gflops", "train_fraction_of_roofline", "train_fraction_of_best_kernel"}) {
      REQUIRE(n.contains(k));
    }
    // The roofline is the FMA peak of the threads used, measured beside the step: a fraction,
    // not a timed bound (a core shared with other work while the peak is measured lowers it,
    // so the test does not ask for < 1).
    const double fraction = n["train_fraction_of_roofline"].get<double>();
    CHECK(std::isfinite(fraction));
    CHECK(fraction > 0.0);
    CHECK(n["forward_gflop"].get<double>() > 0.1);  // ResNet-18 layers at 160 x 120
    CHECK(n["train_profile"].size() == 3);
  }
  // The CPU preset's nets: both ResNet-18 trunks end at layer2, 20 columns at 160 px.
  CHECK(j["mono_cpu"]["columns"] == 20);
  CHECK(j["mv_cpu"]["columns"] == 20);
  CHECK(j["precision"] == "fp32");  // the default; --precision bf16 times the trainer's bf16 step
  CHECK(j["mv_cpu"]["train_precision"] == "fp32");
  CHECK(j["cpu_has_bf16"].is_boolean());
  CHECK(Run("bench-models --precision fp16", false).exit_code != 0);
}

TEST_CASE("synth dataset: the tiny preset is read unchanged by info, eval-oracle and track-oracle",
          "[cli]") {
  const std::string out = floc::testing::TempDir("cli_synth") + "/tiny";
  Result r = Run(std::string("synth dataset --config ") + FLOC_SOURCE_DIR +
                 "/experiments/data/tiny.yaml --out " + out);
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  r = Run("info --dataset " + out + "/synth_f");
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("chunks") && Contains("scene_00004"));
  // A Structured3D-layout set: its maps are 0.02 m/px, and the layout info prints is one that
  // --layout takes.
  r = Run("info --dataset " + out + "/synth_s3d");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.output, Contains("layout   frames") && Contains("maps     0.02 m/px"));
  CHECK(Run("info --layout frames --dataset " + out + "/synth_s3d").exit_code == 0);
  r = Run(
      "eval-oracle --dataset " + out + "/synth_f --split test --json --cache " + out + "/../cache",
      false);
  REQUIRE(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.output)["n"] == 8);
  r = Run(
      "track-oracle --dataset " + out + "/synth_t --split test --json --cache " + out + "/../cache",
      false);
  REQUIRE(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.output)["n"] == 1);
  r = Run("synth preview --dataset " + out + " --out-dir " + out + "/../preview");
  REQUIRE(r.exit_code == 0);
  CHECK(FileExists(out + "/../preview/contact_sheet.png"));
  // A second run into the same folder refuses instead of mixing datasets.
  r = Run(std::string("synth dataset --config ") + FLOC_SOURCE_DIR +
          "/experiments/data/tiny.yaml --out " + out);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("already holds a dataset"));
}

TEST_CASE("synth render-layout: a bad layout fails naming the problem, and a good one renders",
          "[cli]") {
  const std::string dir = floc::testing::TempDir("cli_layout");
  WriteFileAtomic(
      dir + "/bad.json",
      R"({"format": "floc-layout-1", "rooms": [{"id": 0, "type": "dungeon", "polygon": [[0,0],[3,0],[3,3]]}]})");
  Result r = Run("synth render-layout --layout " + dir + "/bad.json --out " + dir + "/set");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("bad.json: room 0 (dungeon): unknown room type 'dungeon'"));
  CHECK_FALSE(floc::DirExists(dir + "/set"));
  REQUIRE(Run("synth layout --seed 4 --out " + dir + "/good.json").exit_code == 0);
  r = Run("synth render-layout --layout " + dir + "/good.json --chunks 3 --out " + dir + "/set");
  REQUIRE(r.exit_code == 0);
  CHECK(FileExists(dir + "/set/layout/rgb/00002-3.png"));
  CHECK(Run("eval-oracle --dataset " + dir + "/set --cache " + dir + "/cache").exit_code == 0);
}

TEST_CASE("reproduce.sh: a data path that does not exist, an unknown preset or table fail at once",
          "[cli]") {
  const std::string runs = floc::testing::TempDir("cli_repro");
  auto run = [&](const std::string& args) {
    return RunShell(std::string("bash ") + FLOC_SOURCE_DIR + "/scripts/reproduce.sh " + args +
                    " --runs " + runs + " 2>&1");
  };
  Result r = run("--preset tiny --data /nonexistent/gibson");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("data folder '/nonexistent/gibson' does not exist"));
  r = run("--preset huge");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("unknown preset 'huge'"));
  r = run("--preset tiny --only table4");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.output, Contains("unknown table 'table4'"));
  CHECK(floc::testing::CountEntries(runs) == 0);  // nothing written
}

TEST_CASE("config-hash --relative-to: the same config in two folders hashes the same", "[cli]") {
  // As floc plan composes a run's config: absolute bases and a data path under the run folder.
  const std::string root = floc::testing::TempDir("cli_config_hash");
  const std::string src = FLOC_SOURCE_DIR;
  auto compose = [&](const std::string& run) {
    WriteFileAtomic(run + "/model.yaml", "base: [" + src + "/experiments/presets/cpu/model.yaml, " +
                                             src + "/experiments/models/mono.yaml]\n" +
                                             "dataset: {path: " + run + "/data/synth_f}\n");
    return run + "/model.yaml";
  };
  const std::string a = compose(root + "/a/bench"), b = compose(root + "/b/bench");
  auto hash = [&](const std::string& cfg, const std::string& flags) {
    const Result r = Run("config-hash --config " + cfg + " " + flags);
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    REQUIRE(r.output.size() == 17);  // 16 hex digits and a newline
    return r.output;
  };
  CHECK(hash(a, "") != hash(b, ""));  // the paths differ
  CHECK(hash(a, "--relative-to " + root + "/a/bench") ==
        hash(b, "--relative-to " + root + "/b/bench"));
  CHECK(hash(a, "--relative-to " + root + "/a/bench/") ==
        hash(b, "--relative-to " + root + "/b/bench"));
  // What is left after the prefix still counts.
  CHECK(hash(a, "--relative-to " + root + "/a/bench --set train.seed=1") !=
        hash(b, "--relative-to " + root + "/b/bench"));
  CHECK(hash(a, "--relative-to " + root + "/a") != hash(b, "--relative-to " + root + "/b/bench"));
}

TEST_CASE("pretrain: bad configs and bad metadata fail with one clear line", "[cli]") {
  const std::string dir = floc::testing::TempDir("cli_pretrain");
  WriteFileAtomic(dir + "/captures.csv",
                  "image,scene,episode,difficulty,position,position_id,heading,x,y,yaw\n"
                  "a.png,s0,0,easy,start,0,0,0,0,0\n");
  WriteFileAtomic(dir + "/cfg.yaml", "data: {episodes: " + dir + "}\n");
  Result r = Run("pretrain --config " + dir + "/cfg.yaml --out " + dir + "/run");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("captures.csv:2") && Contains("a.png does not exist"));
  WriteFileAtomic(dir + "/cfg.yaml", "data: {episodes: " + dir + "}\ntrain: {epochs: 0}\n");
  r = Run("pretrain --config " + dir + "/cfg.yaml --out " + dir + "/run");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("train.epochs"));
  CHECK_FALSE(FileExists(dir + "/run/encoder.pt"));
}

namespace {
// An eval JSON with per-frame outcomes: frames of `floors` floors, the first `hits` within 1 m.
nlohmann::json FakeEval(int n, int floors, int hits, const std::string& commit, bool converged) {
  nlohmann::json scene = nlohmann::json::array(), index = nlohmann::json::array(),
                 err = nlohmann::json::array(), yaw = nlohmann::json::array();
  for (int i = 0; i < n; ++i) {
    scene.push_back("floor" + std::to_string(i % floors));
    index.push_back(i);
    err.push_back(i < hits ? 0.3 : 2.0);
    yaw.push_back(5.0);
  }
  const double r = static_cast<double>(hits) / n;
  return {{"n", n},
          {"floors", floors},
          {"recall_0.1m", 0.0},
          {"recall_0.5m", r},
          {"recall_1m", r},
          {"recall_1m_30deg", r},
          {"l1_m", 0.2},
          {"converged", converged},
          {"items", {{"scene", scene}, {"index", index}, {"error_m", err}, {"yaw_error_deg", yaw}}},
          {"provenance", {{"git_commit", commit}, {"config_hash", "0"}}}};
}
}  // namespace

TEST_CASE("tables: seeds aggregated, long-form CSV, paired comparisons, --strict on commits",
          "[cli]") {
  const std::string dir = floc::testing::TempDir("cli_tables"), run = dir + "/run";
  floc::MakeDirs(run + "/eval");
  WriteFileAtomic(
      dir + "/tables.yaml",
      "t1:\n  title: T\n  kind: recall\n  sets: {g: G}\n  rows:\n"
      "    - {id: a, method: A, paper: {g: [1, 2, 3, 4]}, result: \"eval/a{seed}_{set}.json\"}\n"
      "    - {id: b, method: B, result: \"eval/b{seed}_{set}.json\"}\n"
      "    - {id: c, method: \"C, constant\", result: \"eval/c_{set}.json\"}\n"
      "    - {method: D, note: not implemented (D)}\n"
      "  comparisons: [[a, b], [a, c]]\n");
  // A: 30, 40, 50 of 100 frames over 4 floors (3 seeds); B: 20, 20, 20; C: 10 (no seed).
  const int a_hits[] = {30, 40, 50};
  for (int s = 0; s < 3; ++s) {
    const std::string tag = s == 0 ? "" : "@" + std::to_string(s);
    WriteFileAtomic(run + "/eval/a" + tag + "_g.json",
                    FakeEval(100, 4, a_hits[s], "c1", s != 2).dump());
    WriteFileAtomic(run + "/eval/b" + tag + "_g.json", FakeEval(100, 4, 20, "c1", true).dump());
  }
  WriteFileAtomic(run + "/eval/c_g.json", FakeEval(100, 4, 10, "c1", true).dump());
  const std::string base = "tables --spec " + dir + "/tables.yaml --run " + run;
  // The result files of --seeds 3: seed 0 plain, @1 and @2 for the seeded rows only.
  Result r = Run(base + " --results t1 --seeds 3", false);
  REQUIRE(r.exit_code == 0);
  CHECK(r.output ==
        "eval/a_g.json\neval/b_g.json\neval/c_g.json\neval/a@1_g.json\neval/b@1_g.json\n"
        "eval/a@2_g.json\neval/b@2_g.json\n");
  r = Run(base + " --seeds 3 --strict");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string md = ReadFile(run + "/tables/t1.md");
  CHECK_THAT(md, Contains("| A (not converged: 1 of 3 seeds) | 3 | 100 (4) | 1.0 | 0.0 ± 0.0 | 2.0 "
                          "| 40.0 ± 10.0 |"));
  CHECK_THAT(md, Contains("| C, constant | 1 | 100 (4) | - | 0.0 [0.0, 3.7] |"));
  CHECK_THAT(md, Contains("| D | - | - | - | not implemented (D) |"));
  const std::string csv = ReadFile(run + "/tables/t1.csv");
  CHECK_THAT(csv, Contains("table,method,set,metric,mean,std,min,max,seeds,n,floors,converged\n"));
  CHECK_THAT(csv, Contains("t1,A,g,recall_1m,40,10,30,50,3,100,4,false\n"));
  CHECK_THAT(csv, Contains("t1,\"C, constant\",g,recall_1m,10,0,10,10,1,100,4,true\n"));
  const std::string cmp = ReadFile(run + "/tables/comparisons.csv");
  CHECK_THAT(cmp,
             Contains("table,set,metric,method_a,method_b,diff_mean,ci_low,ci_high,p_value\n"));
  CHECK_THAT(cmp, Contains("t1,g,recall_1m,A,B,20,"));
  CHECK_THAT(cmp, Contains("t1,g,recall_1m,A,\"C, constant\",30,"));
  // The headline comparisons with a verdict: A's three seeds all beat B and C.
  const std::string claims = ReadFile(run + "/tables/comparisons.md");
  CHECK_THAT(claims, Contains("| t1 | g | A | B | R@1 m | +20.0 | [+"));
  CHECK_THAT(claims, Contains("| 3 / 3 | 100 (4) | supported |"));
  CHECK_THAT(claims, Contains("| 3 / 1 | 100 (4) | supported |"));
  // Two of three seeds: the cell says so, and --strict fails.
  std::remove((run + "/eval/b@2_g.json").c_str());
  r = Run(base + " --seeds 3 --strict");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("results are missing"));
  r = Run(base + " --seeds 3");
  CHECK(r.exit_code == 0);
  CHECK_THAT(ReadFile(run + "/tables/t1.md"), Contains("20.0 ± 0.0 (2 of 3 seeds)"));
  // One result from another build: --strict refuses the table, naming both commits.
  WriteFileAtomic(run + "/eval/b@2_g.json", FakeEval(100, 4, 20, "c2-dirty", true).dump());
  r = Run(base + " --seeds 3 --strict");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output,
             Contains("t1 mixes the results of 2 builds; c1 (6 results, e.g. eval/a_g.json)"));
  CHECK_THAT(r.output, Contains("c2-dirty (1 results, e.g. eval/b@2_g.json)"));
  CHECK(Run(base + " --seeds 3").exit_code == 0);  // without --strict: a warning and a note
  CHECK_THAT(ReadFile(run + "/tables/t1.md"), Contains("come from 2 builds"));
  // Rows on different test items are not compared.
  WriteFileAtomic(run + "/eval/b@2_g.json", FakeEval(90, 4, 20, "c1", true).dump());
  r = Run(base + " --seeds 3");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("have n 100 and 90"));
}

TEST_CASE("tables: a row whose model never beat its no-image level reads did not learn", "[cli]") {
  const std::string dir = floc::testing::TempDir("cli_tables_learned"), run = dir + "/run";
  floc::MakeDirs(run + "/eval");
  WriteFileAtomic(dir + "/tables.yaml",
                  "t1:\n  title: T\n  kind: recall\n  sets: {g: G}\n  rows:\n"
                  "    - {id: p, method: P, result: \"eval/p{seed}_{set}.json\"}\n");
  for (int s = 0; s < 3; ++s) {
    nlohmann::json j = FakeEval(100, 4, 20, "c1", true);
    if (s > 0) j["learned"] = false;  // as PF-net's seeds that stayed at uniform weights
    WriteFileAtomic(
        run + "/eval/p" + std::string(s == 0 ? "" : "@" + std::to_string(s)) + "_g.json", j.dump());
  }
  const Result r = Run("tables --spec " + dir + "/tables.yaml --run " + run + " --seeds 3");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(ReadFile(run + "/tables/t1.md"), Contains("| P (did not learn: 2 of 3 seeds) | 3 |"));
}

TEST_CASE("tables: a tracking table reads success after 10 frames from the pieces' history",
          "[cli]") {
  const std::string dir = floc::testing::TempDir("cli_tables_track"), run = dir + "/run";
  floc::MakeDirs(run + "/eval");
  WriteFileAtomic(dir + "/tables.yaml",
                  "t2:\n  title: T\n  kind: tracking\n  sets: {t: T}\n  rows:\n"
                  "    - {id: a, method: A, result: \"eval/track_a.json\"}\n"
                  "    - {id: b, method: B, result: \"eval/track_b.json\"}\n"
                  "  comparisons: [[a, b]]\n");
  // 10 pieces on 2 floors, every one within 0.2 m at its end; after 10 frames A has 8 within
  // 1 m, B 3 (B's five misses are pieces A also gets).
  auto track = [](int hits10) {
    nlohmann::json scene = nlohmann::json::array(), worst = nlohmann::json::array(),
                   h10 = nlohmann::json::array(), h1 = nlohmann::json::array();
    for (int i = 0; i < 10; ++i) {
      scene.push_back("floor" + std::to_string(i % 2));
      worst.push_back(0.1);
      h10.push_back(i < hits10 ? 0.5 : 3.0);
      h1.push_back(4.0);
    }
    return nlohmann::json{{"n", 10},
                          {"floors", 2},
                          {"success_0.2m", 1.0},
                          {"success_1.0m", 1.0},
                          {"rmse_s_m", 0.05},
                          {"rmse_a_m", 0.05},
                          {"pieces", {{"scene", scene}, {"worst_last_m", worst}}},
                          {"history_frames", {1, 10}},
                          {"history_errors_m", {{"1", h1}, {"10", h10}}},
                          {"provenance", {{"git_commit", "c1"}, {"config_hash", "0"}}}};
  };
  WriteFileAtomic(run + "/eval/track_a.json", track(8).dump());
  WriteFileAtomic(run + "/eval/track_b.json", track(3).dump());
  const Result r = Run("tables --spec " + dir + "/tables.yaml --run " + run + " --strict");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  const std::string csv = ReadFile(run + "/tables/t2.csv");
  CHECK_THAT(csv, Contains("t2,A,t,success_1.0m_h10,80,0,80,80,1,10,2,\n"));
  CHECK_THAT(csv, Contains("t2,B,t,success_1.0m_h10,30,0,30,30,1,10,2,\n"));
  CHECK_THAT(ReadFile(run + "/tables/t2.md"), Contains("R@1 m after 10 frames"));
  const std::string cmp = ReadFile(run + "/tables/comparisons.csv");
  CHECK_THAT(cmp, Contains("t2,t,success_1.0m,A,B,0,0,0,1\n"));
  // Five discordant pieces, all A's: McNemar's exact p = 2 / 2^5.
  CHECK_THAT(cmp, Contains("t2,t,success_1.0m_h10,A,B,50,"));
  CHECK_THAT(cmp, Contains(",0.0625\n"));
  CHECK_THAT(ReadFile(run + "/tables/comparisons.md"),
             Contains("| R@1 m after 10 frames | +50.0 |"));
}

TEST_CASE("figure-history: NAME@k.json are the seeds of a row, with a band and a CSV", "[cli]") {
  const std::string dir = floc::testing::TempDir("cli_figure_history");
  auto track = [&](const std::string& name, const std::string& method, double miss) {
    nlohmann::json scene = nlohmann::json::array(), h1 = nlohmann::json::array(),
                   h5 = nlohmann::json::array();
    for (int i = 0; i < 6; ++i) {
      scene.push_back("floor" + std::to_string(i / 3));
      h1.push_back(i == 0 ? miss : 0.1);
      h5.push_back(0.1);
    }
    WriteFileAtomic(dir + "/" + name, nlohmann::json{{"method", method},
                                                     {"pieces", {{"scene", scene}}},
                                                     {"history_frames", {1, 5}},
                                                     {"history_errors_m", {{"1", h1}, {"5", h5}}}}
                                          .dump());
  };
  track("a.json", "A", 3.0);
  track("a@1.json", "A", 0.1);
  track("b.json", "B", 3.0);
  track("c.json", "C", 3.0);  // another row of one method name: its label says its file
  track("c_exact.json", "C", 0.1);
  Result r = Run("figure-history --track " + dir + "/a.json --track " + dir + "/a@1.json --track " +
                 dir + "/b.json --track " + dir + "/c.json --track " + dir +
                 "/c_exact.json --out " + dir + "/fig.png --max-threshold 1");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  CHECK(floc::FileExists(dir + "/fig.png"));
  const std::string csv = ReadFile(dir + "/fig.csv");
  CHECK_THAT(csv, Contains("method,history,threshold_m,mean,low,high,seeds,pieces,floors\n"));
  // A's two seeds: 5 of 6 and 6 of 6 pieces within 1 m after 1 frame; B's one seed 5 of 6.
  CHECK_THAT(csv, Contains("\"A\",1,1.00,0.9167,"));
  CHECK_THAT(csv, Contains(",2,6,2\n"));
  CHECK_THAT(csv, Contains("\"B\",1,1.00,0.8333,"));
  CHECK_THAT(csv, Contains("\"B\",5,1.00,1.0000,1.0000,1.0000,1,6,2\n"));
  CHECK_THAT(csv, Contains("\"C [c]\",1,1.00,0.8333,"));
  CHECK_THAT(csv, Contains("\"C [c_exact]\",1,1.00,1.0000,"));
  // A second seed with other pieces is refused, naming the file.
  WriteFileAtomic(dir + "/a@2.json",
                  nlohmann::json{{"method", "A"},
                                 {"history_frames", {1, 5}},
                                 {"history_errors_m", {{"1", {0.1}}, {"5", {0.1}}}}}
                      .dump());
  r = Run("figure-history --track " + dir + "/a.json --track " + dir + "/a@2.json --out " + dir +
          "/fig2.png");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("a@2.json: another seed of "));
}

// ---------------------------------------------------------------------------------------------
// The error promise: a failing command exits 1 with one line naming the culprit, and leaves no
// new file or folder behind (the listing of its working folder is the same before and after).

namespace {

std::set<std::string> Listing(const std::string& root) {
  std::set<std::string> paths;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root))
    paths.insert(std::filesystem::relative(e.path(), root).string());
  return paths;
}

// Runs `args` in a folder `root` (under which the command's outputs go), expecting exit 1, a
// message holding every one of `messages`, and the listing of `root` unchanged.
void ExpectCleanFailure(const std::string& root, const std::string& args,
                        const std::vector<std::string>& messages) {
  const auto before = Listing(root);
  const Result r = Run(args);
  INFO(args << "\n" << r.output);
  CHECK(r.exit_code == 1);
  for (const auto& m : messages) CHECK_THAT(r.output, Contains(m));
  CHECK(Listing(root) == before);
}

}  // namespace

TEST_CASE("error promise: a failed train leaves no run folder", "[cli]") {
  const std::string root = floc::testing::TempDir("err_train");
  REQUIRE(Run(std::string("synth dataset --config ") + FLOC_SOURCE_DIR +
              "/experiments/data/tiny.yaml --set synth_s3d.enabled=false --out " + root + "/tiny")
              .exit_code == 0);
  const std::string set = root + "/tiny/synth_f";
  const std::string train = std::string("train --config ") + FLOC_SOURCE_DIR +
                            "/experiments/models/tiny_mono.yaml --threads 1 --out " + root +
                            "/run --set dataset.path=";
  ExpectCleanFailure(root, train + set + " --set model.trunk_init=/nonexistent.pt",
                     {"/nonexistent.pt"});
  ExpectCleanFailure(
      root, train + set + " --set model.trunk_init=", {"no value for key 'model.trunk_init'"});
  // The set's parent folder instead of the set: the error lists the sets inside it.
  ExpectCleanFailure(root, train + root + "/tiny",
                     {"split.yaml", "is a dataset folder holding the sets", "synth_f"});
}

TEST_CASE("error promise: synth preview with an unknown scene writes no picture", "[cli]") {
  const std::string root = floc::testing::TempDir("err_preview");
  const std::string out = root + "/tiny";
  REQUIRE(Run(std::string("synth dataset --config ") + FLOC_SOURCE_DIR +
              "/experiments/data/tiny.yaml --set synth_s3d.enabled=false --out " + out)
              .exit_code == 0);
  std::filesystem::create_directories(root + "/pics");
  ExpectCleanFailure(root,
                     "synth preview --dataset " + out + " --out-dir " + root + "/pics --scene nope",
                     {"no scene 'nope'"});
  // Each command says which folder it takes: preview the dataset folder, info a set.
  ExpectCleanFailure(root,
                     "synth preview --dataset " + out + "/synth_f --out-dir " + root + "/pics",
                     {"a set (it holds split.yaml)", out});
  ExpectCleanFailure(root, "info --dataset " + out,
                     {"is a dataset folder holding the sets", "synth_g"});
}

TEST_CASE("error promise: command-line errors exit 1 and name the culprit", "[cli]") {
  const std::string root = floc::testing::TempDir("err_parse");
  ExpectCleanFailure(root, "evall", {"unknown command 'evall'", "did you mean 'eval'"});
  ExpectCleanFailure(root, "synth previw",
                     {"floc synth: unknown command 'previw'", "did you mean 'preview'"});
  ExpectCleanFailure(root, "synth", {"floc synth: a command is required", "render-layout"});
  ExpectCleanFailure(root, "eval-oracle --dataset " + root + " --bogus",
                     {"floc eval-oracle:", "--bogus"});
  ExpectCleanFailure(root, "bench-core --threads -3", {"--threads", "negative"});
  ExpectCleanFailure(root, "bench-core --threads 100000", {"hardware threads"});
  ExpectCleanFailure(root, "synth render-layout --layout x.json --out " + root + "/o --noise -5",
                     {"--noise"});
  // --help is not an error.
  CHECK(Run("eval --help").exit_code == 0);
}

TEST_CASE("floc runs the commands that need no LibTorch itself and hands the others over",
          "[cli]") {
  // floc does not link LibTorch (its start costs a fraction of floc-torch's).
  CHECK(RunShell(std::string("readelf -d ") + FLOC_BINARY + " | grep -q 'NEEDED.*libtorch'")
            .exit_code == 1);
  CHECK(RunShell(std::string("readelf -d ") + FLOC_BINARY + "-torch | grep -q 'NEEDED.*libtorch'")
            .exit_code == 0);
  // A copy without its floc-torch runs the others, and a LibTorch command fails naming the file.
  const std::string root = floc::testing::TempDir("handover");
  const std::string copy = root + "/floc-copy";
  std::filesystem::copy_file(FLOC_BINARY, copy);
  const Result list =
      RunShell(copy + " tables --list --spec " FLOC_SOURCE_DIR "/experiments/tables.yaml 2>&1");
  INFO(list.output);
  CHECK(list.exit_code == 0);
  CHECK_THAT(list.output, Contains("table1"));
  const Result train = RunShell(copy + " -v train --config x.yaml --out " + root + "/o 2>&1");
  INFO(train.output);
  CHECK(train.exit_code == 1);
  CHECK_THAT(train.output, Contains("floc train: this command needs LibTorch"));
  CHECK_THAT(train.output, Contains(root + "/floc-copy-torch"));
  CHECK_FALSE(FileExists(root + "/o"));
  // Handed over, a command's flags and exit status are floc-torch's.
  const Result bogus = Run("train --config x.yaml --out " + root + "/o2 --bogus");
  CHECK(bogus.exit_code == 1);
  CHECK_THAT(bogus.output, Contains("floc train:"));
  CHECK_THAT(bogus.output, Contains("--bogus"));
  const Result help = Run("--help");
  CHECK(help.exit_code == 0);
  for (const char* c : {"train", "pretrain", "laser-track", "tables", "synth"})
    CHECK_THAT(help.output, Contains(c));
}

TEST_CASE("error promise: errors in a config with base name the file and line", "[cli]") {
  const std::string set = MakeSet("err_base");
  const std::string root = set + "/..";
  WriteFileAtomic(root + "/top.yaml",
                  std::string("base: ") + FLOC_SOURCE_DIR +
                      "/experiments/models/tiny_mono.yaml\ntrain:\n  epochs: -2\n");
  ExpectCleanFailure(
      root, "train --config " + root + "/top.yaml --out " + root + "/run --set dataset.path=" + set,
      {"top.yaml:3: key 'train.epochs'"});
  WriteFileAtomic(root + "/typo.yaml", std::string("base: ") + FLOC_SOURCE_DIR +
                                           "/experiments/models/tiny_mono.yaml\n\n\n\ntrain:\n"
                                           "  epohcs: 3\n");
  ExpectCleanFailure(
      root,
      "train --config " + root + "/typo.yaml --out " + root + "/run --set dataset.path=" + set,
      {"typo.yaml:6: unknown key 'train.epohcs'", "did you mean 'epochs'"});
}

TEST_CASE("a user's own 4-room floor: render-layout, oracle, training, eval and track", "[cli]") {
  const std::string dir = floc::testing::TempDir("own_floor");
  // Four rooms, three doors; the same floor under three names for the train / val / test splits.
  auto layout = [](const std::string& name) {
    return "{\"format\": \"floc-layout-1\", \"name\": \"" + name +
           "\", \"rooms\": ["
           "{\"id\": 0, \"type\": \"living_room\", \"polygon\": [[0,0],[5,0],[5,4],[0,4]]},"
           "{\"id\": 1, \"type\": \"kitchen\", \"polygon\": [[5,0],[8,0],[8,4],[5,4]]},"
           "{\"id\": 2, \"type\": \"bedroom\", \"polygon\": [[0,4],[4,4],[4,7],[0,7]]},"
           "{\"id\": 3, \"type\": \"bathroom\", \"polygon\": [[4,4],[8,4],[8,7],[4,7]]}],"
           "\"doors\": [{\"a\": [5,1.5], \"b\": [5,2.5]}, {\"a\": [1.5,4], \"b\": [2.5,4]},"
           "{\"a\": [4,5], \"b\": [4,6]}]}";
  };
  const std::string set = dir + "/home_f", set_t = dir + "/home_t";
  int seed = 1;
  for (const auto& [name, split] : std::vector<std::pair<std::string, std::string>>{
           {"home_a", "train"}, {"home_b", "val"}, {"home_c", "test"}}) {
    WriteFileAtomic(dir + "/" + name + ".json", layout(name));
    const Result r =
        Run(fmt::format("synth render-layout --layout {}/{}.json --out {} --chunks 6 "
                        "--split {} --seed {}",
                        dir, name, set, split, seed++));
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
  }
  // The second and third renders were added beside the first.
  CHECK(ReadFile(set + "/split.yaml") ==
        "train:\n  - home_a\nval:\n  - home_b\ntest:\n  - home_c\n");
  // Re-rendering with fewer chunks replaces the scene: no stale images.
  REQUIRE(Run("synth render-layout --layout " + dir + "/home_c.json --out " + set +
              " --chunks 4 --seed 3")
              .exit_code == 0);
  CHECK_FALSE(FileExists(set + "/home_c/rgb/00005-0.png"));
  CHECK(FileExists(set + "/home_c/rgb/00003-3.png"));
  // A trajectory set; a trajectory cannot join the chunk set.
  Result r =
      Run("synth render-layout --layout " + dir + "/home_c.json --out " + set + " --trajectory 60");
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.output, Contains("holds chunks"));
  REQUIRE(Run("synth render-layout --layout " + dir + "/home_c.json --out " + set_t +
              " --trajectory 60 --seed 4")
              .exit_code == 0);
  const std::string cache = " --cache " + dir + "/cache";
  r = Run("eval-oracle --dataset " + set + " --split test --json" + cache, false);
  REQUIRE(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.output)["n"] == 4);
  r = Run("track-oracle --dataset " + set_t + " --split test --traj-len 30 --json --figure " + dir +
              "/track.png" + cache,
          false);
  REQUIRE(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.output)["n"] == 2);
  CHECK(FileExists(dir + "/track.png"));
  // A tiny training on the floor, then eval and track with it.
  const std::string run = dir + "/run";
  r = Run(std::string("train --config ") + FLOC_SOURCE_DIR +
          "/experiments/models/tiny_mono.yaml --threads 1 --out " + run + " --set dataset.path=" +
          set + " --set train.epochs=1 --set train.min_epochs=1 --set train.val_recall=false");
  INFO(r.output);
  REQUIRE(r.exit_code == 0);
  r = Run("eval --config " + run + "/config.yaml --checkpoint " + run + "/best.pt --dataset " +
              set + " --split test --json",
          false);
  REQUIRE(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.output)["n"] == 4);
  r = Run("track --config " + run + "/config.yaml --checkpoint " + run + "/best.pt --dataset " +
              set_t + " --split test --traj-len 30 --json",
          false);
  REQUIRE(r.exit_code == 0);
  CHECK(nlohmann::json::parse(r.output)["n"] == 2);
}
