// The torch parts of the pre-training: the losses against hand computations, balanced pair
// sampling, gradients reaching the encoder, the encoder's transfer into the observation
// models (and the error for one that does not fit), and a tiny end-to-end run.
// LibTorch pulls in glog, whose CHECK macro would shadow Catch's: Catch comes last.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "floc/core/config.h"
#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/json_file.h"
#include "floc/core/provenance.h"
#include "floc/geometry/floorplan.h"
#include "floc/models/observation_model.h"
#include "floc/models/resnet.h"
#include "floc/models/state_dict.h"
#include "pretrain/methods/crl.h"
#include "pretrain/methods/ecl.h"
#include "pretrain/methods/ego2map.h"
#include "pretrain/methods/pri3d.h"
#include "pretrain/methods/room_style.h"
#include "pretrain/methods/spa.h"
#include "pretrain/networks.h"
#include "pretrain/pretrainer.h"
#include "tests/testing.h"
#include "tests/train_set.h"
#undef CHECK
#include <catch2/catch.hpp>

using Catch::Matchers::Contains;
using namespace floc;
using namespace floc::pretrain;

namespace {

// Two training scenes with navigation episodes (6 positions x 4 headings at 48 x 48), written
// once per test binary run; the tests only read it.
const std::string& EpisodeData() {
  static const std::string root = testing::WriteSynthSet(
      "pretrain_data",
      "seed: 2\nscenes: {train: 2, val: 1, test: 0}\nlayout: {min_rooms: 4, max_rooms: 5}\n"
      "synth_f: {chunks_per_scene: 1}\nsynth_g: {chunks_per_scene: 0}\nsynth_t: {frames: 20, "
      "splits: []}\nsynth_s3d: {enabled: false}\nepisodes: {per_scene: 6, headings: 4, camera: "
      "{width: 48, height: 48, fov_deg: 90}}\ntargets: true\n");
  return root;
}

}  // namespace

TEST_CASE("cluster contrastive loss equals a hand computation") {
  const torch::Tensor f = torch::tensor({{1.0f, 0.0f}, {0.6f, 0.8f}});
  const torch::Tensor memory = torch::tensor({{1.0f, 0.0f}, {0.0f, 1.0f}, {-1.0f, 0.0f}});
  const torch::Tensor labels = torch::tensor({0L, 1L});
  const double tau = 0.5;
  // Sample 0: logits (2, 0, -2), label 0. Sample 1: logits (1.2, 1.6, -1.2), label 1.
  auto nll = [](std::vector<double> z, int y) {
    double s = 0;
    for (double v : z) s += std::exp(v);
    return -(z[y] - std::log(s));
  };
  const double expect = 0.5 * (nll({2, 0, -2}, 0) + nll({1.2, 1.6, -1.2}, 1));
  CHECK(ClusterContrastLoss(f, labels, memory, tau).item<double>() == Approx(expect).epsilon(1e-6));
}

TEST_CASE("centroid memory: momentum update of the clusters in the batch only") {
  torch::Tensor memory = torch::tensor({{1.0f, 0.0f}, {0.0f, 1.0f}});
  const torch::Tensor f = torch::tensor({{0.0f, 1.0f}, {0.0f, 1.0f}});
  UpdateMemory(memory, f, torch::tensor({0L, 0L}), 0.5);
  const float s = 1.0f / std::sqrt(2.0f);
  CHECK(memory[0][0].item<float>() == Approx(s));
  CHECK(memory[0][1].item<float>() == Approx(s));
  CHECK(memory[1][1].item<float>() == Approx(1.0f));  // untouched
}

TEST_CASE("style network pairs are balanced") {
  std::mt19937_64 rng(4);
  const std::vector<int> labels = {0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3};
  const PairSample p = SampleBalancedPairs(labels, 64, rng);
  REQUIRE(p.target.size() == 48);  // 24 same-label pairs exist; as many different-label ones
  CHECK(p.positives() == 24);
  for (size_t k = 0; k < p.a.size(); ++k)
    CHECK((labels[p.a[k]] == labels[p.b[k]]) == (p.target[k] > 0.5f));
  const PairSample small = SampleBalancedPairs(labels, 10, rng);
  CHECK(small.target.size() == 10);
  CHECK(small.positives() == 5);
  CHECK(SampleBalancedPairs({1, 1, 1}, 10, rng).target.empty());  // no negatives: no pairs
}

TEST_CASE("NT-Xent equals a hand computation") {
  const torch::Tensor z1 = torch::tensor({{1.0f, 0.0f}, {0.0f, 1.0f}});
  const torch::Tensor z2 = torch::tensor({{1.0f, 0.0f}, {1.0f, 0.0f}});
  const double tau = 1.0;
  // z = [e1, e2, e1, e1]; row 0 positive is 2: sims to (1, 2, 3) = (0, 1, 1).
  auto nll = [](std::vector<double> z, int y) {
    double s = 0;
    for (double v : z) s += std::exp(v);
    return -(z[y] - std::log(s));
  };
  const double l0 = nll({0, 1, 1}, 1), l1 = nll({0, 0, 0}, 2), l2 = nll({1, 0, 1}, 0),
               l3 = nll({1, 0, 1}, 1);
  CHECK(NtXentLoss(z1, z2, tau).item<double>() == Approx((l0 + l1 + l2 + l3) / 4).epsilon(1e-6));
}

TEST_CASE("image-depth InfoNCE equals a hand computation") {
  const torch::Tensor a = torch::tensor({{2.0f, 0.0f}, {0.0f, 1.0f}});  // normalized: e1, e2
  const torch::Tensor b =
      torch::tensor({{1.0f, 1.0f}, {0.0f, 3.0f}});  // normalized: (1,1)/sqrt2, e2
  const double tau = 0.5, r = 1 / std::sqrt(2.0);
  // logits = a b^T / tau = [[r, 0], [r, 1]] / tau; targets the diagonal.
  auto nll = [](std::vector<double> z, int y) {
    double s = 0;
    for (double v : z) s += std::exp(v);
    return -(z[y] - std::log(s));
  };
  const double rows = (nll({r / tau, 0}, 0) + nll({r / tau, 1 / tau}, 1)) / 2;
  const double cols = (nll({r / tau, r / tau}, 0) + nll({0, 1 / tau}, 1)) / 2;
  CHECK(AlignInfoNceLoss(a, b, tau).item<double>() == Approx((rows + cols) / 2).epsilon(1e-6));
}

TEST_CASE("column profiles follow the crop and flip of their images (fast = plain)") {
  const int64_t B = 5, C = 9;
  torch::manual_seed(4);
  const torch::Tensor d = torch::rand({B, C}) + 0.5;
  std::vector<float> th = {1,     0, 0,    0, 1,    0, -1,   0,     0,     0,
                           1,     0, 0.6f, 0, 0.3f, 0, 0.6f, -0.1f, -0.7f, 0,
                           -0.2f, 0, 0.7f, 0, 0.5f, 0, 0.9f, 0,     0.5f,  0};
  const torch::Tensor theta = torch::from_blob(th.data(), {B, 2, 3}).clone();
  const torch::Tensor fast = ResampleColumns(d, theta);
  CHECK(torch::allclose(fast[0], d[0]));            // identity
  CHECK(torch::allclose(fast[1], d[1].flip({0})));  // flip reverses the columns
  for (int64_t b = 0; b < B; ++b) {
    for (int64_t j = 0; j < C; ++j) {
      // Plain: input x in [-1, 1] -> continuous column u = ((x + 1) C - 1) / 2, clamped, linear.
      const double x = th[6 * b] * ((2.0 * j + 1) / C - 1) + th[6 * b + 2];
      const double u = std::clamp(((x + 1) * C - 1) / 2, 0.0, static_cast<double>(C - 1));
      const int64_t i0 = static_cast<int64_t>(std::floor(u)), i1 = std::min<int64_t>(i0 + 1, C - 1);
      const double w = u - i0,
                   want = (1 - w) * d[b][i0].item<double>() + w * d[b][i1].item<double>();
      INFO("b " << b << " j " << j);
      CHECK(fast[b][j].item<double>() == Approx(want).margin(1e-5));
    }
  }
}

TEST_CASE("gradients of L_C + gamma L_pred reach the encoder") {
  torch::manual_seed(0);
  StyleEncoder enc(models::ResNetOptions{18, {false, false, false}, 4, false});
  StyleNet net(enc->dim(), 32);
  const torch::Tensor x = torch::randn({4, 3, 32, 32});
  const torch::Tensor f = enc->forward(x);
  CHECK(f.norm(2, 1).sub(1).abs().max().item<float>() < 1e-5);
  const torch::Tensor memory = torch::nn::functional::normalize(
      torch::randn({2, enc->dim()}), torch::nn::functional::NormalizeFuncOptions().dim(1));
  const torch::Tensor labels = torch::tensor({0L, 0L, 1L, 1L});
  const torch::Tensor lp = torch::nn::functional::binary_cross_entropy_with_logits(
      net->forward(f.index_select(0, torch::tensor({0L, 0L})),
                   f.index_select(0, torch::tensor({1L, 2L}))),
      torch::tensor({1.0f, 0.0f}));
  (ClusterContrastLoss(f, labels, memory, 0.05) + lp).backward();
  CHECK(enc->trunk->conv1->weight.grad().abs().sum().item<double>() > 0);
  CHECK(enc->trunk->layers[3]->parameters().front().grad().abs().sum().item<double>() > 0);
  CHECK(net->fc1->weight.grad().abs().sum().item<double>() > 0);
}

TEST_CASE(
    "an encoder initializes the observation trunks by name, and one that does not fit is refused") {
  const std::string dir = testing::TempDir("transfer");
  StyleEncoder enc(models::ResNetOptions{18, {false, false, false}, 4, false});
  models::WriteTensorDict(dir + "/encoder.pt", models::StateDict(*enc->trunk));
  models::ModelOptions mo;
  mo.type = models::ModelType::kMono;
  mo.mono.trunk = {18, {false, false, false}, 3, false};
  mo.mono.depth.num_hypotheses = 16;
  mo.mono.feature_channels = 16;
  models::ObservationModel model(mo);
  const auto reps = model->InitTrunks(models::ReadTensorDict(dir + "/encoder.pt"), "");
  REQUIRE(reps.size() == 1);
  CHECK(reps[0].loaded > 0);
  CHECK(torch::equal(model->mono->depth_feature->trunk->conv1->weight, enc->trunk->conv1->weight));
  // A ResNet-34 encoder into a ResNet-18 trunk: a clear error naming the source.
  StyleEncoder big(models::ResNetOptions{34, {false, false, false}, 4, false});
  models::WriteTensorDict(dir + "/encoder34.pt", models::StateDict(*big->trunk));
  CHECK_THROWS_WITH(model->InitTrunks(models::ReadTensorDict(dir + "/encoder34.pt"), ""),
                    Contains("trunk_init") && Contains("unexpected"));
}

TEST_CASE("a tiny room style pre-training runs end to end and writes its logs and encoder") {
  const std::string& root = EpisodeData();
  const std::string cfg = testing::TempDir("pretrain_cfg") + "/tiny-pretrain.yaml";
  WriteFileAtomic(cfg,
                  "data: {episodes: " + root + "/episodes, split_file: " + root +
                      "/synth_f/split.yaml}\n"
                      "images: {width: 32, height: 32}\n"
                      "cleaning: {enabled: true, min_segments: 2}\n"
                      "encoder: {trunk: {depth: 18}}\n"
                      "clustering: {min_cluster_size: 2}\nroom_style: {instances_per_cluster: 2}\n"
                      "train: {epochs: 2, batch_size: 8, threads: 1, seed: 3, "
                      "snapshot_epochs: [1]}\n");
  const std::string run = testing::TempDir("pretrain_run");
  const auto o = LoadPretrainOptions(ConfigNode::LoadFile(cfg));
  CHECK(o.method == "room_style");
  CHECK(LoadRoomStyleOptions(ConfigNode::LoadFile(cfg).Child("room_style"), 8).lambda_learnable);
  const auto s = Pretrain(o, run, "");
  CHECK(s.epochs == 2);
  std::ifstream in(run + "/metrics.jsonl");
  std::string line;
  int lines = 0;
  while (std::getline(in, line)) {
    const auto j = nlohmann::json::parse(line);
    for (const char* k : {"epoch", "purity", "nmi", "clusters", "loss", "lambda", "outliers"})
      CHECK(j.contains(k));
    CHECK(j["epoch"] == ++lines);
    CHECK(std::isfinite(j["loss"].get<double>()));
  }
  CHECK(lines == 2);
  for (const char* f : {"encoder.pt", "style_net.pt", "metrics.csv", "summary.json", "config.yaml"})
    CHECK(FileExists(run + "/" + f));
  CHECK(models::ReadTensorDict(run + "/encoder.pt").count("layer4.1.bn2.running_var") == 1);
  // snapshot_epochs: the encoder after epoch 1 kept beside the final one, and no other.
  REQUIRE(FileExists(run + "/encoder_e1.pt"));
  CHECK_FALSE(FileExists(run + "/encoder_e2.pt"));
  CHECK_FALSE(torch::equal(models::ReadTensorDict(run + "/encoder_e1.pt").at("conv1.weight"),
                           models::ReadTensorDict(run + "/encoder.pt").at("conv1.weight")));

  // The cross-modal alternative: images aligned with the depths cast on the maps at their poses.
  const std::string dcfg = testing::TempDir("pretrain_cfg") + "/tiny-depth.yaml";
  const std::string common =
      "data: {episodes: " + root + "/episodes, split_file: " + root +
      "/synth_f/split.yaml}\n"
      "images: {width: 32, height: 32, min_crop_scale: 0.8}\nencoder: {trunk: {depth: 18}}\n"
      "clustering: {min_cluster_size: 2}\n"
      "train: {epochs: 1, batch_size: 8, threads: 1, seed: 3}\n";
  WriteFileAtomic(dcfg, common +
                            "method: depth_align\ncleaning: {enabled: false}\n"
                            "depth_align: {tau: 0.1, maps: " +
                            root + "/synth_f, columns: 16}\n");
  const std::string drun = testing::TempDir("pretrain_depth_run");
  const auto ds = Pretrain(LoadPretrainOptions(ConfigNode::LoadFile(dcfg)), drun, "");
  CHECK(ds.epochs == 1);
  const auto dj = nlohmann::json::parse(ReadFile(drun + "/metrics.jsonl"));
  CHECK(dj["align_top1"].get<double>() >= 0.0);
  CHECK(dj["align_top1"].get<double>() <= 1.0);
  CHECK(std::isfinite(dj["loss"].get<double>()));
  CHECK(models::ReadTensorDict(drun + "/encoder.pt").count("conv1.weight") == 1);
  CHECK(nlohmann::json::parse(ReadFile(drun + "/summary.json"))["method"] == "depth_align");
  // A method's section belongs to that method only; depth_align's maps must exist and hold
  // every scene.
  WriteFileAtomic(dcfg, common + "depth_align: {maps: " + root + "/synth_f}\n");
  CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(dcfg)),
                    Contains("depth_align") && Contains("only applies") && Contains("room_style"));
  WriteFileAtomic(dcfg, common + "method: simclr\nroom_style: {tau: 0.1}\n");
  CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(dcfg)),
                    Contains("room_style") && Contains("only applies"));
  WriteFileAtomic(dcfg, common + "method: moco\n");
  CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(dcfg)),
                    Contains("moco") && Contains("simclr"));
  WriteFileAtomic(dcfg, common + "room_style: {instances_per_cluster: 3}\n");
  CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(dcfg)),
                    Contains("instances_per_cluster") && Contains("batch_size"));
  WriteFileAtomic(dcfg,
                  common + "method: depth_align\ndepth_align: {maps: " + root + "/nowhere}\n");
  CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(dcfg)),
                    Contains("maps") && Contains("does not exist"));
  const std::string empty_maps = testing::TempDir("pretrain_no_maps");
  WriteFileAtomic(dcfg, common +
                            "method: depth_align\ncleaning: {enabled: false}\n"
                            "depth_align: {maps: " +
                            empty_maps + "}\n");
  CHECK_THROWS_WITH(Pretrain(LoadPretrainOptions(ConfigNode::LoadFile(dcfg)), drun, ""),
                    Contains("map.png"));

  // Unknown keys and bad values are refused with the key named.
  WriteFileAtomic(
      cfg, "data: {episodes: " + root + "/episodes}\nroom_style: {refinement: {lamda: 0.5}}\n");
  CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(cfg)), Contains("lamda"));
  WriteFileAtomic(cfg, "data: {episodes: " + root + "/episodes}\nrefinement: {lambda: 0.5}\n");
  CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(cfg)), Contains("refinement"));
  WriteFileAtomic(cfg, "data: {episodes: " + root + "/nowhere}\n");
  CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(cfg)), Contains("does not exist"));
  WriteFileAtomic(cfg,
                  "data: {episodes: " + root +
                      "/episodes}\nroom_style: {refinement: {lambda: 0.0, lambda_init: 0.3}}\n");
  CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(cfg)), Contains("lambda_init"));
  for (const char* bad : {"[3]", "[2, 1]", "[0]"}) {
    INFO(bad);
    WriteFileAtomic(cfg, "data: {episodes: " + root + "/episodes}\ntrain: {epochs: 2, " +
                             "snapshot_epochs: " + bad + "}\n");
    CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(cfg)),
                      Contains("snapshot_epochs") && Contains("1..2"));
  }
  // The paper preset's ImageNet file, missing: the message names the script that writes it.
  WriteFileAtomic(cfg, "data: {episodes: " + root + "/episodes}\nencoder: {init: " + root +
                           "/resnet50_torchvision.pt}\n");
  CHECK_THROWS_WITH(LoadPretrainOptions(ConfigNode::LoadFile(cfg)),
                    Contains("encoder.init") && Contains("scripts/export_torchvision_resnet.py"));
}

namespace {

// What a pre-training run leaves that must not change under a refactor: per encoder tensor its
// sum and sum of absolute values, and every per-epoch metric apart from the timings.
nlohmann::json RunFingerprint(const std::string& run) {
  nlohmann::json f;
  for (const auto& [name, t] : models::ReadTensorDict(run + "/encoder.pt")) {
    const torch::Tensor d = t.to(torch::kDouble);
    f["encoder"][name] = {d.sum().item<double>(), d.abs().sum().item<double>()};
  }
  std::ifstream in(run + "/metrics.jsonl");
  std::string line;
  while (std::getline(in, line)) {
    nlohmann::json j = nlohmann::json::parse(line);
    for (const char* k : {"seconds", "cluster_seconds"}) j.erase(k);
    f["metrics"].push_back(j);
  }
  return f;
}

// Where `got` differs from `want`, one line each ("where: want X, got Y"): numbers beyond a
// relative 1e-4, other values that are not equal, keys missing from `got`, and keys new in `got`
// outside the metrics; a null or absent value in `want` matches a null or absent one in `got`.
void Differences(const nlohmann::json& want, const nlohmann::json& got, const std::string& where,
                 std::vector<std::string>* out) {
  if (want.is_object()) {
    if (!got.is_object()) return out->push_back(where + ": want an object, got " + got.dump());
    for (const auto& [k, v] : want.items()) {
      if (v.is_null()) {
        if (got.contains(k) && !got[k].is_null()) out->push_back(where + "." + k + ": want null");
      } else if (!got.contains(k)) {
        out->push_back(where + "." + k + ": missing");
      } else {
        Differences(v, got[k], where + "." + k, out);
      }
    }
    for (const auto& [k, v] : got.items())
      if (!want.contains(k) && !v.is_null() && where.find("metrics") == std::string::npos)
        out->push_back(where + "." + k + " is new");
  } else if (want.is_array()) {
    if (!got.is_array() || got.size() != want.size())
      return out->push_back(where + ": want " + std::to_string(want.size()) + " items, got " +
                            (got.is_array() ? std::to_string(got.size()) : got.dump()));
    for (size_t i = 0; i < want.size(); ++i)
      Differences(want[i], got[i], where + "[" + std::to_string(i) + "]", out);
  } else if (want.is_number()) {
    const bool same = got.is_number() && std::abs(want.get<double>() - got.get<double>()) <=
                                             1e-4 * std::max(1.0, std::abs(want.get<double>()));
    if (!same) out->push_back(where + ": want " + want.dump() + ", got " + got.dump());
  } else if (want != got) {
    out->push_back(where + ": want " + want.dump() + ", got " + got.dump());
  }
}

}  // namespace

TEST_CASE("crl: per-image NT-Xent averages to NT-Xent, and the loss-driven draw") {
  torch::manual_seed(4);
  const torch::Tensor z1 = torch::randn({6, 5}), z2 = torch::randn({6, 5});
  const torch::Tensor per = NtXentPerImage(z1, z2, 0.3);
  REQUIRE(per.size(0) == 6);
  CHECK(per.mean().item<double>() == Approx(NtXentLoss(z1, z2, 0.3).item<double>()).epsilon(1e-5));
  // Identical views of orthogonal images: each image's loss is log(1 + (2B - 2) e^(-1 / tau))
  // against its positive at e^(1 / tau) (here B = 2, tau = 1).
  const torch::Tensor e = torch::eye(2, 4);
  const double want = std::log(1.0 + 2.0 * std::exp(-1.0));
  CHECK(NtXentPerImage(e, e, 1.0)[0].item<double>() == Approx(want).epsilon(1e-5));
  // The draw: distinct, never a taken item, and a far higher score is drawn first.
  std::mt19937_64 rng(1);
  std::vector<double> score(50, 0.0);
  score[17] = 40.0;
  const auto picked = SelectByScore(score, 10, {3, 4}, 0.5, rng);
  REQUIRE(picked.size() == 10);
  CHECK(picked[0] == 17);
  std::set<int64_t> distinct(picked.begin(), picked.end());
  CHECK(distinct.size() == 10);
  CHECK(distinct.count(3) == 0);
  CHECK(distinct.count(4) == 0);
  // Asking for more than there is returns what there is.
  CHECK(SelectByScore(std::vector<double>(3, 1.0), 5, {0}, 1.0, rng).size() == 2);
}

TEST_CASE("ego2map: the egocentric window shows the wall ahead, the marker on the right") {
  // 10 x 10 m of floor (2) at 0.1 m/px, a wall (1) across x in [1.0, 1.5) m, a marker (7) at
  // (0.25, -1.25) m: on the right of a pose at the origin facing +x (the right is (s, -c)).
  ClassRaster r;
  r.resolution_m_per_px = 0.1;
  r.ids.rows = r.ids.cols = 100;
  r.ids.channels = 1;
  r.ids.data.assign(100 * 100, 2);
  for (int row = 0; row < 100; ++row)
    for (int col = 60; col < 65; ++col) r.ids.data[row * 100 + col] = 1;
  r.ids.data[static_cast<size_t>(-1.25 / 0.1 + 50) * 100 + static_cast<size_t>(0.25 / 0.1 + 50)] =
      7;
  // 8 x 8 cells of 0.5 m: row k lies (3.5 - k) x 0.5 m ahead, column q (q - 3.5) x 0.5 m right.
  const auto w = EgoWindow(r, {0.0, 0.0, 0.0}, 8, 0.5, false);
  for (int q = 0; q < 8; ++q) {
    CHECK(w[1 * 8 + q] == 1);  // 1.25 m ahead: the wall
    CHECK(w[2 * 8 + q] == 2);  // 0.75 m ahead: floor
  }
  CHECK(w[3 * 8 + 6] == 7);
  CHECK(EgoWindow(r, {0.0, 0.0, 0.0}, 8, 0.5, true)[3 * 8 + 1] == 7);  // mirrored
  // Facing -x, the wall is 1.25 m behind (row 6) and the marker on the left.
  const auto back = EgoWindow(r, {0.0, 0.0, M_PI}, 8, 0.5, false);
  for (int q = 0; q < 8; ++q) CHECK(back[6 * 8 + q] == 1);
  CHECK(back[4 * 8 + 1] == 7);
  // Outside the raster: 0.
  CHECK(EgoWindow(r, {4.9, 0.0, 0.0}, 8, 0.5, false)[0] == 0);
  // Without semantics.png a floor's raster is map.png's walls (1) and free space (2).
  const std::string dir = testing::TempDir("ego2map_raster");
  floc::geometry::Floorplan(2, 2, {0, 255, 255, 255}, 0.01).SavePng(dir + "/map.png");
  const ClassRaster m = LoadClassRaster(dir, 0.01);
  CHECK_FALSE(m.semantic);
  CHECK(m.ids.data == std::vector<uint8_t>{1, 2, 2, 2});
  Image8 sem;
  sem.rows = sem.cols = 2;
  sem.channels = 1;
  sem.data = {1, 5, 2, 2};
  WritePngAtomic(dir + "/semantics.png", sem);
  const ClassRaster s = LoadClassRaster(dir, 0.01);
  CHECK(s.semantic);
  CHECK(s.ids.data == sem.data);
}

TEST_CASE("pri3d: pairwise InfoNCE of identical matches equals a hand computation") {
  // P = 2 pairs of M = 4 orthonormal matches, tau = 1: each row's positive logit is 1, the
  // others 0, so each cross-entropy is log(e + (M - 1)) - 1; the second pair has one invalid
  // match, which leaves its rows and columns: log(e + 2) - 1 there.
  const torch::Tensor e = torch::eye(4, 6).unsqueeze(0).repeat({2, 1, 1});
  torch::Tensor valid = torch::ones({2, 4}, torch::kBool);
  valid[1][2] = false;
  double top1 = 0;
  const double got = PairwiseInfoNce(e, e * 3.0, valid, 1.0, &top1).item<double>();
  const double want = (4 * (std::log(M_E + 3) - 1) + 3 * (std::log(M_E + 2) - 1)) / 7;
  CHECK(got == Approx(want).epsilon(1e-5));
  CHECK(top1 == Approx(1.0));
  // Matches paired with the wrong partner (b shifted by one): top-1 0, a larger loss.
  const torch::Tensor shifted = torch::roll(e, 1, 1);
  CHECK(PairwiseInfoNce(e, shifted, torch::ones({2, 4}, torch::kBool), 1.0, &top1).item<double>() >
        got);
  CHECK(top1 == Approx(0.0));
  // PointNet: one feature per point, and the cloud's order does not change a point's feature.
  torch::manual_seed(1);
  PointNet net(6, 16, 8);
  const torch::Tensor pts = torch::randn({1, 5, 6});
  const torch::Tensor f = net->forward(pts);
  CHECK(f.sizes() == torch::IntArrayRef({1, 5, 8}));
  const torch::Tensor perm = torch::tensor(std::vector<int64_t>{3, 0, 4, 1, 2});
  CHECK(torch::allclose(net->forward(pts.index_select(1, perm)), f.index_select(1, perm), 1e-5,
                        1e-6));
}

TEST_CASE("ecl: windows are one position's captures turning left, other counts left out") {
  // Position 0 of scene 0: four headings given out of order (yaw 2.0, 0.4, -2.7, -1.2); position
  // 1: three captures (not a window); position 0 of scene 1: another window.
  const std::vector<int> scene = {0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1};
  const std::vector<int> position = {0, 0, 0, 0, 1, 1, 1, 0, 0, 0, 0};
  const std::vector<double> yaw = {2.0, 0.4, -2.7, -1.2, 0, 1, 2, 0.1, 1.7, 3.2, -1.5};
  const auto w = CaptureWindows(scene, position, yaw, 4);
  REQUIRE(w.size() == 2);
  // From the first (2.0) counter-clockwise: 2.0 -> -2.7 (3.58) -> -1.2 (5.08) -> 0.4 (6.68).
  CHECK(w[0] == std::vector<int64_t>{0, 2, 3, 1});
  CHECK(w[1] == std::vector<int64_t>{7, 8, 9, 10});
  CHECK(CaptureWindows(scene, position, yaw, 3).size() == 1);
}

TEST_CASE("spa: volume rendering of a density slab gives its depth and colour") {
  // Samples every 0.25 m from 0.25 m; an opaque slab from 2 m (sample 7) on, red there.
  const torch::Tensor t = (torch::arange(1, 17, torch::kFloat) * 0.25).unsqueeze(0).repeat({3, 1});
  torch::Tensor sigma = torch::zeros({3, 16});
  sigma[0].slice(0, 7) = 1e4;
  torch::Tensor rgb = torch::zeros({3, 16, 3});
  rgb[0].slice(0, 7).select(1, 0) = 1.0;
  // Ray 1: nothing (the far background); ray 2: one half-opaque sample at 1 m, then nothing.
  sigma[1] = 0;
  sigma[2][3] = static_cast<float>(std::log(2.0) / 0.25);
  rgb[2][3][1] = 1.0;
  const Rendered r = VolumeRender(sigma, rgb, t, 6.0);
  CHECK(r.depth[0].item<double>() == Approx(2.0).epsilon(1e-5));
  CHECK(r.color[0][0].item<double>() == Approx(1.0).epsilon(1e-5));
  CHECK(r.weights[0].sum().item<double>() == Approx(1.0).epsilon(1e-5));
  CHECK(r.depth[1].item<double>() == Approx(6.0));
  CHECK(r.color[1].abs().sum().item<double>() == Approx(0.0).margin(1e-9));
  CHECK(r.depth[2].item<double>() == Approx(0.5 * 1.0 + 0.5 * 6.0).epsilon(1e-5));
  CHECK(r.color[2][1].item<double>() == Approx(0.5).epsilon(1e-5));
  // The depth moves with the slab, and its gradient reaches the densities.
  torch::Tensor s = sigma.clone().requires_grad_(true);
  VolumeRender(s, rgb, t, 6.0).depth.sum().backward();
  CHECK(s.grad().abs().sum().item<double>() > 0);
}

TEST_CASE("spa: lifting averages the views that see a point and masking blanks half the patches") {
  // One window of 2 views, constant features 1 and 3; point 0 seen by both, 1 by view 1 only,
  // 2 by none.
  torch::Tensor f = torch::ones({1, 2, 2, 4, 4});
  f[0][1] *= 3.0;
  const torch::Tensor grid = torch::zeros({1, 2, 3, 2});
  torch::Tensor seen = torch::zeros({1, 2, 3}, torch::kBool);
  seen[0][0][0] = true;
  seen[0][1][0] = true;
  seen[0][1][1] = true;
  const torch::Tensor l = LiftToPoints(f, grid, seen);
  REQUIRE(l.sizes() == torch::IntArrayRef({1, 3, 3}));
  CHECK(l[0][0][0].item<double>() == Approx(2.0));
  CHECK(l[0][1][1].item<double>() == Approx(3.0));
  CHECK(l[0][0][2].item<double>() == Approx(0.0));
  CHECK(l[0][2][0].item<double>() == Approx(1.0));  // fraction of the views that see it
  CHECK(l[0][2][1].item<double>() == Approx(0.5));
  CHECK(l[0][2][2].item<double>() == Approx(0.0));
  // A feature map that varies: a point at a pixel's centre takes that pixel's value.
  torch::Tensor g =
      torch::arange(16, torch::kFloat).reshape({1, 1, 1, 4, 4}).repeat({1, 2, 1, 1, 1});
  torch::Tensor at = torch::zeros({1, 2, 1, 2});
  at[0][0][0][0] = (2 + 0.5) / 4 * 2 - 1;  // column 2
  at[0][0][0][1] = (1 + 0.5) / 4 * 2 - 1;  // row 1
  CHECK(LiftToPoints(g, at, torch::tensor({true, false}).reshape({1, 2, 1}))[0][0][0]
            .item<double>() == Approx(6.0));
  // Masking: 8 x 8 images in 4 x 4 patches, half of the 4 blanked, per image.
  std::mt19937_64 rng(5);
  const torch::Tensor m = MaskPatches(torch::ones({3, 2, 8, 8}), 4, 0.5, rng);
  for (int b = 0; b < 3; ++b) {
    CHECK(m[b].sum().item<double>() == Approx(2 * 32));
    CHECK(m[b][0].equal(m[b][1]));
  }
  CHECK_FALSE((m[0].equal(m[1]) && m[1].equal(m[2])));
}

TEST_CASE("crl ego2map pri3d ecl spa and room_type: tiny pre-trainings run and log their columns") {
  const std::string& root = EpisodeData();
  const std::string common = "data: {episodes: " + root + "/episodes, split_file: " + root +
                             "/synth_f/split.yaml}\n"
                             "images: {width: 32, height: 32}\nencoder: {trunk: {depth: 18}}\n"
                             "cleaning: {enabled: false}\nclustering: {min_cluster_size: 2}\n"
                             "train: {epochs: 1, batch_size: 8, threads: 1, seed: 3}\n";
  const std::vector<std::pair<std::string, std::string>> runs = {
      {"crl", "method: crl\ncrl: {tau: 0.2, projection_dim: 16}\n"},
      {"ego2map", "method: ego2map\nego2map: {tau: 0.1, projection_dim: 16, maps: " + root +
                      "/synth_f, cells: 16, channels: 8}\n"},
      {"pri3d",
       "method: pri3d\npri3d: {matches: 32, points: 32, point_hidden: 16, "
       "feature_dim: 16, max_distance_m: 6.0, min_overlap: 0.1}\n"},
      {"ecl", "method: ecl\necl: {projection_dim: 16, hidden: 32, points: 64, point_hidden: 16}\n"},
      {"spa",
       "method: spa\nspa: {feature_dim: 8, volume_hidden: 8, voxels_xy: 8, voxels_z: 4, rays: 16, "
       "samples: 8}\n"},
      {"room_type", "method: room_type\nroom_type: {}\n"}};
  for (const auto& [name, section] : runs) {
    INFO(name);
    const std::string cfg = testing::TempDir("pretrain_new_cfg") + "/" + name + ".yaml";
    WriteFileAtomic(cfg, common + section);
    const std::string run = testing::TempDir("pretrain_new_run");
    const auto sum = Pretrain(LoadPretrainOptions(ConfigNode::LoadFile(cfg)), run, "");
    CHECK(sum.epochs == 1);
    const std::string text = ReadFile(run + "/metrics.jsonl");
    const auto j = nlohmann::json::parse(text.substr(text.rfind('{')));
    const std::map<std::string, const char*> columns = {
        {"crl", "selection_gain"}, {"ego2map", "map_top1"}, {"pri3d", "match_top1"},
        {"ecl", "window_top1"},    {"spa", "depth_l1"},     {"room_type", "type_accuracy"}};
    const char* column = columns.at(name);
    CHECK(std::isfinite(j[column].get<double>()));
    if (name == "pri3d") CHECK(std::isfinite(j["point_top1"].get<double>()));
    if (name == "ecl") CHECK(std::isfinite(j["action_acc"].get<double>()));
    if (name == "spa") CHECK(std::isfinite(j["rgb_l1"].get<double>()));
    if (name == "room_type") {
      CHECK(j["type_accuracy"].get<double>() >= 0.0);
      CHECK(j["type_accuracy"].get<double>() <= 1.0);
    }
    CHECK(std::isfinite(j["loss"].get<double>()));
    CHECK(nlohmann::json::parse(ReadFile(run + "/summary.json"))["method"] == name);
  }
}

// The guard of the pre-training refactor: each method at seed 0, one thread, on a small synthetic
// set gives the encoder tensors and per-epoch metrics recorded in a file of
// tests/golden/pretrain/. LibTorch's kernels take other paths on other CPUs, and two epochs of
// training carry the rounding differences far beyond any tolerance (running means 0.67 against
// 0.60), so each CPU class (avx512, avx2, baseline) has one or more files, fingerprint_<class>.json
// and fingerprint_<class>_family_<f>_model_<m>.json, and a run passes when it matches one of them:
// - avx512: written by the code before the methods moved behind the registry (65134c4); the
//   code since passed it on the machines of those sessions (the last CI run there: a531db5, and
//   later 61325f0's). Their CPU family and model were not recorded; the README's bench-core
//   figures name an AMD EPYC with AVX-512, and the file fails on an AMD EPYC without it.
// - avx2: written by ce2d1fe on an AMD EPYC without AVX-512; its pre-training code and the
//   libraries it uses are a531db5's (only floc/core gained files since).
// - avx512_family_25_model_17: written on an AMD EPYC with AVX-512 (family 25, model 17, KVM),
//   where avx512 failed in 431 of 3175 numbers (e.g. SimCLR's epoch-2 loss 1.820 against 1.866);
//   its pre-training code is 61325f0's, which passed avx512 in CI.
// A machine that matches no file of its class fails, listing the differences from the closest
// file and saying how to record one: FLOC_UPDATE_FINGERPRINT=1 writes this machine's
// fingerprint_<class>_family_<f>_model_<m>.json from the current code (do that only with code that
// passes another machine's file). The run uses NCHW trunks, as when the files were recorded.
TEST_CASE("each pre-training method reproduces its recorded encoder and metrics at seed 0") {
  // The files were recorded with NCHW trunks (trunk.layout: nchw); the channels-last trunk
  // rounds otherwise, and models_parity_test compares it with the NCHW one.
  const std::string& root = EpisodeData();
  const std::string common =
      "data: {episodes: " + root + "/episodes, split_file: " + root +
      "/synth_f/split.yaml, holdout_fraction: 0.4}\n"
      "images: {width: 32, height: 32, color_jitter: 0.2}\n"
      "cleaning: {enabled: true, min_segments: 2}\nencoder: {trunk: {depth: 18, layout: nchw}}\n"
      "clustering: {min_cluster_size: 2}\n"
      "train: {epochs: 2, batch_size: 8, threads: 1, seed: 0}\n";
  const std::map<std::string, std::string> methods = {
      {"room_style",
       "method: room_style\nroom_style: {tau: 0.05, momentum: 0.2, gamma: 1.0, pairs_per_batch: "
       "8, style_hidden: 32, instances_per_cluster: 2, refinement: {lambda: learnable, "
       "lambda_init: 0.4}}\n"},
      {"simclr", "method: simclr\nsimclr: {tau: 0.2, projection_dim: 16}\n"},
      {"depth_align", "method: depth_align\ndepth_align: {tau: 0.1, projection_dim: 16, maps: " +
                          root + "/synth_f, columns: 16, hidden: 32}\n"}};
  nlohmann::json got;
  for (const auto& [name, section] : methods) {
    const std::string cfg = testing::TempDir("pretrain_fp_cfg") + "/" + name + ".yaml";
    WriteFileAtomic(cfg, common + section);
    const std::string run = testing::TempDir("pretrain_fp_run");
    Pretrain(LoadPretrainOptions(ConfigNode::LoadFile(cfg)), run, "");
    got[name] = RunFingerprint(run);
  }
  const std::string cpu_class = __builtin_cpu_supports("avx512f") ? "avx512"
                                : __builtin_cpu_supports("avx2")  ? "avx2"
                                                                  : "baseline";
  std::string signature = CpuSignature();  // "family 25 model 17" -> "family_25_model_17"
  std::replace(signature.begin(), signature.end(), ' ', '_');
  const std::string dir = testing::GoldenDir() + "/pretrain";
  const std::string own =
      dir + "/fingerprint_" + cpu_class + (signature.empty() ? "" : "_" + signature) + ".json";
  if (std::getenv("FLOC_UPDATE_FINGERPRINT")) {
    MakeDirs(dir);
    WriteFileAtomic(own, got.dump(1) + "\n");
    WARN("wrote " << own);
  }
  // Every recorded file of this class; the run must match one of them.
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const std::string stem = e.path().stem().string(), want = "fingerprint_" + cpu_class;
    if (e.path().extension() == ".json" && (stem == want || stem.rfind(want + "_", 0) == 0))
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  {
    INFO("no fingerprint for this CPU class (" << cpu_class << ") in " << dir
                                               << "; see the comment above the test");
    REQUIRE_FALSE(files.empty());
  }
  std::string closest;
  std::vector<std::string> closest_diffs;
  for (const std::string& f : files) {
    const nlohmann::json want = ReadJsonFile(f);
    std::vector<std::string> diffs;
    for (const auto& [name, section] : methods) {
      if (!want.contains(name)) {
        diffs.push_back(name + ": not in the file");
        continue;
      }
      Differences(want.at(name), got.at(name), name, &diffs);
    }
    if (closest.empty() || diffs.size() < closest_diffs.size()) {
      closest = f;
      closest_diffs = std::move(diffs);
    }
  }
  std::string listed;
  for (size_t i = 0; i < closest_diffs.size() && i < 20; ++i) listed += "\n  " + closest_diffs[i];
  INFO("this machine (" << MachineDescription() << ") matches none of the " << files.size()
                        << " file(s) of its class; the closest, " << closest << ", differs in "
                        << closest_diffs.size() << " values:" << listed
                        << "\nrecord this machine's file with FLOC_UPDATE_FINGERPRINT=1 (see the "
                           "comment above the test)");
  CHECK(closest_diffs.empty());
}
