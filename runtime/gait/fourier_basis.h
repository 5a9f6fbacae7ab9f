#pragma once
/// \file
/// Truncated Fourier basis for joint velocities (the Basis Algorithm's inputs).
///
/// Over one period T, with w = 2 pi / T and c = sqrt(2 / T), joint j's velocity is
///   u_j(t) = sum_{f=1..F} a_jf c sin(f w t) + b_jf c cos(f w t)
/// (for T = 2 pi, c = 1/sqrt(pi): the paper's basis). The functions are orthonormal in
/// L2[0, T], so the cost int_0^T |u|^2 dt equals |alpha|^2 exactly.
///
/// alpha is joint-major: for joint j, entries [2F j, 2F j + F) are a_j1..a_jF (sine) and
/// [2F j + F, 2F (j+1)) are b_j1..b_jF (cosine).
///
/// The inputs are periodic with zero mean, so the shape returns: r(T) = r(0). The shape is
/// known in closed form: r_j(t) = r_j(0) + sum_f a_jf c (1 - cos(f w t)) / (f w)
///                                       + b_jf c sin(f w t) / (f w).

#include <Eigen/Core>

#include "runtime/model/inline_vectors.h"

namespace anguilla::gait {

/// The paper's period, T = 2 pi (nondimensional time).
inline constexpr double kPaperPeriod = 6.283185307179586;

class FourierBasis {
 public:
  /// harmonics F and period T [time units of the model] in the ranges of gait_ranges.h.
  /// Throws model::FieldError naming `harmonics` or `period`.
  FourierBasis(int harmonics, double period);

  int harmonics() const { return harmonics_; }
  double period() const { return period_; }
  /// Coefficients per joint, 2F.
  int per_joint() const { return 2 * harmonics_; }

  /// The 2F basis values at time t: (c sin(w t), ..., c sin(F w t), c cos(w t), ...).
  void values(double t, double* out) const;
  /// Their integrals from 0 to t (the shape displacement per unit coefficient).
  void integrals(double t, double* out) const;

  /// Joint velocities u(t) (length `joints`) for alpha (length joints * 2F). Allocates
  /// nothing (gait playback samples it every control cycle).
  model::JointVector velocity(const Eigen::VectorXd& alpha, int joints, double t) const;
  /// Shape displacement r(t) - r(0).
  model::JointVector displacement(const Eigen::VectorXd& alpha, int joints, double t) const;

  /// out_j = sum_k alpha[j * per_joint + k] phi[k] for j < joints: a joint-major alpha applied
  /// to basis values (or their integrals) phi. No checks: the hot path of the solver.
  static void combine(const double* alpha, int joints, int per_joint, const double* phi,
                      double* out);

 private:
  int harmonics_;
  double period_;
  double omega_;
  double scale_;
};

}  // namespace anguilla::gait
