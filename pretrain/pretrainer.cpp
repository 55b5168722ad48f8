#include "pretrain/pretrainer.h"

#include <fmt/format.h>
#include <omp.h>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/parallel.h"
#include "floc/core/progress.h"
#include "floc/data/dataset.h"
#include "floc/geometry/camera.h"
#include "floc/geometry/floorplan.h"
#include "floc/models/observation_model.h"
#include "floc/models/state_dict.h"
#include "floc/train/distributed.h"
#include "pretrain/networks.h"

namespace floc::pretrain {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Every image of the collection decoded once, resized to the network input, RGB uint8
// [N, 3, H, W] (20,000 images at 64 x 64 are 246 MB).
torch::Tensor LoadBank(const Collection& c, int w, int h, int threads) {
  const int64_t n = static_cast<int64_t>(c.size());
  torch::Tensor bank = torch::empty({n, 3, h, w}, torch::kUInt8);
  uint8_t* out = bank.data_ptr<uint8_t>();
  Progress progress("load images", n);
  ParallelFor(
      n, threads,
      [&](int64_t i) {
        const cv::Mat img = cv::imread(c.ImagePath(i), cv::IMREAD_COLOR);
        if (img.empty()) throw Error(fmt::format("{}: cannot read the image", c.ImagePath(i)));
        cv::Mat small;
        cv::resize(img, small, {w, h}, 0, 0, cv::INTER_AREA);
        uint8_t* dst = out + i * 3 * h * w;
        for (int y = 0; y < h; ++y) {
          const uint8_t* row = small.ptr<uint8_t>(y);
          for (int x = 0; x < w; ++x) {
            for (int ch = 0; ch < 3; ++ch)
              dst[(2 - ch) * h * w + y * w + x] = row[3 * x + ch];  // BGR -> RGB
          }
        }
#pragma omp critical
        progress.Tick();
      },
      16);
  progress.Done();
  return bank;
}

// uint8 RGB -> ImageNet-normalized float, as the observation models see their images.
torch::Tensor Normalize(const torch::Tensor& u8) {
  const torch::Tensor mean = torch::tensor({0.485f, 0.456f, 0.406f}).view({1, 3, 1, 1});
  const torch::Tensor std = torch::tensor({0.229f, 0.224f, 0.225f}).view({1, 3, 1, 1});
  return (u8.to(torch::kFloat) / 255.0f - mean) / std;
}

// Batched augmentation (one affine_grid + grid_sample for the batch): random resized crop
// (square, scale in [min_scale, 1]), horizontal flip, brightness / contrast jitter.
// theta_out (optional): the [B,2,3] affine of each sample (output -> input, normalized coords).
torch::Tensor Augment(const torch::Tensor& u8, const PretrainOptions& o, std::mt19937_64& rng,
                      torch::Tensor* theta_out = nullptr) {
  const int64_t b = u8.size(0);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> theta(b * 6), bright(b), contrast(b);
  for (int64_t i = 0; i < b; ++i) {
    const float s = o.min_crop_scale + (1.0f - static_cast<float>(o.min_crop_scale)) * u(rng);
    const float tx = (1 - s) * (2 * u(rng) - 1), ty = (1 - s) * (2 * u(rng) - 1);
    const float flip = (o.flip && u(rng) < 0.5f) ? -1.0f : 1.0f;
    const float t[6] = {s * flip, 0, tx, 0, s, ty};
    std::copy(t, t + 6, theta.begin() + 6 * i);
    bright[i] = 1 + static_cast<float>(o.color_jitter) * (2 * u(rng) - 1);
    contrast[i] = 1 + static_cast<float>(o.color_jitter) * (2 * u(rng) - 1);
  }
  torch::Tensor x = u8.to(torch::kFloat) / 255.0f;
  const torch::Tensor th = torch::from_blob(theta.data(), {b, 2, 3}).clone();
  if (theta_out) *theta_out = th;
  namespace F = torch::nn::functional;
  const torch::Tensor grid = F::affine_grid(th, {b, 3, x.size(2), x.size(3)}, false);
  x = F::grid_sample(x, grid,
                     F::GridSampleFuncOptions()
                         .mode(torch::kBilinear)
                         .padding_mode(torch::kReflection)
                         .align_corners(false));
  if (o.color_jitter > 0) {
    const torch::Tensor br = torch::from_blob(bright.data(), {b, 1, 1, 1}).clone();
    const torch::Tensor co = torch::from_blob(contrast.data(), {b, 1, 1, 1}).clone();
    const torch::Tensor m = x.mean({1, 2, 3}, true);
    x = ((x - m) * co + m) * br;
    x = x.clamp(0, 1);
  }
  const torch::Tensor mean = torch::tensor({0.485f, 0.456f, 0.406f}).view({1, 3, 1, 1});
  const torch::Tensor std = torch::tensor({0.229f, 0.224f, 0.225f}).view({1, 3, 1, 1});
  return (x - mean) / std;
}

// Planar column depths [N, C] (metres) of every image of `c` from its scene's floorplan at its
// capture pose: depth_align's targets.
torch::Tensor DepthTargets(const Collection& c, const DepthAlignOptions& d, double f_w,
                           int threads) {
  if (c.poses.size() != c.size()) {
    throw Error(fmt::format(
        "{}/captures.csv: method depth_align needs the capture poses (columns x, y, yaw)", c.dir));
  }
  const int64_t n = static_cast<int64_t>(c.size());
  torch::Tensor out = torch::empty({n, d.columns});
  float* dst = out.data_ptr<float>();
  std::map<int, geometry::Floorplan> maps;
  for (const ImageMeta& m : c.meta) {
    if (maps.count(m.scene)) continue;
    const std::string path = d.maps + "/" + c.scene_names[m.scene] + "/map.png";
    if (!FileExists(path))
      throw Error(
          fmt::format("depth.maps: {} does not exist (scene {})", path, c.scene_names[m.scene]));
    maps.emplace(m.scene, geometry::Floorplan::LoadPng(path, d.resolution_m_per_px));
  }
  ParallelFor(
      n, threads,
      [&](int64_t i) {
        try {
          const std::vector<float> v = geometry::ColumnDepths(maps.at(c.meta[i].scene), c.poses[i],
                                                              d.columns, f_w, d.max_range_m);
          std::copy(v.begin(), v.end(), dst + i * d.columns);
        } catch (const Error& e) {
          throw Error(
              fmt::format("{}: depth targets of image {}: {}", c.dir, c.images[i], e.what()));
        }
      },
      64);
  for (int64_t i = 0; i < n * d.columns; ++i) {
    if (!(dst[i] > 0.0f) || !std::isfinite(dst[i])) {
      const int64_t k = i / d.columns;
      throw Error(fmt::format(
          "{}: depth {} at column {} of image {} (pose {:.3f}, {:.3f}): is the capture inside the "
          "map {}?",
          c.dir, dst[i], i % d.columns, c.images[k], c.poses[k].x_m, c.poses[k].y_m, d.maps));
    }
  }
  return out;
}

// Embeddings of bank rows `rows` (eval mode, no autograd), as an Eigen matrix.
Embeddings Embed(StyleEncoder& enc, const torch::Tensor& bank, const std::vector<int64_t>& rows,
                 int batch) {
  torch::NoGradGuard no_grad;
  enc->eval();
  Embeddings out(static_cast<Eigen::Index>(rows.size()), enc->dim());
  for (size_t s = 0; s < rows.size(); s += batch) {
    const size_t e = std::min(rows.size(), s + batch);
    const torch::Tensor idx = torch::from_blob(const_cast<int64_t*>(rows.data() + s),
                                               {static_cast<int64_t>(e - s)}, torch::kLong);
    const torch::Tensor f = enc->forward(Normalize(bank.index_select(0, idx))).contiguous();
    std::memcpy(out.row(static_cast<Eigen::Index>(s)).data(), f.data_ptr<float>(),
                sizeof(float) * f.numel());
  }
  return out;
}

torch::Tensor ToTensor(const Embeddings& e) {
  return torch::from_blob(const_cast<float*>(e.data()), {e.rows(), e.cols()}).clone();
}

// Embed with the rows shared out over the ranks (rank r takes rows r, r + W, ...) and gathered
// back, so that every rank holds all embeddings in the original order.
Embeddings EmbedAll(StyleEncoder& enc, const torch::Tensor& bank, const std::vector<int64_t>& rows,
                    int batch, train::Distributed& dd) {
  if (!dd.active()) return Embed(enc, bank, rows, batch);
  const int w = dd.world();
  std::vector<int64_t> mine;
  for (size_t i = static_cast<size_t>(dd.rank()); i < rows.size(); i += w) mine.push_back(rows[i]);
  Embeddings part = mine.empty() ? Embeddings(0, enc->dim()) : Embed(enc, bank, mine, batch);
  const torch::Tensor g = dd.AllGatherRows(ToTensor(part)).contiguous();
  Embeddings out(static_cast<Eigen::Index>(rows.size()), enc->dim());
  int64_t off = 0;
  for (int r = 0; r < w; ++r) {
    for (size_t i = static_cast<size_t>(r); i < rows.size(); i += w, ++off) {
      std::memcpy(out.row(static_cast<Eigen::Index>(i)).data(), g[off].data_ptr<float>(),
                  sizeof(float) * enc->dim());
    }
  }
  return out;
}

// E_s on held-out images against the true rooms (EVALUATION ONLY): balanced same-room /
// different-room pairs inside each scene; returns accuracy at 0.5 (or -1 without pairs).
double HeldOutStyleAccuracy(StyleNet& net, const Embeddings& f, const std::vector<int>& rooms,
                            const std::vector<int>& scenes, std::mt19937_64& rng) {
  std::map<int, std::vector<int>> by_scene;
  for (size_t i = 0; i < rooms.size(); ++i) {
    if (rooms[i] >= 0) by_scene[scenes[i]].push_back(static_cast<int>(i));
  }
  std::vector<int64_t> a, b;
  std::vector<float> t;
  for (const auto& [s, ids] : by_scene) {
    std::vector<int> labels;
    for (int i : ids) labels.push_back(rooms[i]);
    const PairSample p = SampleBalancedPairs(labels, 200, rng);
    for (size_t k = 0; k < p.a.size(); ++k) {
      a.push_back(ids[p.a[k]]);
      b.push_back(ids[p.b[k]]);
      t.push_back(p.target[k]);
    }
  }
  if (a.empty()) return -1;
  torch::NoGradGuard no_grad;
  net->eval();
  const torch::Tensor ft = ToTensor(f);
  const torch::Tensor ia = torch::tensor(a), ib = torch::tensor(b), tt = torch::tensor(t);
  const torch::Tensor pred =
      (net->forward(ft.index_select(0, ia), ft.index_select(0, ib)) > 0).to(torch::kFloat);
  net->train();
  return (pred == tt).to(torch::kFloat).mean().item<double>();
}

// Cluster purity and NMI per epoch (the clustering at the start of each epoch, then the final
// one) as a line chart, written atomically.
void WritePurityPlot(const std::string& path, const std::vector<double>& purity,
                     const std::vector<double>& nmi) {
  const int w = 520, h = 320, l = 50, r = 20, t = 30, b = 40;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const int n = static_cast<int>(purity.size());
  auto px = [&](int i) { return l + (n > 1 ? i * (w - l - r) / (n - 1) : 0); };
  auto py = [&](double v) { return static_cast<int>(h - b - v * (h - t - b)); };
  cv::rectangle(img, {l, t}, {w - r, h - b}, {0, 0, 0}, 1);
  for (int k = 0; k <= 4; ++k) {
    cv::line(img, {l, py(k / 4.0)}, {w - r, py(k / 4.0)}, {220, 220, 220}, 1);
    cv::putText(img, fmt::format("{:.2f}", k / 4.0), {8, py(k / 4.0) + 4}, cv::FONT_HERSHEY_SIMPLEX,
                0.4, {0, 0, 0}, 1, cv::LINE_AA);
  }
  for (int i = 0; i < n; ++i) {
    const std::string label = i + 1 == n ? "end" : std::to_string(i + 1);
    cv::putText(img, label, {px(i) - 8, h - b + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1,
                cv::LINE_AA);
  }
  auto series = [&](const std::vector<double>& v, cv::Scalar c) {
    for (int i = 0; i < n; ++i) {
      cv::circle(img, {px(i), py(v[i])}, 3, c, cv::FILLED, cv::LINE_AA);
      if (i > 0) cv::line(img, {px(i - 1), py(v[i - 1])}, {px(i), py(v[i])}, c, 2, cv::LINE_AA);
    }
  };
  series(purity, {200, 80, 0});
  series(nmi, {0, 120, 230});
  cv::putText(img, "cluster purity (blue), NMI (orange) vs hidden rooms, per epoch", {l, 20},
              cv::FONT_HERSHEY_SIMPLEX, 0.42, {0, 0, 0}, 1, cv::LINE_AA);
  cv::putText(img, "epoch (clustering at its start)", {w / 2 - 90, h - 8}, cv::FONT_HERSHEY_SIMPLEX,
              0.4, {0, 0, 0}, 1, cv::LINE_AA);
  std::vector<uchar> png;
  cv::imencode(".png", img, png);
  WriteFileAtomic(path, std::string(png.begin(), png.end()));
}

nlohmann::json Finite(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

void AppendLine(const std::string& path, const std::string& line) {
  const std::string old = FileExists(path) ? ReadFile(path) : "";
  WriteFileAtomic(path, old + line + "\n");
}

}  // namespace

PretrainOptions LoadPretrainOptions(const ConfigNode& n) {
  PretrainOptions o;
  o.method = n.GetChoice("method", o.method, {"room_style", "simclr", "depth_align"});
  const ConfigNode d = n.Child("data");
  o.data.episodes_dir = d.Require<std::string>("episodes");
  o.data.split_file = d.Get<std::string>("split_file", "");
  o.data.max_images = d.GetInt("max_images", 0, 0, 100000000);
  o.holdout_fraction = d.GetDouble("holdout_fraction", o.holdout_fraction, 0.0, 0.9);
  d.Finish();
  if (!DirExists(o.data.episodes_dir))
    d.Fail("episodes", fmt::format("'{}' does not exist", o.data.episodes_dir));
  if (!o.data.split_file.empty() && !FileExists(o.data.split_file))
    d.Fail("split_file", fmt::format("'{}' does not exist", o.data.split_file));
  const ConfigNode im = n.Child("images");
  o.width = im.GetInt("width", o.width, 16, 4096);
  o.height = im.GetInt("height", o.height, 16, 4096);
  o.min_crop_scale = im.GetDouble("min_crop_scale", o.min_crop_scale, 0.05, 1.0);
  o.flip = im.Get<bool>("flip", o.flip);
  o.color_jitter = im.GetDouble("color_jitter", o.color_jitter, 0.0, 1.0);
  im.Finish();
  o.cleaning = LoadCleaningOptions(n.Child("cleaning"));
  const ConfigNode en = n.Child("encoder");
  o.trunk = models::LoadResNetOptions(en.Child("trunk"), o.trunk);
  o.trunk.last_layer = 4;
  o.init = en.Get<std::string>("init", "");
  o.init_prefix = en.Get<std::string>("init_prefix", "");
  en.Finish();
  if (!o.init.empty() && !FileExists(o.init))
    en.Fail("init", fmt::format("'{}' does not exist", o.init));
  const ConfigNode r = n.Child("refinement");
  // lambda: "learnable" (the default; starts at lambda_init) or a fixed number (0: no refinement).
  const std::string lam = r.Get<std::string>("lambda", "learnable");
  o.lambda_learnable = lam == "learnable";
  if (o.lambda_learnable) {
    o.lambda = r.GetDouble("lambda_init", o.lambda, 0.0, 10.0);
  } else {
    o.lambda = r.GetDouble("lambda", 0.0, 0.0, 10.0);
    if (r.Has("lambda_init")) r.Fail("lambda_init", "only applies to lambda: learnable");
  }
  o.max_lambda = r.GetDouble("max_lambda", o.max_lambda, 0.0, 10.0);
  r.Finish();
  const ConfigNode g = n.Child("graph");
  o.knn.k = g.GetInt("k", o.knn.k, 1, 1000);
  o.knn.min_similarity =
      static_cast<float>(g.GetDouble("min_similarity", o.knn.min_similarity, -1.0, 1.0));
  o.knn.block_rows = g.GetInt("block_rows", o.knn.block_rows, 1, 1000000);
  g.Finish();
  const ConfigNode c = n.Child("clustering");
  o.clustering.trials = c.GetInt("trials", o.clustering.trials, 1, 1000);
  o.clustering.min_cluster_size =
      c.GetInt("min_cluster_size", o.clustering.min_cluster_size, 1, 1000000);
  c.Finish();
  const ConfigNode l = n.Child("loss");
  o.tau = l.GetDouble("tau", o.tau, 1e-4, 10.0);
  o.momentum = l.GetDouble("momentum", o.momentum, 0.0, 1.0);
  o.gamma = l.GetDouble("gamma", o.gamma, 0.0, 100.0);
  o.pairs_per_batch = l.GetInt("pairs_per_batch", o.pairs_per_batch, 2, 100000);
  o.style_hidden = l.GetInt("style_hidden", o.style_hidden, 1, 100000);
  o.projection_dim = l.GetInt("projection_dim", o.projection_dim, 1, 100000);
  l.Finish();
  if (o.method == "depth_align") {
    const ConfigNode dp = n.Child("depth");
    o.depth.maps = dp.Require<std::string>("maps");
    o.depth.resolution_m_per_px =
        dp.GetDouble("resolution_m_per_px", o.depth.resolution_m_per_px, 1e-4, 1.0);
    o.depth.columns = dp.GetInt("columns", o.depth.columns, 2, 4096);
    o.depth.max_range_m = dp.GetDouble("max_range_m", o.depth.max_range_m, 0.1, 1000.0);
    o.depth.f_w = dp.GetDouble("f_w", o.depth.f_w, 0.0, 100.0);
    o.depth.hidden = dp.GetInt("hidden", o.depth.hidden, 1, 100000);
    dp.Finish();
    if (!DirExists(o.depth.maps)) dp.Fail("maps", fmt::format("'{}' does not exist", o.depth.maps));
  } else if (n.Has("depth")) {
    n.Fail("depth", "only applies to method: depth_align");
  }
  const ConfigNode op = n.Child("optim");
  o.lr = op.GetDouble("lr", o.lr, 0.0, 10.0);
  o.weight_decay = op.GetDouble("weight_decay", o.weight_decay, 0.0, 1.0);
  op.Finish();
  const ConfigNode t = n.Child("train");
  o.epochs = t.GetInt("epochs", o.epochs, 1, 100000);
  o.batch_size = t.GetInt("batch_size", o.batch_size, 2, 100000);
  o.instances_per_cluster = t.GetInt("instances_per_cluster", o.instances_per_cluster, 2, 100000);
  o.steps_per_epoch = t.GetInt("steps_per_epoch", 0, 0, 100000000);
  o.embed_batch = t.GetInt("embed_batch", o.embed_batch, 1, 100000);
  o.threads = t.GetInt("threads", o.threads, 0, 4096);
  o.seed = static_cast<uint64_t>(t.Get<int64_t>("seed", 0));
  t.Finish();
  if (o.batch_size % o.instances_per_cluster != 0) {
    t.Fail("batch_size", fmt::format("must be a multiple of instances_per_cluster ({})",
                                     o.instances_per_cluster));
  }
  o.knn.threads = o.cleaning.threads = o.threads;
  o.clustering.seed = o.seed;
  n.Finish();
  return o;
}

PretrainSummary Pretrain(const PretrainOptions& o, const std::string& run_dir,
                         const std::string& resolved, const train::DistOptions& dist) {
  const auto t0 = Clock::now();
  MakeDirs(run_dir);
  train::Distributed dd(dist);
  const bool main_rank = dd.main();
  const int threads = ResolveThreads(o.threads);
  torch::set_num_threads(threads);
  torch::manual_seed(o.seed);
  std::mt19937_64 rng(o.seed);
  const std::string metrics_path = run_dir + "/metrics.jsonl", csv_path = run_dir + "/metrics.csv";
  if (main_rank) {
    WriteFileAtomic(run_dir + "/config.yaml", resolved);
    for (const auto& p : {metrics_path, csv_path}) {
      if (FileExists(p)) std::remove(p.c_str());
    }
  }

  // Stage 1: collection and cleaning.
  const Collection all = ReadCollection(o.data);
  spdlog::info("pretrain: {} images, {} scenes, {} episodes, {} capture positions from {}",
               all.size(), all.scene_names.size(), all.episodes, all.positions,
               o.data.episodes_dir);
  const CleaningResult cleaned = CleanCollection(all, o.cleaning);
  if (o.cleaning.enabled && main_rank) {
    WriteCleaningSheet(run_dir + "/cleaning.png", all, cleaned);
    spdlog::info(
        "pretrain: cleaning dropped {} of {} images as blank (< {} segments) -> {}/cleaning.png",
        cleaned.dropped, all.size(), o.cleaning.min_segments, run_dir);
  } else if (!o.cleaning.enabled) {
    spdlog::info("pretrain: cleaning off");
  }
  const Collection col = Subset(all, cleaned.keep);
  const std::vector<int> rooms = ReadEvalRooms(col);  // evaluation only: purity, NMI, E_s accuracy
  if (rooms.empty())
    spdlog::warn("pretrain: no captures_eval_only.csv: purity and NMI are not computed");

  // Held-out capture positions (E_s accuracy); the rest trains.
  std::vector<int> pos_order(col.positions);
  std::iota(pos_order.begin(), pos_order.end(), 0);
  std::shuffle(pos_order.begin(), pos_order.end(), rng);
  std::vector<bool> held(col.positions, false);
  for (int k = 0; k < static_cast<int>(o.holdout_fraction * col.positions); ++k)
    held[pos_order[k]] = true;
  std::vector<int64_t> train_rows, held_rows;
  for (size_t i = 0; i < col.size(); ++i)
    (held[col.meta[i].position] ? held_rows : train_rows).push_back(static_cast<int64_t>(i));
  std::vector<ImageMeta> meta;
  std::vector<int> train_rooms, held_rooms, held_scenes;
  for (int64_t i : train_rows) {
    meta.push_back(col.meta[i]);
    train_rooms.push_back(rooms.empty() ? -1 : rooms[i]);
  }
  for (int64_t i : held_rows) {
    held_rooms.push_back(rooms.empty() ? -1 : rooms[i]);
    held_scenes.push_back(col.meta[i].scene);
  }
  if (train_rows.size() < 2) throw Error("pretrain: fewer than 2 training images after cleaning");
  const torch::Tensor bank = LoadBank(col, o.width, o.height, threads);
  torch::Tensor depth_targets;  // depth_align: [N, C] planar depths of the bank's images
  if (o.method == "depth_align") {
    double f_w = o.depth.f_w;
    if (f_w == 0.0) {
      const data::CameraInfo cam = data::LoadCameraInfo(o.data.episodes_dir);
      if (!cam.from_file) {
        throw Error(
            fmt::format("{}/camera.yaml does not exist: depth_align needs the capture camera's F_W "
                        "(or depth.f_w)",
                        o.data.episodes_dir));
      }
      f_w = cam.f_w;
    }
    depth_targets = DepthTargets(col, o.depth, f_w, threads);
    spdlog::info(
        "pretrain: depth_align targets: {} columns per image (F_W {:.3f}, max {:.1f} m) from the "
        "maps in {}, "
        "median depth {:.2f} m",
        o.depth.columns, f_w, o.depth.max_range_m, o.depth.maps,
        depth_targets.median().item<float>());
  }

  StyleEncoder enc(o.trunk);
  if (!o.init.empty()) {
    const auto rep = models::LoadStateDict(*enc->trunk, models::ReadTensorDict(o.init),
                                           o.init_prefix, true, {"fc."}, o.init);
    spdlog::info("pretrain: encoder initialized from {} ({} tensors)", o.init, rep.loaded);
  }
  const int dim = enc->dim();
  StyleNet style(dim, o.style_hidden);
  torch::nn::Sequential proj(torch::nn::Linear(dim, dim), torch::nn::ReLU(),
                             torch::nn::Linear(dim, o.projection_dim));
  DepthNet depth_net(o.depth.columns, o.depth.hidden, o.projection_dim);
  std::vector<torch::Tensor> params = enc->parameters();
  for (const auto& p : (o.method == "room_style" ? style->parameters() : proj->parameters()))
    params.push_back(p);
  if (o.method == "depth_align") {
    for (const auto& p : depth_net->parameters()) params.push_back(p);
  }
  torch::optim::Adam opt(params, torch::optim::AdamOptions(o.lr).weight_decay(o.weight_decay));
  // Data parallel: every rank starts from rank 0's weights. Each rank computes everything
  // (embedding shards gathered, clustering, sampling, augmentation of the global batch) the same
  // way and only the forward/backward of its slice of the global batch differs; gradients are
  // summed weighted by slice share. BatchNorm: per-rank batch statistics while training, running
  // statistics averaged over the ranks after every epoch.
  std::vector<torch::Tensor> float_buffers;
  for (auto* m :
       {static_cast<torch::nn::Module*>(enc.get()), static_cast<torch::nn::Module*>(style.get()),
        static_cast<torch::nn::Module*>(proj.ptr().get())}) {
    for (const auto& b : m->buffers()) {
      if (b.is_floating_point()) float_buffers.push_back(b);
    }
  }
  if (dd.active()) {
    std::vector<torch::Tensor> state = params;
    for (const auto& b : enc->buffers()) state.push_back(b);
    dd.Broadcast(state);
  }
  const int world = dd.world();

  double lambda = o.lambda;
  PretrainSummary sum;
  sum.images = static_cast<int>(col.size());
  sum.dropped = cleaned.dropped;
  auto cluster = [&](const Embeddings& f, double lam, SparseGraph* graph) {
    KnnOptions k = o.knn;
    k.lambda = lam;
    *graph = RefinedKnn(f, meta, k);
    return InfoMapClusters(*graph, o.clustering);
  };
  std::vector<double> purity_log, nmi_log;
  const std::string header =
      "epoch,clusters,outliers,purity,nmi,lambda,loss,loss_contrast,loss_pred,style_acc_train,"
      "style_acc_heldout,align_top1,seconds";
  for (int epoch = 0; epoch <= o.epochs; ++epoch) {
    const auto te = Clock::now();
    // Embed, refine, cluster.
    const Embeddings f = EmbedAll(enc, bank, train_rows, o.embed_batch, dd);
    const auto tc = Clock::now();
    SparseGraph graph;
    Clustering cl = cluster(f, o.method == "room_style" ? lambda : 0.0, &graph);
    if (dd.active()) {  // one set of pseudo-labels: rank 0's
      torch::Tensor lab = torch::tensor(std::vector<int64_t>(cl.labels.begin(), cl.labels.end()));
      dd.Broadcast({lab});
      for (size_t i = 0; i < cl.labels.size(); ++i)
        cl.labels[i] = static_cast<int>(lab[i].item<int64_t>());
    }
    const double cluster_s = Since(tc);
    const ClusterQuality q = EvaluateClusters(cl.labels, train_rooms);
    const double lambda_used = o.method == "room_style" ? lambda : 0.0;
    purity_log.push_back(q.purity);
    nmi_log.push_back(q.nmi);
    if (epoch == o.epochs) {  // after the last epoch: the final clustering only
      sum.final_purity = q.purity;
      sum.final_nmi = q.nmi;
      sum.final_clusters = cl.clusters;
      spdlog::info("pretrain: final: {} clusters ({} outliers), purity {:.3f}, NMI {:.3f}",
                   cl.clusters, cl.outliers, q.purity, q.nmi);
      break;
    }
    if (o.method == "room_style" && o.lambda_learnable) {
      // Calibrated on this epoch's pseudo-labels (see FitLambda), used at the next clustering.
      const LambdaFit fit = FitLambda(f, meta, cl.labels, graph, o.max_lambda);
      if (fit.ok) lambda = fit.lambda;
      spdlog::info("pretrain: lambda fit a={:.3f} l={:.3f} on {} pairs -> lambda {:.3f}{}", fit.a,
                   fit.l, fit.pairs, lambda, fit.ok ? "" : " (fit rejected, unchanged)");
    }
    // Train one epoch.
    enc->train();
    style->train();
    double loss_sum = 0, lc_sum = 0, lp_sum = 0, acc_sum = 0;
    int steps_done = 0;
    std::vector<std::vector<int64_t>> members(cl.clusters);
    int64_t clustered = 0;
    for (size_t i = 0; i < cl.labels.size(); ++i) {
      if (cl.labels[i] >= 0) {
        members[cl.labels[i]].push_back(static_cast<int64_t>(i));
        ++clustered;
      }
    }
    torch::Tensor memory = ToTensor(Centroids(f, cl));
    if (o.method == "room_style" && cl.clusters < 2) {
      throw Error(
          fmt::format("pretrain: epoch {}: {} clusters of at least {} images; lower "
                      "clustering.min_cluster_size or raise "
                      "graph.k",
                      epoch + 1, cl.clusters, o.clustering.min_cluster_size));
    }
    const int64_t pool =
        o.method == "room_style" ? clustered : static_cast<int64_t>(train_rows.size());
    const int global_batch = o.batch_size * world;
    const int steps = o.steps_per_epoch > 0
                          ? o.steps_per_epoch
                          : static_cast<int>(std::max<int64_t>(1, pool / global_batch));
    std::vector<int64_t> order(train_rows.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<int> cluster_order(cl.clusters);
    std::iota(cluster_order.begin(), cluster_order.end(), 0);
    size_t next_cluster = cluster_order.size(), next_image = 0;
    Progress progress(fmt::format("epoch {}/{}", epoch + 1, o.epochs), steps);
    for (int step = 0; step < steps; ++step) {
      std::vector<int64_t> local;  // indices into train_rows
      std::vector<int> labels;
      if (o.method == "room_style") {
        // P clusters x K instances (cluster-contrast's sampler); clusters visited in a shuffled
        // cycle.
        const int per = o.instances_per_cluster,
                  clusters_per_batch = std::min<int>(global_batch / per, cl.clusters);
        for (int p = 0; p < clusters_per_batch; ++p) {
          if (next_cluster >= cluster_order.size()) {
            std::shuffle(cluster_order.begin(), cluster_order.end(), rng);
            next_cluster = 0;
          }
          std::vector<int64_t> m = members[cluster_order[next_cluster++]];
          std::shuffle(m.begin(), m.end(), rng);
          for (int k = 0; k < per; ++k) {
            local.push_back(m[k % m.size()]);
            labels.push_back(cl.labels[local.back()]);
          }
        }
      } else {
        for (int k = 0; k < global_batch; ++k) {
          if (next_image >= order.size()) {
            std::shuffle(order.begin(), order.end(), rng);
            next_image = 0;
          }
          local.push_back(order[next_image++]);
        }
      }
      std::vector<int64_t> rows;
      for (int64_t l : local) rows.push_back(train_rows[l]);
      const torch::Tensor row_index = torch::tensor(rows);
      const torch::Tensor u8 = bank.index_select(0, row_index);
      // This rank's slice [a, b) of the global batch.
      const int64_t gn = static_cast<int64_t>(rows.size()), share = (gn + world - 1) / world;
      const int64_t a = std::min(gn, dd.rank() * share), b = std::min(gn, a + share), ln = b - a;
      opt.zero_grad();
      torch::Tensor loss;
      if (o.method == "room_style") {
        const torch::Tensor fb = enc->forward(Augment(u8, o, rng).narrow(0, a, ln));
        const std::vector<int> local_labels(labels.begin() + a, labels.begin() + b);
        const torch::Tensor lt =
            torch::tensor(std::vector<int64_t>(local_labels.begin(), local_labels.end()));
        const torch::Tensor lc = ClusterContrastLoss(fb, lt, memory, o.tau);
        // Pairs inside each slice, drawn for every slice on every rank (the draws stay in step).
        PairSample ps;
        for (int r = 0; r < world; ++r) {
          const int64_t ra = std::min(gn, r * share), rb = std::min(gn, ra + share);
          PairSample p = SampleBalancedPairs(
              std::vector<int>(labels.begin() + ra, labels.begin() + rb), o.pairs_per_batch, rng);
          if (r == dd.rank()) ps = std::move(p);
        }
        torch::Tensor lp = torch::zeros({});
        if (!ps.a.empty()) {
          const torch::Tensor logits = style->forward(fb.index_select(0, torch::tensor(ps.a)),
                                                      fb.index_select(0, torch::tensor(ps.b)));
          const torch::Tensor tgt = torch::tensor(ps.target);
          lp = torch::nn::functional::binary_cross_entropy_with_logits(logits, tgt);
          acc_sum +=
              ((logits > 0).to(torch::kFloat) == tgt).to(torch::kFloat).mean().item<double>();
        }
        loss = lc + o.gamma * lp;
        loss.backward();
        dd.ReduceGradients(params, ln, gn);
        opt.step();
        if (dd.active()) {
          UpdateMemory(memory, dd.AllGatherRows(fb.detach()),
                       torch::tensor(std::vector<int64_t>(labels.begin(), labels.end())),
                       o.momentum);
        } else {
          UpdateMemory(memory, fb, lt, o.momentum);
        }
        lc_sum += lc.item<double>();
        lp_sum += lp.item<double>();
      } else if (o.method == "depth_align") {
        // Image <-> depth InfoNCE over this rank's slice; the depths follow each image's crop /
        // flip.
        torch::Tensor theta;
        const torch::Tensor img = Augment(u8, o, rng, &theta).narrow(0, a, ln);
        const torch::Tensor dep =
            ResampleColumns(depth_targets.index_select(0, row_index), theta).narrow(0, a, ln);
        const torch::Tensor za = proj->forward(enc->forward(img)),
                            zb = depth_net->forward(dep.log());
        loss = AlignInfoNceLoss(za, zb, o.tau);
        loss.backward();
        dd.ReduceGradients(params, ln, gn);
        opt.step();
        // Retrieval top-1 inside the slice: does each image pick its own depth profile?
        const torch::Tensor pick = torch::matmul(za.detach(), zb.detach().t()).argmax(1);
        acc_sum +=
            (pick == torch::arange(ln, torch::kLong)).to(torch::kFloat).mean().item<double>();
      } else {
        // NT-Xent over this rank's slice (its negatives are the slice's other images).
        const torch::Tensor z1 = proj->forward(enc->forward(Augment(u8, o, rng).narrow(0, a, ln)));
        const torch::Tensor z2 = proj->forward(enc->forward(Augment(u8, o, rng).narrow(0, a, ln)));
        loss = NtXentLoss(z1, z2, o.tau);
        loss.backward();
        dd.ReduceGradients(params, ln, gn);
        opt.step();
      }
      const double lv = loss.item<double>();
      if (!std::isfinite(lv))
        throw Error(fmt::format("pretrain: epoch {} step {}: loss is {}", epoch + 1, step, lv));
      loss_sum += lv;
      ++steps_done;
      progress.Tick();
    }
    progress.Done();
    if (dd.active()) {
      dd.AllReduceSum(float_buffers);
      for (auto& bf : float_buffers) bf.detach().div_(world);
      const auto r = dd.AllReduceSum({loss_sum, lc_sum, lp_sum, acc_sum});
      loss_sum = r[0] / world;
      lc_sum = r[1] / world;
      lp_sum = r[2] / world;
      acc_sum = r[3] / world;
    }
    double held_acc = -1;
    if (o.method == "room_style" && !held_rows.empty() && !rooms.empty()) {
      held_acc = HeldOutStyleAccuracy(style, EmbedAll(enc, bank, held_rows, o.embed_batch, dd),
                                      held_rooms, held_scenes, rng);
    }
    const double sd = std::max(1, steps_done);
    nlohmann::json j = {
        {"epoch", epoch + 1},
        {"images", static_cast<int64_t>(train_rows.size())},
        {"clusters", cl.clusters},
        {"outliers", cl.outliers},
        {"purity", q.purity},
        {"nmi", q.nmi},
        {"lambda", lambda_used},
        {"knn_edges", static_cast<int64_t>(graph.edges())},
        {"cluster_seconds", cluster_s},
        {"loss", loss_sum / sd},
        {"loss_contrast", o.method == "room_style" ? Finite(lc_sum / sd) : nullptr},
        {"loss_pred", o.method == "room_style" ? Finite(lp_sum / sd) : nullptr},
        {"style_acc_train", o.method == "room_style" ? Finite(acc_sum / sd) : nullptr},
        {"style_acc_heldout", held_acc >= 0 ? Finite(held_acc) : nullptr},
        {"align_top1", o.method == "depth_align" ? Finite(acc_sum / sd) : nullptr},
        {"seconds", Since(te)}};
    if (main_rank) AppendLine(metrics_path, j.dump());
    auto cell = [&](const char* k) { return j[k].is_null() ? std::string("") : j[k].dump(); };
    if (main_rank)
      AppendLine(csv_path,
                 (epoch == 0 ? header + "\n" : std::string()) +
                     fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}", epoch + 1, cl.clusters,
                                 cl.outliers, q.purity, q.nmi, lambda_used, cell("loss"),
                                 cell("loss_contrast"), cell("loss_pred"), cell("style_acc_train"),
                                 cell("style_acc_heldout"), cell("align_top1"), cell("seconds")));
    spdlog::info(
        "pretrain: epoch {}/{}: {} clusters ({} outliers), purity {:.3f}, NMI {:.3f}, lambda "
        "{:.3f}, loss {:.4f}, "
        "E_s held-out acc {}{}, clustering {:.1f} s, epoch {:.1f} s",
        epoch + 1, o.epochs, cl.clusters, cl.outliers, q.purity, q.nmi, lambda_used, loss_sum / sd,
        held_acc >= 0 ? fmt::format("{:.3f}", held_acc) : "-",
        o.method == "depth_align" ? fmt::format(", image->depth top-1 {:.3f}", acc_sum / sd) : "",
        cluster_s, Since(te));
    if (main_rank) models::WriteTensorDict(run_dir + "/encoder.pt", models::StateDict(*enc->trunk));
    if (main_rank && o.method == "room_style")
      models::WriteTensorDict(run_dir + "/style_net.pt", models::StateDict(*style));
    sum.epochs = epoch + 1;
  }
  if (!rooms.empty() && main_rank) WritePurityPlot(run_dir + "/purity.png", purity_log, nmi_log);
  sum.lambda = o.method == "room_style" ? lambda : 0.0;
  sum.seconds = Since(t0);
  const nlohmann::json s = {{"method", o.method},
                            {"images", sum.images},
                            {"dropped", sum.dropped},
                            {"epochs", sum.epochs},
                            {"final_purity", sum.final_purity},
                            {"final_nmi", sum.final_nmi},
                            {"final_clusters", sum.final_clusters},
                            {"lambda", sum.lambda},
                            {"seconds", sum.seconds},
                            {"encoder", run_dir + "/encoder.pt"}};
  if (main_rank) WriteFileAtomic(run_dir + "/summary.json", s.dump(2) + "\n");
  return sum;
}

}  // namespace floc::pretrain
