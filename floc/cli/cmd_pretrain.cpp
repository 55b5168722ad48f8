// floc pretrain / bench-cluster: the room style pre-training and the timing of its clustering step.
#include <fmt/format.h>
#include <sys/resource.h>
#include <torch/torch.h>

#include <chrono>
#include <iostream>
#include <nlohmann/json.hpp>
#include <random>

#include "floc/cli/commands.h"
#include "floc/cli/common.h"
#include "floc/cli/dist_flags.h"
#include "floc/core/log.h"
#include "pretrain/clustering.h"
#include "pretrain/pretrainer.h"

namespace floc::cli {
namespace {

double PeakRssMiB() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // Linux: kilobytes
}

Runner AddPretrain(CLI::App& app) {
  struct Args {
    std::string config, out;
    std::vector<std::string> set;
    ConfigFlags flags;  // --threads
  };
  auto a = std::make_shared<Args>();
  app.add_option("--config", a->config, "Pre-training config (experiments/pretrain/*.yaml)")
      ->required();
  app.add_option("--out", a->out,
                 "Run folder (encoder.pt, metrics.jsonl/csv, cleaning.png, summary.json)")
      ->required();
  app.add_option("--set", a->set, "Override a config value: --set train.epochs=3 (repeatable)");
  a->flags.Add(app, "--threads", "train.threads", "Threads (0: all cores)");
  auto dist = std::make_shared<DistFlags>();
  AddDistFlags(app, dist.get());
  return [a, dist]() {
    const dist::DistOptions d = ResolveDist(*dist);
    const RunConfig rc = LoadRunConfig(a->config, a->set, a->flags);
    const pretrain::PretrainOptions o = pretrain::LoadPretrainOptions(rc.node);
    const auto s = pretrain::Pretrain(o, a->out, rc.resolved_yaml, d);
    if (d.rank != 0) return 0;
    spdlog::info(
        "pretrain: {} epochs in {:.1f} s; final purity {:.3f}, NMI {:.3f}, {} clusters -> "
        "{}/encoder.pt",
        s.epochs, s.seconds, s.final_purity, s.final_nmi, s.final_clusters, a->out);
    return 0;
  };
}

// The clustering step alone (kNN under R + InfoMap) on N embeddings with planted clusters, to
// measure its time and the process's peak memory at pre-training scale.
Runner AddBenchCluster(CLI::App& app) {
  struct Args {
    int n = 20000, dim = 512, clusters = 400, k = 10, threads = 0;
    double noise = 0.6, lambda = 0.5;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  app.add_option("--images", a->n, "Number of embeddings")->check(CLI::Range(2, 10000000));
  app.add_option("--dim", a->dim, "Embedding size (ResNet-18: 512, ResNet-50: 2048)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--clusters", a->clusters, "Planted clusters")->check(CLI::Range(1, 10000000));
  app.add_option("--noise", a->noise, "Noise scale around each cluster direction")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--k", a->k, "Neighbours per image")->check(CLI::Range(1, 1000));
  app.add_option("--lambda", a->lambda, "Refinement strength")->check(CLI::Range(0.0, 10.0));
  AddThreadsFlag(app, &a->threads, "Threads (0: all cores)");
  app.add_flag("--json", a->json, "Print JSON");
  return [a]() {
    std::mt19937_64 rng(0);
    std::normal_distribution<float> g(0.0f, 1.0f);
    pretrain::Embeddings centers(a->clusters, a->dim), f(a->n, a->dim);
    for (int c = 0; c < a->clusters; ++c) {
      for (int d = 0; d < a->dim; ++d) centers(c, d) = g(rng);
      centers.row(c).normalize();
    }
    std::vector<pretrain::ImageMeta> meta(a->n);
    std::vector<int> truth(a->n);
    const float sigma = static_cast<float>(a->noise / std::sqrt(static_cast<double>(a->dim)));
    for (int i = 0; i < a->n; ++i) {
      truth[i] = i % a->clusters;
      for (int d = 0; d < a->dim; ++d) f(i, d) = centers(truth[i], d) + sigma * g(rng);
      f.row(i).normalize();
      meta[i].scene = truth[i] % 24;  // 24 scenes; 8 images per capture position
      meta[i].position = i / 8;
      meta[i].episode = i / 16;
    }
    const double rss_before = PeakRssMiB();
    const auto t0 = std::chrono::steady_clock::now();
    pretrain::KnnOptions ko;
    ko.k = a->k;
    ko.lambda = a->lambda;
    ko.threads = a->threads;
    const auto graph = pretrain::RefinedKnn(f, meta, ko);
    const auto t1 = std::chrono::steady_clock::now();
    const auto cl = pretrain::InfoMapClusters(graph, {});
    const auto t2 = std::chrono::steady_clock::now();
    const auto q = pretrain::EvaluateClusters(cl.labels, truth);
    const double knn_s = std::chrono::duration<double>(t1 - t0).count(),
                 info_s = std::chrono::duration<double>(t2 - t1).count();
    nlohmann::json j = {{"images", a->n},
                        {"dim", a->dim},
                        {"k", a->k},
                        {"edges", static_cast<int64_t>(graph.edges())},
                        {"knn_seconds", knn_s},
                        {"infomap_seconds", info_s},
                        {"clustering_seconds", knn_s + info_s},
                        {"clusters", cl.clusters},
                        {"planted", a->clusters},
                        {"purity", q.purity},
                        {"nmi", q.nmi},
                        {"peak_rss_mib", PeakRssMiB()},
                        {"rss_before_clustering_mib", rss_before},
                        {"threads", ResolveThreads(a->threads)}};
    if (a->json) {
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << fmt::format(
          "clustering {} embeddings (dim {}, k {}): kNN {:.2f} s, InfoMap {:.2f} s, total {:.2f} "
          "s; "
          "{} clusters ({} planted), purity {:.3f}, NMI {:.3f}; peak RSS {:.0f} MiB ({:.0f} MiB "
          "before)\n",
          a->n, a->dim, a->k, knn_s, info_s, knn_s + info_s, cl.clusters, a->clusters, q.purity,
          q.nmi, PeakRssMiB(), rss_before);
    }
    return 0;
  };
}

}  // namespace

Runner AddPretrainCommand(CLI::App& app) { return AddPretrain(app); }
Runner AddBenchClusterCommand(CLI::App& app) { return AddBenchCluster(app); }

}  // namespace floc::cli
