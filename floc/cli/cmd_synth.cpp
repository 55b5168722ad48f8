// floc synth ...: the synthetic indoor benchmark (layouts, rendering, datasets, previews).
#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/log.h"
#include "floc/synth/generator.h"
#include "floc/synth/navigation.h"
#include "floc/synth/preview.h"
#include "floc/synth/render_layout.h"
#include "floc/synth/renderer.h"
#include "floc/synth/writer.h"

namespace floc::cli {
namespace {

Runner AddDataset(CLI::App& app) {
  struct Args {
    std::string config, out;
    std::vector<std::string> set;
    ConfigFlags flags;  // --threads
  };
  auto a = std::make_shared<Args>();
  app.add_option("--config", a->config,
                 "Preset YAML (experiments/data/tiny.yaml, bench.yaml, paper.yaml)")
      ->required();
  app.add_option("--set", a->set,
                 "Override a config value: --set layout.repetition=0.9 (repeatable)");
  app.add_option("--out", a->out,
                 "Output folder (synth_f, synth_g, synth_t, synth_s3d, desdf, episodes)")
      ->required();
  a->flags.Add(app, "--threads", "threads", "Threads (0: all cores)");
  return [a]() {
    const synth::SynthDatasetOptions o =
        synth::LoadSynthDatasetOptions(LoadRunConfig(a->config, a->set, a->flags).node);
    const auto s = synth::WriteSynthDataset(o, a->out, synth::SynthOptionsYaml(o));
    spdlog::info("synth dataset: {} scenes, {} images, {} episodes, {} captures in {:.1f} s -> {}",
                 s.scenes.size(), s.images, s.episodes, s.captures, s.seconds, a->out);
    return 0;
  };
}

Runner AddSemantics(CLI::App& app) {
  auto data = std::make_shared<std::string>();
  app.add_option("--data", *data, "A dataset folder written by `floc synth dataset`")->required();
  return [data]() {
    const int n = synth::WriteSemantics(*data);
    spdlog::info(
        "synth semantics: {} top-down class rasters (semantics.png) and classes.yaml in {}", n,
        *data);
    return 0;
  };
}

Runner AddRooms(CLI::App& app) {
  auto data = std::make_shared<std::string>();
  app.add_option("--data", *data, "A dataset folder written by `floc synth dataset`")->required();
  return [data]() {
    const int n = synth::WriteRoomRasters(*data);
    spdlog::info("synth rooms: {} room-type rasters (rooms.png, rooms.yaml) in {}", n, *data);
    return 0;
  };
}

Runner AddTargets(CLI::App& app) {
  struct Args {
    std::string data;
    int threads = 0;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--data", a->data, "A dataset folder written by `floc synth dataset`")->required();
  AddThreadsFlag(app, &a->threads, "Render threads (0: all cores)");
  return [a]() {
    const int n = synth::WriteCaptureTargets(a->data, a->threads);
    spdlog::info("synth targets: per-pixel depth and classes of {} captures in {}/episodes", n,
                 a->data);
    return 0;
  };
}

Runner AddLayout(CLI::App& app) {
  struct Args {
    std::string out, config, name = "layout";
    uint64_t seed = 0;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--out", a->out, "Layout JSON to write")->required();
  app.add_option("--seed", a->seed, "Random seed");
  app.add_option("--name", a->name, "Layout name");
  app.add_option("--config", a->config,
                 "YAML with generator options (the 'layout' map of a preset)");
  return [a]() {
    const synth::GeneratorOptions g = synth::LoadGeneratorOptions(LoadConfigOrDefaults(a->config));
    const synth::Layout l = synth::GenerateLayout(a->seed, g, a->name);
    synth::SaveLayout(a->out, l);
    spdlog::info("layout {}: {} rooms, {} doors -> {}", l.name, l.rooms.size(), l.doors.size(),
                 a->out);
    return 0;
  };
}

Runner AddRenderLayout(CLI::App& app) {
  auto o = std::make_shared<synth::RenderLayoutOptions>();
  o->camera.width = 160;
  o->camera.height = 120;
  o->camera.f_w = 3.0 / 8.0;
  app.add_option("--layout", o->layout_path, "Layout JSON (format floc-layout-1)")->required();
  app.add_option("--out", o->set_dir,
                 "Set folder to write or add to (Gibson layout: split.yaml, camera.yaml, "
                 "<layout name>/...)")
      ->required();
  app.add_option("--split", o->split, "Split the scene goes to")
      ->check(CLI::IsMember({"train", "val", "test"}));
  app.add_option("--chunks", o->chunks, "Chunks of 4 views")->check(CLI::Range(1, 1000000));
  app.add_option("--trajectory", o->trajectory_frames,
                 "Render a trajectory of this many frames (a walk through the rooms, as "
                 "synth_t) instead of chunks")
      ->check(CLI::Range(20, 10000000));
  app.add_option("--width", o->camera.width, "Image width")->check(CLI::Range(8, 8192));
  app.add_option("--height", o->camera.height, "Image height")->check(CLI::Range(8, 8192));
  app.add_option("--f-w", o->camera.f_w, "Focal length / width")->check(CLI::PositiveNumber);
  app.add_option("--noise", o->noise_sigma, "Pixel noise sigma (0..255 units)")
      ->check(CLI::Range(0.0, 255.0));
  app.add_option("--seed", o->seed, "Seed for furniture, styles and poses");
  AddThreadsFlag(app, &o->threads, "Threads (0: all cores)");
  return [o]() {
    const synth::RenderLayoutResult r = synth::RenderLayoutIntoSet(*o);
    spdlog::info(
        "render-layout: {} images of '{}' ({}, split {}; layout recentred on its "
        "bounds){} -> {}",
        r.images, r.scene, o->trajectory_frames > 0 ? "a trajectory" : "chunks", o->split,
        r.replaced ? ", replacing the earlier render" : "", o->set_dir);
    return 0;
  };
}

Runner AddPreview(CLI::App& app) {
  struct Args {
    std::string dataset, out_dir, scene = "scene_00000", set = "synth_f";
  };
  auto a = std::make_shared<Args>();
  app.add_option("--dataset", a->dataset, "Folder written by 'floc synth dataset'")->required();
  app.add_option("--out-dir", a->out_dir, "Where contact_sheet.png and floorplan_<scene>.png go")
      ->required();
  app.add_option("--scene", a->scene, "Scene for the floorplan picture");
  app.add_option("--set", a->set,
                 "Whose poses the floorplan picture draws: synth_f, synth_g (arrows) or synth_t "
                 "(the trajectory)")
      ->check(CLI::IsMember({"synth_f", "synth_g", "synth_t"}));
  return [a]() {
    // The floorplan picture first: it is the one that checks --scene.
    synth::WriteFloorplanPreview(a->dataset, a->scene,
                                 a->out_dir + "/floorplan_" + a->scene + ".png", a->set);
    synth::WriteContactSheet(a->dataset, a->out_dir + "/contact_sheet.png");
    spdlog::info("preview: {}/contact_sheet.png, {}/floorplan_{}.png", a->out_dir, a->out_dir,
                 a->scene);
    return 0;
  };
}

Runner AddBench(CLI::App& app) {
  struct Args {
    int frames = 600, width = 160, height = 120;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--frames", a->frames, "Frames to render")->check(CLI::Range(1, 1000000));
  app.add_option("--width", a->width, "Image width")->check(CLI::Range(8, 8192));
  app.add_option("--height", a->height, "Image height")->check(CLI::Range(8, 8192));
  app.add_flag("--json", a->json, "Print one JSON object");
  return [a]() {
    synth::GeneratorOptions g;
    g.min_rooms = g.max_rooms = 10;
    const synth::Scene scene = synth::BuildScene(synth::GenerateLayout(5, g, "bench"), 5, 0.01);
    std::mt19937_64 rng(1);
    const auto poses =
        synth::SampleChunks(scene.floorplan, scene.clearance_m, (a->frames + 3) / 4, {}, rng);
    synth::CameraModel cam;
    cam.width = a->width;
    cam.height = a->height;
    const auto t0 = std::chrono::steady_clock::now();
    uint64_t checksum = 0;
    for (int i = 0; i < a->frames; ++i) {
      const Image8 img = synth::Render(scene, poses[i], cam, {2.0, static_cast<uint64_t>(i)});
      checksum += img.data[img.data.size() / 2];
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double ips = a->frames / s;
    if (a->json) {
      std::cout << nlohmann::json({{"images_per_second_per_core", ips},
                                   {"width", a->width},
                                   {"height", a->height},
                                   {"frames", a->frames},
                                   {"boxes", scene.boxes.size()}})
                       .dump()
                << std::endl;
    } else {
      std::cout << fmt::format(
          "renderer: {} x {} px, {} rooms, {} furniture boxes, one core: {:.0f} images/s ({:.2f} "
          "ms each)\n",
          a->width, a->height, scene.layout.rooms.size(), scene.boxes.size(), ips, 1000.0 / ips);
    }
    return checksum == 0 ? 1 : 0;
  };
}

}  // namespace

Runner AddSynthCommand(CLI::App& app) {
  app.require_subcommand(1);
  std::vector<std::pair<CLI::App*, Runner>> subs;
  auto add = [&](const char* name, const char* help, Runner (*fn)(CLI::App&)) {
    CLI::App* s = app.add_subcommand(name, help);
    subs.emplace_back(s, fn(*s));
  };
  add("dataset",
      "Write a synthetic benchmark from a preset (Gibson + Structured3D layouts, episodes)",
      AddDataset);
  add("semantics",
      "Write each floor's top-down class raster (semantics.png) into an existing dataset",
      AddSemantics);
  add("rooms",
      "Write each floor's room-type raster (rooms.png, rooms.yaml) into an existing dataset",
      AddRooms);
  add("targets",
      "Write per-pixel depth and classes of every capture (episodes/depth/, episodes/classes/) "
      "into an existing dataset",
      AddTargets);
  add("layout", "Generate a procedural layout JSON", AddLayout);
  add("render-layout", "Render a layout JSON into a Gibson-layout set", AddRenderLayout);
  add("preview", "Contact sheet and coloured floorplan of a synthetic dataset", AddPreview);
  add("bench", "Renderer throughput on one core", AddBench);
  return [subs]() {
    for (const auto& [s, run] : subs) {
      if (s->parsed()) return run();
    }
    throw Error("synth: no subcommand");
  };
}

}  // namespace floc::cli
