#pragma once
/// \file
/// Joint angle [rad] <-> drive position [counts] for one joint, from configuration.
///
///   counts = round(counts_per_radian * angle) + zero_offset_counts
///   angle  = (counts - zero_offset_counts) / counts_per_radian
/// Velocities scale without the offset (counts/s <-> rad/s). The joint angle is in the
/// model's convention (runtime/model: the paper's phi1, phi2, phi4, phi5); a negative
/// counts_per_radian flips a drive whose positive direction is the other way round.
///
/// Example: a 4096-line encoder read in quadrature behind a 100:1 gear:
///   JointScaling s{16384 * 100 / (2 * M_PI), 0};   // ~260760 counts/rad

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::can {

struct JointScaling {
  double counts_per_radian = 65536.0 / (2.0 * M_PI);  ///< default: 16-bit per turn, direct drive
  std::int32_t zero_offset_counts = 0;                ///< counts at angle 0

  /// Throws std::invalid_argument naming the value if counts_per_radian is 0 or not finite.
  void validate() const {
    if (!std::isfinite(counts_per_radian) || counts_per_radian == 0.0)
      throw std::invalid_argument(fmt::format(
          "joint scaling: counts_per_radian = {} must be finite and non-zero", counts_per_radian));
  }

  /// Throws std::invalid_argument naming the value for a non-finite angle or one whose count
  /// is outside the int32 range: neither may become a drive target (NaN would otherwise
  /// convert to INT32_MIN, a full-range move).
  std::int32_t to_counts(double radians) const {
    return checked_counts(std::round(counts_per_radian * radians) + zero_offset_counts, radians,
                          "angle", "rad");
  }
  double to_radians(std::int32_t counts) const {
    return (static_cast<double>(counts) - zero_offset_counts) / counts_per_radian;
  }
  /// As to_counts(), for velocities (no offset).
  std::int32_t to_counts_per_second(double radians_per_second) const {
    return checked_counts(std::round(counts_per_radian * radians_per_second), radians_per_second,
                          "velocity", "rad/s");
  }
  double to_radians_per_second(std::int32_t counts_per_second) const {
    return counts_per_second / counts_per_radian;
  }

 private:
  std::int32_t checked_counts(double counts, double value, const char* quantity,
                              const char* unit) const {
    // Exact bounds: int32 min is -2^31, max 2^31 - 1 (both representable in a double).
    constexpr double lo = std::numeric_limits<std::int32_t>::min();
    constexpr double hi = std::numeric_limits<std::int32_t>::max();
    if (!std::isfinite(value))
      throw std::invalid_argument(
          fmt::format("joint scaling: {} {} {} is not finite", quantity, value, unit));
    if (!(counts >= lo && counts <= hi))
      throw std::invalid_argument(fmt::format(
          "joint scaling: {} {} {} is {} counts, outside the int32 range (counts_per_radian {})",
          quantity, value, unit, counts, counts_per_radian));
    return static_cast<std::int32_t>(counts);
  }
};

}  // namespace anguilla::can
