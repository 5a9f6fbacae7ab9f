#include "runtime/control/cycle_histogram.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace anguilla::control {
namespace {

// Against the exact quantile of the sorted samples (the independent reference): within one
// bin width, for a long-tailed distribution like a loaded host's cycle times.
TEST(CycleHistogram, QuantilesMatchTheSortedSamplesToABin) {
  std::mt19937 rng(3);
  std::lognormal_distribution<double> cycle(std::log(40.0), 0.6);
  CycleHistogram h;
  std::vector<double> all;
  for (int k = 0; k < 100000; ++k) {
    const double us = cycle(rng);
    h.add(us);
    all.push_back(us);
  }
  std::sort(all.begin(), all.end());
  for (double q : {0.01, 0.5, 0.9, 0.99, 0.999}) {
    const double exact = all[static_cast<std::size_t>(std::ceil(q * all.size())) - 1];
    EXPECT_NEAR(h.quantile(q), exact, CycleHistogram::kBinUs) << q;
    EXPECT_GE(h.quantile(q), exact) << "the bin's upper edge: never optimistic";
  }
  EXPECT_EQ(h.count(), all.size());
  EXPECT_DOUBLE_EQ(h.max(), all.back());
  EXPECT_DOUBLE_EQ(h.quantile(1.0), all.back());
}

TEST(CycleHistogram, EdgesAndEmpty) {
  CycleHistogram h;
  EXPECT_TRUE(std::isnan(h.quantile(0.5)));
  h.add(50000.0);  // beyond the top bin: reported as the max
  h.add(NAN);      // counted as 0
  EXPECT_EQ(h.count(), 2u);
  EXPECT_DOUBLE_EQ(h.quantile(1.0), 5000.0);
  EXPECT_DOUBLE_EQ(h.max(), 50000.0);
  EXPECT_DOUBLE_EQ(h.quantile(0.5), CycleHistogram::kBinUs);
  // Times no int holds go to the top bin too.
  h.add(INFINITY);
  h.add(1e300);
  EXPECT_EQ(h.count(), 4u);
  EXPECT_DOUBLE_EQ(h.quantile(1.0), 5000.0);
  EXPECT_EQ(h.max(), INFINITY);
}

}  // namespace
}  // namespace anguilla::control
