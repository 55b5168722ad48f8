// floc bench-models: forward latency and the cost of a training step of each observation
// network at the CPU preset's and the paper's shapes, broken down (image decoding, forward,
// backward, optimizer) and set against the machine's limits measured on the same threads: the
// FMA peak of the cores in use (the roofline: no step can exceed it) and the best that LibTorch's
// own kernels reach (a 2048^3 matrix product, a ResNet-shaped oneDNN convolution). A benchmark
// that prints figures, not a timed test.
#include <fmt/format.h>
#include <torch/torch.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <thread>

#include "floc/baselines/laser/laser_run.h"
#include "floc/baselines/pfnet/pfnet_run.h"
#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/cli/machine_limits.h"
#include "floc/core/file_io.h"
#include "floc/core/log.h"
#include "floc/core/stopwatch.h"
#include "floc/data/torch_dataset.h"
#include "floc/eval/oracle.h"
#include "floc/geometry/desdf.h"
#include "floc/models/depth_nets.h"
#include "floc/models/observation_model.h"
#include "floc/models/precision.h"
#include "floc/models/profile.h"
#include "floc/train/trainer.h"

namespace floc::cli {
namespace {

// The `top` ops of a profile, with their share of its self time.
nlohmann::json TopOps(const std::vector<models::OpTime>& ops, int top) {
  double all = 0;
  for (const auto& op : ops) all += op.self_ms;
  nlohmann::json out = nlohmann::json::array();
  for (size_t k = 0; k < ops.size() && static_cast<int>(k) < top; ++k) {
    out.push_back({{"op", ops[k].name},
                   {"self_ms", ops[k].self_ms},
                   {"calls", ops[k].calls},
                   {"share", ops[k].self_ms / std::max(all, 1e-9)}});
  }
  return out;
}

// TopOps' entries as indented text lines: share, self time, calls, op.
std::string OpLines(const nlohmann::json& ops) {
  std::string text;
  for (const auto& op : ops) {
    text += fmt::format("       {:5.1f} % {:8.1f} ms {:5d} x {}\n", 100 * op["share"].get<double>(),
                        op["self_ms"].get<double>(), op["calls"].get<int>(),
                        op["op"].get<std::string>());
  }
  return text;
}

// Cores busy with other work over half a second (from /proc/stat): with OpenMP threads that
// spin-wait, a 2-thread figure taken beside other work means little.
double BusyCores() {
  auto sample = [] {
    std::ifstream in("/proc/stat");
    std::string cpu;
    double user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0, steal = 0;
    in >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq >> steal;
    return std::make_pair(user + nice + system + irq + softirq + steal, idle + iowait);
  };
  const auto a = sample();
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const auto b = sample();
  const double busy = b.first - a.first, total = busy + b.second - a.second;
  const double cores = static_cast<double>(std::thread::hardware_concurrency());
  return total > 0 ? cores * busy / total : 0.0;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// The networks benchmarked at one image size: the preset shapes, or the model of one config.
struct Shape {
  std::string name;
  int width, height;
  std::vector<std::tuple<std::string, models::ModelOptions, int>> nets;  // name, model, batch
};

models::ModelOptions Net(models::ModelType type, int depth, std::array<bool, 3> dilate,
                         int last_layer) {
  models::ModelOptions o;
  o.type = type;
  models::ResNetOptions& t = type == models::ModelType::kMono ? o.mono.trunk : o.mv.trunk;
  t.depth = depth;
  t.dilate = dilate;
  t.last_layer = last_layer;
  o.mono.position_code_quirk = false;
  return o;
}

// One network at one shape: forward latency (batch 1), and a training step of `batch` samples
// split into forward (with the loss), backward and optimizer, with its GFLOP/s. The training
// step's forward runs at `precision`, as the trainer's (the latency forward stays float32).
nlohmann::json BenchNetwork(const models::ModelOptions& mo, int width, int height, int batch,
                            int repeats, double roofline_gflops, double kernel_gflops,
                            int profile_top, models::Precision precision) {
  models::ObservationModel m(mo);
  const int L = mo.source_frames;
  auto inputs = [&](int b) {
    std::vector<float> offsets;  // sources behind the reference, 0.1 m apart
    for (int l = 0; l < L; ++l) offsets.insert(offsets.end(), {-0.1f * (L - l), 0.f, 0.f});
    return std::make_tuple(torch::randn({b, 3, height, width}),
                           torch::randn({b, L, 3, height, width}),
                           torch::tensor({0.f, 0.f, 0.f}).repeat({b, 1}),
                           torch::tensor(offsets).reshape({1, L, 3}).repeat({b, 1, 1}));
  };
  nlohmann::json j;
  j["columns"] = m->OutputColumns(width);
  {
    torch::NoGradGuard ng;
    m->eval();
    auto [r, sr, rp, sp] = inputs(1);
    m->forward(r, sr, rp, sp);  // warm-up
    j["forward_ms"] = MedianMs(repeats, [&] { m->forward(r, sr, rp, sp); });
    j["forward_gflop"] = models::CountFlops([&] { m->forward(r, sr, rp, sp); }) / 1e9;
  }
  m->train();
  torch::optim::Adam opt(m->parameters(), torch::optim::AdamOptions(1e-3));
  auto [r, sr, rp, sp] = inputs(batch);
  const torch::Tensor gt = torch::rand({batch, m->OutputColumns(width)}) * 5 + 1;
  auto train_forward = [&] {
    torch::Tensor depth;
    {
      const models::ScopedTrunkPrecision trunks(*m, precision);
      depth = m->forward(r, sr, rp, sp).depth;
    }
    return models::ComputeDepthLoss(depth, gt, 1.0);
  };
  std::vector<double> fwd, bwd, step_ms;
  for (int i = 0; i <= repeats; ++i) {  // the first is a warm-up
    auto t0 = std::chrono::steady_clock::now();
    opt.zero_grad();
    const auto loss = train_forward();
    loss.total.item<double>();
    const double f = MsSince(t0);
    t0 = std::chrono::steady_clock::now();
    loss.total.backward();
    const double b = MsSince(t0);
    t0 = std::chrono::steady_clock::now();
    opt.step();
    const double o = MsSince(t0);
    if (i == 0) continue;
    fwd.push_back(f);
    bwd.push_back(b);
    step_ms.push_back(o);
  }
  const double f = Median(fwd), b = Median(bwd), o = Median(step_ms), total = f + b + o;
  // A training step's arithmetic: the forward's flops (counted at this batch) and a backward
  // of about twice that (gradients of the inputs and of the weights of each layer). At bf16 the
  // same count is set against the float32 roofline.
  const double train_gflop = 3.0 * models::CountFlops([&] {
                               torch::NoGradGuard ng;
                               m->forward(r, sr, rp, sp);
                             }) /
                             1e9;
  const double gflops = train_gflop / (total / 1e3);
  j["train_batch"] = batch;
  j["train_precision"] = models::PrecisionName(precision);
  j["train_forward_ms"] = f;
  j["train_backward_ms"] = b;
  j["train_optimizer_ms"] = o;
  j["train_step_ms"] = total;
  j["train_samples_per_s"] = batch * 1e3 / total;
  j["train_gflop_per_step"] = train_gflop;
  j["train_gflops"] = gflops;
  j["train_fraction_of_roofline"] = gflops / roofline_gflops;
  j["train_fraction_of_best_kernel"] = gflops / kernel_gflops;
  if (profile_top > 0) {
    // One more training step under the profiler: the ops that take its time.
    const auto ops = models::ProfileOps([&] {
      opt.zero_grad();
      train_forward().total.backward();
      opt.step();
    });
    j["train_profile"] = TopOps(ops, profile_top);
  }
  return j;
}

// Milliseconds to decode one PNG at the network's input size into a normalized tensor (the
// work of the training data loader per image).
double DecodeMs(int width, int height, int repeats) {
  cv::Mat img(height, width, CV_8UC3);
  cv::randu(img, 0, 255);
  cv::GaussianBlur(img, img, {0, 0}, 3.0);  // a photo compresses less than noise and more than flat
  const std::string path =
      fmt::format("/tmp/floc_bench_decode_{}_{}x{}.png", ::getpid(), width, height);
  cv::imwrite(path, img);
  data::ImageOptions o;
  o.width = width;
  o.height = height;
  const double ms = MedianMs(std::max(repeats, 5), [&] { data::LoadImageTensor(path, o); });
  std::remove(path.c_str());
  return ms;
}

}  // namespace

// The per-frame cost of the localizers that score poses from images (Table 1's PF-net and LASER),
// at the CPU preset's settings with untrained weights on a 10 x 10 m floor of four rooms: PF-net
// one observation update of K particles (image features, local maps, likelihoods, resampling);
// LASER one frame (image ring, all cells x 36 orientations of the 0.1 m grid, 3 refinements) and
// the rendering of the floor's grid that it does once per floor. profile_top > 0: one more of
// each under the profiler, its `profile_top` costliest ops.
nlohmann::json BenchLocalizers(int repeats, int profile_top) {
  const int n = 1000;
  std::vector<uint8_t> v(static_cast<size_t>(n) * n, 255);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const bool wall = r < 10 || c < 10 || r >= n - 10 || c >= n - 10 ||
                        ((r / 5 == 100 || c / 5 == 100) && (r % 500 > 80 || c % 500 > 80));
      if (wall) v[static_cast<size_t>(r) * n + c] = 0;
    }
  eval::SceneMaps maps;
  maps.floorplan = geometry::Floorplan(n, n, v, 0.01);
  maps.desdf = geometry::ComputeDesdf(maps.floorplan, geometry::DesdfOptions());
  const std::string dir =
      (std::filesystem::temp_directory_path() / fmt::format("floc_bench_localizers_{}", getpid()))
          .string();
  MakeDirs(dir);
  const std::string image = dir + "/frame.png";
  cv::Mat frame(120, 160, CV_8UC3);
  cv::randu(frame, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::imwrite(image, frame);
  const data::FrameSet set;
  const data::SceneData scene;
  const eval::ObservedFrame observed{set, scene, 0, image};
  nlohmann::json j;
  {
    baselines::pfnet::PfNetRunOptions o;  // K = 1000 (the evaluation's)
    baselines::pfnet::PfNetLocalizer loc(baselines::pfnet::PfNetObservationModel(o.model), o);
    loc.UseScene(maps);
    std::vector<double> ms;
    for (int i = 0; i < repeats + 1; ++i) {
      loc.Begin(static_cast<uint64_t>(i));
      const auto t0 = std::chrono::steady_clock::now();
      loc.Observe(observed);
      if (i > 0) ms.push_back(MsSince(t0));  // the first call warms up
    }
    j["pfnet_ms_per_view"] = Median(ms);
    j["pfnet_particles"] = o.particles;
    if (profile_top > 0) {
      j["pfnet_profile"] = TopOps(models::ProfileOps([&] {
                                    loc.Begin(0);
                                    loc.Observe(observed);
                                  }),
                                  profile_top);
    }
  }
  {
    baselines::laser::LaserRunOptions o;
    baselines::laser::LaserLocalizer loc(baselines::laser::LaserNet(o.model), o, 0.375);
    const auto t0 = std::chrono::steady_clock::now();
    loc.UseScene(maps);
    j["laser_render_ms_per_floor"] = MsSince(t0);
    j["laser_grid_cells"] = maps.desdf.rows * maps.desdf.cols;
    std::vector<double> ms;
    for (int i = 0; i < repeats + 1; ++i) {
      const auto t1 = std::chrono::steady_clock::now();
      loc.Observe(observed);
      if (i > 0) ms.push_back(MsSince(t1));
    }
    j["laser_ms_per_frame"] = Median(ms);
    if (profile_top > 0) {
      j["laser_profile"] = TopOps(models::ProfileOps([&] { loc.Observe(observed); }), profile_top);
    }
  }
  std::filesystem::remove_all(dir);
  return j;
}

namespace {

// The shapes to bench: the model of a run config (and its train.precision unless --precision
// says), or the presets' networks; *precision is the training steps' precision.
std::vector<Shape> ShapesToBench(const std::string& config, const std::vector<std::string>& sets,
                                 bool only_cpu, const std::string& precision_flag,
                                 models::Precision* precision) {
  std::vector<Shape> shapes;
  *precision = precision_flag == "bf16" ? models::Precision::kBf16 : models::Precision::kFp32;
  if (!config.empty()) {
    // The model a config trains, at its image size and batch (comp/hard train only a selector
    // over loaded branches: bench those branches' configs instead).
    const train::TrainOptions o = train::LoadTrainOptions(LoadRunConfig(config, sets, {}).node);
    if (o.model.type != models::ModelType::kMono && o.model.type != models::ModelType::kMv)
      throw std::runtime_error(
          fmt::format("{}: model.type {} is not benchmarked (its branches are mono and mv configs)",
                      config, models::ModelTypeName(o.model.type)));
    if (precision_flag.empty()) *precision = o.precision;
    shapes.push_back({"config",
                      o.images.width,
                      o.images.height,
                      {{models::ModelTypeName(o.model.type), o.model, o.batch_size}}});
  } else {
    using models::ModelType;
    // The presets' networks (experiments/presets/{cpu,paper}/model.yaml): at 160 x 120 both
    // ResNet-18 trunks end at layer2 (20 columns).
    shapes.push_back({"cpu",
                      160,
                      120,
                      {{"mono", Net(ModelType::kMono, 18, {false, false, false}, 2), 8},
                       {"mv", Net(ModelType::kMv, 18, {false, false, false}, 2), 4}}});
    if (!only_cpu)
      shapes.push_back({"paper",
                        640,
                        480,
                        {{"mono", Net(ModelType::kMono, 50, {false, false, true}, 4), 4},
                         {"mv", Net(ModelType::kMv, 50, {false, false, false}, 1), 4}}});
  }
  return shapes;
}

}  // namespace

Runner AddBenchModelsCommand(CLI::App& app) {
  struct Args {
    int threads = 0, repeats = 3, profile = 0;
    bool json = false, only_cpu = false, localizers = false;
    std::string config, precision;
    std::vector<std::string> set;
  };
  auto args = std::make_shared<Args>();
  AddThreadsFlag(app, &args->threads, "Intra-op threads (0: all cores)");
  app.add_option("--repeats", args->repeats, "Timed repetitions (median)")
      ->check(CLI::Range(1, 100));
  app.add_flag("--cpu-only", args->only_cpu, "Only the CPU preset's shapes (skip 640 x 480)");
  app.add_option("--config", args->config,
                 "Bench the model of this run config (mono or mv) instead of the preset shapes")
      ->check(CLI::ExistingFile);
  app.add_option("--set", args->set, "Override a config key of --config (key=value), repeatable");
  app.add_option("--precision", args->precision,
                 "Training step precision, fp32 or bf16 (default: the config's train.precision, "
                 "fp32 for the preset shapes)")
      ->check(CLI::IsMember({"fp32", "bf16"}));
  app.add_option("--profile", args->profile,
                 "Also list the N ops that take most of a training step (self time), and with "
                 "--localizers of a PF-net view and a LASER frame")
      ->check(CLI::Range(0, 1000));
  app.add_flag("--json", args->json, "Print one JSON object");
  app.add_flag("--localizers", args->localizers,
               "Also time PF-net's and LASER's per-frame cost (CPU preset, untrained weights)");
  return [args]() {
    const double busy = BusyCores();
    torch::set_num_threads(ResolveThreads(args->threads));
    nlohmann::json j = {{"threads", torch::get_num_threads()},
                        {"busy_cores_at_start", busy},
                        {"cores", std::thread::hardware_concurrency()}};
    if (busy > 0.5)
      spdlog::warn("bench-models: {:.1f} cores were busy at the start: the figures are low", busy);
    // The roofline is the FMA peak of the cores in use; the best of LibTorch's GEMM and oneDNN
    // convolution is what its kernels reach in practice (the part of the gap no schedule of
    // floc's can close).
    const int limit_repeats = std::max(args->repeats, 3);
    const double roofline = FmaGflops(torch::get_num_threads(), limit_repeats);
    const double matmul = models::MatmulGflops(2048, limit_repeats);
    const double conv = models::ConvGflops(limit_repeats);
    const double best_kernel = std::max(matmul, conv);
    j["fma_peak_gflops"] = roofline;
    j["matmul_2048_gflops"] = matmul;
    j["conv3x3_gflops"] = conv;
    models::Precision precision = models::Precision::kFp32;
    const std::vector<Shape> shapes =
        ShapesToBench(args->config, args->set, args->only_cpu, args->precision, &precision);
    const bool has_bf16 = models::CpuHasBf16();
    std::string text = fmt::format(
        "threads {}, {:.1f} of {} cores busy at the start; roofline (FMA peak) {:.1f} GFLOP/s, "
        "best kernel {:.1f} GFLOP/s (2048^3 matmul {:.1f}, 3x3 convolution {:.1f}); training "
        "steps at {}{}\n",
        torch::get_num_threads(), busy, std::thread::hardware_concurrency(), roofline, best_kernel,
        matmul, conv, models::PrecisionName(precision),
        precision == models::Precision::kBf16 && !has_bf16
            ? " (this CPU has no bfloat16 instructions: emulated)"
            : "");
    j["precision"] = models::PrecisionName(precision);
    j["cpu_has_bf16"] = has_bf16;
    for (const Shape& s : shapes) {
      const double decode = DecodeMs(s.width, s.height, args->repeats);
      j[fmt::format("decode_ms_per_image_{}", s.name)] = decode;
      text += fmt::format("{} shape ({} x {}): decode {:.2f} ms/image\n", s.name, s.width, s.height,
                          decode);
      for (const auto& [type, model, batch] : s.nets) {
        const nlohmann::json n = BenchNetwork(model, s.width, s.height, batch, args->repeats,
                                              roofline, best_kernel, args->profile, precision);
        j[fmt::format("{}_{}", type, s.name)] = n;
        // The keys of earlier versions, kept for scripts that read them.
        j[fmt::format("{}_forward_ms_{}", type, s.name)] = n["forward_ms"];
        j[fmt::format("{}_train_img_per_s_{}", type, s.name)] = n["train_samples_per_s"];
        text += fmt::format(
            "  {:4} {} cols: forward {:.1f} ms ({:.2f} GFLOP); training batch {}: {:.1f} ms "
            "(forward {:.1f}, backward {:.1f}, optimizer {:.1f}) = {:.2f} samples/s, {:.1f} "
            "GFLOP/s = {:.0f} % of the roofline, {:.0f} % of the best kernel\n",
            type, n["columns"].get<int>(), n["forward_ms"].get<double>(),
            n["forward_gflop"].get<double>(), n["train_batch"].get<int>(),
            n["train_step_ms"].get<double>(), n["train_forward_ms"].get<double>(),
            n["train_backward_ms"].get<double>(), n["train_optimizer_ms"].get<double>(),
            n["train_samples_per_s"].get<double>(), n["train_gflops"].get<double>(),
            100 * n["train_fraction_of_roofline"].get<double>(),
            100 * n["train_fraction_of_best_kernel"].get<double>());
        if (n.contains("train_profile")) text += OpLines(n["train_profile"]);
        spdlog::info("bench-models: {} {} done", s.name, type);
      }
    }
    if (args->localizers) {
      const nlohmann::json l = BenchLocalizers(args->repeats, args->profile);
      j["localizers"] = l;
      text += fmt::format(
          "localizers (10 x 10 m floor, {} grid cells): PF-net {:.1f} ms per view at K = {}; "
          "LASER {:.1f} ms per frame, {:.0f} ms to render a floor's grid\n",
          l["laser_grid_cells"].get<int>(), l["pfnet_ms_per_view"].get<double>(),
          l["pfnet_particles"].get<int>(), l["laser_ms_per_frame"].get<double>(),
          l["laser_render_ms_per_floor"].get<double>());
      for (const char* key : {"pfnet_profile", "laser_profile"}) {
        if (!l.contains(key)) continue;
        text += fmt::format("  {}:\n", key) + OpLines(l[key]);
      }
    }
    if (args->json) {
      std::cout << j.dump() << std::endl;
    } else {
      std::cout << text;
    }
    return 0;
  };
}

}  // namespace floc::cli
