#include "floc/baselines/laser/laser_run.h"

#include <ATen/Parallel.h>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <random>
#include <set>
#include <tuple>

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

namespace floc::baselines::laser {

namespace {

constexpr double kDeg = M_PI / 180.0;

}  // namespace

LaserRunOptions LoadLaserRunOptions(const ConfigNode& n) {
  LaserRunOptions o;
  data::LoadRunHead(n, "images", &o, &o.max_train_images, &o.max_val_images).Finish();
  o.images = data::LoadImageOptions(n.Child("images"));
  if (o.images.max_roll_deg > 0 || o.images.max_pitch_deg > 0)
    n.Child("images").Fail("max_roll_deg", "LASER trains without roll / pitch augmentation");
  const ConfigNode m = n.Child("model");
  RenderOptions& r = o.model.render;
  o.model.descriptor_dim = m.GetInt("descriptor_dim", o.model.descriptor_dim, 4, 4096);
  r.angle_codes = m.GetInt("angle_codes", r.angle_codes, 2, 1024);
  r.distance_codes = m.GetInt("distance_codes", r.distance_codes, 2, 1024);
  r.max_distance_m = m.GetDouble("max_distance_m", r.max_distance_m, 0.1, 1000.0);
  r.ring_bins = m.GetInt("ring_bins", r.ring_bins, 4, 4096);
  r.render_bins = m.GetInt("render_bins", r.render_bins, 4, 65536);
  if (r.render_bins % r.ring_bins != 0)
    m.Fail("render_bins", fmt::format("must be a multiple of ring_bins ({})", r.ring_bins));
  const ConfigNode t = m.Child("trunk");
  o.model.trunk_depth = t.GetInt("depth", o.model.trunk_depth, 18, 50);
  if (o.model.trunk_depth != 18 && o.model.trunk_depth != 34 && o.model.trunk_depth != 50)
    t.Fail("depth", "must be 18, 34 or 50");
  o.model.trunk_last_layer = t.GetInt("last_layer", o.model.trunk_last_layer, 1, 4);
  t.Finish();
  o.model.point_width = m.GetInt("point_width", o.model.point_width, 8, 8192);
  const ConfigNode b = m.Child("boundary");
  o.boundary.spacing_m = b.GetDouble("spacing_m", o.boundary.spacing_m, 0.005, 10.0);
  o.boundary.normal_radius_px = b.GetInt("normal_radius_px", o.boundary.normal_radius_px, 1, 100);
  b.Finish();
  o.max_points = m.GetInt("max_points", o.max_points, 16, 1000000);
  m.Finish();
  const ConfigNode tr = n.Child("train");
  ReadEpochLoopKeys(tr, &o);
  o.floors_per_batch = tr.GetInt("floors_per_batch", o.floors_per_batch, 1, 1024);
  o.images_per_floor = tr.GetInt("images_per_floor", o.images_per_floor, 1, 1024);
  o.negatives = tr.GetInt("negatives", o.negatives, 3, 100000);
  o.refine_poses = tr.GetInt("refine_poses", o.refine_poses, 0, 100000);
  o.lr = tr.GetDouble("lr", o.lr, 0.0, 10.0);
  o.margin = tr.GetDouble("margin", o.margin, 0.0, 2.0);
  o.refine_weight = tr.GetDouble("refine_weight", o.refine_weight, 0.0, 1000.0);
  o.refine_radius_m = tr.GetDouble("refine_radius_m", o.refine_radius_m, 0.0, 100.0);
  o.refine_yaw_deg = tr.GetDouble("refine_yaw_deg", o.refine_yaw_deg, 0.0, 180.0);
  o.min_negative_distance_m =
      tr.GetDouble("min_negative_distance_m", o.min_negative_distance_m, 0.0, 100.0);
  o.rotate_floors = tr.Get<bool>("rotate_floors", o.rotate_floors);
  tr.Finish();
  const ConfigNode f = n.Child("filter");
  o.refine_iterations = f.GetInt("refine_iterations", o.refine_iterations, 0, 100);
  o.temperature = f.GetDouble("temperature", o.temperature, 1e-4, 100.0);
  o.grid_batch = f.GetInt("grid_batch", o.grid_batch, 1, 10000000);
  f.Finish();
  o.localization = eval::LoadScorerLocalizationOptions(n.Child("localization"), "LASER",
                                                       o.resolution_m_per_px, o.threads);
  n.Finish();
  return o;
}

std::string LaserLabel(const LaserRunOptions& o, int64_t steps) {
  if (!o.method.empty()) return o.method;
  return fmt::format("LASER (re-impl., no semantics; ResNet-{}, D = {}, {} its)",
                     o.model.trunk_depth, o.model.descriptor_dim, steps);
}

FloorPoints LoadFloorPoints(const geometry::Floorplan& fp, const LaserRunOptions& o) {
  std::vector<geometry::BoundaryPoint> pts = geometry::ExtractBoundaryPoints(fp, o.boundary);
  if (static_cast<int>(pts.size()) > o.max_points) {
    std::mt19937_64 rng(fp.Checksum());
    std::shuffle(pts.begin(), pts.end(), rng);
    pts.resize(static_cast<size_t>(o.max_points));
  }
  return ToTensors(pts);
}

namespace {

struct Item {
  int floor = 0;
  std::string path;
  geometry::Pose2 pose;
};

struct TrainSet {
  std::vector<FloorPoints> floors;
  std::vector<std::vector<geometry::Pose2>> pools;  // every pose of each floor
  std::vector<Item> items;
  double f_w = 0;
};

TrainSet LoadTrainSet(const LaserRunOptions& o, const std::string& split, int max_images) {
  const data::FrameSet set = data::FrameSet::Open(o.dataset, "chunks", 3, o.resolution_m_per_px);
  TrainSet s;
  s.f_w = set.camera().f_w;
  const int views = set.source_frames() + 1;
  const auto& scenes = set.split().Get(split);
  Progress progress(fmt::format("laser: {} floors", split), static_cast<int64_t>(scenes.size()));
  for (const std::string& name : scenes) {
    const data::SceneData sd = set.LoadScene(name, 0);
    const geometry::Floorplan fp =
        geometry::Floorplan::LoadPng(set.MapPath(name), o.resolution_m_per_px);
    eval::CheckPosesInside(fp, sd);
    s.floors.push_back(LoadFloorPoints(fp, o));
    s.pools.push_back(sd.poses);
    const int f = static_cast<int>(s.floors.size()) - 1;
    for (size_t i = 0; i < sd.poses.size(); ++i) {
      if (max_images > 0 && static_cast<int>(s.items.size()) >= max_images) break;
      const int k = static_cast<int>(i) / views, v = static_cast<int>(i) % views;
      s.items.push_back({f, set.ChunkImagePath(name, k, v), sd.poses[i]});
    }
    progress.Tick();
  }
  if (s.items.empty()) throw Error(fmt::format("{}: no images in split '{}'", o.dataset, split));
  return s;
}

// Batches: groups of images_per_floor images of one floor, floors_per_batch groups per batch.
std::vector<std::vector<size_t>> MakeBatches(const TrainSet& s, const LaserRunOptions& o,
                                             std::mt19937_64& rng, bool shuffle) {
  std::vector<std::vector<size_t>> by_floor(s.floors.size());
  for (size_t i = 0; i < s.items.size(); ++i) by_floor[s.items[i].floor].push_back(i);
  std::vector<std::vector<size_t>> groups;
  for (auto& f : by_floor) {
    if (shuffle) std::shuffle(f.begin(), f.end(), rng);
    for (size_t at = 0; at < f.size(); at += o.images_per_floor)
      groups.emplace_back(f.begin() + at, f.begin() + std::min(f.size(), at + o.images_per_floor));
  }
  if (shuffle) std::shuffle(groups.begin(), groups.end(), rng);
  std::vector<std::vector<size_t>> batches;
  for (size_t at = 0; at < groups.size(); at += o.floors_per_batch) {
    std::vector<size_t> b;
    for (size_t g = at; g < std::min(groups.size(), at + o.floors_per_batch); ++g)
      b.insert(b.end(), groups[g].begin(), groups[g].end());
    batches.push_back(std::move(b));
  }
  return batches;
}

struct StepLoss {
  torch::Tensor total, per_bin, averaged, refine;
  double rank1 = 0;  // fraction of images whose true pose outscores every negative
};

// One training (or validation) step: images -> rings; per floor, the codebook of its (rotated)
// points, the rings of the true poses, the negatives and the perturbed poses; the losses.
StepLoss RunStep(LaserNet& net, const LaserRunOptions& o, const TrainSet& s,
                 const std::vector<size_t>& batch, const torch::Tensor& assignment,
                 const torch::Tensor& image_valid, std::mt19937_64& rng, bool augment) {
  const int64_t B = static_cast<int64_t>(batch.size()), Q = o.negatives, R = o.refine_poses;
  std::vector<torch::Tensor> imgs;
  for (size_t i : batch) imgs.push_back(data::LoadImageTensor(s.items[i].path, o.images));
  const torch::Tensor image = net->image(torch::stack(imgs), assignment);  // [B, V, D]
  std::uniform_real_distribution<double> u(0.0, 1.0);
  // Per image, rows of (x, y, yaw) to render: the truth, Q negatives, R perturbed poses.
  std::vector<torch::Tensor> pos_d, neg_d, ref_d, pos_v, neg_v, ref_v;
  std::vector<float> targets;
  std::vector<int64_t> order;  // batch position of each rendered image, floor by floor
  std::set<int> floors;
  for (size_t i : batch) floors.insert(s.items[i].floor);
  for (int f : floors) {
    const double alpha = augment && o.rotate_floors ? u(rng) * 2 * M_PI : 0.0;
    const double ca = std::cos(alpha), sa = std::sin(alpha);
    const FloorPoints pts = alpha != 0.0 ? Rotate(s.floors[f], alpha) : s.floors[f];
    const torch::Tensor code = net->pointnet(PointFeatures(pts));
    const auto& pool = s.pools[f];
    std::uniform_int_distribution<size_t> pick(0, pool.size() - 1);
    auto rot = [&](double x, double y) { return std::pair{ca * x - sa * y, sa * x + ca * y}; };
    std::vector<float> rows;
    int64_t n_img = 0;
    for (int64_t b = 0; b < B; ++b) {
      const Item& it = s.items[batch[b]];
      if (it.floor != f) continue;
      order.push_back(b);
      ++n_img;
      const auto [tx, ty] = rot(it.pose.x_m, it.pose.y_m);
      const double tyaw = it.pose.yaw_rad + alpha;
      rows.insert(rows.end(), {float(tx), float(ty), float(tyaw)});
      for (int64_t q = 0; q < Q; ++q) {
        const int kind = static_cast<int>(q * 3 / Q);  // thirds: rotation, position, random
        double x = tx, y = ty, yaw = tyaw;
        if (kind == 0) {
          yaw = tyaw + (30.0 + u(rng) * 300.0) * kDeg;
        } else {
          for (int tries = 0; tries < 8; ++tries) {
            const geometry::Pose2& p = pool[pick(rng)];
            std::tie(x, y) = rot(p.x_m, p.y_m);
            if (std::hypot(x - tx, y - ty) >= o.min_negative_distance_m) break;
          }
          if (kind == 2) yaw = u(rng) * 2 * M_PI;
        }
        rows.insert(rows.end(), {float(x), float(y), float(yaw)});
      }
      for (int64_t r = 0; r < R; ++r) {
        const double rad = o.refine_radius_m * std::sqrt(u(rng)), phi = u(rng) * 2 * M_PI;
        const double px = tx + rad * std::cos(phi), py = ty + rad * std::sin(phi);
        const double pyaw = tyaw + (2 * u(rng) - 1) * o.refine_yaw_deg * kDeg;
        rows.insert(rows.end(), {float(px), float(py), float(pyaw)});
        // The truth in the perturbed pose's frame: what the refiner must output.
        const geometry::Pose2 rel = geometry::RelativePose({px, py, pyaw}, {tx, ty, tyaw});
        targets.insert(targets.end(), {float(rel.x_m), float(rel.y_m), float(rel.yaw_rad)});
      }
    }
    const int64_t per = 1 + Q + R;
    const torch::Tensor poses = torch::tensor(rows).view({n_img * per, 3});
    const Visibility vis = VisiblePoints(pts, poses.slice(1, 0, 2).contiguous(), o.model.render);
    Rings world = RenderRings(code, vis, o.model.render);
    world.descriptors = Unit(world.descriptors);
    const Rings view = RotateRings(world, poses.select(1, 2));
    const int64_t V = o.model.render.ring_bins, D = o.model.descriptor_dim;
    const torch::Tensor vd = view.descriptors.view({n_img, per, V, D});
    const torch::Tensor vv = view.valid.view({n_img, per, V});
    pos_d.push_back(vd.select(1, 0));
    pos_v.push_back(vv.select(1, 0));
    neg_d.push_back(vd.slice(1, 1, 1 + Q));
    neg_v.push_back(vv.slice(1, 1, 1 + Q));
    ref_d.push_back(vd.slice(1, 1 + Q, per));
    ref_v.push_back(vv.slice(1, 1 + Q, per));
  }
  // Back to batch order.
  const torch::Tensor perm = torch::tensor(order, torch::kLong);
  const torch::Tensor img = image.index_select(0, perm);
  const Rings pos{torch::cat(pos_d), torch::cat(pos_v)}, neg{torch::cat(neg_d), torch::cat(neg_v)};
  StepLoss l;
  const TripletTerms t = TripletLosses(img, image_valid, pos, neg, o.margin);
  l.per_bin = t.per_bin;
  l.averaged = t.averaged;
  l.total = t.per_bin + t.averaged;
  if (R > 0) {
    const int64_t V = o.model.render.ring_bins, D = o.model.descriptor_dim;
    const torch::Tensor rend = torch::cat(ref_d).reshape({B * R, V, D});
    const torch::Tensor rep = img.unsqueeze(1).expand({B, R, V, D}).reshape({B * R, V, D});
    const torch::Tensor pred = net->refiner(rep, image_valid, rend).view({B, R, 3});
    l.refine = RefineLoss(pred, torch::tensor(targets).view({B, R, 3}));
    l.total = l.total + o.refine_weight * l.refine;
  } else {
    l.refine = torch::zeros({});
  }
  {
    torch::NoGradGuard ng;
    const torch::Tensor sp = RingScores(
        img, image_valid, {pos.descriptors.unsqueeze(1), pos.valid.unsqueeze(1)});  // [B, 1]
    const torch::Tensor sn = RingScores(img, image_valid, neg);                     // [B, Q]
    l.rank1 = (sp.squeeze(1) > std::get<0>(sn.max(1))).to(torch::kFloat).mean().item<double>();
  }
  return l;
}

// best.pt: the weights and meta.epoch / val_loss / steps. last.pt also keeps what a resumed run
// needs to go on as an uninterrupted one (`resume`: the optimizer, the engines, the plateau).
void SaveCheckpoint(LaserNet& net, const std::string& path, int epoch, double val_loss,
                    int64_t steps, const models::TensorDict& resume = {}) {
  models::TensorDict d = resume;
  for (const auto& [k, v] : models::StateDict(*net)) d["model." + k] = v;
  d["meta.epoch"] = torch::tensor(static_cast<int64_t>(epoch));
  d["meta.val_loss"] = torch::tensor(val_loss, torch::kDouble);
  d["meta.steps"] = torch::tensor(steps);
  models::WriteTensorDict(path, d);
}

torch::Tensor Assignment(LaserNet& net, const LaserRunOptions& o, double f_w,
                         torch::Tensor* valid) {
  const int64_t w = net->image->OutputColumns(o.images.width, o.images.height);
  return ColumnAssignment(static_cast<int>(w), f_w, o.model.render.ring_bins, valid);
}

}  // namespace

int64_t LoadLaserWeights(LaserNet& net, const std::string& checkpoint) {
  if (!FileExists(checkpoint)) throw Error(fmt::format("{}: no such checkpoint", checkpoint));
  models::TensorDict d = models::ReadTensorDict(checkpoint);
  models::LoadStateDict(*net, d, "model.", /*strict=*/true, {"meta."}, checkpoint);
  const auto it = d.find("meta.steps");
  return it == d.end() ? 0 : it->second.item<int64_t>();
}

namespace {

// The validation losses: the same losses on a fixed draw of negatives, no rotation.
struct LaserValidation {
  double loss = 0, per_bin = 0, averaged = 0, refine = 0, rank1 = 0;
};
LaserValidation Validate(LaserNet& net, const LaserRunOptions& o, const TrainSet& val,
                         const torch::Tensor& assignment, const torch::Tensor& image_valid) {
  net->eval();
  torch::NoGradGuard ng;
  std::mt19937_64 val_rng(o.seed + 1);
  LaserValidation v;
  int64_t n = 0;
  for (const auto& batch : MakeBatches(val, o, val_rng, /*shuffle=*/false)) {
    const StepLoss l = RunStep(net, o, val, batch, assignment, image_valid, val_rng, false);
    const double w = static_cast<double>(batch.size());
    v.loss += w * l.total.item<double>();
    v.per_bin += w * l.per_bin.item<double>();
    v.averaged += w * l.averaged.item<double>();
    v.refine += w * l.refine.item<double>();
    v.rank1 += w * l.rank1;
    n += static_cast<int64_t>(batch.size());
  }
  const double d = static_cast<double>(n);
  return {v.loss / d, v.per_bin / d, v.averaged / d, v.refine / d, v.rank1 / d};
}

}  // namespace

RunSummary TrainLaser(const LaserRunOptions& o, const std::string& out_dir,
                      const std::string& resolved_yaml, bool resume) {
  EpochLoopOptions loop = EpochLoopOptionsOf("laser", o);
  const std::string last_path = models::BeginRunFolder(out_dir, resolved_yaml, resume, o.seed);
  const TrainSet train = LoadTrainSet(o, o.train_split, o.max_train_images);
  const TrainSet val = LoadTrainSet(o, o.val_split, o.max_val_images);
  LaserNet net(o.model);
  torch::Tensor image_valid;
  const torch::Tensor assignment = Assignment(net, o, train.f_w, &image_valid);
  spdlog::info(
      "laser train: {} training images on {} floors, {} validation images; {} ring bins, {} in "
      "the {:.0f} deg field of view; {} negatives, {} refinement poses per image",
      train.items.size(), train.floors.size(), val.items.size(), o.model.render.ring_bins,
      image_valid.sum().item<int64_t>(), 2 * std::atan(0.5 / train.f_w) / kDeg, o.negatives,
      o.refine_poses);
  torch::optim::Adam opt(net->parameters(), torch::optim::AdamOptions(o.lr));
  const RunLog log(
      out_dir + "/metrics",
      {"epoch", "steps", "train_loss", "val_loss", "val_triplet_bin", "val_triplet_avg",
       "val_refine", "val_rank1", "train_seconds", "train_images_per_second", "seconds"},
      resume ? RunLog::Mode::kResume : RunLog::Mode::kFresh);
  std::mt19937_64 rng(o.seed);
  RunRecord record;
  int64_t total_steps = 0;
  double last_val_rank1 = 0;
  if (resume) {
    const models::TensorDict d = models::ReadTensorDict(last_path);
    auto need = [&](const char* key) -> const torch::Tensor& {
      return models::NeedKey(d, key, last_path);
    };
    models::LoadStateDict(*net, d, "model.", /*strict=*/true, {"meta."}, last_path);
    record = models::RestoreRunRecord(d, last_path, opt);
    models::SetEngineState(rng, models::TensorBytes(need("meta.rng")));
    total_steps = need("meta.steps").item<int64_t>();
    last_val_rank1 = need("meta.val_rank1").item<double>();
    spdlog::info("laser train: resuming {} after epoch {}", out_dir, record.plateau.epochs);
  }
  EpochHooks hooks;
  hooks.run = [&](int epoch) {
    const auto batches = MakeBatches(train, o, rng, /*shuffle=*/true);
    net->train();
    const auto t_epoch = Clock::now();
    double loss_sum = 0;
    int steps = 0;
    EpochOutcome e;
    for (const auto& batch : batches) {
      opt.zero_grad();
      const StepLoss l = RunStep(net, o, train, batch, assignment, image_valid, rng, true);
      l.total.backward();
      opt.step();
      loss_sum += l.total.item<double>();
      ++steps;
      ++total_steps;
      e.items += static_cast<double>(batch.size());
      if (steps % o.log_every == 0 || steps == static_cast<int>(batches.size()))
        spdlog::info(
            "laser epoch {} of {} step {}/{} loss {:.4f} (bins {:.4f}, mean {:.4f}, refine "
            "{:.4f}); rank-1 {:.2f}",
            epoch, o.epochs, steps, batches.size(), l.total.item<double>(),
            l.per_bin.item<double>(), l.averaged.item<double>(), l.refine.item<double>(), l.rank1);
    }
    e.train_seconds = SecondsSince(t_epoch);
    const LaserValidation v = Validate(net, o, val, assignment, image_valid);
    last_val_rank1 = v.rank1;
    e.train_loss = loss_sum / std::max(steps, 1);
    e.val_loss = v.loss;
    e.row = {{"epoch", epoch},  // from 0, as floc train and best_epoch
             {"steps", total_steps},
             {"train_loss", e.train_loss},
             {"val_loss", v.loss},
             {"val_triplet_bin", v.per_bin},
             {"val_triplet_avg", v.averaged},
             {"val_refine", v.refine},
             {"val_rank1", v.rank1},
             {"train_seconds", e.train_seconds},
             {"train_images_per_second", static_cast<double>(train.items.size()) / e.train_seconds},
             {"seconds", record.seconds + SecondsSince(loop.started)}};
    e.text = fmt::format("train loss {:.4f}, val loss {:.4f}, val rank-1 {:.3f}", e.train_loss,
                         v.loss, v.rank1);
    return e;
  };
  hooks.save = [&](int epoch, bool improved, const RunRecord& r) {
    if (improved) SaveCheckpoint(net, out_dir + "/best.pt", epoch, r.last_val_loss, total_steps);
    models::TensorDict resume_state = {
        {"meta.rng", models::BytesTensor(models::EngineState(rng))},
        {"meta.val_rank1", torch::tensor(last_val_rank1, torch::kDouble)}};
    models::PutRunRecord(r, opt, &resume_state);
    SaveCheckpoint(net, last_path, epoch, r.last_val_loss, total_steps, resume_state);
  };
  RunSummary s = RunEpochs(loop, record, hooks, &log);
  s.extra["steps"] = total_steps;
  s.extra["last_val_rank1"] = last_val_rank1;
  return s;
}

SceneRings RenderScene(LaserNet& net, const LaserRunOptions& o, const eval::SceneMaps& maps) {
  const auto t0 = Clock::now();
  torch::NoGradGuard ng;
  SceneRings s;
  s.points = LoadFloorPoints(maps.floorplan, o);
  s.codebook = net->pointnet(PointFeatures(s.points));
  const geometry::Desdf& d = maps.desdf;
  const geometry::Floorplan& fp = maps.floorplan;
  s.rows = d.rows;
  s.cols = d.cols;
  std::vector<float> xy;
  xy.reserve(static_cast<size_t>(d.rows) * d.cols * 2);
  for (int r = 0; r < d.rows; ++r)
    for (int c = 0; c < d.cols; ++c)
      xy.insert(xy.end(), {static_cast<float>(fp.ColToWorld(d.CellXToCol(c))),
                           static_cast<float>(fp.RowToWorld(d.CellYToRow(r)))});
  const torch::Tensor pos = torch::tensor(xy).view({-1, 2});
  std::vector<torch::Tensor> desc, valid;
  for (int64_t at = 0; at < pos.size(0); at += o.grid_batch) {
    const torch::Tensor p = pos.slice(0, at, std::min<int64_t>(pos.size(0), at + o.grid_batch));
    const Rings w =
        RenderRings(s.codebook, VisiblePoints(s.points, p, o.model.render), o.model.render);
    desc.push_back(Unit(w.descriptors));
    valid.push_back(w.valid);
  }
  s.grid = {torch::cat(desc), torch::cat(valid)};
  s.cross = (s.grid.descriptors * s.grid.descriptors.roll(-1, 1)).sum(-1);
  s.seconds = SecondsSince(t0);
  return s;
}

ImageRing EncodeImage(LaserNet& net, const LaserRunOptions& o, const std::string& path,
                      double f_w) {
  torch::NoGradGuard ng;
  ImageRing r;
  const torch::Tensor a = Assignment(net, o, f_w, &r.valid);
  const torch::Tensor img = data::LoadImageTensor(path, o.images).unsqueeze(0);
  r.ring = Unit(net->image(img, a)[0]);  // [V, D]
  return r;
}

torch::Tensor ScoreGrid(const SceneRings& s, const ImageRing& image, int O) {
  torch::NoGradGuard ng;
  const int64_t V = image.ring.size(0);
  const torch::Tensor bins = torch::nonzero(image.valid).flatten();  // image bins in the FOV
  const int64_t K = bins.size(0);
  FLOC_CHECK(K > 0, "an image ring with no bin in the field of view");
  // Dot products of every grid bin with every image bin in view: [M, V, K] (one BLAS product).
  const torch::Tensor a = image.ring.index_select(0, bins);  // [K, D]
  const torch::Tensor P = s.grid.descriptors.matmul(a.t()).contiguous();
  const int64_t M = P.size(0);
  // View bin k at yaw 2 pi o / O reads world bin k + o V / O: b0 and the weight w of b0 + 1,
  // per (o, k).
  const torch::Tensor o = torch::arange(O, torch::kFloat).unsqueeze(1);  // [O, 1]
  const torch::Tensor b = bins.to(torch::kFloat).unsqueeze(0) + o * (static_cast<double>(V) / O);
  const torch::Tensor b0f = torch::floor(b);
  const torch::Tensor w = (b - b0f).flatten().contiguous();  // [O K]
  const torch::Tensor b0 = torch::remainder(b0f.to(torch::kLong), V).flatten().contiguous();
  const torch::Tensor valid = s.grid.valid.to(torch::kBool).contiguous();  // [M, V]
  const torch::Tensor cross = s.cross.to(torch::kFloat).contiguous();      // [M, V]
  torch::Tensor out = torch::empty({M, O}, torch::kFloat);
  const float* pp = P.data_ptr<float>();
  const float* wp = w.data_ptr<float>();
  const int64_t* b0p = b0.data_ptr<int64_t>();
  const bool* vp = valid.data_ptr<bool>();
  const float* xp = cross.data_ptr<float>();
  float* op = out.data_ptr<float>();
  // Written by hand (no library op fuses this gather): as ~20 tensor ops, each streamed an
  // [M, O K] temporary through memory; this loop makes one pass over P per cell, on the intra-op
  // threads. The score is the cosine of the interpolated world bin (1 - w) u0 + w u1, whose
  // squared norm is (1 - w)^2 n0 + w^2 n1 + 2 w (1 - w) u0 . u1, averaged over the image bins
  // whose two world neighbours are valid (or carry no weight).
  at::parallel_for(0, M, 64, [&](int64_t m0, int64_t m1) {
    for (int64_t m = m0; m < m1; ++m) {
      const float* pm = pp + m * V * K;
      const bool* vm = vp + m * V;
      const float* xm = xp + m * V;
      for (int64_t oi = 0; oi < O; ++oi) {
        float sum = 0.0f, count = 0.0f;
        for (int64_t k = 0; k < K; ++k) {
          const int64_t j = oi * K + k;
          const int64_t i0 = b0p[j], i1 = i0 + 1 == V ? 0 : i0 + 1;
          const float wt = wp[j];
          const bool v0 = vm[i0], v1 = vm[i1];
          if (!((v0 || wt > 1 - 1e-6f) && (v1 || wt < 1e-6f))) continue;
          const float n0 = v0 ? 1.0f : 0.0f, n1 = v1 ? 1.0f : 0.0f;
          const float den = std::sqrt(
              std::max((1 - wt) * (1 - wt) * n0 + wt * wt * n1 + 2 * wt * (1 - wt) * xm[i0], 0.0f));
          const float num = (1 - wt) * pm[i0 * K + k] + wt * pm[i1 * K + k];
          sum += num / std::max(den, 1e-8f);
          count += 1.0f;
        }
        op[m * O + oi] = sum / std::max(count, 1.0f);
      }
    }
  });
  return out;
}

torch::Tensor Refine(LaserNet& net, const LaserRunOptions& o, const SceneRings& s,
                     const ImageRing& image, torch::Tensor pose, int iterations) {
  torch::NoGradGuard ng;
  for (int i = 0; i < iterations; ++i) {
    const torch::Tensor p = pose.view({1, 3});
    Rings w = RenderRings(s.codebook,
                          VisiblePoints(s.points, p.slice(1, 0, 2).contiguous(), o.model.render),
                          o.model.render);
    w.descriptors = Unit(w.descriptors);
    const Rings view = RotateRings(w, p.select(1, 2));
    const torch::Tensor delta =
        net->refiner(image.ring.unsqueeze(0), image.valid, view.descriptors);
    pose = ApplyCorrection(p, delta)[0];
  }
  return pose;
}

LaserLocalizer::LaserLocalizer(LaserNet net, const LaserRunOptions& o, double f_w)
    : net_(std::move(net)), o_(o), f_w_(f_w) {
  net_->eval();
}

void LaserLocalizer::UseScene(const eval::SceneMaps& maps) {
  maps_ = &maps;
  scene_ = RenderScene(net_, o_, maps);
  render_s_ += scene_.seconds;
  ++scenes_;
}

filters::CellPose LaserLocalizer::Observe(const eval::ObservedFrame& frame) {
  FLOC_CHECK(maps_ != nullptr, "LaserLocalizer::UseScene first");
  const auto t0 = Clock::now();
  const geometry::Desdf& d = maps_->desdf;
  const geometry::Floorplan& fp = maps_->floorplan;
  const ImageRing img = EncodeImage(net_, o_, frame.image_path, f_w_);
  const torch::Tensor sc = ScoreGrid(scene_, img, d.orientations);  // [M, O]
  const int64_t best = sc.flatten().argmax().item<int64_t>();
  const int64_t cell = best / d.orientations, ori = best % d.orientations;
  const int r = static_cast<int>(cell / d.cols), c = static_cast<int>(cell % d.cols);
  torch::Tensor pose = torch::tensor({static_cast<float>(fp.ColToWorld(d.CellXToCol(c))),
                                      static_cast<float>(fp.RowToWorld(d.CellYToRow(r))),
                                      static_cast<float>(2 * M_PI * ori / d.orientations)});
  pose = Refine(net_, o_, scene_, img, pose, o_.refine_iterations);
  filters::CellPose out;
  out.x_cell = d.ColToCellX(fp.WorldToCol(pose[0].item<double>()));
  out.y_cell = d.RowToCellY(fp.WorldToRow(pose[1].item<double>()));
  out.yaw_rad = pose[2].item<double>();
  out.score = sc.flatten()[best].item<float>();
  ms_ += SecondsSince(t0) * 1e3;
  ++frames_;
  return out;
}

std::map<std::string, double> LaserLocalizer::Stats() const {
  return {{"laser_ms_per_frame", frames_ ? ms_ / frames_ : 0.0},
          {"laser_render_s_per_floor", scenes_ ? render_s_ / scenes_ : 0.0}};
}

LaserVolumes::LaserVolumes(LaserNet net, const LaserRunOptions& o, const data::FrameSet& set)
    : net_(std::move(net)), o_(o), set_(set) {
  net_->eval();
}

void LaserVolumes::operator()(const eval::SceneMaps& maps, const data::SceneData& scene,
                              size_t index, filters::LikelihoodVolume* out) {
  auto it = scenes_.find(scene.name);
  if (it == scenes_.end()) it = scenes_.emplace(scene.name, RenderScene(net_, o_, maps)).first;
  const geometry::Desdf& d = maps.desdf;
  const ImageRing img = EncodeImage(
      net_, o_, set_.StepImagePath(scene.name, static_cast<int>(index)), set_.camera().f_w);
  const torch::Tensor sc = ScoreGrid(it->second, img, d.orientations);  // [M, O]
  const torch::Tensor prob = torch::exp((sc - sc.max()) / o_.temperature).contiguous();
  const auto [p2, am] = prob.max(1);
  out->rows = d.rows;
  out->cols = d.cols;
  out->orientations = d.orientations;
  out->prob.assign(prob.data_ptr<float>(), prob.data_ptr<float>() + prob.numel());
  const torch::Tensor p2c = p2.contiguous();
  out->prob_2d.assign(p2c.data_ptr<float>(), p2c.data_ptr<float>() + p2c.numel());
  const torch::Tensor amc = am.to(torch::kInt).contiguous();
  out->argmax_o.assign(amc.data_ptr<int32_t>(), amc.data_ptr<int32_t>() + amc.numel());
}

}  // namespace floc::baselines::laser
