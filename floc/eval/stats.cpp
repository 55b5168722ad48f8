#include "floc/eval/stats.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "floc/core/error.h"

namespace floc::eval {

SeedSummary SummarizeSeeds(const std::vector<double>& v) {
  SeedSummary s;
  s.seeds = static_cast<int>(v.size());
  if (v.empty()) return s;
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  if (v.size() > 1) {
    double sq = 0;
    for (double x : v) sq += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(sq / (v.size() - 1));
  }
  return s;
}

Interval WilsonInterval(int k, int n, double z) {
  FLOC_CHECK(n > 0 && k >= 0 && k <= n, fmt::format("wilson: {} of {}", k, n));
  const double p = static_cast<double>(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

double McNemarExactP(int64_t b, int64_t c) {
  FLOC_CHECK(b >= 0 && c >= 0, "mcnemar: negative counts");
  const int64_t n = b + c, k = std::min(b, c);
  if (n == 0) return 1.0;
  // P(X <= k) for X ~ Binomial(n, 1/2), summed in log space (n may be thousands).
  const double log_half_n = -static_cast<double>(n) * std::log(2.0);
  const double lg_n = std::lgamma(static_cast<double>(n) + 1);
  double tail = 0;
  for (int64_t i = 0; i <= k; ++i) {
    tail += std::exp(lg_n - std::lgamma(static_cast<double>(i) + 1) -
                     std::lgamma(static_cast<double>(n - i) + 1) + log_half_n);
  }
  return std::min(1.0, 2 * tail);
}

namespace {

// successes[s][f]: successes of seed s on floor f.
std::vector<std::vector<double>> PerFloor(const std::vector<std::vector<uint8_t>>& rows,
                                          const std::vector<int>& floor, int floors) {
  std::vector<std::vector<double>> out(rows.size(), std::vector<double>(floors, 0.0));
  for (size_t s = 0; s < rows.size(); ++s)
    for (size_t i = 0; i < floor.size(); ++i) out[s][floor[i]] += rows[s][i];
  return out;
}

double Percentile(std::vector<double> sorted, double q) {
  std::sort(sorted.begin(), sorted.end());
  const double pos = q * (sorted.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos)), hi = std::min(sorted.size() - 1, lo + 1);
  return sorted[lo] + (pos - lo) * (sorted[hi] - sorted[lo]);
}

}  // namespace

Comparison CompareRows(const PairedOutcomes& p, int resamples, uint64_t rng_seed) {
  const size_t items = p.floor.size();
  FLOC_CHECK(!p.a.empty() && !p.b.empty(), "compare: a row without seeds");
  FLOC_CHECK(items > 0 && p.floors > 0, "compare: no test items");
  FLOC_CHECK(resamples > 0, "compare: resamples must be positive");
  for (const auto* rows : {&p.a, &p.b})
    for (const auto& r : *rows)
      FLOC_CHECK(r.size() == items,
                 fmt::format("compare: {} outcomes for {} items", r.size(), items));
  for (int f : p.floor) FLOC_CHECK(f >= 0 && f < p.floors, fmt::format("compare: floor {}", f));
  const auto sa = PerFloor(p.a, p.floor, p.floors), sb = PerFloor(p.b, p.floor, p.floors);
  std::vector<double> n_floor(p.floors, 0.0);
  for (int f : p.floor) n_floor[f] += 1;

  auto mean_recall = [&](const std::vector<std::vector<double>>& s, const std::vector<int>& seeds,
                         const std::vector<double>& weight) {
    double n = 0;
    for (int f = 0; f < p.floors; ++f) n += weight[f] * n_floor[f];
    double sum = 0;
    for (int k : seeds) {
      double hits = 0;
      for (int f = 0; f < p.floors; ++f) hits += weight[f] * s[k][f];
      sum += hits / n;
    }
    return sum / seeds.size();
  };
  std::vector<int> all_a(p.a.size()), all_b(p.b.size());
  std::iota(all_a.begin(), all_a.end(), 0);
  std::iota(all_b.begin(), all_b.end(), 0);
  const std::vector<double> ones(p.floors, 1.0);
  Comparison c;
  c.diff = mean_recall(sa, all_a, ones) - mean_recall(sb, all_b, ones);

  std::mt19937_64 rng(rng_seed);
  std::uniform_int_distribution<int> pick_floor(0, p.floors - 1);
  std::uniform_int_distribution<int> pick_a(0, static_cast<int>(p.a.size()) - 1),
      pick_b(0, static_cast<int>(p.b.size()) - 1);
  std::vector<double> diffs;
  diffs.reserve(resamples);
  std::vector<double> weight(p.floors);
  std::vector<int> seeds_a(p.a.size()), seeds_b(p.b.size());
  for (int r = 0; r < resamples; ++r) {
    std::fill(weight.begin(), weight.end(), 0.0);
    double drawn = 0;
    for (int f = 0; f < p.floors; ++f) {
      const int g = pick_floor(rng);
      weight[g] += 1;
      drawn += n_floor[g];
    }
    for (auto& k : seeds_a) k = pick_a(rng);
    for (auto& k : seeds_b) k = pick_b(rng);
    if (drawn == 0) continue;  // only floors without items (cannot happen when all have some)
    diffs.push_back(mean_recall(sa, seeds_a, weight) - mean_recall(sb, seeds_b, weight));
  }
  c.ci_low = Percentile(diffs, 0.025);
  c.ci_high = Percentile(diffs, 0.975);
  for (size_t s = 0; s < std::min(p.a.size(), p.b.size()); ++s) {
    for (size_t i = 0; i < items; ++i) {
      c.only_a += p.a[s][i] && !p.b[s][i];
      c.only_b += !p.a[s][i] && p.b[s][i];
    }
  }
  c.p_mcnemar = McNemarExactP(c.only_a, c.only_b);
  return c;
}

}  // namespace floc::eval
