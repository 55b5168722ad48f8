#pragma once
// The episode constraints and the refined distance of the method (paper eq. 2-3):
// D_ij = 1 - cos(f_i, f_j), M_ij by four rules (first match wins, else 0), R = D - lambda M.
// R is never stored densely: RefinedKnn keeps each image's k nearest neighbours under R,
// computed block by block from the embeddings (one GEMM per block of rows). Torch-free.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "pretrain/collection.h"

namespace floc::pretrain {

using Embeddings = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic,
                                 Eigen::RowMajor>;  // N x d, rows L2-normalized

// Rule values (paper): different scenes -1; same capture position +1; same episode and both
// easy +0.5; same episode and both hard -0.5; otherwise 0.
inline float ConstraintValue(const ImageMeta& a, const ImageMeta& b) {
  if (a.scene != b.scene) return -1.0f;
  if (a.position == b.position) return 1.0f;
  if (a.episode == b.episode) {
    if (a.difficulty == Difficulty::kEasy && b.difficulty == Difficulty::kEasy) return 0.5f;
    if (a.difficulty == Difficulty::kHard && b.difficulty == Difficulty::kHard) return -0.5f;
  }
  return 0.0f;
}

// Undirected weighted graph, edges stored once with src < dst.
struct SparseGraph {
  int nodes = 0;
  std::vector<int32_t> src, dst;
  std::vector<float> weight;
  size_t edges() const { return src.size(); }
};

struct KnnOptions {
  int k = 10;                   // neighbours per image under R
  float min_similarity = 0.0f;  // an edge needs similarity 1 - R above this
  double lambda = 0.0;          // refinement strength; 0 is plain cosine distance
  int threads = 0;              // 0: all cores
  int block_rows = 256;         // rows per GEMM block (memory: block_rows x N floats per thread)
};

// The kNN graph under R with edge weight 1 - R_ij (= cos_ij + lambda M_ij), symmetrized (an
// edge when either end lists the other).
SparseGraph RefinedKnn(const Embeddings& f, const std::vector<ImageMeta>& meta,
                       const KnnOptions& options);

// Plain versions for tests and small N: the dense R, and the kNN graph taken from it.
Eigen::MatrixXf RefinedDistanceDense(const Embeddings& f, const std::vector<ImageMeta>& meta,
                                     double lambda);
SparseGraph KnnFromDense(const Eigen::MatrixXf& r, const KnnOptions& options);

// "Learnable" lambda (ours; the paper gives no mechanism). A pairwise calibration
//   P(same cluster | i, j) = sigmoid(a cos_ij + l M_ij + b)
// is fitted by (class-balanced) logistic regression, Newton's method, to the current
// pseudo-labels on the pairs of the kNN graph (the pairs whose fate the clustering decides). Since
// a cos + l M = a (1 - (D - (l / a) M)), the refined distance that ranks pairs as the fitted
// model does is R = D - (l / a) M, so lambda = l / a, clamped to [0, max_lambda].
struct LambdaFit {
  double lambda = 0, a = 0, l = 0, b = 0;
  int pairs = 0;
  bool ok = false;  // false when the pairs hold one class only or a <= 0 (lambda then unchanged)
};
LambdaFit FitLambda(const Embeddings& f, const std::vector<ImageMeta>& meta,
                    const std::vector<int>& labels, const SparseGraph& graph, double max_lambda);

}  // namespace floc::pretrain
