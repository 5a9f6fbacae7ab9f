#pragma once
/// \file
/// Explicit Runge-Kutta methods as Butcher tableaux, for the gait machinery's fixed-step
/// integrations of zdot = F(t, z) (simulation, the solver's flow and its forward
/// sensitivities: one step formula for all three, so they are the same discrete map).
///
/// A step of size h from (t, z): stage i is K_i = F(t + c_i h, z + h sum_{j<i} a_ij K_j), and
/// z += h sum_i b_i K_i. The methods:
/// - rk4: the classical fourth-order method (4 stages). Global error O(h^4).
/// - rk6: Butcher's sixth-order method (7 stages, rational coefficients).
/// - rk8: the eighth-order formula of Dormand and Prince's DOP853 (12 stages; Hairer,
///   Norsett, Wanner, Solving ODEs I, sec. II.10), used with a fixed step here.
/// Error per cost on REEL II's forward wave (end state after one period T = 2 pi against an
/// rk8 run at 4096 steps; `anguilla gait bench` prints the current figures):
///   rk4 128 steps (512 evaluations) 1.5e-5, 512 steps (2048) 4.3e-8;
///   rk6 128 steps (896) 5e-7, 256 steps (1792) 6e-9;
///   rk8 32 steps (384) 2.3e-6, 64 steps (768) 7.4e-9, 96 steps (1152) 2.4e-10.
/// The drag makes the momentum equation stiff: rk4 and rk6 diverge at 32 steps per period,
/// rk8 at 16 (its stability region reaches further along the negative real axis), hence each
/// method's largest step `max_step`.
///
/// Example:
///   const ButcherTableau& m = butcher_tableau(Integrator::kRk8);
///   explicit_rk_step(m, [&](int i, const Vec& zs, Vec& k) { k = f(t + m.c[i] * h, zs); }, h,
///                    z, stages);

#include <array>
#include <string>

namespace anguilla::model {

enum class Integrator { kRk4, kRk6, kRk8 };

/// "rk4", "rk6", "rk8".
const char* to_string(Integrator integrator);
/// Parses "rk4", "rk6" or "rk8"; throws model::FieldError (`integrator`) naming the value.
Integrator integrator_from_string(const std::string& name);

inline constexpr int kMaxRkStages = 12;

struct ButcherTableau {
  Integrator integrator;
  int stages;
  int order;
  /// Largest stable step on REEL II's drag at the paper's period (model time units), with a
  /// margin of 2 on the step where it diverges: rk4 and rk6 2 pi / 64 (both diverge at
  /// 2 pi / 32), rk8 2 pi / 32 (diverges at 2 pi / 16).
  double max_step;
  std::array<double, kMaxRkStages> c;
  std::array<std::array<double, kMaxRkStages>, kMaxRkStages> a;  ///< strictly lower triangular
  std::array<double, kMaxRkStages> b;
};

const ButcherTableau& butcher_tableau(Integrator integrator);

/// One step of size h with the right-hand side given per stage: rhs(i, z_i, K_i) for
/// i = 0..stages-1, stage i at time t + c_i h. Stages run in order, so a caller may carry its
/// own stage quantities along (the flow's sensitivities do). `k` holds the stages (sized by
/// the caller to the state's size: no allocation here).
template <typename Vector, typename StageRhs>
void explicit_rk_step(const ButcherTableau& m, const StageRhs& rhs, double h, Vector& z,
                      std::array<Vector, kMaxRkStages>& k, Vector& stage) {
  for (int i = 0; i < m.stages; ++i) {
    stage = z;
    for (int j = 0; j < i; ++j)
      if (m.a[i][j] != 0.0) stage += (h * m.a[i][j]) * k[j];
    rhs(i, stage, k[i]);
  }
  for (int i = 0; i < m.stages; ++i)
    if (m.b[i] != 0.0) z += (h * m.b[i]) * k[i];
}

}  // namespace anguilla::model
