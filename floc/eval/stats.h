#pragma once
// The statistics of the tables: a row's spread over training seeds, Wilson intervals of a
// recall, and the paired comparison of two rows evaluated on the same test items (a bootstrap
// over test floors and seeds of the recall difference, and McNemar's exact test). Torch-free.
//
// Written by hand: none of the stack's libraries (Eigen, OpenCV, igraph) offers a cluster
// bootstrap or an exact McNemar test, and both are a few lines.
#include <cstdint>
#include <string>
#include <vector>

namespace floc::eval {

struct SeedSummary {
  int seeds = 0;
  double mean = 0, std = 0, min = 0, max = 0;  // std: sample standard deviation (0 for 1 seed)
};
SeedSummary SummarizeSeeds(const std::vector<double>& values);

struct Interval {
  double low = 0, high = 0;
};
// The 95 % Wilson score interval of k successes in n trials (z = 1.96).
Interval WilsonInterval(int k, int n, double z = 1.959963984540054);

// Two-sided exact McNemar test of paired binary outcomes: b pairs where only A succeeds, c
// where only B does; p = min(1, 2 P(X <= min(b, c))) for X ~ Binomial(b + c, 1/2); 1 when
// b + c = 0.
double McNemarExactP(int64_t b, int64_t c);

// One row's outcomes on a table's test items: success[s][i] for seed s and item i, and the
// test floor of each item (floor[i] in [0, floors)).
struct PairedOutcomes {
  std::vector<std::vector<uint8_t>> a, b;  // seeds x items, the same items in the same order
  std::vector<int> floor;                  // items
  int floors = 0;
};

struct Comparison {
  double diff = 0;                 // mean over A's seeds minus mean over B's seeds (fraction)
  double ci_low = 0, ci_high = 0;  // 95 % percentile interval of the bootstrap
  double p_mcnemar = 1;            // McNemar over seed pairs (s of A with s of B), pooled
  int64_t only_a = 0, only_b = 0;  // the discordant pairs it counts
  bool Outside() const { return ci_low > 0 || ci_high < 0; }  // the interval excludes 0
};
// The bootstrap resamples test floors with replacement (all items of a drawn floor, which keeps
// the correlation of the frames of one floor) and, independently, the seeds of each row; each
// resample's statistic is the difference of the seed-mean recalls over the drawn items.
// Deterministic for a given `rng_seed`.
Comparison CompareRows(const PairedOutcomes& p, int resamples = 2000, uint64_t rng_seed = 0);

}  // namespace floc::eval
