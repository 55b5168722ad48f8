// floc plan: the reproduction's runs (experiments/runs.yaml) composed for a preset.
#include <fmt/format.h>

#include <iostream>
#include <set>
#include <sstream>

#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/core/error.h"
#include "floc/core/provenance.h"
#include "floc/eval/tables.h"
#include "floc/plan/plan.h"
#include "floc/plan/result_stage.h"

namespace floc::cli {

Runner AddPlanCommand(CLI::App& app) {
  struct Args {
    plan::PlanInputs in;
    std::vector<std::string> sets;
    std::string out;
    std::string results, spec = "experiments/tables.yaml";
    int seeds = 1;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--manifest", a->in.manifest, "The runs (default experiments/runs.yaml)");
  app.add_option("--experiments", a->in.experiments,
                 "Folder of pretrain/ and models/ configs (default experiments)");
  app.add_option("--preset-dir", a->in.preset_dir,
                 "The preset's bases, e.g. experiments/presets/cpu")
      ->required();
  app.add_option("--run", a->in.run_dir, "Run folder the encoders and checkpoints go to")
      ->required();
  app.add_option("--set-dir", a->sets,
                 "A set folder by key: f=DIR, g=DIR, t=DIR, s3d=DIR, episodes=DIR (repeatable)");
  app.add_option("--seed", a->in.seed,
                 "Training seed k: runs named <name>@k with train.seed = k (default 0: the plain "
                 "names)")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--out", a->out, "Where the composed configs go (default <run>/configs)");
  app.add_option("--results", a->results,
                 "Instead of the configs: for each result file of these tables (comma-separated, "
                 "as `floc tables --results` lists them), the stage that makes it, one line each: "
                 "file, kind, subject, set, variant, seed tag ('-' when empty); a result naming "
                 "no run of the manifest is an error");
  app.add_option("--spec", a->spec, "The tables, for --results (default experiments/tables.yaml)");
  app.add_option("--seeds", a->seeds, "For --results: training seeds 0..N-1 (default 1)")
      ->check(CLI::Range(1, 1000));
  return [a]() {
    for (const std::string& s : a->sets) {
      const size_t eq = s.find('=');
      if (eq == std::string::npos || eq == 0)
        throw Error(fmt::format("--set-dir {}: expected KEY=DIR", s));
      a->in.sets[s.substr(0, eq)] = s.substr(eq + 1);
    }
    if (!a->results.empty()) {
      // The runs of every seed: a result's run carries its seed tag (f3loc_s@2).
      std::set<std::string> runs;
      for (int k = 0; k < a->seeds; ++k) {
        plan::PlanInputs in = a->in;
        in.seed = k;
        for (const auto& r : plan::MakePlan(in))
          if (r.kind == "model") runs.insert(r.name);
      }
      const auto is_run = [&](const std::string& n) { return runs.count(n) > 0; };
      const auto specs = eval::LoadTableSpecs(a->spec);
      std::set<std::string> printed;
      std::istringstream tables(a->results);
      for (std::string t; std::getline(tables, t, ',');) {
        for (const auto& file :
             eval::TableResultFiles(eval::FindTable(specs, t, a->spec), a->seeds))
          if (printed.insert(file).second)
            std::cout << plan::StageLine(plan::StageOfResult(file, is_run)) << '\n';
      }
      return 0;
    }
    const auto runs = plan::MakePlan(a->in);
    const auto paths = plan::WritePlan(runs, a->out.empty() ? a->in.run_dir + "/configs" : a->out);
    // One line per run: kind, name, config, the runs it needs (comma-separated, "-" for none).
    for (size_t i = 0; i < runs.size(); ++i) {
      std::string needs;
      for (const auto& n : runs[i].needs) needs += (needs.empty() ? "" : ",") + n;
      std::cout << runs[i].kind << '\t' << runs[i].name << '\t' << paths[i] << '\t'
                << (needs.empty() ? "-" : needs) << '\n';
    }
    return 0;
  };
}

// floc machine: the machine as results' provenance.machine and stages.tsv name it (CPU model,
// its family and model numbers, cores, AVX-512 or not), so that scripts/reproduce.sh writes the
// same string as the results.
Runner AddMachineCommand(CLI::App& app) {
  (void)app;
  return [] {
    std::cout << MachineDescription() << std::endl;
    return 0;
  };
}

// floc config-hash: the hash of a config as a command resolves it (file, bases, --set), the
// provenance.config_hash its results carry; scripts/reproduce.sh re-runs a stage when it changes.
// --relative-to DIR (repeatable, in order) hashes the text with each "DIR/" removed first: the
// key of a result that stays the same wherever the run folder and the checkout are (floc plan
// writes absolute paths).
Runner AddConfigHashCommand(CLI::App& app) {
  struct Args {
    std::string config;
    std::vector<std::string> sets, relative_to;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--config", a->config, "YAML config")->required();
  app.add_option("--set", a->sets, "Override a dotted key (KEY=VALUE), as the commands take it");
  app.add_option("--relative-to", a->relative_to,
                 "Remove this folder's prefix (DIR/) from the resolved text before hashing; "
                 "repeatable, applied in order");
  return [a]() {
    std::string text = LoadRunConfig(a->config, a->sets, ConfigFlags{}).resolved_yaml;
    for (std::string dir : a->relative_to) {
      while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
      if (dir.empty()) throw Error("floc config-hash: --relative-to is empty");
      dir += '/';
      std::string out;
      for (size_t pos = 0;;) {
        const size_t hit = text.find(dir, pos);
        out.append(text, pos, hit == std::string::npos ? std::string::npos : hit - pos);
        if (hit == std::string::npos) break;
        pos = hit + dir.size();
      }
      text = std::move(out);
    }
    std::cout << ConfigHash(text) << "\n";
    return 0;
  };
}

}  // namespace floc::cli
