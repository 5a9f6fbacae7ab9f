#include "runtime/gait/sqp_finish.h"

#include <algorithm>
#include <functional>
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
  // Active joint-limit samples: row (of problem.limits) held at its aimed bound.
  struct ActiveLimit {
    int row;            ///< the extreme sample of the peak
    double bound;       ///< the aimed bound it is held at (the row's lo or hi)
    Eigen::VectorXd g;  ///< the gradient at the peak time (after follow_peak)
  };
  std::vector<ActiveLimit> active;
  auto m = [&] { return static_cast<int>(active.size()); };
  // The rows by (joint, kind, sample), to follow an active peak from sample to sample.
  const int samples = problem.limits ? problem.samples : 0;
  std::vector<int> row_at;
  if (problem.limits) {
    row_at.assign(static_cast<std::size_t>(model::kMaxLinks) * 3 * samples, -1);
    for (std::size_t r = 0; r < problem.limits->size(); ++r) {
      const LimitRow& row = (*problem.limits)[r];
      row_at[(static_cast<std::size_t>(row.joint) * 3 + row.kind) * samples + row.sample] =
          static_cast<int>(r);
    }
  }
  // Samples within an eighth of the top harmonic's period belong to the same peak.
  const int neighbourhood = problem.limits ? std::max(2, samples / (4 * problem.per_joint)) : 0;
  // An active peak moves with alpha: its row becomes the extreme sample (the largest value at
  // an upper bound, the smallest at a lower one) within the neighbourhood of where it was,
  // whose value and gradient are the peak's to first order (the envelope theorem).
  auto follow_peak = [&](const Eigen::VectorXd& alpha, ActiveLimit* act) {
    const std::vector<LimitRow>& limits = *problem.limits;
    const LimitRow& at = limits[act->row];
    const double sign = act->bound == at.hi ? 1.0 : -1.0;
    const std::size_t base = (static_cast<std::size_t>(at.joint) * 3 + at.kind) * samples;
    auto row_of = [&](int sample) { return row_at[base + (sample % samples + samples) % samples]; };
    auto value = [&](int r) { return sign * limits[r].value(alpha, problem.per_joint); };
    int best = act->row;
    double best_value = value(best);
    for (int ds = -neighbourhood; ds <= neighbourhood; ++ds) {
      const int r = row_of(at.sample + ds);
      if (r >= 0 && value(r) > best_value) {
        best = r;
        best_value = value(r);
      }
    }
    act->row = best;
    const LimitRow& peak = limits[best];
    const int before = row_of(peak.sample - 1), after = row_of(peak.sample + 1);
    double shift = 0.0;  // of the parabola's vertex, in samples
    if (before >= 0 && after >= 0) {
      const double vm = value(before), vp = value(after);
      const double curvature = vm - 2.0 * best_value + vp;
      if (curvature < 0.0) shift = std::clamp(0.5 * (vm - vp) / curvature, -0.5, 0.5);
    }
    const double period = problem.basis->period();
    act->g =
        limit_gradient(*problem.basis, peak.kind,
                       limit_sample_time(period, peak.sample, samples) + shift * period / samples);
    return peak.offset +
           act->g.dot(alpha.segment(peak.joint * problem.per_joint, problem.per_joint));
  };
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
  // Where `jac` (and `jac_end`) were integrated: asked again at the same alpha (an active set
  // that changed after convergence), the constraint rows are rebuilt without integrating.
  Eigen::VectorXd jac_alpha, jac_end;
  auto constraints = [&](const Eigen::VectorXd& alpha, Eigen::VectorXd* c, Eigen::MatrixXd* a) {
    if (a && jac_alpha.size() == alpha.size() && jac_alpha == alpha) {
      end = jac_end;
    } else if (a) {
      jacobian_flow.end_state_and_jacobian(alpha, problem.z0, &end, &jac);
      jac_alpha = alpha;
      jac_end = end;
    } else {
      end = jacobian_flow.end_state(alpha, problem.z0);
    }
    c->resize(k + m());
    c->head(k) = weighted(end) + defect;
    // The active peaks move with alpha only where a Jacobian is taken (the accepted points):
    // a trial point, which may be rejected, follows them on copies.
    for (int i = 0; i < m(); ++i) {
      ActiveLimit trial = active[i];
      ActiveLimit& act = a ? active[i] : trial;
      (*c)[k + i] = follow_peak(alpha, &act) - act.bound;
    }
    if (a) {
      a->setZero(k + m(), na);
      for (int r = 0; r < k; ++r) a->row(r) = w[rows[r]] * jac.row(rows[r]);
      for (int i = 0; i < m(); ++i) {
        const LimitRow& row = (*problem.limits)[active[i].row];
        a->row(k + i).segment(row.joint * problem.per_joint, problem.per_joint) = active[i].g;
      }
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
    defect += model_c - c->head(k);
    c->head(k) = model_c;
    return true;
  };
  // Once converged: the active set's next round. Drops active peaks whose multiplier says
  // the limit pulls the wrong way, and adds every peak (a local extreme of the samples) beyond
  // the true limits that is not near an active one. True if the set changed.
  auto update_active_set = [&](const Eigen::VectorXd& alpha, const Eigen::VectorXd& lambda) {
    if (!problem.limits) return false;
    const std::vector<LimitRow>& limits = *problem.limits;
    bool changed = false;
    for (int i = m() - 1; i >= 0; --i) {
      const bool upper = active[i].bound == limits[active[i].row].hi;
      const double l = lambda.size() == k + m() ? lambda[k + i] : 0.0;
      if (upper ? l < 0.0 : l > 0.0) {
        active.erase(active.begin() + i);
        changed = true;
      }
    }
    std::vector<std::pair<double, int>> violated;  // (excess, row) of the peaks beyond a limit
    for (std::size_t r = 0; r < limits.size(); ++r) {
      const LimitRow& row = limits[r];
      const double e = row.limit_excess(alpha, problem.per_joint);
      if (e <= 0.0) continue;
      // Only a local extreme of the sampled limit is a peak of its own.
      const double sign = row.excess(alpha, problem.per_joint) > 0.0 ? 1.0 : -1.0;
      const std::size_t base = (static_cast<std::size_t>(row.joint) * 3 + row.kind) * samples;
      const double v = sign * row.value(alpha, problem.per_joint);
      bool peak = true;
      for (int ds : {-1, 1}) {
        const int other = row_at[base + (row.sample + ds + samples) % samples];
        peak = peak && (other < 0 || sign * limits[other].value(alpha, problem.per_joint) <= v);
      }
      if (peak) violated.emplace_back(e, static_cast<int>(r));
    }
    std::sort(violated.begin(), violated.end(), std::greater<>());
    for (const auto& [e, r] : violated) {
      const LimitRow& row = limits[r];
      const double bound = row.excess(alpha, problem.per_joint) > 0.0 ? row.hi : row.lo;
      bool near = false;
      for (const ActiveLimit& act : active) {
        const LimitRow& other = limits[act.row];
        const int gap = std::abs(other.sample - row.sample);
        near = near || (other.joint == row.joint && other.kind == row.kind && act.bound == bound &&
                        std::min(gap, samples - gap) <= neighbourhood);
      }
      if (near || m() + k >= na) continue;
      active.push_back({r, bound, row.g});
      changed = true;
    }
    return changed;
  };

  SqpResult result;
  result.alpha = alpha0;
  Eigen::VectorXd alpha = alpha0, c, c_next, d, lambda;
  Eigen::MatrixXd a, a_next;
  Eigen::MatrixXd h = 2.0 * Eigen::MatrixXd::Identity(na, na);
  Eigen::MatrixXd kkt;
  Eigen::VectorXd rhs;
  // [H A^T; A 0] and [-2 alpha; -c] for the current active set.
  auto build_kkt = [&](const Eigen::VectorXd& alpha_now) {
    const int rows_now = static_cast<int>(a.rows());
    kkt.setZero(na + rows_now, na + rows_now);
    kkt.topLeftCorner(na, na) = h;
    kkt.topRightCorner(na, rows_now) = a.transpose();
    kkt.bottomLeftCorner(rows_now, na) = a;
    rhs.resize(na + rows_now);
    rhs << -2.0 * alpha_now, -c;
  };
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
      build_kkt(alpha);
      const Eigen::VectorXd sol = kkt.partialPivLu().solve(rhs);
      if (sol.allFinite()) {
        const Eigen::VectorXd lambda0 = sol.segment(na, k);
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
    int rounds = 0;
    // Converged on the current active set: the next round of the set, or done.
    auto accept_convergence = [&] {
      if (rounds < options.max_limit_rounds && update_active_set(alpha, lambda)) {
        ++rounds;
        return false;
      }
      return true;
    };
    for (int it = 0; it < options.max_iterations; ++it) {
      if (out_of_time()) break;
      build_kkt(alpha);
      const Eigen::VectorXd sol = kkt.partialPivLu().solve(rhs);
      if (!sol.allFinite()) break;
      d = sol.head(na);
      lambda = sol.tail(a.rows());
      const double kkt_residual = (2.0 * alpha + a.transpose() * lambda).norm();
      if (kkt_residual <= options.kkt_tolerance * alpha.norm()) {
        if (c.norm() <= feasible) {
          if (!check_model(alpha, &c)) break;
          if (c.norm() <= feasible) {
            if (accept_convergence()) {
              result.converged = true;
              break;
            }
            if (!constraints(alpha, &c, &a)) break;
            continue;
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
          // lambda is the last KKT solve's, at the point before the projections: their steps
          // are small and leave the multipliers' signs.
          if (accept_convergence()) {
            result.converged = true;
            break;
          }
          if (!constraints(alpha, &c, &a)) break;
          continue;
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
