// bench-core: times the CPU core on a 20 x 25 m floor with rooms at 0.01 m/px (a 200 x 250
// cell, 36-orientation DESDF), fast paths against the plain reference implementations, and reads
// the likelihood and the motion update against the machine's limits measured in the same run
// (a streaming copy for memory bandwidth, an FMA loop for the arithmetic peak of the cores used).
#include <fmt/format.h>
#include <omp.h>

#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "filters/histogram_filter.h"
#include "filters/likelihood.h"
#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/cli/machine_limits.h"
#include "floc/core/config.h"
#include "floc/geometry/desdf.h"
#include "floc/synth/builtin_scene.h"

namespace floc::cli {
namespace {

nlohmann::json RunBench(int threads, int repeats, bool plain) {
  const auto fp = synth::MakeBuiltinFloorplan(11, 20.0, 25.0, 0.01);
  geometry::DesdfOptions dopt;
  dopt.threads = threads;
  geometry::Desdf d;
  const double desdf_ms =
      MedianMs(std::max(1, repeats / 4), [&] { d = geometry::ComputeDesdf(fp, dopt); });
  const double rays = static_cast<double>(d.rows) * d.cols * d.orientations;

  std::vector<float> ray(11);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0.5f, 4.f);
  for (auto& r : ray) r = u(rng);
  filters::LikelihoodOptions lopt;
  lopt.threads = threads;
  filters::LikelihoodVolume vol;
  const double like_ms = MedianMs(repeats, [&] {
    filters::ComputeLikelihood(d.values.data(), d.rows, d.cols, d.orientations, ray.data(), 11,
                               lopt, &vol);
  });

  filters::MotionModelOptions mopt = filters::TrackingMotionOptions();
  mopt.threads = threads;
  std::vector<float> in = vol.prob, out(in.size());
  const geometry::Pose2 motion{0.12, -0.03, 0.08};
  const double motion_ms = MedianMs(repeats, [&] {
    filters::MotionUpdate(in.data(), d.rows, d.cols, d.orientations, motion, mopt, out.data());
  });

  // What one call reads and writes at the least (each input once, each output once) and the
  // arithmetic it does. Likelihood: per cell and orientation V subtractions, absolute values and
  // additions and the scale by -1/lambda (the exp counted apart); reads the DESDF, writes the
  // volume, its 2-D maximum and argmax. Motion update: per cell and orientation the row and the
  // column pass of the separable translation kernel (t multiply-adds each) and the rotation
  // kernel (r); reads the belief and writes it.
  const double cells = static_cast<double>(d.rows) * d.cols, vol_elems = cells * d.orientations;
  const double like_bytes = 2 * vol_elems * sizeof(float) + cells * 8;
  const double like_flops = vol_elems * (3.0 * 11 + 1);
  const double motion_bytes = 2 * vol_elems * sizeof(float);
  const double motion_flops = vol_elems * 2.0 * (2 * mopt.trans_kernel_size + mopt.rot_kernel_size);
  const double copy_gbps = CopyGbps(threads, repeats), fma_gflops = FmaGflops(threads, repeats);
  auto rate = [](double amount, double ms) { return amount / (ms * 1e6); };

  nlohmann::json j = {
      {"threads", threads},
      {"map_px", {fp.rows(), fp.cols()}},
      {"desdf_cells", {d.rows, d.cols}},
      {"orientations", d.orientations},
      {"rays", 11},
      {"motion_kernel", {mopt.trans_kernel_size, mopt.rot_kernel_size}},
      {"desdf_total_ms", desdf_ms},
      {"desdf_us_per_ray", desdf_ms * 1000.0 / rays},
      {"likelihood_ms", like_ms},
      {"motion_update_ms", motion_ms},
      {"likelihood_bytes", like_bytes},
      {"likelihood_flops", like_flops},
      {"likelihood_exps", vol_elems},
      {"likelihood_gbps", rate(like_bytes, like_ms)},
      {"likelihood_gflops", rate(like_flops, like_ms)},
      {"motion_update_bytes", motion_bytes},
      {"motion_update_flops", motion_flops},
      {"motion_update_gbps", rate(motion_bytes, motion_ms)},
      {"motion_update_gflops", rate(motion_flops, motion_ms)},
      {"machine_copy_gbps", copy_gbps},
      {"machine_fma_gflops", fma_gflops},
      {"likelihood_fraction_of_bandwidth", rate(like_bytes, like_ms) / copy_gbps},
      {"likelihood_fraction_of_fma_peak", rate(like_flops, like_ms) / fma_gflops},
      {"motion_update_fraction_of_bandwidth", rate(motion_bytes, motion_ms) / copy_gbps},
      {"motion_update_fraction_of_fma_peak", rate(motion_flops, motion_ms) / fma_gflops}};
  if (plain) {
    // Plain versions on one thread: one CastRayPx per ray on 10 cell rows, the naive L1 loops,
    // the full 2-D kernels.
    geometry::DesdfOptions p = dopt;
    const auto box = geometry::BlockedCrop(fp, 10);
    geometry::GridView g{fp.values().data() + static_cast<int64_t>(box.t) * fp.cols() + box.l, 100,
                         box.r - box.l, fp.cols()};
    geometry::Desdf dp;
    const double plain_desdf_ms =
        MedianMs(1, [&] { dp = geometry::ComputeDesdfOnGridPlain(g, 0.01, 10, p); });
    const double plain_like_ms = MedianMs(1, [&] {
      filters::ComputeLikelihoodPlain(d.values.data(), d.rows, d.cols, d.orientations, ray.data(),
                                      11, 40.0, &vol);
    });
    const double plain_motion_ms = MedianMs(1, [&] {
      filters::MotionUpdatePlain(in.data(), d.rows, d.cols, d.orientations, motion, mopt,
                                 out.data());
    });
    j["plain_desdf_us_per_ray"] =
        plain_desdf_ms * 1000.0 / (static_cast<double>(dp.rows) * dp.cols * dp.orientations);
    j["plain_likelihood_ms"] = plain_like_ms;
    j["plain_motion_update_ms"] = plain_motion_ms;
  }
  return j;
}

}  // namespace

Runner AddBenchCoreCommand(CLI::App& app) {
  struct Args {
    int threads = -1, repeats = 9;
    bool json = false, plain = false;
  };
  auto a = std::make_shared<Args>();
  AddThreadsFlag(app, &a->threads, "Thread count (default: 1 and all cores)");
  app.add_option("--repeats", a->repeats, "Timed repetitions (median reported)")
      ->check(CLI::Range(1, 1000));
  app.add_flag("--json", a->json, "Print one JSON object per thread setting");
  app.add_flag("--plain", a->plain, "Also time the plain reference implementations (slow)");
  return [a]() {
    std::vector<int> settings;
    if (a->threads >= 0)
      settings = {ResolveThreads(a->threads)};
    else
      settings = {1, ResolveThreads(0)};
    if (settings.size() == 2 && settings[0] == settings[1]) settings.pop_back();
    for (int t : settings) {
      const auto j = RunBench(t, a->repeats, a->plain);
      if (a->json) {
        std::cout << j.dump() << std::endl;
        continue;
      }
      std::cout << fmt::format(
          "threads {}: DESDF {} x {} x {} from a {} x {} px map: {:.3f} us/ray ({:.0f} ms); "
          "likelihood {:.2f} ms; "
          "motion update ({}x{}, {}) {:.2f} ms\n",
          t, j["desdf_cells"][0].get<int>(), j["desdf_cells"][1].get<int>(),
          j["orientations"].get<int>(), j["map_px"][0].get<int>(), j["map_px"][1].get<int>(),
          j["desdf_us_per_ray"].get<double>(), j["desdf_total_ms"].get<double>(),
          j["likelihood_ms"].get<double>(), j["motion_kernel"][0].get<int>(),
          j["motion_kernel"][0].get<int>(), j["motion_kernel"][1].get<int>(),
          j["motion_update_ms"].get<double>());
      std::cout << fmt::format(
          "  limits measured now: copy {:.1f} GB/s, FMA peak {:.1f} GFLOP/s; likelihood {:.1f} "
          "GB/s ({:.0f} % of the copy), {:.1f} GFLOP/s ({:.0f} % of the peak) + {:.2g} exp; "
          "motion update {:.1f} GB/s ({:.0f} %), {:.1f} GFLOP/s ({:.0f} %)\n",
          j["machine_copy_gbps"].get<double>(), j["machine_fma_gflops"].get<double>(),
          j["likelihood_gbps"].get<double>(),
          100 * j["likelihood_fraction_of_bandwidth"].get<double>(),
          j["likelihood_gflops"].get<double>(),
          100 * j["likelihood_fraction_of_fma_peak"].get<double>(),
          j["likelihood_exps"].get<double>(), j["motion_update_gbps"].get<double>(),
          100 * j["motion_update_fraction_of_bandwidth"].get<double>(),
          j["motion_update_gflops"].get<double>(),
          100 * j["motion_update_fraction_of_fma_peak"].get<double>());
      if (a->plain) {
        std::cout << fmt::format(
            "  plain reference implementations: DESDF {:.3f} us/ray; likelihood {:.1f} ms; motion "
            "update {:.1f} ms\n",
            j["plain_desdf_us_per_ray"].get<double>(), j["plain_likelihood_ms"].get<double>(),
            j["plain_motion_update_ms"].get<double>());
      }
    }
    return 0;
  };
}

}  // namespace floc::cli
