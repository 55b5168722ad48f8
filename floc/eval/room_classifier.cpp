#include "floc/eval/room_classifier.h"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/data/rooms.h"
#include "floc/eval/frame_localizer.h"
#include "floc/geometry/floorplan.h"
#include "floc/models/state_dict.h"
#include "pretrain/clustering.h"
#include "pretrain/constraints.h"

namespace floc::eval {
namespace {

constexpr const char* kWeightsFile = "classifier.pt";
constexpr const char* kTableFile = "classifier.yaml";
constexpr int64_t kEmbedBatch = 64;

// An [N, C] float tensor as a row-major Eigen matrix (the clustering is Eigen, torch-free).
pretrain::Embeddings ToEigen(const torch::Tensor& t) {
  const torch::Tensor c = t.contiguous().to(torch::kFloat32);
  pretrain::Embeddings e(c.size(0), c.size(1));
  std::copy(c.data_ptr<float>(), c.data_ptr<float>() + c.numel(), e.data());
  return e;
}

}  // namespace

RoomClassifierOptions LoadRoomClassifierOptions(const ConfigNode& n) {
  RoomClassifierOptions o;
  o.kind = n.GetChoice("kind", o.kind, {"linear", "clusters"});
  o.width = n.GetInt("width", o.width, 8, 4096);
  o.height = n.GetInt("height", o.height, 8, 4096);
  o.steps = n.GetInt("steps", o.steps, 1, 1000000);
  o.lr = n.GetDouble("lr", o.lr, 1e-6, 10.0);
  o.weight_decay = n.GetDouble("weight_decay", o.weight_decay, 0.0, 10.0);
  o.k = n.GetInt("k", o.k, 1, 1000);
  o.min_similarity = n.GetDouble("min_similarity", o.min_similarity, -1.0, 1.0);
  o.trials = n.GetInt("trials", o.trials, 1, 100);
  o.min_cluster_size = n.GetInt("min_cluster_size", o.min_cluster_size, 1, 1000000);
  o.tau = n.GetDouble("tau", o.tau, 1e-4, 10.0);
  o.seed = static_cast<uint64_t>(n.GetInt("seed", 0, 0, 1 << 30));
  n.Finish();
  return o;
}

LabelledFrames ReadLabelledFrames(const data::FrameSet& set, const std::string& split,
                                  const data::ImageOptions& images,
                                  const std::vector<std::string>& known_types) {
  LabelledFrames out;
  out.types = known_types;
  out.images = images;
  auto type_index = [&out](const std::string& name) {
    const auto it = std::find(out.types.begin(), out.types.end(), name);
    if (it != out.types.end()) return static_cast<int64_t>(it - out.types.begin());
    out.types.push_back(name);
    return static_cast<int64_t>(out.types.size() - 1);
  };
  const bool trajectory = set.layout() == data::SetLayout::kTrajectory;
  const int views = set.layout() == data::SetLayout::kFrames ? 1 : set.source_frames() + 1;
  for (const std::string& scene : set.split().Get(split)) {
    const data::SceneData d = set.LoadScene(scene, 0);
    const auto fp = geometry::Floorplan::LoadPng(set.MapPath(scene), set.resolution_m_per_px());
    const data::RoomRaster rooms =
        data::LoadRoomRaster(set.SceneDir(scene), fp.rows(), fp.cols(), fp.resolution_m_per_px());
    for (const auto& [id, name] : rooms.names) type_index(name);
    for (size_t i = 0; i < d.poses.size(); ++i) {
      const int id = RoomIdAt(rooms, fp, d.poses[i]);
      if (id == 0) continue;  // a door opening or a wall pixel: no label
      const int chunk = static_cast<int>(i) / views, view = static_cast<int>(i) % views;
      const std::string path = trajectory ? set.StepImagePath(scene, static_cast<int>(i))
                                          : set.ChunkImagePath(scene, chunk, view);
      if (!FileExists(path)) throw Error(fmt::format("{}: image not found", path));
      out.paths.push_back(path);
      out.labels.push_back(type_index(rooms.names.at(id)));
    }
  }
  if (out.paths.empty())
    throw Error(fmt::format("{}: no labelled frames in split {}", set.dir(), split));
  return out;
}

torch::Tensor LabelledFrames::Images(size_t begin, size_t end) const {
  std::vector<torch::Tensor> imgs;
  for (size_t i = begin; i < end; ++i) imgs.push_back(data::LoadImageTensor(paths[i], images));
  return torch::stack(imgs);
}

torch::Tensor RoomClassifier::Features(const torch::Tensor& images) {
  torch::NoGradGuard no_grad;
  trunk_->eval();
  std::vector<torch::Tensor> parts;
  for (int64_t b = 0; b < images.size(0); b += kEmbedBatch) {
    torch::Tensor x = images.slice(0, b, std::min(images.size(0), b + kEmbedBatch));
    if (x.size(2) != options_.height || x.size(3) != options_.width)
      x = torch::adaptive_avg_pool2d(x, {options_.height, options_.width});
    torch::Tensor f = trunk_->forward(x).mean({2, 3});
    if (options_.kind == "clusters") f = torch::nn::functional::normalize(f, {});
    parts.push_back(f);
  }
  return torch::cat(parts);
}

torch::Tensor RoomClassifier::Features(const LabelledFrames& frames) {
  std::vector<torch::Tensor> parts;
  const size_t batch = static_cast<size_t>(kEmbedBatch);
  for (size_t b = 0; b < frames.size(); b += batch)
    parts.push_back(Features(frames.Images(b, std::min(frames.size(), b + batch))));
  return torch::cat(parts);
}

RoomClassifier RoomClassifier::Fit(models::ResNet trunk, const models::ResNetOptions& trunk_options,
                                   const RoomClassifierOptions& options,
                                   const LabelledFrames& train) {
  RoomClassifier c;
  c.options_ = options;
  c.trunk_options_ = trunk_options;
  c.trunk_ = std::move(trunk);
  c.types_ = train.types;
  const int64_t T = static_cast<int64_t>(c.types_.size());
  torch::manual_seed(options.seed);
  const torch::Tensor f = c.Features(train);
  const torch::Tensor y = torch::tensor(train.labels, torch::kInt64);
  if (options.kind == "linear") {
    c.mean_ = f.mean(0);
    c.std_ = f.std(0).clamp_min(1e-6);
    const torch::Tensor x = (f - c.mean_) / c.std_;
    torch::Tensor w = torch::zeros({T, f.size(1)}, torch::requires_grad());
    torch::Tensor b = torch::zeros({T}, torch::requires_grad());
    torch::optim::Adam opt({w, b}, torch::optim::AdamOptions(options.lr));
    for (int s = 0; s < options.steps; ++s) {
      opt.zero_grad();
      const torch::Tensor loss =
          torch::nn::functional::cross_entropy(torch::addmm(b, x, w.t()), y) +
          options.weight_decay * w.pow(2).sum();
      loss.backward();
      opt.step();
    }
    c.weight_ = w.detach();
    c.bias_ = b.detach();
    return c;
  }
  // clusters: the pre-training's kNN graph (plain cosine: no episode constraints here) and
  // InfoMap; outliers and clusters alike take no label into account.
  const pretrain::Embeddings e = ToEigen(f);
  pretrain::KnnOptions knn;
  knn.k = options.k;
  knn.min_similarity = static_cast<float>(options.min_similarity);
  const std::vector<pretrain::ImageMeta> meta(static_cast<size_t>(e.rows()));
  const pretrain::Clustering cl = pretrain::InfoMapClusters(
      pretrain::RefinedKnn(e, meta, knn), {options.trials, options.min_cluster_size, options.seed});
  if (cl.clusters == 0)
    throw Error(fmt::format("room classifier: InfoMap found no cluster of at least {} frames",
                            options.min_cluster_size));
  const pretrain::Embeddings cen = pretrain::Centroids(e, cl);
  c.centroids_ =
      torch::from_blob(const_cast<float*>(cen.data()), {cen.rows(), cen.cols()}, torch::kFloat32)
          .clone();
  // Each cluster's type histogram from its members' map labels, add-one smoothed.
  torch::Tensor h = torch::ones({cl.clusters, T});
  auto acc = h.accessor<float, 2>();
  for (size_t i = 0; i < cl.labels.size(); ++i) {
    if (cl.labels[i] >= 0) acc[cl.labels[i]][train.labels[i]] += 1.0f;
  }
  c.cluster_types_ = h / h.sum(1, true);
  return c;
}

torch::Tensor RoomClassifier::Predict(const torch::Tensor& images) {
  return Probabilities(Features(images));
}

torch::Tensor RoomClassifier::Predict(const LabelledFrames& frames) {
  return Probabilities(Features(frames));
}

torch::Tensor RoomClassifier::Probabilities(const torch::Tensor& f) const {
  torch::NoGradGuard no_grad;
  if (options_.kind == "linear") {
    return torch::softmax(torch::addmm(bias_, (f - mean_) / std_, weight_.t()), 1);
  }
  const torch::Tensor a = torch::softmax(f.matmul(centroids_.t()) / options_.tau, 1);
  return a.matmul(cluster_types_);
}

void RoomClassifier::Save(const std::string& dir) const {
  std::filesystem::create_directories(dir);
  models::TensorDict d;
  for (const auto& [k, v] : models::StateDict(*trunk_)) d["trunk." + k] = v;
  if (options_.kind == "linear") {
    d["head.mean"] = mean_;
    d["head.std"] = std_;
    d["head.weight"] = weight_;
    d["head.bias"] = bias_;
  } else {
    d["head.centroids"] = centroids_;
    d["head.cluster_types"] = cluster_types_;
  }
  models::WriteTensorDict(dir + "/" + kWeightsFile, d);
  YAML::Emitter y;
  y << YAML::BeginMap;
  y << YAML::Key << "kind" << YAML::Value << options_.kind;
  y << YAML::Key << "width" << YAML::Value << options_.width;
  y << YAML::Key << "height" << YAML::Value << options_.height;
  y << YAML::Key << "tau" << YAML::Value << options_.tau;
  y << YAML::Key << "trunk" << YAML::Value << YAML::Flow << YAML::BeginMap;
  y << YAML::Key << "depth" << YAML::Value << trunk_options_.depth;
  y << YAML::Key << "last_layer" << YAML::Value << trunk_options_.last_layer;
  y << YAML::Key << "dilate" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (bool b : trunk_options_.dilate) y << b;
  y << YAML::EndSeq << YAML::EndMap;
  y << YAML::Key << "types" << YAML::Value << YAML::Flow << types_;
  y << YAML::EndMap;
  WriteFileAtomic(
      dir + "/" + kTableFile,
      std::string("# A room-type classifier of floc (floc room-classifier).\n") + y.c_str() + "\n");
}

RoomClassifier RoomClassifier::Load(const std::string& dir) {
  const std::string table = dir + "/" + kTableFile;
  if (!FileExists(table)) {
    throw Error(fmt::format("{}: not a room classifier (no {}; floc room-classifier writes it)",
                            dir, kTableFile));
  }
  const ConfigNode n = ConfigNode::LoadFile(table);
  RoomClassifier c;
  c.options_.kind = n.GetChoice("kind", "linear", {"linear", "clusters"});
  c.options_.width = n.GetInt("width", 160, 8, 4096);
  c.options_.height = n.GetInt("height", 120, 8, 4096);
  c.options_.tau = n.GetDouble("tau", 0.05, 1e-4, 10.0);
  const ConfigNode t = n.Child("trunk");
  c.trunk_options_.depth = t.GetInt("depth", 18, 18, 50);
  if (c.trunk_options_.depth != 18 && c.trunk_options_.depth != 34 && c.trunk_options_.depth != 50)
    t.Fail("depth", "must be 18, 34 or 50");
  c.trunk_options_.last_layer = t.GetInt("last_layer", 4, 1, 4);
  const auto dilate = t.Get<std::vector<bool>>("dilate", {false, false, false});
  if (dilate.size() != 3) t.Fail("dilate", "must list 3 booleans (layer2..layer4)");
  std::copy(dilate.begin(), dilate.end(), c.trunk_options_.dilate.begin());
  t.Finish();
  c.types_ = n.Require<std::vector<std::string>>("types");
  if (c.types_.empty()) n.Fail("types", "must name at least one room type");
  n.Finish();
  c.trunk_ = models::ResNet(c.trunk_options_);
  const models::TensorDict d = models::ReadTensorDict(dir + "/" + kWeightsFile);
  models::LoadStateDict(*c.trunk_, d, "trunk.", /*strict=*/true, {}, dir + "/" + kWeightsFile);
  auto head = [&](const std::string& key) {
    const auto it = d.find("head." + key);
    if (it == d.end()) throw Error(fmt::format("{}/{}: no tensor head.{}", dir, kWeightsFile, key));
    return it->second;
  };
  const int64_t T = static_cast<int64_t>(c.types_.size());
  if (c.options_.kind == "linear") {
    c.mean_ = head("mean");
    c.std_ = head("std");
    c.weight_ = head("weight");
    c.bias_ = head("bias");
    if (c.weight_.size(0) != T)
      throw Error(fmt::format("{}: the head has {} outputs, the table {} types", dir,
                              c.weight_.size(0), T));
  } else {
    c.centroids_ = head("centroids");
    c.cluster_types_ = head("cluster_types");
    if (c.cluster_types_.size(1) != T)
      throw Error(fmt::format("{}: the cluster table has {} types, the table {}", dir,
                              c.cluster_types_.size(1), T));
  }
  c.trunk_->eval();
  return c;
}

RoomClassifierScore ScoreRoomClassifier(const torch::Tensor& probs,
                                        const std::vector<int64_t>& labels, int types) {
  RoomClassifierScore s;
  s.n = static_cast<int>(labels.size());
  s.confusion.assign(static_cast<size_t>(types), std::vector<int>(static_cast<size_t>(types), 0));
  const torch::Tensor pred = probs.argmax(1).contiguous();
  const int64_t* p = pred.data_ptr<int64_t>();
  int right = 0;
  for (size_t i = 0; i < labels.size(); ++i) {
    ++s.confusion[static_cast<size_t>(labels[i])][static_cast<size_t>(p[i])];
    right += p[i] == labels[i];
  }
  s.accuracy = s.n ? static_cast<double>(right) / s.n : 0.0;
  return s;
}

}  // namespace floc::eval
