#include "runtime/gait/sqp_finish.h"

#include <algorithm>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "runtime/gait/basis_solver.h"

namespace anguilla::gait {

SqpResult sqp_finish(GaitFlow& flow, GaitFlow& jacobian_flow, const SqpProblem& problem,
                     const std::vector<JacobianSample>& history, const Eigen::VectorXd& alpha0,
                     const SqpOptions& options, const std::function<bool()>& out_of_time,
                     const std::function<void(const Eigen::VectorXd&, double)>& on_step) {
  const int n = flow.state_dim();
  const int na = flow.alpha_dim();
  const Eigen::VectorXd& w = problem.weights;
  std::vector<int> rows;  // the weighted pose and momentum rows
  for (int i = 0; i < model::state_index::kR && i < n; ++i)
    if (w[i] > 0.0) rows.push_back(i);
  const int k = static_cast<int>(rows.size());
  Eigen::VectorXd end;
  Eigen::MatrixXd jac;
  // With a separate Jacobian model, every evaluation inside the iteration is that model's
  // (its end state comes with its Jacobian, and is 4x cheaper than the model's own), shifted by
  // the defect c_model - c_jacobian_model measured at the last check. The defect changes by
  // the Jacobian model's relative error times the change of c, so the iteration converges to
  // where the shifted constraint vanishes; there check_model() measures the model itself, and
  // if it is not yet met, the defect is renewed and the iteration goes on.
  const bool separate = &jacobian_flow != &flow;
  Eigen::VectorXd defect = Eigen::VectorXd::Zero(k);
  auto weighted = [&](const Eigen::VectorXd& end_state) {
    const Eigen::VectorXd e = BasisSolver::state_error(end_state, problem.z_target);
    Eigen::VectorXd c(k);
    for (int r = 0; r < k; ++r) c[r] = w[rows[r]] * e[rows[r]];
    return c;
  };
  // c (and A when `a` is given) at alpha.
  auto constraints = [&](const Eigen::VectorXd& alpha, Eigen::VectorXd* c, Eigen::MatrixXd* a) {
    if (a) {
      jacobian_flow.end_state_and_jacobian(alpha, problem.z0, &end, &jac);
    } else {
      end = jacobian_flow.end_state(alpha, problem.z0);
    }
    *c = weighted(end) + defect;
    if (a) {
      a->resize(k, na);
      for (int r = 0; r < k; ++r) a->row(r) = w[rows[r]] * jac.row(rows[r]);
    }
    return c->allFinite() && (!a || a->allFinite());
  };
  // The model's own c at alpha, where `c` holds the shifted one: renews the defect.
  Eigen::VectorXd model_end, model_alpha;  // the last model evaluation and where
  auto check_model = [&](const Eigen::VectorXd& alpha, Eigen::VectorXd* c,
                         const Eigen::VectorXd* known_end = nullptr) {
    if (!separate) return true;
    model_end = known_end ? *known_end : flow.end_state(alpha, problem.z0);
    model_alpha = alpha;
    const Eigen::VectorXd model_c = weighted(model_end);
    if (!model_c.allFinite()) return false;
    defect += model_c - *c;
    *c = model_c;
    return true;
  };

  SqpResult result;
  result.alpha = alpha0;
  Eigen::VectorXd alpha = alpha0, c, c_next, d, lambda;
  Eigen::MatrixXd a, a_next;
  Eigen::MatrixXd h = 2.0 * Eigen::MatrixXd::Identity(na, na);
  Eigen::MatrixXd kkt(na + k, na + k);
  Eigen::VectorXd rhs(na + k);
  const double feasible = options.constraint_fraction * problem.tolerance;
  // Damped BFGS update of H with the step s and the Lagrangian's gradient change y.
  auto bfgs_update = [&](const Eigen::VectorXd& step, Eigen::VectorXd y) {
    const Eigen::VectorXd hs = h * step;
    const double shs = step.dot(hs);
    double sy = step.dot(y);
    if (sy < options.bfgs_damping * shs) {
      const double theta = (1.0 - options.bfgs_damping) * shs / (shs - sy);
      y = theta * y + (1.0 - theta) * hs;
      sy = step.dot(y);
    }
    if (shs > 1e-300 && sy > 1e-300) h += y * y.transpose() / sy - hs * hs.transpose() / shs;
  };
  auto weighted_rows = [&](const Eigen::MatrixXd& j) {
    Eigen::MatrixXd out(k, na);
    for (int r = 0; r < k; ++r) out.row(r) = w[rows[r]] * j.row(rows[r]);
    return out;
  };
  try {
    if (!constraints(alpha, &c, &a) || !check_model(alpha, &c, problem.start_end)) return result;
    if (options.warm_bfgs && history.size() >= 2) {
      // lambda_0 of the first KKT system (H = 2I), then the penalty stages' steps.
      kkt.setZero();
      kkt.topLeftCorner(na, na) = h;
      kkt.topRightCorner(na, k) = a.transpose();
      kkt.bottomLeftCorner(k, na) = a;
      rhs << -2.0 * alpha, -c;
      const Eigen::VectorXd sol = kkt.partialPivLu().solve(rhs);
      if (sol.allFinite()) {
        const Eigen::VectorXd lambda0 = sol.tail(k);
        for (std::size_t i = 0; i + 1 < history.size(); ++i) {
          const Eigen::VectorXd step = history[i + 1].alpha - history[i].alpha;
          if (step.squaredNorm() == 0.0) continue;
          const Eigen::MatrixXd da =
              weighted_rows(history[i + 1].jacobian) - weighted_rows(history[i].jacobian);
          if (!da.allFinite()) continue;
          bfgs_update(step, 2.0 * step + da.transpose() * lambda0);
        }
      }
    }
    for (int it = 0; it < options.max_iterations; ++it) {
      if (out_of_time()) break;
      kkt.setZero();
      kkt.topLeftCorner(na, na) = h;
      kkt.topRightCorner(na, k) = a.transpose();
      kkt.bottomLeftCorner(k, na) = a;
      rhs << -2.0 * alpha, -c;
      const Eigen::VectorXd sol = kkt.partialPivLu().solve(rhs);
      if (!sol.allFinite()) break;
      d = sol.head(na);
      lambda = sol.tail(k);
      const double kkt_residual = (2.0 * alpha + a.transpose() * lambda).norm();
      if (kkt_residual <= options.kkt_tolerance * alpha.norm()) {
        if (c.norm() <= feasible) {
          if (!check_model(alpha, &c)) break;
          if (c.norm() <= feasible) {
            result.converged = true;
            break;
          }
        }
        // Stationary but not yet feasible: minimum-norm projections onto c = 0 with the A at
        // hand, no new Jacobian. Their steps lie in the range of A^T, so they leave the cost
        // stationary to first order; each one cuts |c| by about A's relative error.
        bool restored = false;
        int moved = 0;
        for (int r = 0; r < options.restoration_steps; ++r) {
          if (out_of_time()) break;
          const Eigen::VectorXd step = -a.transpose() * (a * a.transpose()).ldlt().solve(c);
          const Eigen::VectorXd next = alpha + step;
          if (!step.allFinite() || !constraints(next, &c_next, nullptr) ||
              !(c_next.norm() < 0.5 * c.norm()))
            break;
          alpha = next;
          c = c_next;
          ++moved;
          ++result.steps;
          result.alpha = alpha;
          if (on_step) on_step(alpha, c.norm());
          if (c.norm() <= feasible) {
            if (!check_model(alpha, &c)) break;
            if (c.norm() <= feasible) {
              restored = true;
              break;
            }
          }
        }
        if (restored) {
          result.converged = true;
          break;
        }
        if (moved > 0) {  // a fresh SQP iteration from the new point, with its own A
          if (!constraints(alpha, &c, &a)) break;
          continue;
        }
      }
      // Never jump further than the gait's own size (keeps the integration in range).
      const double cap = std::max(1.0, alpha.norm());
      if (d.norm() > cap) d *= cap / d.norm();
      Eigen::VectorXd next;
      bool accepted = false;
      for (double scale = 1.0; scale > options.min_step_scale; scale *= 0.5) {
        next = alpha + scale * d;
        if (constraints(next, &c_next, nullptr) &&
            (c_next.norm() <= c.norm() ||
             (next.squaredNorm() < alpha.squaredNorm() &&
              c_next.norm() <=
                  std::max(options.max_constraint_growth * c.norm(), 10.0 * feasible)))) {
          accepted = true;
          break;
        }
      }
      if (!accepted || !constraints(next, &c_next, &a_next)) break;
      // The Lagrangian's gradient change at the new multipliers.
      const Eigen::VectorXd step = next - alpha;
      bfgs_update(step, 2.0 * step + (a_next - a).transpose() * lambda);
      alpha = next;
      c = c_next;
      a = a_next;
      ++result.steps;
      result.alpha = alpha;
      if (on_step) on_step(alpha, c.norm());
    }
  } catch (const TimeLimitReached&) {
    // The flow's deadline passed inside an evaluation: stop with the last accepted iterate.
  }
  if (separate && model_alpha.size() == result.alpha.size() && model_alpha == result.alpha)
    result.model_end = model_end;
  return result;
}

}  // namespace anguilla::gait
