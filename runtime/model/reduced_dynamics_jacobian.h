#pragma once
/// \file
/// Hand-derived Jacobians of the reduced dynamics, F_z = d zdot / d z and F_u = d zdot / d u
/// (reduced_dynamics.h), for the basis solver's forward sensitivities.
///
/// The derivation differentiates each step of state_derivative along one direction at a time
/// (a joint angle r_k, a joint velocity u_j, the heading theta or a momentum component p_k),
/// using the chain's structure: link poses depend on r only, with d beta_i / d r_k = 1 when
/// joint k lies between link i and the body link; shape velocities are S_i(r) u with
/// dc_i/dr the same S_i; xi = I^-1 (p - I_A u) gives d xi = I^-1 (dp - d(I_A u) - dI xi).
/// Columns x and y of F_z are zero (the dynamics are invariant under translation).
/// tests/unit/model/reduced_dynamics_jacobian_test.cpp checks every entry against ceres::Jet.

#include <Eigen/Core>

#include "runtime/model/eel_parameters.h"

namespace anguilla::model {

/// zdot (state_dim), F_z (state_dim x state_dim) and F_u (state_dim x shape_dim) at (z, u).
void state_derivative_and_jacobians(const EelParameters& params, const double* z, const double* u,
                                    double* zdot, Eigen::MatrixXd* f_z, Eigen::MatrixXd* f_u);

}  // namespace anguilla::model
