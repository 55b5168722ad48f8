#include "floc/plan/result_stage.h"

#include <fmt/format.h>

#include <algorithm>

#include "floc/core/error.h"
#include "floc/core/seed_name.h"

namespace floc::plan {
namespace {

bool StartsWith(const std::string& s, const std::string& p) { return s.rfind(p, 0) == 0; }

// The grammar of a result name (eval/NAME.json), as the top of experiments/tables.yaml gives it:
//   tracking:     track_[hard_][VARIANT_](oracle | laser[@k] | RUN)
//   single-frame: [VARIANT_](oracle_cols_RUN | oracle_METHOD | pfnet[@k] | laser[@k] | RUN)_SET
// The variants each subject takes:
const std::vector<std::string> kFrameVariants = {"mcl",     "posefree", "roomprior", "roomprior0",
                                                 "roomcls", "roomdisc", "constant"};
const std::vector<std::string> kTrackVariants = {"exact", "roomprior", "roomprior0", "roomcls",
                                                 "roomdisc"};
const std::vector<std::string> kSets = {"f", "g", "s3d"};
const std::vector<std::string> kOracleMethods = {"histogram", "mcl"};
const std::vector<std::string> kBaselines = {"pfnet", "laser"};

// Splits "VARIANT_REST" off `name` where VARIANT is one of `variants` and `name` is not itself a
// run (a run's own name wins); returns the variant ("" for none) and leaves REST in `name`.
std::string TakeVariant(std::string& name, const std::vector<std::string>& variants,
                        const std::function<bool(const std::string&)>& is_run) {
  if (is_run(name)) return "";
  for (const auto& v : variants) {
    if (StartsWith(name, v + "_")) {
      name = name.substr(v.size() + 1);
      return v;
    }
  }
  return "";
}

// Whether `name` is a baseline with an optional seed tag (pfnet, laser@2); sets subject and tag.
bool IsBaseline(const std::string& name, const std::string& file, ResultStage& s) {
  const std::string plain = name.substr(0, name.find('@'));
  if (std::find(kBaselines.begin(), kBaselines.end(), plain) == kBaselines.end()) return false;
  const SeededRun run = ParseSeededName(name, file);
  s.subject = run.name;
  s.seed_tag = SeedTag(run.seed);
  return true;
}

}  // namespace

ResultStage StageOfResult(const std::string& file,
                          const std::function<bool(const std::string&)>& is_run) {
  auto fail = [&](const std::string& why) {
    throw Error(fmt::format("result file '{}': {}", file, why));
  };
  auto takes = [&](ResultStage& s, const std::vector<std::string>& allowed) {
    if (std::find(allowed.begin(), allowed.end(), s.variant) == allowed.end())
      fail(fmt::format("a {} result takes no variant '{}' (it takes: {})", s.kind, s.variant,
                       fmt::join(allowed, ", ")));
  };
  const std::string pre = "eval/", post = ".json";
  if (!StartsWith(file, pre) || file.size() <= pre.size() + post.size() ||
      file.compare(file.size() - post.size(), post.size(), post) != 0)
    fail("expected eval/NAME.json");
  std::string name = file.substr(pre.size(), file.size() - pre.size() - post.size());
  ResultStage s;
  s.file = file;

  if (StartsWith(name, "track_")) {
    name = name.substr(6);
    s.set = "t";
    if (StartsWith(name, "hard_") && !is_run(name)) {
      s.set = "hard";
      name = name.substr(5);
    }
    s.variant = TakeVariant(name, kTrackVariants, is_run);
    if (name == "oracle") {
      s.kind = "track_oracle";
      takes(s, {"", "roomprior", "exact"});
      if (s.variant == "exact" && s.set != "hard")
        fail("exact odometry is the hard set's diagnostic (track_hard_exact_oracle)");
    } else if (IsBaseline(name, file, s)) {
      s.kind = "baseline_track";
      if (s.subject != "laser") fail("only LASER's scores are tracked (track_laser[@k])");
      takes(s, {""});
    } else if (is_run(name)) {
      s.kind = "track";
      s.subject = name;
      takes(s, {"", "roomprior", "roomprior0", "roomcls", "roomdisc"});
    } else {
      fail(
          fmt::format("'{}' is no run of the manifest (experiments/runs.yaml), nor oracle or "
                      "laser[@k]",
                      name));
    }
    return s;
  }

  const size_t us = name.rfind('_');
  if (us == std::string::npos)
    fail(fmt::format("expected NAME_SET (a set of: {})", fmt::join(kSets, ", ")));
  s.set = name.substr(us + 1);
  name = name.substr(0, us);
  if (std::find(kSets.begin(), kSets.end(), s.set) == kSets.end())
    fail(fmt::format("unknown set '{}' (one of: {})", s.set, fmt::join(kSets, ", ")));
  s.variant = TakeVariant(name, kFrameVariants, is_run);
  if (StartsWith(name, "oracle_cols_") && !is_run(name)) {
    s.kind = "oracle_cols";
    s.subject = name.substr(12);
    if (!is_run(s.subject))
      fail(fmt::format("'{}' is no run of the manifest (experiments/runs.yaml)", s.subject));
    takes(s, {"", "roomprior"});
  } else if (StartsWith(name, "oracle_") && !is_run(name)) {
    s.kind = "oracle";
    s.subject = name.substr(7);
    if (std::find(kOracleMethods.begin(), kOracleMethods.end(), s.subject) == kOracleMethods.end())
      fail(fmt::format("unknown oracle method '{}' (one of: {})", s.subject,
                       fmt::join(kOracleMethods, ", ")));
    takes(s, {"", "roomprior"});
  } else if (!is_run(name) && IsBaseline(name, file, s)) {
    s.kind = "baseline";
    takes(s, {""});
  } else if (is_run(name)) {
    s.subject = name;
    if (s.variant == "constant") {
      s.kind = "constant";
      s.variant = "";
    } else {
      s.kind = "eval";
      takes(s, {"", "mcl", "posefree", "roomprior", "roomprior0", "roomcls", "roomdisc"});
    }
  } else {
    fail(
        fmt::format("'{}' is no run of the manifest (experiments/runs.yaml), nor oracle_METHOD, "
                    "oracle_cols_RUN, pfnet[@k] or laser[@k]",
                    name));
  }
  return s;
}

std::string StageLine(const ResultStage& s) {
  auto dash = [](const std::string& x) { return x.empty() ? std::string("-") : x; };
  return fmt::format("{}\t{}\t{}\t{}\t{}\t{}", s.file, s.kind, dash(s.subject), s.set,
                     dash(s.variant), dash(s.seed_tag));
}

}  // namespace floc::plan
