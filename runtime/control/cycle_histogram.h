#pragma once
/// \file
/// CycleHistogram: the real-time loop's CPU time per cycle, in fixed bins, so that a run of
/// any length keeps the same memory and the loop never allocates to record a cycle (a vector
/// of every cycle grew by 5.8 MB per hour at 200 Hz). Quantiles are exact to one bin width
/// (1 us) below the top bin's edge; a cycle beyond it (5 ms) lands in the top bin and the
/// quantile reports it as `max()` at most.
///
///   CycleHistogram h;  h.add(37.2);  h.quantile(0.99);  // us

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace anguilla::control {

class CycleHistogram {
 public:
  static constexpr double kBinUs = 1.0;
  static constexpr int kBins = 5000;  ///< up to 5 ms per cycle (20 KB)

  void add(double us) {
    if (!(us >= 0.0)) us = 0.0;  // NaN or a clock step backwards: counted as 0
    // Clamped before the conversion: a huge or infinite time cast to int is undefined.
    const int bin = static_cast<int>(std::min(us / kBinUs, kBins - 1.0));
    ++bins_[static_cast<std::size_t>(bin)];
    ++count_;
    max_ = std::max(max_, us);
  }
  std::uint64_t count() const { return count_; }
  double max() const { return max_; }
  /// The q-quantile (0..1) [us]: the upper edge of the bin holding the ceil(q n)-th smallest
  /// cycle (never above max()); NaN when empty.
  double quantile(double q) const {
    if (count_ == 0) return std::nan("");
    const auto rank = static_cast<std::uint64_t>(
        std::max(1.0, std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(count_))));
    std::uint64_t seen = 0;
    for (int b = 0; b < kBins; ++b) {
      seen += bins_[static_cast<std::size_t>(b)];
      if (seen >= rank) return std::min(max_, (b + 1) * kBinUs);
    }
    return max_;
  }

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace anguilla::control
