#pragma once
// Which stage makes a result file that a table row reads (experiments/tables.yaml), as fields
// instead of a file name: the kind of command, the run or method it evaluates, the test set and
// the evaluation's variant. The file names follow one grammar, parsed here once and checked
// against the runs of experiments/runs.yaml, so that a typo in tables.yaml is an error naming
// the file before anything runs; scripts/reproduce.sh dispatches on the fields (floc plan
// --results). Torch-free.
#include <functional>
#include <string>
#include <vector>

namespace floc::plan {

struct ResultStage {
  std::string file;  // as the table names it, e.g. eval/roomprior_f3loc_s@1_f.json
  // eval (floc eval of a run), track (floc track of a run), constant (floc eval --constant-depth
  // at a run's column count), oracle (floc eval-oracle with a localizer method), oracle_cols
  // (the oracle at a run's column count), track_oracle (floc track-oracle), baseline (a
  // re-implemented baseline's evaluation: pfnet-eval, laser-eval), baseline_track (laser-track).
  std::string kind;
  // The run of experiments/runs.yaml (with its seed tag, f3loc_s@1) for eval, track, constant
  // and oracle_cols; the localizer method (histogram, mcl) for oracle; the baseline (pfnet,
  // laser) for baseline and baseline_track; empty for track_oracle.
  std::string subject;
  // f, g or s3d (single-frame sets); t (the tracking set) or hard (the hard tracking set, noisy
  // odometry) for the tracking kinds.
  std::string set;
  // "" (plain), mcl (MCL on the run's rays), posefree (source poses at the reference),
  // roomprior (room prior at the true type), roomprior0 (the same run without it), roomcls
  // (prior from a linear room classifier on the run's trunk), roomdisc (prior from the room
  // discriminator), exact (track_oracle on the hard set with exact odometry).
  std::string variant;
  std::string seed_tag;  // a baseline's seed: "" or "@k" (a run's is part of its name)
};

// The stage of `file` (eval/NAME.json). `is_run` says whether a name is a run of the manifest
// (seed tags included). An unknown run, set, variant or a variant that the kind does not take
// is an error naming the file.
ResultStage StageOfResult(const std::string& file,
                          const std::function<bool(const std::string&)>& is_run);

// One line per stage, tab-separated: file, kind, subject, set, variant ("-" when empty), seed
// tag ("-" when empty): what `floc plan --results` prints for scripts/reproduce.sh.
std::string StageLine(const ResultStage& s);

}  // namespace floc::plan
