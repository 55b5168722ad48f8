#include "pretrain/pretrainer.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "floc/core/error.h"
#include "floc/core/file_io.h"
#include "floc/core/parallel.h"
#include "floc/core/progress.h"
#include "floc/core/provenance.h"
#include "floc/core/run_log.h"
#include "floc/core/stopwatch.h"
#include "floc/dist/distributed.h"
#include "floc/models/state_dict.h"
#include "pretrain/embedding.h"
#include "pretrain/image_bank.h"
#include "pretrain/method.h"

namespace floc::pretrain {

ShuffledCycle::ShuffledCycle(int64_t n, std::mt19937_64& rng) : order_(n) {
  std::iota(order_.begin(), order_.end(), 0);
  std::shuffle(order_.begin(), order_.end(), rng);
}

int64_t ShuffledCycle::Next(std::mt19937_64& rng) {
  FLOC_CHECK(!order_.empty(), "a cycle over no items");
  if (next_ >= order_.size()) {
    std::shuffle(order_.begin(), order_.end(), rng);
    next_ = 0;
  }
  return order_[next_++];
}

namespace {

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

// The images of the run: the cleaned collection, split by capture position into training rows
// and held-out rows (E_s accuracy), with the evaluation-only rooms where they are known.
struct Rows {
  Collection col;
  int dropped = 0;
  std::vector<int64_t> train, held;
  std::vector<ImageMeta> meta;                            // of the training rows
  std::vector<int> train_rooms, held_rooms, held_scenes;  // rooms: EVALUATION ONLY
  bool rooms_known = false;
};

Rows CollectRows(const PretrainOptions& o, const std::string& run_dir, bool main_rank,
                 std::mt19937_64& rng) {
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
  Rows r;
  r.col = Subset(all, cleaned.keep);
  r.dropped = cleaned.dropped;
  const std::vector<int> rooms = ReadEvalRooms(r.col);
  r.rooms_known = !rooms.empty();
  if (!r.rooms_known)
    spdlog::warn("pretrain: no captures_eval_only.csv: purity and NMI are not computed");
  std::vector<int> pos_order(r.col.positions);
  std::iota(pos_order.begin(), pos_order.end(), 0);
  std::shuffle(pos_order.begin(), pos_order.end(), rng);
  std::vector<bool> held(r.col.positions, false);
  for (int k = 0; k < static_cast<int>(o.holdout_fraction * r.col.positions); ++k)
    held[pos_order[k]] = true;
  for (size_t i = 0; i < r.col.size(); ++i)
    (held[r.col.meta[i].position] ? r.held : r.train).push_back(static_cast<int64_t>(i));
  for (int64_t i : r.train) {
    r.meta.push_back(r.col.meta[i]);
    r.train_rooms.push_back(r.rooms_known ? rooms[i] : -1);
  }
  if (r.rooms_known) {
    for (int64_t i : r.held) {
      r.held_rooms.push_back(rooms[i]);
      r.held_scenes.push_back(r.col.meta[i].scene);
    }
  }
  if (r.train.size() < 2) throw Error("pretrain: fewer than 2 training images after cleaning");
  return r;
}

// What trains: the encoder's and the method's heads' parameters, the modules, and the
// floating-point buffers (BatchNorm statistics) that data-parallel ranks average.
struct Trainable {
  std::vector<torch::Tensor> params;
  std::vector<torch::nn::Module*> modules;
  std::vector<torch::Tensor> float_buffers;
};
Trainable CollectTrainable(StyleEncoder& enc, PretrainMethod& method, dist::Distributed& dd) {
  Trainable t;
  t.params = enc->parameters();
  t.modules = {enc.get()};
  for (torch::nn::Module* head : method.Heads()) {
    t.modules.push_back(head);
    for (const auto& p : head->parameters()) t.params.push_back(p);
  }
  // Data parallel: every rank starts from rank 0's weights. Each rank computes everything
  // (embedding shards gathered, clustering, sampling, augmentation of the global batch) the same
  // way and only the forward/backward of its slice of the global batch differs; gradients are
  // summed weighted by slice share. BatchNorm: per-rank batch statistics while training, running
  // statistics averaged over the ranks after every epoch.
  for (auto* m : t.modules) {
    for (const auto& b : m->buffers()) {
      if (b.is_floating_point()) t.float_buffers.push_back(b);
    }
  }
  if (dd.active()) {
    std::vector<torch::Tensor> state = t.params;
    for (const auto& b : enc->buffers()) state.push_back(b);
    dd.Broadcast(state);
  }
  return t;
}

// One epoch's training steps on the method's batches (this rank's slice of each global batch,
// gradients all-reduced); adds the losses to *loss_sum and returns the steps run.
int TrainSteps(const PretrainOptions& o, int epoch, int steps, int global_batch, const Rows& rows,
               const torch::Tensor& bank, PretrainMethod& method, StyleEncoder& enc,
               torch::optim::Adam& opt, std::vector<torch::Tensor>& params, dist::Distributed& dd,
               std::mt19937_64& rng, double* loss_sum) {
  const int world = dd.world();
  ShuffledCycle images(static_cast<int64_t>(rows.train.size()), rng);
  int steps_done = 0;
  Progress progress(fmt::format("epoch {}/{}", epoch + 1, o.epochs), steps);
  for (int step = 0; step < steps; ++step) {
    const Batch batch = method.SampleBatch(global_batch, images, rng);
    std::vector<int64_t> bank_rows;
    for (int64_t i : batch.items) bank_rows.push_back(rows.train[i]);
    const torch::Tensor row_index = torch::tensor(bank_rows);
    const torch::Tensor u8 = bank.index_select(0, row_index);
    // This rank's slice [a, a + n) of the global batch.
    const int64_t gn = static_cast<int64_t>(bank_rows.size()), share = (gn + world - 1) / world;
    const int64_t a = std::min(gn, dd.rank() * share), n = std::min(gn, a + share) - a;
    const StepInput in{batch, u8, row_index, a, n, gn, dd.rank(), world};
    opt.zero_grad();
    const torch::Tensor loss = method.Loss(enc, in, rng);
    loss.backward();
    dd.ReduceGradients(params, n, gn);
    opt.step();
    method.AfterStep(in, dd);
    const double lv = loss.item<double>();
    if (!std::isfinite(lv))
      throw Error(fmt::format("pretrain: epoch {} step {}: loss is {}", epoch + 1, step, lv));
    *loss_sum += lv;
    ++steps_done;
    progress.Tick();
  }
  progress.Done();
  return steps_done;
}

// summary.json of a pre-training run (written atomically).
void WritePretrainSummary(const PretrainOptions& o, const PretrainSummary& sum,
                          const std::string& run_dir, const std::string& resolved) {
  const nlohmann::json s = {{"method", o.method},
                            {"images", sum.images},
                            {"dropped", sum.dropped},
                            {"epochs", sum.epochs},
                            {"final_purity", sum.final_purity},
                            {"final_nmi", sum.final_nmi},
                            {"final_clusters", sum.final_clusters},
                            {"lambda", sum.lambda},
                            {"seconds", sum.seconds},
                            {"encoder", run_dir + "/encoder.pt"},
                            {"provenance", ProvenanceJson(resolved)}};
  WriteFileAtomic(run_dir + "/summary.json", s.dump(2) + "\n");
}

// One epoch's figures, as metrics.csv / .jsonl and the log line show them.
struct EpochLine {
  int epoch, epochs;  // 1-based
  const Clustering& cl;
  const ClusterQuality& q;
  double lambda, loss;
  int64_t images, knn_edges;
  double cluster_seconds, seconds;
};

void LogEpoch(const RunLog& log, const EpochLine& e, const std::vector<std::string>& columns,
              const std::vector<double>& extra) {
  FLOC_CHECK(extra.size() == columns.size(), "a value per method column");
  nlohmann::json row = {{"epoch", e.epoch},
                        {"clusters", e.cl.clusters},
                        {"outliers", e.cl.outliers},
                        {"purity", e.q.purity},
                        {"nmi", e.q.nmi},
                        {"lambda", e.lambda},
                        {"loss", e.loss},
                        {"images", e.images},
                        {"knn_edges", e.knn_edges},
                        {"cluster_seconds", e.cluster_seconds},
                        {"seconds", e.seconds}};
  std::string extra_text;
  for (size_t k = 0; k < extra.size(); ++k) {
    row[columns[k]] = extra[k];
    extra_text += fmt::format(", {} {}", columns[k],
                              std::isfinite(extra[k]) ? fmt::format("{:.3f}", extra[k]) : "-");
  }
  log.Append(row);
  spdlog::info(
      "pretrain: epoch {}/{}: {} clusters ({} outliers), purity {:.3f}, NMI {:.3f}, lambda "
      "{:.3f}, loss {:.4f}{}, clustering {:.1f} s, epoch {:.1f} s",
      e.epoch, e.epochs, e.cl.clusters, e.cl.outliers, e.q.purity, e.q.nmi, e.lambda, e.loss,
      extra_text, e.cluster_seconds, e.seconds);
}

}  // namespace

PretrainSummary Pretrain(const PretrainOptions& o, const std::string& run_dir,
                         const std::string& resolved, const dist::DistOptions& dist) {
  FLOC_CHECK(o.spec != nullptr, "PretrainOptions without a method (use LoadPretrainOptions)");
  const auto t0 = Clock::now();
  MakeDirs(run_dir);
  dist::Distributed dd(dist);
  const bool main_rank = dd.main();
  const int threads = ResolveThreads(o.threads);
  torch::set_num_threads(threads);
  torch::manual_seed(o.seed);
  std::mt19937_64 rng(o.seed);
  if (main_rank) WriteFileAtomic(run_dir + "/config.yaml", resolved);

  const Rows rows = CollectRows(o, run_dir, main_rank, rng);
  const torch::Tensor bank = LoadBank(rows.col, o.width, o.height, threads);
  StyleEncoder enc(o.trunk);
  if (!o.init.empty()) {
    const auto rep = models::LoadStateDict(*enc->trunk, models::ReadTensorDict(o.init),
                                           o.init_prefix, true, {"fc."}, o.init);
    spdlog::info("pretrain: encoder initialized from {} ({} tensors)", o.init, rep.loaded);
  }
  const std::unique_ptr<PretrainMethod> method = o.spec->Build({o, rows.col, enc->dim(), threads});
  Trainable tr = CollectTrainable(enc, *method, dd);
  std::vector<torch::Tensor>& params = tr.params;
  torch::optim::Adam opt(params, torch::optim::AdamOptions(o.lr).weight_decay(o.weight_decay));
  const int world = dd.world();

  std::vector<std::string> columns = {"epoch", "clusters", "outliers", "purity",
                                      "nmi",   "lambda",   "loss"};
  for (const std::string& c : method->LogColumns()) columns.push_back(c);
  for (const char* c : {"images", "knn_edges", "cluster_seconds", "seconds"}) columns.push_back(c);
  const RunLog log(run_dir + "/metrics", columns, RunLog::Mode::kFresh);
  PretrainSummary sum;
  sum.images = static_cast<int>(rows.col.size());
  sum.dropped = rows.dropped;
  std::vector<double> purity_log, nmi_log;
  for (int epoch = 0; epoch <= o.epochs; ++epoch) {
    const auto te = Clock::now();
    // Embed, refine, cluster.
    const Embeddings f = EmbedAll(enc, bank, rows.train, o.embed_batch, dd);
    const auto tc = Clock::now();
    KnnOptions knn = o.knn;
    knn.lambda = method->ClusteringLambda();
    const SparseGraph graph = RefinedKnn(f, rows.meta, knn);
    Clustering cl = InfoMapClusters(graph, o.clustering);
    if (dd.active()) {  // one set of pseudo-labels: rank 0's
      torch::Tensor lab = torch::tensor(std::vector<int64_t>(cl.labels.begin(), cl.labels.end()));
      dd.Broadcast({lab});
      for (size_t i = 0; i < cl.labels.size(); ++i)
        cl.labels[i] = static_cast<int>(lab[i].item<int64_t>());
    }
    const double cluster_s = SecondsSince(tc);
    const ClusterQuality q = EvaluateClusters(cl.labels, rows.train_rooms);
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
    // Train one epoch.
    const double lambda_used = knn.lambda;
    const int64_t pool = method->BeginEpoch({epoch, f, cl, graph, rows.meta, rows.train}, rng);
    enc->train();
    for (auto* m : tr.modules) m->train();
    const int global_batch = o.batch_size * world;
    const int steps = o.steps_per_epoch > 0
                          ? o.steps_per_epoch
                          : static_cast<int>(std::max<int64_t>(1, pool / global_batch));
    double loss_sum = 0;
    const int steps_done = TrainSteps(o, epoch, steps, global_batch, rows, bank, *method, enc, opt,
                                      params, dd, rng, &loss_sum);
    if (dd.active()) {
      dd.AllReduceSum(tr.float_buffers);
      for (auto& bf : tr.float_buffers) bf.detach().div_(world);
      loss_sum = dd.AllReduceSum(std::vector<double>{loss_sum})[0] / world;
    }
    const EpochEnd end{
        rows.held, rows.held_rooms, rows.held_scenes,
        [&](const std::vector<int64_t>& r) { return EmbedAll(enc, bank, r, o.embed_batch, dd); }};
    const std::vector<double> extra = method->EndEpoch(enc, end, dd, rng);
    if (main_rank) {
      LogEpoch(log,
               {epoch + 1, o.epochs, cl, q, lambda_used, loss_sum / std::max(1, steps_done),
                static_cast<int64_t>(rows.train.size()), static_cast<int64_t>(graph.edges()),
                cluster_s, SecondsSince(te)},
               method->LogColumns(), extra);
      const models::TensorDict weights = models::StateDict(*enc->trunk);
      models::WriteTensorDict(run_dir + "/encoder.pt", weights);
      if (std::count(o.snapshot_epochs.begin(), o.snapshot_epochs.end(), epoch + 1))
        models::WriteTensorDict(fmt::format("{}/encoder_e{}.pt", run_dir, epoch + 1), weights);
      method->Save(run_dir);
    }
    sum.epochs = epoch + 1;
  }
  if (rows.rooms_known && main_rank) WritePurityPlot(run_dir + "/purity.png", purity_log, nmi_log);
  sum.lambda = method->ClusteringLambda();
  sum.seconds = SecondsSince(t0);
  if (main_rank) WritePretrainSummary(o, sum, run_dir, resolved);
  return sum;
}

}  // namespace floc::pretrain
