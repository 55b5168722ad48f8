#include "pretrain/constraints.h"

#include <omp.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "floc/core/error.h"

namespace floc::pretrain {
namespace {

int Threads(int t) { return t > 0 ? t : omp_get_max_threads(); }

// Symmetrized, deduplicated graph from per-row neighbour lists (similarity is symmetric).
SparseGraph Symmetrize(int n, const std::vector<std::vector<std::pair<float, int32_t>>>& rows) {
  std::vector<std::pair<int64_t, float>> e;
  for (int i = 0; i < n; ++i) {
    for (const auto& [s, j] : rows[i]) {
      const int32_t a = std::min<int32_t>(i, j), b = std::max<int32_t>(i, j);
      e.emplace_back(static_cast<int64_t>(a) * n + b, s);
    }
  }
  std::sort(e.begin(), e.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  SparseGraph g;
  g.nodes = n;
  for (size_t k = 0; k < e.size(); ++k) {
    if (k > 0 && e[k].first == e[k - 1].first) continue;
    g.src.push_back(static_cast<int32_t>(e[k].first / n));
    g.dst.push_back(static_cast<int32_t>(e[k].first % n));
    g.weight.push_back(e[k].second);
  }
  return g;
}

// Keeps the k largest similarities (excluding self) above the threshold; `buf` is reused.
void TopK(const float* sim, int n, int self, const KnnOptions& o,
          std::vector<std::pair<float, int32_t>>* buf,
          std::vector<std::pair<float, int32_t>>* out) {
  buf->clear();
  for (int j = 0; j < n; ++j) {
    if (j != self && sim[j] > o.min_similarity) buf->emplace_back(sim[j], j);
  }
  const auto greater = [](const auto& x, const auto& y) {
    return x.first > y.first || (x.first == y.first && x.second < y.second);
  };
  const size_t k = std::min<size_t>(o.k, buf->size());
  std::partial_sort(buf->begin(), buf->begin() + k, buf->end(), greater);
  out->assign(buf->begin(), buf->begin() + k);
}

void CheckInputs(const Embeddings& f, const std::vector<ImageMeta>& meta, const KnnOptions& o) {
  if (static_cast<size_t>(f.rows()) != meta.size())
    throw Error("RefinedKnn: embeddings and metadata differ in count");
  if (o.k < 1) throw Error("RefinedKnn: k must be at least 1");
  if (!f.allFinite()) throw Error("RefinedKnn: embeddings contain NaN or Inf");
}

}  // namespace

SparseGraph RefinedKnn(const Embeddings& f, const std::vector<ImageMeta>& meta,
                       const KnnOptions& o) {
  CheckInputs(f, meta, o);
  const int n = static_cast<int>(f.rows());
  const int block = std::max(1, o.block_rows);
  const float lam = static_cast<float>(o.lambda);
  std::vector<std::vector<std::pair<float, int32_t>>> rows(n);
  const int blocks = (n + block - 1) / block;
#pragma omp parallel num_threads(Threads(o.threads))
  {
    Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> s;
    std::vector<std::pair<float, int32_t>> buf;
    buf.reserve(n);
#pragma omp for schedule(dynamic)
    for (int b = 0; b < blocks; ++b) {
      const int r0 = b * block, r1 = std::min(n, r0 + block);
      s.noalias() = f.middleRows(r0, r1 - r0) * f.transpose();  // cos, one GEMM per block
      for (int i = r0; i < r1; ++i) {
        float* row = s.row(i - r0).data();
        if (lam != 0.0f) {
          for (int j = 0; j < n; ++j)
            row[j] += lam * ConstraintValue(meta[i], meta[j]);  // 1 - R = cos + lambda M
        }
        TopK(row, n, i, o, &buf, &rows[i]);
      }
    }
  }
  return Symmetrize(n, rows);
}

Eigen::MatrixXf RefinedDistanceDense(const Embeddings& f, const std::vector<ImageMeta>& meta,
                                     double lambda) {
  const int n = static_cast<int>(f.rows());
  Eigen::MatrixXf r(n, n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const float cos = f.row(i).dot(f.row(j));
      r(i, j) = (1.0f - cos) - static_cast<float>(lambda) * ConstraintValue(meta[i], meta[j]);
    }
  }
  return r;
}

SparseGraph KnnFromDense(const Eigen::MatrixXf& r, const KnnOptions& o) {
  const int n = static_cast<int>(r.rows());
  std::vector<std::vector<std::pair<float, int32_t>>> rows(n);
  std::vector<std::pair<float, int32_t>> buf;
  std::vector<float> sim(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) sim[j] = 1.0f - r(i, j);
    TopK(sim.data(), n, i, o, &buf, &rows[i]);
  }
  return Symmetrize(n, rows);
}

LambdaFit FitLambda(const Embeddings& f, const std::vector<ImageMeta>& meta,
                    const std::vector<int>& labels, const SparseGraph& g, double max_lambda) {
  struct Pair {
    double cos, m, y;
  };
  std::vector<Pair> pairs;
  auto add = [&](int i, int j) {
    if (labels[i] < 0 || labels[j] < 0 || i == j) return;
    pairs.push_back({f.row(i).dot(f.row(j)), ConstraintValue(meta[i], meta[j]),
                     labels[i] == labels[j] ? 1.0 : 0.0});
  };
  // The graph's edges are the decisions the clustering makes: far pairs are separated by
  // appearance alone whatever lambda is, and would only inflate a.
  for (size_t e = 0; e < g.edges(); ++e) add(g.src[e], g.dst[e]);
  LambdaFit fit;
  fit.pairs = static_cast<int>(pairs.size());
  double pos = 0;
  for (const auto& p : pairs) pos += p.y;
  if (pos == 0 || pos == pairs.size()) return fit;
  // Class-balanced weights, a small ridge for stability; Newton's method on (a, l, b).
  const double wp = 0.5 / pos, wn = 0.5 / (pairs.size() - pos), ridge = 1e-6;
  Eigen::Vector3d theta(1.0, 0.0, 0.0);
  for (int it = 0; it < 50; ++it) {
    Eigen::Vector3d grad = -ridge * theta;
    Eigen::Matrix3d hess = -ridge * Eigen::Matrix3d::Identity();
    for (const auto& p : pairs) {
      const Eigen::Vector3d x(p.cos, p.m, 1.0);
      const double z = std::clamp(theta.dot(x), -40.0, 40.0), s = 1.0 / (1.0 + std::exp(-z)),
                   w = p.y > 0 ? wp : wn;
      grad += w * (p.y - s) * x;
      hess -= w * s * (1 - s) * x * x.transpose();
    }
    const Eigen::Vector3d step = hess.ldlt().solve(grad);
    theta -= step;
    if (!theta.allFinite()) return fit;
    if (step.norm() < 1e-9) break;
  }
  fit.a = theta[0];
  fit.l = theta[1];
  fit.b = theta[2];
  if (fit.a <= 0) return fit;
  fit.lambda = std::clamp(fit.l / fit.a, 0.0, max_lambda);
  fit.ok = true;
  return fit;
}

}  // namespace floc::pretrain
