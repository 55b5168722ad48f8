#include "pretrain/clustering.h"

#include <fmt/format.h>
#include <igraph/igraph.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

#include "floc/core/error.h"

namespace floc::pretrain {
namespace {

void Check(igraph_error_t e, const char* what) {
  if (e != IGRAPH_SUCCESS)
    throw Error(fmt::format("igraph: {} failed: {}", what, igraph_strerror(e)));
}

// RAII holders for the igraph objects.
struct Graph {
  igraph_t g;
  bool made = false;
  ~Graph() {
    if (made) igraph_destroy(&g);
  }
};
struct IntVec {
  igraph_vector_int_t v;
  explicit IntVec(igraph_integer_t n) { Check(igraph_vector_int_init(&v, n), "vector_int_init"); }
  ~IntVec() { igraph_vector_int_destroy(&v); }
};
struct RealVec {
  igraph_vector_t v;
  explicit RealVec(igraph_integer_t n) { Check(igraph_vector_init(&v, n), "vector_init"); }
  ~RealVec() { igraph_vector_destroy(&v); }
};

}  // namespace

Clustering InfoMapClusters(const SparseGraph& sg, const ClusterOptions& o) {
  if (sg.nodes <= 0) throw Error("InfoMapClusters: empty graph");
  for (size_t e = 0; e < sg.edges(); ++e) {
    if (!(sg.weight[e] > 0) || !std::isfinite(sg.weight[e])) {
      throw Error(fmt::format("InfoMapClusters: edge {} has weight {} (must be positive)", e,
                              sg.weight[e]));
    }
  }
  // igraph's error handler aborts by default; errors become return codes we turn into floc::Error.
  igraph_set_error_handler(igraph_error_handler_ignore);
  igraph_rng_seed(igraph_rng_default(), static_cast<igraph_uint_t>(o.seed));
  IntVec edges(static_cast<igraph_integer_t>(2 * sg.edges()));
  for (size_t e = 0; e < sg.edges(); ++e) {
    VECTOR(edges.v)[2 * e] = sg.src[e];
    VECTOR(edges.v)[2 * e + 1] = sg.dst[e];
  }
  Graph g;
  Check(igraph_create(&g.g, &edges.v, sg.nodes, IGRAPH_UNDIRECTED), "create");
  g.made = true;
  RealVec w(static_cast<igraph_integer_t>(sg.edges()));
  for (size_t e = 0; e < sg.edges(); ++e) VECTOR(w.v)[e] = sg.weight[e];
  IntVec membership(0);
  igraph_real_t codelength = 0;
  Check(igraph_community_infomap(&g.g, &w.v, nullptr, std::max(1, o.trials), &membership.v,
                                 &codelength),
        "community_infomap");

  const int n = sg.nodes;
  std::map<int, int> size;
  for (int i = 0; i < n; ++i) ++size[static_cast<int>(VECTOR(membership.v)[i])];
  // Dense ids, largest cluster first (ties by igraph's id), outliers -1.
  std::vector<std::pair<int, int>> order;
  for (const auto& [id, s] : size) order.emplace_back(-s, id);
  std::sort(order.begin(), order.end());
  std::map<int, int> dense;
  for (const auto& [neg, id] : order) {
    if (-neg >= o.min_cluster_size) dense[id] = static_cast<int>(dense.size());
  }
  Clustering c;
  c.labels.resize(n);
  c.codelength = codelength;
  c.clusters = static_cast<int>(dense.size());
  for (int i = 0; i < n; ++i) {
    const auto it = dense.find(static_cast<int>(VECTOR(membership.v)[i]));
    c.labels[i] = it == dense.end() ? -1 : it->second;
    c.outliers += it == dense.end();
  }
  return c;
}

Embeddings Centroids(const Embeddings& f, const Clustering& c) {
  Embeddings m = Embeddings::Zero(c.clusters, f.cols());
  for (size_t i = 0; i < c.labels.size(); ++i) {
    if (c.labels[i] >= 0) m.row(c.labels[i]) += f.row(static_cast<Eigen::Index>(i));
  }
  for (int k = 0; k < c.clusters; ++k) {
    const float norm = m.row(k).norm();
    if (norm > 0) m.row(k) /= norm;
  }
  return m;
}

ClusterQuality EvaluateClusters(const std::vector<int>& labels, const std::vector<int>& rooms) {
  if (labels.size() != rooms.size())
    throw Error("EvaluateClusters: labels and rooms differ in count");
  std::map<std::pair<int, int>, int> joint;
  std::map<int, int> per_label, per_room;
  int n = 0;
  for (size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] < 0 || rooms[i] < 0) continue;
    ++joint[{labels[i], rooms[i]}];
    ++per_label[labels[i]];
    ++per_room[rooms[i]];
    ++n;
  }
  ClusterQuality q;
  q.images = n;
  if (n == 0) return q;
  std::map<int, int> majority;
  for (const auto& [key, count] : joint) majority[key.first] = std::max(majority[key.first], count);
  double pure = 0;
  for (const auto& [l, m] : majority) pure += m;
  q.purity = pure / n;
  auto entropy = [n](const std::map<int, int>& counts) {
    double h = 0;
    for (const auto& [k, c] : counts) h -= (double(c) / n) * std::log(double(c) / n);
    return h;
  };
  double mi = 0;
  for (const auto& [key, c] : joint) {
    const double pxy = double(c) / n, px = double(per_label[key.first]) / n,
                 py = double(per_room[key.second]) / n;
    mi += pxy * std::log(pxy / (px * py));
  }
  const double hl = entropy(per_label), hr = entropy(per_room);
  q.nmi = (hl + hr) > 0 ? 2 * mi / (hl + hr) : 1.0;
  return q;
}

}  // namespace floc::pretrain
