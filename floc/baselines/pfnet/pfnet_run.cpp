#include "floc/baselines/pfnet/pfnet_run.h"

#include <ATen/CPUGeneratorImpl.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "floc/core/config.h"
#include "floc/core/epoch_loop_keys.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/progress.h"
#include "floc/core/run_log.h"
#include "floc/core/stopwatch.h"
#include "floc/data/dataset.h"
#include "floc/data/dataset_section.h"
#include "floc/geometry/floorplan.h"
#include "floc/models/state_dict.h"
#include "floc/models/train_state.h"

namespace floc::baselines::pfnet {

namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

PfNetRunOptions LoadPfNetRunOptions(const ConfigNode& n) {
  PfNetRunOptions o;
  data::LoadRunHead(n, "chunks", &o, &o.max_train_chunks, &o.max_val_chunks).Finish();
  const ConfigNode m = n.Child("model");
  o.model.patch_cells = m.GetInt("patch_cells", o.model.patch_cells, 28, 28);
  o.model.image_size = m.GetInt("image_size", o.model.image_size, 56, 56);
  o.model.cell_m = m.GetDouble("cell_m", o.model.cell_m, 0.01, 2.0);
  m.Finish();
  const ConfigNode t = n.Child("train");
  ReadEpochLoopKeys(t, &o);
  o.batch_size = t.GetInt("batch_size", o.batch_size, 1, 4096);
  o.train_particles = t.GetInt("particles", o.train_particles, 1, 100000);
  o.init_std_m = t.GetDouble("init_std_m", o.init_std_m, 0.0, 100.0);
  o.init_std_deg = t.GetDouble("init_std_deg", o.init_std_deg, 0.0, 360.0);
  o.lr = t.GetDouble("lr", o.lr, 0.0, 10.0);
  o.lr_decay = t.GetDouble("lr_decay", o.lr_decay, 0.0, 1.0);
  o.lr_decay_epochs = t.GetInt("lr_decay_epochs", o.lr_decay_epochs, 1, 100000);
  o.weight_decay = t.GetDouble("weight_decay", o.weight_decay, 0.0, 1.0);
  o.rmsprop_alpha = t.GetDouble("rmsprop_alpha", o.rmsprop_alpha, 0.0, 1.0);
  t.Finish();
  const ConfigNode f = n.Child("filter");
  o.particles = f.GetInt("particles", o.particles, 1, 10000000);
  o.resample_alpha = f.GetDouble("resample_alpha", o.resample_alpha, 0.0, 1.0);
  o.trans_std_m = f.GetDouble("trans_std_m", o.trans_std_m, 0.0, 10.0);
  o.rot_std_deg = f.GetDouble("rot_std_deg", o.rot_std_deg, 0.0, 180.0);
  f.Finish();
  o.localization = eval::LoadScorerLocalizationOptions(n.Child("localization"), "PF-net",
                                                       o.resolution_m_per_px, o.threads);
  n.Finish();
  return o;
}

std::string PfNetLabel(const PfNetRunOptions& o, bool single_view) {
  if (!o.method.empty()) return o.method;
  return fmt::format(
      "PF-net (re-impl.; {} x {} RGB, wall map {:.2f} m cells, K = {}, global init, {})",
      o.model.image_size, o.model.image_size, o.model.cell_m, o.particles,
      single_view ? "single view" : "4 views");
}

torch::Tensor LoadPfNetImage(const std::string& path, int size) {
  cv::Mat bgr = cv::imread(path, cv::IMREAD_COLOR);
  if (bgr.empty()) throw Error(fmt::format("{}: cannot read the image", path));
  cv::Mat rgb, small;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  cv::resize(rgb, small, cv::Size(size, size), 0, 0, cv::INTER_AREA);
  torch::Tensor t = torch::from_blob(small.data, {size, size, 3}, torch::kUInt8).clone();
  return t.permute({2, 0, 1}).to(torch::kFloat) / 127.5 - 1.0;
}

namespace {

// The 4-view chunks of one split, decoded once (56 x 56 images are small), with each scene's
// coarse map.
struct ChunkSet {
  std::vector<CoarseMap> maps;
  std::vector<int> scene;             // per chunk
  std::vector<torch::Tensor> images;  // per chunk [V, 3, S, S]
  std::vector<torch::Tensor> poses;   // per chunk [V, 3] (double)
  int views = 0;
  size_t size() const { return scene.size(); }
};

ChunkSet LoadChunks(const PfNetRunOptions& o, const std::string& split, int max_chunks) {
  const data::FrameSet set = data::FrameSet::Open(o.dataset, "chunks", 3, o.resolution_m_per_px);
  ChunkSet c;
  c.views = set.source_frames() + 1;
  const auto& scenes = set.split().Get(split);
  Progress progress(fmt::format("pfnet: {} images", split), static_cast<int64_t>(scenes.size()));
  for (const std::string& name : scenes) {
    const data::SceneData sd = set.LoadScene(name, 0);
    c.maps.push_back(MakeCoarseMap(
        geometry::Floorplan::LoadPng(set.MapPath(name), o.resolution_m_per_px), o.model.cell_m));
    const int chunks = static_cast<int>(sd.poses.size()) / c.views;
    for (int k = 0; k < chunks; ++k) {
      if (max_chunks > 0 && static_cast<int>(c.size()) >= max_chunks) break;
      std::vector<torch::Tensor> imgs;
      std::vector<double> p;
      for (int v = 0; v < c.views; ++v) {
        imgs.push_back(LoadPfNetImage(set.ChunkImagePath(name, k, v), o.model.image_size));
        const geometry::Pose2& q = sd.poses[static_cast<size_t>(k) * c.views + v];
        p.insert(p.end(), {q.x_m, q.y_m, q.yaw_rad});
      }
      c.scene.push_back(static_cast<int>(c.maps.size()) - 1);
      c.images.push_back(torch::stack(imgs));
      c.poses.push_back(torch::tensor(p, torch::kDouble).view({c.views, 3}));
    }
    progress.Tick();
  }
  if (c.size() == 0) throw Error(fmt::format("{}: no chunks in split '{}'", o.dataset, split));
  return c;
}

// One BPTT segment over a batch of chunks: the filter runs through the views in order from the
// tracking initialization around the first view's pose; returns PF-net's loss. `uniform`, when
// given, gets the loss of the same particles with uniform weights: without resampling and
// transition noise (training) the particles do not depend on the weights, so that is the loss
// of a filter that ignores the images (the level a useful observation model must get below).
PfNetLoss RunSegment(PfNetObservationModel& model, const PfNetRunOptions& o, const ChunkSet& c,
                     const std::vector<size_t>& batch, at::Generator& gen,
                     PfNetLoss* uniform = nullptr) {
  const int64_t B = static_cast<int64_t>(batch.size()), V = c.views, K = o.train_particles;
  std::vector<torch::Tensor> imgs, poses;
  for (size_t i : batch) {
    imgs.push_back(c.images[i]);
    poses.push_back(c.poses[i]);
  }
  const torch::Tensor images = torch::stack(imgs);  // [B, V, 3, S, S]
  const torch::Tensor truth = torch::stack(poses).to(torch::kFloat).transpose(0, 1);  // [V, B, 3]
  const int64_t S = o.model.image_size;
  const torch::Tensor feat =
      model->ImageFeatures(images.view({B * V, 3, S, S})).view({B, V, 16, 14, 14});
  ParticleState s = TrackingInit(truth[0], K, o.init_std_m, o.init_std_deg * kDeg,
                                 c10::optional<at::Generator>(gen));
  std::vector<torch::Tensor> particles, log_w;
  for (int64_t t = 0; t < V; ++t) {
    if (t > 0) {
      // Odometry between consecutive views (no transition noise in training, as PF-net).
      std::vector<double> odom;
      for (size_t i : batch) {
        const auto p = c.poses[i].accessor<double, 2>();
        const geometry::Pose2 a{p[t - 1][0], p[t - 1][1], p[t - 1][2]},
            b{p[t][0], p[t][1], p[t][2]};
        const geometry::Pose2 r = geometry::RelativePose(a, b);
        odom.insert(odom.end(), {r.x_m, r.y_m, r.yaw_rad});
      }
      s.particles =
          Transition(s.particles,
                     torch::tensor(odom, torch::kDouble).view({B, 3}).to(torch::kFloat), 0.0, 0.0);
    }
    std::vector<torch::Tensor> local;
    for (int64_t b = 0; b < B; ++b)
      local.push_back(LocalMaps(c.maps[c.scene[batch[b]]], s.particles[b], o.model.patch_cells));
    const torch::Tensor lik = model->forward(feat.select(1, t), torch::cat(local), K);
    s = ObservationUpdate(s, lik);
    particles.push_back(s.particles);
    log_w.push_back(s.log_weights);
  }
  const torch::Tensor all = torch::stack(particles), all_w = torch::stack(log_w);
  if (uniform != nullptr) {
    *uniform =
        ComputePfNetLoss(all, torch::full_like(all_w, -std::log(static_cast<double>(K))), truth);
  }
  return ComputePfNetLoss(all, all_w, truth);
}

// best.pt: the weights and meta.epoch / meta.val_loss. last.pt also keeps what a resumed run
// needs to go on as an uninterrupted one (`resume`: the optimizer, the engines, the plateau).
void SaveCheckpoint(PfNetObservationModel& model, const std::string& path, int epoch,
                    double val_loss, const models::TensorDict& resume = {}) {
  models::TensorDict d = resume;
  for (const auto& [k, v] : models::StateDict(*model)) d["model." + k] = v;
  d["meta.epoch"] = torch::tensor(static_cast<int64_t>(epoch));
  d["meta.val_loss"] = torch::tensor(val_loss, torch::kDouble);
  models::WriteTensorDict(path, d);
}

}  // namespace

void LoadPfNetWeights(PfNetObservationModel& model, const std::string& checkpoint) {
  if (!FileExists(checkpoint)) throw Error(fmt::format("{}: no such checkpoint", checkpoint));
  models::TensorDict d = models::ReadTensorDict(checkpoint);
  models::LoadStateDict(*model, d, "model.", /*strict=*/true, {"meta."}, checkpoint);
}

namespace {

// The validation losses: the same segments from a fixed draw of the initial particles.
struct PfNetValidation {
  double loss = 0, position = 0, orientation = 0, uniform = 0;
};
PfNetValidation Validate(PfNetObservationModel& model, const PfNetRunOptions& o,
                         const ChunkSet& val) {
  model->eval();
  torch::NoGradGuard ng;
  auto val_gen = at::make_generator<at::CPUGeneratorImpl>(o.seed + 1);
  PfNetValidation v;
  for (size_t at = 0; at < val.size(); at += o.batch_size) {
    std::vector<size_t> batch;
    for (size_t i = at; i < std::min(val.size(), at + o.batch_size); ++i) batch.push_back(i);
    PfNetLoss u;
    const PfNetLoss l = RunSegment(model, o, val, batch, val_gen, &u);
    const double w = static_cast<double>(batch.size());
    v.uniform += w * u.total.item<double>();
    v.loss += w * l.total.item<double>();
    v.position += w * l.position.item<double>();
    v.orientation += w * l.orientation.item<double>();
  }
  const double n = static_cast<double>(val.size());
  return {v.loss / n, v.position / n, v.orientation / n, v.uniform / n};
}

}  // namespace

RunSummary TrainPfNet(const PfNetRunOptions& o, const std::string& out_dir,
                      const std::string& resolved_yaml, bool resume) {
  EpochLoopOptions loop = EpochLoopOptionsOf("pfnet", o);
  const std::string last_path = models::BeginRunFolder(out_dir, resolved_yaml, resume, o.seed);
  const ChunkSet train = LoadChunks(o, o.train_split, o.max_train_chunks);
  const ChunkSet val = LoadChunks(o, o.val_split, o.max_val_chunks);
  spdlog::info("pfnet train: {} training chunks, {} validation chunks of {} views, K = {}",
               train.size(), val.size(), train.views, o.train_particles);
  PfNetObservationModel model(o.model);
  torch::optim::RMSprop opt(
      model->parameters(),
      torch::optim::RMSpropOptions(o.lr).alpha(o.rmsprop_alpha).weight_decay(o.weight_decay));
  std::mt19937_64 order_rng(o.seed);
  auto gen = at::make_generator<at::CPUGeneratorImpl>(o.seed);
  RunRecord record;
  double val_loss_uniform = std::numeric_limits<double>::quiet_NaN();
  if (resume) {
    const models::TensorDict d = models::ReadTensorDict(last_path);
    models::LoadStateDict(*model, d, "model.", /*strict=*/true, {"meta."}, last_path);
    record = models::RestoreRunRecord(d, last_path, opt);
    models::SetEngineState(order_rng,
                           models::TensorBytes(models::NeedKey(d, "meta.order_rng", last_path)));
    models::SetGeneratorState(gen,
                              models::TensorBytes(models::NeedKey(d, "meta.generator", last_path)));
    // A last.pt of a build before this key: the next validation computes it again.
    if (d.count("meta.val_loss_uniform"))
      val_loss_uniform = d.at("meta.val_loss_uniform").item<double>();
    spdlog::info("pfnet train: resuming {} after epoch {}", out_dir, record.plateau.epochs);
  }
  const RunLog log(out_dir + "/metrics",
                   {"epoch", "lr", "train_loss", "val_loss", "val_position_m2",
                    "val_orientation_rad2", "val_loss_uniform", "seconds"},
                   resume ? RunLog::Mode::kResume : RunLog::Mode::kFresh);
  EpochHooks hooks;
  hooks.run = [&](int epoch) {
    const double lr = o.lr * std::pow(o.lr_decay, epoch / o.lr_decay_epochs);
    for (auto& g : opt.param_groups())
      static_cast<torch::optim::RMSpropOptions&>(g.options()).lr(lr);
    std::vector<size_t> order(train.size());
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), order_rng);
    model->train();
    const auto t_epoch = Clock::now();
    double loss_sum = 0;
    int steps = 0;
    const int n_steps = static_cast<int>((order.size() + o.batch_size - 1) / o.batch_size);
    for (size_t at = 0; at < order.size(); at += o.batch_size) {
      const std::vector<size_t> batch(order.begin() + at,
                                      order.begin() + std::min(order.size(), at + o.batch_size));
      opt.zero_grad();
      const PfNetLoss l = RunSegment(model, o, train, batch, gen);
      l.total.backward();
      opt.step();
      loss_sum += l.total.item<double>();
      ++steps;
      if (steps % o.log_every == 0 || steps == n_steps)
        spdlog::info("pfnet epoch {} of {} step {}/{} loss {:.4f}", epoch, o.epochs, steps, n_steps,
                     l.total.item<double>());
    }
    EpochOutcome e;
    e.train_seconds = SecondsSince(t_epoch);
    e.items = static_cast<double>(order.size());
    const PfNetValidation v = Validate(model, o, val);
    val_loss_uniform = v.uniform;
    e.train_loss = loss_sum / std::max(steps, 1);
    e.val_loss = v.loss;
    e.row = {{"epoch", epoch},  // from 0, as floc train and best_epoch
             {"lr", lr},
             {"train_loss", e.train_loss},
             {"val_loss", v.loss},
             {"val_position_m2", v.position},
             {"val_orientation_rad2", v.orientation},
             {"val_loss_uniform", v.uniform},
             {"seconds", record.seconds + SecondsSince(loop.started)}};
    e.text = fmt::format("train loss {:.4f}, val loss {:.4f} (uniform weights {:.4f})",
                         e.train_loss, v.loss, v.uniform);
    return e;
  };
  hooks.save = [&](int epoch, bool improved, const RunRecord& r) {
    if (improved) SaveCheckpoint(model, out_dir + "/best.pt", epoch, r.last_val_loss);
    models::TensorDict resume_state = {
        {"meta.order_rng", models::BytesTensor(models::EngineState(order_rng))},
        {"meta.generator", models::BytesTensor(models::GeneratorState(gen))},
        {"meta.val_loss_uniform", torch::tensor(val_loss_uniform, torch::kDouble)}};
    models::PutRunRecord(r, opt, &resume_state);
    SaveCheckpoint(model, last_path, epoch, r.last_val_loss, resume_state);
  };
  RunSummary s = RunEpochs(loop, record, hooks, &log);
  s.extra["val_loss_uniform"] = val_loss_uniform;  // NaN is written as null
  // A model whose best validation loss is not below that of uniform weights by more than
  // min_delta (the plateau's own notion of an improvement) has learned nothing from the images:
  // it did not converge to anything, whatever its plateau did.
  if (std::isfinite(val_loss_uniform)) {
    const bool learned = s.best_val_loss < val_loss_uniform * (1.0 - o.min_delta);
    s.extra["learned"] = learned;
    if (!learned) {
      s.converged = false;
      s.convergence = fmt::format(
          "did not learn (best val loss {:.6f} not below the uniform-weights loss {:.6f} by "
          "min_delta "
          "{})",
          s.best_val_loss, val_loss_uniform, o.min_delta);
    }
  }
  return s;
}

PfNetLocalizer::PfNetLocalizer(PfNetObservationModel model, const PfNetRunOptions& o)
    : model_(std::move(model)), o_(o) {
  model_->eval();
}

void PfNetLocalizer::UseScene(const eval::SceneMaps& maps) {
  maps_ = &maps;
  map_ = MakeCoarseMap(maps.floorplan, o_.model.cell_m);
  // The maps carry a free-cell mask only for the localizers that ask (MCL); PF-net's global
  // initialization needs one either way.
  const std::vector<uint8_t> free =
      maps.free_cells.empty() ? eval::FreeCells(maps.floorplan, maps.desdf) : maps.free_cells;
  free_cells_.clear();
  for (size_t i = 0; i < free.size(); ++i)
    if (free[i]) free_cells_.push_back(static_cast<int64_t>(i));
  if (free_cells_.empty())
    throw Error(fmt::format("{}: no free DESDF cell for the particles", maps.floorplan.source()));
}

void PfNetLocalizer::Begin(uint64_t episode) {
  FLOC_CHECK(maps_ != nullptr, "PfNetLocalizer::UseScene first");
  gen_ = at::make_generator<at::CPUGeneratorImpl>(o_.seed + episode);
  // K particles uniform over the free cells: a random free cell, a uniform offset inside it, a
  // uniform yaw.
  const int64_t K = o_.particles;
  const geometry::Desdf& d = maps_->desdf;
  const geometry::Floorplan& fp = maps_->floorplan;
  const torch::Tensor pick = torch::randint(static_cast<int64_t>(free_cells_.size()), {K}, gen_,
                                            torch::TensorOptions().dtype(torch::kLong));
  const torch::Tensor jitter = torch::rand({K, 2}, gen_) - 0.5;
  const torch::Tensor yaw = torch::rand({K}, gen_) * (2 * M_PI) - M_PI;
  std::vector<float> p(static_cast<size_t>(K) * 3);
  auto pa = pick.accessor<int64_t, 1>();
  auto ja = jitter.accessor<float, 2>();
  auto ya = yaw.accessor<float, 1>();
  for (int64_t k = 0; k < K; ++k) {
    const int64_t cell = free_cells_[pa[k]];
    const double cx = static_cast<double>(cell % d.cols) + ja[k][0],
                 cy = static_cast<double>(cell / d.cols) + ja[k][1];
    p[3 * k] = static_cast<float>(fp.ColToWorld(d.CellXToCol(cx)));
    p[3 * k + 1] = static_cast<float>(fp.RowToWorld(d.CellYToRow(cy)));
    p[3 * k + 2] = ya[k];
  }
  state_.particles = torch::tensor(p).view({1, K, 3});
  state_.log_weights = torch::full({1, K}, -std::log(static_cast<double>(K)));
}

filters::CellPose PfNetLocalizer::Observe(const eval::ObservedFrame& frame) {
  FLOC_CHECK(state_.particles.defined(), "PfNetLocalizer::Begin first");
  const auto t0 = Clock::now();
  torch::NoGradGuard ng;
  const torch::Tensor image = LoadPfNetImage(frame.image_path, o_.model.image_size).unsqueeze(0);
  const torch::Tensor feat = model_->ImageFeatures(image);
  const int64_t K = o_.particles;
  const torch::Tensor local = LocalMaps(map_, state_.particles[0], o_.model.patch_cells);
  state_ = ObservationUpdate(state_, model_->forward(feat, local, K));
  const torch::Tensor est = EstimatePose(state_)[0];
  // Resampling after the update keeps the particles on the likely poses for the next view.
  state_ = SoftResample(state_, o_.resample_alpha, gen_);
  const geometry::Desdf& d = maps_->desdf;
  const geometry::Floorplan& fp = maps_->floorplan;
  filters::CellPose c;
  c.x_cell = d.ColToCellX(fp.WorldToCol(est[0].item<double>()));
  c.y_cell = d.RowToCellY(fp.WorldToRow(est[1].item<double>()));
  c.yaw_rad = est[2].item<double>();
  ms_ += SecondsSince(t0) * 1e3;
  ++frames_;
  return c;
}

void PfNetLocalizer::Move(const geometry::Pose2& from, const geometry::Pose2& to) {
  const geometry::Pose2 r = geometry::RelativePose(from, to);
  const torch::Tensor odom = torch::tensor({r.x_m, r.y_m, r.yaw_rad}, torch::kFloat).view({1, 3});
  state_.particles =
      Transition(state_.particles, odom, o_.trans_std_m, o_.rot_std_deg * kDeg, gen_);
}

std::map<std::string, double> PfNetLocalizer::Stats() const {
  return {{"pfnet_ms_per_frame", frames_ ? ms_ / frames_ : 0.0},
          {"pfnet_particles", static_cast<double>(o_.particles)}};
}

}  // namespace floc::baselines::pfnet
