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
  app.add_option("--threads", a->threads, "Render threads (0: all cores)")
      ->check(CLI::Range(0, 1024));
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
  struct Args {
    std::string layout, out;
    int chunks = 20, width = 160, height = 120, threads = 0;
    double f_w = 3.0 / 8.0, noise = 2.0;
    uint64_t seed = 0;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--layout", a->layout, "Layout JSON (format floc-layout-1)")->required();
  app.add_option("--out", a->out,
                 "Set folder to write (Gibson layout: split.yaml, camera.yaml, <name>/...)")
      ->required();
  app.add_option("--chunks", a->chunks, "Chunks of 4 views")->check(CLI::Range(1, 1000000));
  app.add_option("--width", a->width, "Image width")->check(CLI::Range(8, 8192));
  app.add_option("--height", a->height, "Image height")->check(CLI::Range(8, 8192));
  app.add_option("--f-w", a->f_w, "Focal length / width")->check(CLI::PositiveNumber);
  app.add_option("--noise", a->noise, "Pixel noise sigma (0..255 units)");
  app.add_option("--seed", a->seed, "Seed for furniture, styles and poses");
  app.add_option("--threads", a->threads, "Threads (0: all cores)");
  return [a]() {
    const synth::Layout layout = synth::LoadLayout(a->layout);
    const synth::Scene scene = synth::BuildScene(layout, a->seed, 0.01);
    synth::CameraModel cam;
    cam.width = a->width;
    cam.height = a->height;
    cam.f_w = a->f_w;
    std::mt19937_64 rng(a->seed);
    const auto poses = synth::SampleChunks(scene.floorplan, scene.clearance_m, a->chunks, {}, rng);
    const std::string name = layout.name;
    const int n = synth::WriteGibsonScene(a->out + "/" + name, scene, poses, 4, cam, a->noise,
                                          a->seed, a->threads);
    synth::SaveLayout(a->out + "/" + name + "/layout.json", scene.layout);
    WriteFileAtomic(a->out + "/split.yaml", "train: []\nval: []\ntest:\n  - " + name + "\n");
    WriteFileAtomic(a->out + "/camera.yaml",
                    fmt::format("F_W: {}\nwidth: {}\nheight: {}\ncamera_height_m: {}\n", cam.f_w,
                                cam.width, cam.height, cam.height_m));
    spdlog::info("render-layout: {} images of '{}' (layout recentred on its bounds) -> {}", n, name,
                 a->out);
    return 0;
  };
}

Runner AddPreview(CLI::App& app) {
  struct Args {
    std::string dataset, out_dir, scene = "scene_00000";
  };
  auto a = std::make_shared<Args>();
  app.add_option("--dataset", a->dataset, "Folder written by 'floc synth dataset'")->required();
  app.add_option("--out-dir", a->out_dir, "Where contact_sheet.png and floorplan_<scene>.png go")
      ->required();
  app.add_option("--scene", a->scene, "Scene for the floorplan picture");
  return [a]() {
    synth::WriteContactSheet(a->dataset, a->out_dir + "/contact_sheet.png");
    synth::WriteFloorplanPreview(a->dataset, a->scene,
                                 a->out_dir + "/floorplan_" + a->scene + ".png");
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
