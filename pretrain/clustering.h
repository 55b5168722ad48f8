#pragma once
// Pseudo-labels: InfoMap (Rosvall & Bergstrom 2008) on the sparse similarity graph, through
// igraph's igraph_community_infomap; clusters below a minimum size are outliers (-1) for the
// epoch. Also the evaluation against hidden room ids (purity, NMI). Torch-free.
#include <cstdint>
#include <vector>

#include "pretrain/constraints.h"

namespace floc::pretrain {

struct ClusterOptions {
  int trials = 2;            // InfoMap restarts (igraph nb_trials)
  int min_cluster_size = 4;  // smaller clusters are outliers
  uint64_t seed = 0;         // igraph's RNG, for reproducible partitions
};

struct Clustering {
  std::vector<int> labels;  // per node: 0..clusters-1 (largest first), or -1 for outliers
  int clusters = 0;
  int outliers = 0;
  double codelength = 0;
};

Clustering InfoMapClusters(const SparseGraph& graph, const ClusterOptions& options);

// Cluster centroids (mean embedding, L2-normalized), clusters x d.
Embeddings Centroids(const Embeddings& f, const Clustering& c);

struct ClusterQuality {
  double purity = 0;  // sum over clusters of the majority room count / clustered images
  double nmi = 0;     // normalized mutual information (arithmetic-mean normalization)
  int images = 0;     // images counted: clustered (not outliers) and inside a room
};
// EVALUATION ONLY: labels against the hidden room ids (-1 ignored on either side).
ClusterQuality EvaluateClusters(const std::vector<int>& labels, const std::vector<int>& rooms);

}  // namespace floc::pretrain
