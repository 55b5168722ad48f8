#include "floc/cli/commands.h"
#include "floc/core/log.h"
#include "floc/synth/builtin_scene.h"

namespace floc::cli {

Runner AddBuiltinDataCommand(CLI::App& app) {
  auto o = std::make_shared<synth::BuiltinSetOptions>();
  auto out = std::make_shared<std::string>();
  app.add_option("--out", *out, "Root folder; builtin_f/ and builtin_t/ are written inside")
      ->required();
  app.add_option("--seed", o->seed, "Random seed");
  app.add_option("--scenes", o->num_scenes, "Number of floors")->check(CLI::Range(1, 1000));
  app.add_option("--chunks", o->chunks_per_scene, "Chunks of 4 views per scene (builtin_f)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--frames", o->trajectory_frames, "Trajectory frames per scene (builtin_t)")
      ->check(CLI::Range(20, 1000000));
  return [o, out]() {
    const auto sets = synth::WriteBuiltinSets(*out, *o);
    for (const auto& s : sets) spdlog::info("wrote {}", s);
    return 0;
  };
}

}  // namespace floc::cli
