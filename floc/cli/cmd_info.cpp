#include <fmt/format.h>

#include <fstream>
#include <iostream>

#include "floc/cli/commands.h"
#include "floc/data/dataset.h"
#include "floc/geometry/floorplan.h"

namespace floc::cli {

Runner AddInfoCommand(CLI::App& app) {
  struct Args {
    std::string dataset, layout = "auto";
    double resolution = 0;  // 0: by the layout
  };
  auto a = std::make_shared<Args>();
  app.add_option("--dataset", a->dataset, "Set folder holding split.yaml")->required();
  app.add_option("--layout", a->layout, "auto, chunks, trajectory or frames (Structured3D)")
      ->check(CLI::IsMember({"auto", "chunks", "trajectory", "frames"}));
  app.add_option("--resolution", a->resolution,
                 "Map resolution, metres per pixel (default: 0.01 for Gibson-layout sets, 0.02 "
                 "for Structured3D-layout sets, as their readers)")
      ->check(CLI::PositiveNumber);
  return [a]() {
    const auto set = data::FrameSet::Open(a->dataset, a->layout);
    // Gibson's maps are 0.01 m/px; the Structured3D maps of F3Loc's helper scripts 0.02 m/px
    // (experiments/oracle/s3d.yaml), as synth_s3d writes them.
    const double resolution = a->resolution > 0
                                  ? a->resolution
                                  : (set.layout() == data::SetLayout::kFrames ? 0.02 : 0.01);
    const auto& cam = set.camera();
    std::cout << fmt::format(
        "dataset  {}\nlayout   {}\ncamera   F_W {:.4f}, {} x {}{}\nmaps     {} m/px{}\n", set.dir(),
        data::LayoutName(set.layout()), cam.f_w, cam.width, cam.height,
        cam.from_file ? " (camera.yaml)" : " (Gibson default; no camera.yaml)", resolution,
        a->resolution > 0 ? " (--resolution)" : " (the layout's default)");
    std::cout << fmt::format("split    train {}, val {}, test {} scenes\n",
                             set.split().train.size(), set.split().val.size(),
                             set.split().test.size());
    std::cout << "scene                           frames  map (px)      map (m)        images  "
                 "depth40 depth160\n";
    for (const auto& scene : set.AllScenes()) {
      const auto d = set.LoadScene(scene, 0);
      const auto fp = geometry::Floorplan::LoadPng(set.MapPath(scene), resolution);
      auto has = [&](int n) {
        return std::string(std::ifstream(fmt::format("{}/depth{}.txt", d.dir, n)) ? "yes" : "no");
      };
      std::cout << fmt::format(
          "{:<30}  {:>6}  {:>5} x {:<5}  {:>5.1f} x {:<5.1f}  {:<6}  {:<7} {}\n", scene,
          d.poses.size(), fp.cols(), fp.rows(), fp.cols() * resolution, fp.rows() * resolution,
          set.HasImages(scene) ? "yes" : "no", has(40), has(160));
    }
    return 0;
  };
}

}  // namespace floc::cli
