#include "floc/eval/tables.h"

#include <catch2/catch.hpp>
#include <map>

#include "floc/core/error.h"

using namespace floc::eval;
using Catch::Matchers::Contains;

namespace {

const char* kSpec = R"(t1:
  title: "Table 1"
  kind: recall
  sets: {f: "set f"}
  rows:
    - {id: a, method: A, paper: {f: [1.0, null, 30.0]}, result: "eval/a{seed}_{set}.json"}
    - {id: b, method: B, result: "eval/b{seed}_{set}.json"}
    - {method: "Oracle", result: "eval/oracle_{set}.json"}
    - {method: "Not here", note: "not implemented"}
  comparisons: [[a, b]]
)";

// A recall result on `n` frames of two floors, the first `hits` within 0.3 m, the rest at 2 m.
nlohmann::json Result(int n, int hits, bool converged = true) {
  nlohmann::json items = {{"scene", {}}, {"index", {}}, {"error_m", {}}, {"yaw_error_deg", {}}};
  for (int i = 0; i < n; ++i) {
    items["scene"].push_back(i % 2 ? "s1" : "s0");
    items["index"].push_back(i);
    items["error_m"].push_back(i < hits ? 0.3 : 2.0);
    items["yaw_error_deg"].push_back(1.0);
  }
  const double r = static_cast<double>(hits) / n;
  return {{"n", n},
          {"floors", 2},
          {"recall_0.1m", 0.0},
          {"recall_0.5m", r},
          {"recall_1m", r},
          {"recall_1m_30deg", r},
          {"converged", converged},
          {"items", items},
          {"provenance", {{"git_commit", "abc"}}}};
}

ResultReader MapReader(const std::map<std::string, nlohmann::json>& files) {
  return [files](const std::string& rel) -> std::optional<nlohmann::json> {
    const auto it = files.find(rel);
    if (it == files.end()) return std::nullopt;
    return it->second;
  };
}

}  // namespace

TEST_CASE("tables: rows over seeds, paper numbers, notes, missing results and the verdict",
          "[eval][tables]") {
  const auto specs = ParseTableSpecs(kSpec, "tables.yaml");
  REQUIRE(specs.size() == 1);
  CHECK(TableResultFiles(specs[0], 2) ==
        std::vector<std::string>{"eval/a_f.json", "eval/b_f.json", "eval/oracle_f.json",
                                 "eval/a@1_f.json", "eval/b@1_f.json"});
  // A beats B on every seed: 40 of 40 against 10 of 40 frames.
  const auto out = MakeTables(specs,
                              MapReader({{"eval/a_f.json", Result(40, 40)},
                                         {"eval/a@1_f.json", Result(40, 38, false)},
                                         {"eval/b_f.json", Result(40, 10)},
                                         {"eval/b@1_f.json", Result(40, 12)}}),
                              "runs/x", 2);
  REQUIRE(out.tables.size() == 1);
  const std::string& md = out.tables[0].md;
  // Seed mean ± sample std; the seed that did not converge is marked on the row.
  CHECK_THAT(md, Contains("| A (not converged: 1 of 2 seeds) | 2 | 40 (2) | 1.0 | 0.0 ± 0.0 | - | "
                          "97.5 ± 3.5 | 30.0 | 97.5 ± 3.5 |"));
  CHECK_THAT(md, Contains("| Not here | - | - | - | not implemented |"));
  CHECK_THAT(md, Contains("not run (eval/oracle_f.json missing)"));
  CHECK(out.missing.size() == 1);
  CHECK(out.mixed.empty());
  CHECK_THAT(out.tables[0].csv, Contains("t1,A,f,recall_1m,97.5,3.53553,95,100,2,40,2,false"));
  // The headline comparison and its generated verdict.
  CHECK_THAT(out.claims_md, Contains("| t1 | f | A | B | R@1 m | +70.0 |"));
  CHECK_THAT(out.claims_md, Contains("| supported |"));
  CHECK_THAT(out.comparisons_csv, Contains("t1,f,recall_1m,A,B,70,"));
  CHECK(Verdict(-1, 2, false) == "not resolved");
  CHECK(Verdict(-3, -1, false) == "contradicted");
  CHECK_THAT(Verdict(1, 2, true), Contains("one seed"));
}

TEST_CASE("tables: results of two builds are reported as mixed", "[eval][tables]") {
  const auto specs = ParseTableSpecs(kSpec, "tables.yaml");
  nlohmann::json other = Result(40, 10);
  other["provenance"]["git_commit"] = "def";
  const auto out = MakeTables(
      specs, MapReader({{"eval/a_f.json", Result(40, 40)}, {"eval/b_f.json", other}}), "runs/x", 1);
  REQUIRE(out.mixed.size() == 1);
  CHECK_THAT(out.mixed[0], Contains("2 builds"));
}

TEST_CASE("tables.yaml is read strictly: unknown keys, sets and ids name the file and line",
          "[eval][tables]") {
  auto fails = [](const std::string& text, const std::string& what, const std::string& where) {
    INFO(text);
    CHECK_THROWS_WITH(ParseTableSpecs(text, "tables.yaml"), Contains(what) && Contains(where));
  };
  const std::string head = "t:\n  title: T\n  sets: {f: F}\n  rows:\n";
  fails(head + "    - {method: A, reslt: x}\n", "reslt", "tables.yaml:5");
  fails(head + "    - {method: A, paper: {g: [1]}}\n", "not one of the table's sets",
        "t.rows[0].paper.g");
  fails(head + "    - {method: A, paper: {f: [1, 2, 3, 4, 5, 6]}}\n", "at most 5", "paper.f");
  fails(head + "    - {method: A, paper: {f: [x]}}\n", "not a number", "paper.f");
  fails(head + "    - {method: A, result: r, note: n}\n", "is not read", "note");
  fails(head + "    - {method: A}\n  comparisons: [[A, B]]\n", "no row with id 'B'", "comparisons");
  fails(head + "    - {method: A}\n    - {method: A}\n", "two rows with id 'A'", "rows");
  fails("t:\n  title: T\n  kind: table\n  sets: {f: F}\n  rows: []\n", "kind", "tables.yaml:3");
  fails("t:\n  sets: {f: F}\n  rows: []\n", "title", "is required");
  fails(head + "    - {method: A}\n  colour: red\n", "colour", "tables.yaml");
}

namespace {

// A tracking result of `n` pieces on two floors: the first `good` pieces within 0.1 m over their
// scored frames and after every history length, the rest at 3 m; `converged` of them reach
// 0.5 m after a mean of `updates` filter updates.
nlohmann::json TrackResult(int n, int good, int converged, double updates) {
  nlohmann::json pieces = {{"scene", {}}, {"worst_last_m", {}}};
  nlohmann::json hist = nlohmann::json::object();
  for (int i = 0; i < n; ++i) {
    pieces["scene"].push_back(i % 2 ? "s1" : "s0");
    pieces["worst_last_m"].push_back(i < good ? 0.1 : 3.0);
    for (const char* k : {"5", "10", "20"}) hist[k].push_back(i < good ? 0.1 : 3.0);
  }
  const double r = static_cast<double>(good) / n;
  return {{"n", n},
          {"floors", 2},
          {"success_0.2m", r},
          {"success_0.5m", r},
          {"success_1.0m", r},
          {"rmse_s_m", 0.1},
          {"rmse_a_m", 1.0},
          {"pieces", pieces},
          {"history_errors_m", hist},
          {"frames_to_convergence",
           {{"threshold_m", 0.5}, {"converged", converged}, {"mean_frames", updates}}},
          {"provenance", {{"git_commit", "abc"}}}};
}

}  // namespace

TEST_CASE(
    "tables: the tracking_detail kind shows success after 5, 10 and 20 updates and the "
    "updates to 0.5 m, without paper columns where the paper has no numbers",
    "[eval][tables]") {
  const auto specs = ParseTableSpecs(R"(t2:
  title: "Hard tracking"
  kind: tracking_detail
  sets: {t: "set t"}
  rows:
    - {id: a, method: A, result: "eval/track_a.json"}
    - {id: b, method: B, result: "eval/track_b.json"}
  comparisons: [[a, b]]
)",
                                     "tables.yaml");
  const auto out = MakeTables(specs,
                              MapReader({{"eval/track_a.json", TrackResult(20, 15, 18, 4.5)},
                                         {"eval/track_b.json", TrackResult(20, 5, 0, 0)}}),
                              "runs/x", 1);
  const std::string& md = out.tables[0].md;
  CHECK_THAT(md, Contains("| t R@0.2 m measured | t R@0.5 m measured |"));
  CHECK_THAT(md, Contains("t R@1 m after 20 measured | t updates to 0.5 m measured |"));
  CHECK_FALSE(Contains("paper |").match(md));
  // 15 of 20 pieces in every success column, 4.50 updates to 0.5 m; B never gets there.
  CHECK_THAT(md, Contains("| A | 1 | 20 (2) | 75.0 [53.1, 88.8] |"));
  CHECK_THAT(md, Contains("| 4.50 | 0.10 | 1.00 |"));
  CHECK_THAT(md, Contains("| n/a (no success) | 0.10 | 1.00 |"));
  CHECK_THAT(out.tables[0].csv, Contains("t2,A,t,success_0.5m_h5,75,"));
  CHECK_THAT(out.tables[0].csv, Contains("t2,A,t,frames_to_0.5m,4.5,"));
  // The paired comparisons are over pieces.
  CHECK_THAT(md, Contains("seed-paired pieces"));
  CHECK_THAT(out.comparisons_csv, Contains("t2,t,success_0.2m,A,B,50,"));
}
