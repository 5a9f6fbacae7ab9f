#pragma once
/// \file
/// Eigen vectors and matrices sized at run time but stored inline, up to the largest chain
/// the model allows (kMaxLinks): what the control cycle computes with, so that it never
/// allocates (tests/integration/cycle_allocation_test). They convert to and from
/// Eigen::VectorXd / MatrixXd; take them as Eigen::Ref<const Eigen::VectorXd> to avoid a copy.

#include <Eigen/Core>

#include "runtime/model/eel_parameters.h"

namespace anguilla::model {

/// Joint angles, velocities, setpoints: shape_dim() = n_links - 1 entries.
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxLinks - 1, 1>;
/// z = (g, p, r): state_dim() = n_links + 5 entries.
using StateVectorXd = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxLinks + 5, 1>;
/// state_dim() x state_dim(), e.g. the estimate's covariance.
using StateMatrixXd =
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxLinks + 5, kMaxLinks + 5>;

}  // namespace anguilla::model
