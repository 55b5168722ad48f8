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
    double resolution = 0.01;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--dataset", a->dataset, "Set folder holding split.yaml")->required();
  app.add_option("--layout", a->layout, "auto, chunks or trajectory")
      ->check(CLI::IsMember({"auto", "chunks", "trajectory"}));
  app.add_option("--resolution", a->resolution, "Map resolution, metres per pixel")
      ->check(CLI::PositiveNumber);
  return [a]() {
    const auto set = data::FrameSet::Open(a->dataset, a->layout);
    const auto& cam = set.camera();
    std::cout << fmt::format(
        "dataset  {}\nlayout   {}\ncamera   F_W {:.4f}, {} x {}{}\n", set.dir(),
        data::LayoutName(set.layout()), cam.f_w, cam.width, cam.height,
        cam.from_file ? " (camera.yaml)" : " (Gibson default; no camera.yaml)");
    std::cout << fmt::format("split    train {}, val {}, test {} scenes\n",
                             set.split().train.size(), set.split().val.size(),
                             set.split().test.size());
    std::cout << "scene                           frames  map (px)      map (m)        images  "
                 "depth40 depth160\n";
    for (const auto& scene : set.AllScenes()) {
      const auto d = set.LoadScene(scene, 0);
      const auto fp = geometry::Floorplan::LoadPng(set.MapPath(scene), a->resolution);
      auto has = [&](int n) {
        return std::string(std::ifstream(fmt::format("{}/depth{}.txt", d.dir, n)) ? "yes" : "no");
      };
      std::cout << fmt::format(
          "{:<30}  {:>6}  {:>5} x {:<5}  {:>5.1f} x {:<5.1f}  {:<6}  {:<7} {}\n", scene,
          d.poses.size(), fp.cols(), fp.rows(), fp.cols() * a->resolution,
          fp.rows() * a->resolution, set.HasImages(scene) ? "yes" : "no", has(40), has(160));
    }
    return 0;
  };
}

}  // namespace floc::cli
