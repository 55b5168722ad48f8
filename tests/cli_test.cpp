// End-to-end tests of the floc executable: the JSON contracts outside scripts rely on, and bad
// input failing with one clear message, a non-zero exit and nothing written.
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <nlohmann/json.hpp>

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
  for (const char* k : {"n", "success_1.0m", "success_0.5m", "success_0.3m", "success_0.2m",
                        "rmse_s_m", "rmse_a_m"}) {
    REQUIRE(j.contains(k));
  }
  CHECK(j["n"] == 1);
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
  for (const char* k :
       {"desdf_us_per_ray", "likelihood_ms", "motion_update_ms", "threads", "desdf_cells"}) {
    REQUIRE(j.contains(k));
  }
  CHECK(j["threads"] == 1);
}

TEST_CASE("bench-models --json: a training step broken down and set against the roofline",
          "[cli]") {
  const Result r = Run("bench-models --threads 1 --repeats 1 --cpu-only --profile 3 --json", false);
  REQUIRE(r.exit_code == 0);
  const auto j = nlohmann::json::parse(r.output);
  for (const char* k : {"threads", "busy_cores_at_start", "matmul_2048_gflops",
                        "decode_ms_per_image_cpu", "mono_forward_ms_cpu"}) {
    REQUIRE(j.contains(k));
  }
  for (const char* net : {"mono_cpu", "mv_cpu"}) {
    INFO(net);
    const auto& n = j[net];
    for (const char* k : {"forward_gflop", "train_forward_ms", "train_backward_ms",
                          "train_optimizer_ms", "train_gflops", "train_fraction_of_roofline"}) {
      REQUIRE(n.contains(k));
    }
    CHECK(n["forward_gflop"].get<double>() > 0.1);  // ResNet-18 layers at 160 x 120
    CHECK(n["train_profile"].size() == 3);
  }
  // The CPU preset's nets: both ResNet-18 trunks end at layer2, 20 columns at 160 px.
  CHECK(j["mono_cpu"]["columns"] == 20);
  CHECK(j["mv_cpu"]["columns"] == 20);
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
