#include "floc/core/config.h"

#include <catch2/catch.hpp>

#include "floc/core/file_io.h"
#include "floc/core/provenance.h"
#include "tests/testing.h"

using Catch::Matchers::Contains;
using floc::ConfigNode;

TEST_CASE("config: reads typed keys and defaults", "[config]") {
  auto c = ConfigNode::FromString("a: 3\nb: 0.5\nsub:\n  name: x\n", "t.yaml");
  REQUIRE(c.Get<int>("a", 1) == 3);
  REQUIRE(c.GetDouble("b", 0.0, 0.0, 1.0) == Approx(0.5));
  REQUIRE(c.Get<int>("absent", 7) == 7);
  auto sub = c.Child("sub");
  REQUIRE(sub.Require<std::string>("name") == "x");
  sub.Finish();
  c.Finish();
}

TEST_CASE("config: unknown and misspelled keys name the key, file and line", "[config]") {
  auto c = ConfigNode::FromString("lambda: 40\nsigma_xx: 1\n", "f.yaml");
  c.Get<double>("lambda", 40.0);
  c.Get<double>("sigma_x", 0.1);
  REQUIRE_THROWS_WITH(c.Finish(), Contains("f.yaml:2") && Contains("unknown key 'sigma_xx'") &&
                                      Contains("did you mean 'sigma_x'"));
}

TEST_CASE("config: wrong type, missing required and out of range fail with the key", "[config]") {
  auto c = ConfigNode::FromString("n: hello\nm: -2\nsub:\n  k: 1\n", "g.yaml");
  REQUIRE_THROWS_WITH(c.Get<int>("n", 1),
                      Contains("g.yaml:1") && Contains("'n'") && Contains("wrong type"));
  REQUIRE_THROWS_WITH(c.GetInt("m", 1, 0, 10), Contains("'m'") && Contains("must be in [0, 10]"));
  REQUIRE_THROWS_WITH(c.Require<int>("req"), Contains("'req'") && Contains("required"));
  auto sub = c.Child("sub");
  REQUIRE_THROWS_WITH(sub.GetInt("k", 5, 2, 3), Contains("'sub.k'"));
  REQUIRE_THROWS_WITH(c.GetChoice("n", "a", {"a", "b"}), Contains("must be one of"));
}

TEST_CASE("config: a missing file and a syntax error are clear errors", "[config]") {
  REQUIRE_THROWS_WITH(ConfigNode::LoadFile("/nonexistent/x.yaml"), Contains("cannot open"));
  const std::string dir = floc::testing::TempDir("cfg");
  floc::WriteFileAtomic(dir + "/bad.yaml", "a: [1, 2\nb: 3\n");
  REQUIRE_THROWS_WITH(ConfigNode::LoadFile(dir + "/bad.yaml"),
                      Contains("bad.yaml") && Contains("syntax"));
}

TEST_CASE("config: command-line overrides replace nested values and are still checked",
          "[config]") {
  const std::string dir = floc::testing::TempDir("cfg");
  floc::WriteFileAtomic(dir + "/o.yaml", "a: 1\nsub:\n  b: 2\n");
  auto c = ConfigNode::LoadFile(dir + "/o.yaml", {"sub.b=5", "sub.new.deep=[1, 2]", "a=3"});
  REQUIRE(c.Get<int>("a", 0) == 3);
  auto sub = c.Child("sub");
  REQUIRE(sub.Get<int>("b", 0) == 5);
  REQUIRE(sub.Child("new").Get<std::vector<int>>("deep", {}) == std::vector<int>{1, 2});
  auto typo = ConfigNode::LoadFile(dir + "/o.yaml", {"sub.bb=1"});
  typo.Get<int>("a", 0);
  auto tsub = typo.Child("sub");
  tsub.Get<int>("b", 0);
  REQUIRE_THROWS_WITH(tsub.Finish(), Contains("unknown key 'sub.bb'"));
  REQUIRE_THROWS_WITH(ConfigNode::LoadFile(dir + "/o.yaml", {"novalue"}),
                      Contains("expected key.path=value"));
  // `--set key=` is refused naming the key; an empty string is written as "".
  REQUIRE_THROWS_WITH(
      ConfigNode::LoadFile(dir + "/o.yaml", {"model.trunk_init="}),
      Contains("--set 'model.trunk_init='") && Contains("no value for key 'model.trunk_init'"));
  auto empty = ConfigNode::LoadFile(dir + "/o.yaml", {"name=\"\""});
  CHECK(empty.Get<std::string>("name", "x").empty());
  // A null (`~`, `null`) is no value for any setting, not the string "null".
  auto null = ConfigNode::LoadFile(dir + "/o.yaml", {"name=~"});
  REQUIRE_THROWS_WITH(null.Get<std::string>("name", "x"),
                      Contains("--set name=~") && Contains("has no value (null)"));
}

TEST_CASE("config: a flag given as an override is range-checked and named in the message",
          "[config]") {
  const std::string dir = floc::testing::TempDir("cfg");
  floc::WriteFileAtomic(dir + "/o.yaml", "traj_len: 100\nsub: {b: 2}\n");
  const auto c = ConfigNode::Load(dir + "/o.yaml", {{"traj_len=5", "--traj-len"}});
  REQUIRE_THROWS_WITH(c.GetInt("traj_len", 100, 10, 1000),
                      Contains("--traj-len 5") && Contains("o.yaml") &&
                          Contains("key 'traj_len' must be in [10, 1000] (got 5)"));
  // No file: the defaults, still strict.
  const auto d = ConfigNode::Load("", {{"sub.c=1", "--set"}});
  auto sub = d.Child("sub");
  REQUIRE_THROWS_WITH(sub.Finish(), Contains("--set sub.c=1: unknown key 'sub.c'"));
  // A key that something else decides is refused with the reason, naming file and line.
  const auto r = ConfigNode::FromString("rays:\n  f_w: 0.5\n", "oracle.yaml");
  REQUIRE_NOTHROW(r.Refuse("threads", "set by the top-level threads"));
  REQUIRE_THROWS_WITH(r.Child("rays").Refuse("f_w", "set by the dataset's camera.yaml (F_W)"),
                      Contains("oracle.yaml:2: key 'rays.f_w' is not a setting here: set by the "
                               "dataset's camera.yaml (F_W)"));
}

TEST_CASE("config: 'base' files compose by override, maps merging key by key", "[config]") {
  const std::string dir = floc::testing::TempDir("cfg");
  floc::WriteFileAtomic(dir + "/base.yaml", "a: 1\nsub:\n  b: 2\n  c: 3\n");
  floc::WriteFileAtomic(dir + "/mid.yaml", "base: base.yaml\nsub:\n  c: 30\n");
  floc::WriteFileAtomic(dir + "/top.yaml", "base: mid.yaml\na: 10\n");
  auto c = ConfigNode::LoadFile(dir + "/top.yaml");
  REQUIRE(c.Get<int>("a", 0) == 10);
  auto sub = c.Child("sub");
  REQUIRE(sub.Get<int>("b", 0) == 2);
  REQUIRE(sub.Get<int>("c", 0) == 30);
  floc::WriteFileAtomic(dir + "/loop.yaml", "base: loop.yaml\n");
  REQUIRE_THROWS_WITH(ConfigNode::LoadFile(dir + "/loop.yaml"), Contains("cycle"));
  floc::WriteFileAtomic(dir + "/missing.yaml", "base: nowhere.yaml\n");
  REQUIRE_THROWS_WITH(ConfigNode::LoadFile(dir + "/missing.yaml"),
                      Contains("nowhere.yaml: cannot open"));
  // A list of bases merges left to right, then the file itself.
  floc::WriteFileAtomic(dir + "/other.yaml", "a: 5\nsub:\n  b: 20\nd: 7\n");
  floc::WriteFileAtomic(dir + "/both.yaml", "base: [mid.yaml, other.yaml]\nd: 8\n");
  auto both = ConfigNode::LoadFile(dir + "/both.yaml");
  CHECK(both.Get<int>("a", 0) == 5);
  CHECK(both.Child("sub").Get<int>("b", 0) == 20);
  CHECK(both.Child("sub").Get<int>("c", 0) == 30);
  CHECK(both.Get<int>("d", 0) == 8);
  floc::WriteFileAtomic(dir + "/bad.yaml", "base: {a: 1}\n");
  REQUIRE_THROWS_WITH(ConfigNode::LoadFile(dir + "/bad.yaml"), Contains("list of file names"));
}

TEST_CASE("config: errors in a config with 'base' name the file and line of the value",
          "[config]") {
  const std::string dir = floc::testing::TempDir("cfg_lines");
  floc::WriteFileAtomic(dir + "/base.yaml", "train:\n  epochs: 5\n  lr: 0.1\n");
  // epochs on line 3, a misspelled key on line 6 (the user's case).
  floc::WriteFileAtomic(dir + "/top.yaml",
                        "base: base.yaml\ntrain:\n  epochs: -2\n\nmodel:\n  widht: 3\n");
  auto c = ConfigNode::LoadFile(dir + "/top.yaml");
  auto train = c.Child("train");
  REQUIRE_THROWS_WITH(train.GetInt("epochs", 1, 1, 100),
                      Contains("top.yaml:3: key 'train.epochs'") && Contains("got -2"));
  // A key the base set is reported in the base file.
  REQUIRE_THROWS_WITH(train.GetDouble("lr", 0.01, 0.0, 0.05),
                      Contains("base.yaml:3: key 'train.lr'"));
  auto model = c.Child("model");
  model.Get<int>("width", 1);
  REQUIRE_THROWS_WITH(model.Finish(), Contains("top.yaml:6: unknown key 'model.widht'") &&
                                          Contains("did you mean 'width'"));
  // An override still names the flag.
  auto o = ConfigNode::LoadFile(dir + "/top.yaml", {"train.epochs=-3"});
  REQUIRE_THROWS_WITH(o.Child("train").GetInt("epochs", 1, 1, 100),
                      Contains("--set train.epochs=-3"));
}

TEST_CASE("provenance: the build commit and a hash of the resolved config", "[config]") {
  const std::string commit = floc::BuildCommit();
  CHECK((commit == "unknown" || commit.size() >= 12));
  const auto j = floc::ProvenanceJson("a: 1\n");
  CHECK(j["git_commit"] == commit);
  CHECK(j["config_hash"] == floc::HexU64(floc::Fnv1a64("a: 1\n", 5)));
  CHECK(floc::ConfigHash("a: 1\n") != floc::ConfigHash("a: 2\n"));
  CHECK_FALSE(floc::ProvenanceJson("").contains("config_hash"));
  // the machine: its CPU model, core count and whether it has AVX-512
  const std::string machine = j["machine"];
  CHECK(machine == floc::MachineDescription());
  CHECK(machine.find(" cores, ") != std::string::npos);
  auto ends_with = [&](const std::string& tail) {
    return machine.size() >= tail.size() &&
           machine.compare(machine.size() - tail.size(), tail.size(), tail) == 0;
  };
  CHECK((ends_with(", AVX-512") || ends_with(", no AVX-512")));
  // the family and model numbers, where /proc/cpuinfo gives them, in parentheses after the name
  const std::string signature = floc::CpuSignature();
  if (!signature.empty()) {
    CHECK(signature.rfind("family ", 0) == 0);
    CHECK(signature.find(" model ") != std::string::npos);
    CHECK(machine.find(" (" + signature + "), ") != std::string::npos);
  }
  CHECK(floc::ProvenanceJson("b: 2\n")["config_hash"] == floc::ConfigHash("b: 2\n"));
  CHECK_FALSE(floc::ProvenanceJson("").contains("config_hash"));
}
