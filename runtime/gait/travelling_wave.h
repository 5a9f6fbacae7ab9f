#pragma once
/// \file
/// Travelling waves: the reference gaits of the three primitives, and the primitives' targets.
///
/// Every wave is, in relative angles psi_k = theta_{k+1} - theta_k (k = 1..n-1, head to tail),
///   psi_k(t) = c_k + a sin(w t - phi_k),   a = pi/6, w = 2 pi / T,
/// so u = psi_dot is first-harmonic only and the cost is J = (n-1) a^2 w^2 T / 2
/// (= 4 pi a^2 = 3.445 for REEL II at T = 2 pi). Offsets c_k cost nothing: they are the
/// initial shape. Phases and offsets:
/// - forward:  phi_k = (k-1) pi/2, c = 0. The wave runs head -> tail, so the eel swims head
///             first: towards -x of the body frame (eel_parameters.h).
/// - turn:     front half phi = (0, pi/2) runs head -> tail, rear half phi = (pi/2, 0) runs
///             tail -> head; offsets c = (pi/4, pi/4, 5pi/24, pi/24) bend the body so the two
///             halves' opposite thrusts make a couple. Found by a grid search maximising
///             |dtheta| - 3 |dxy| over one period from rest (REEL II defaults): it turns by
///             -0.57 rad (clockwise) and drifts 0.03 (0.3% of the body length) per period.
/// - parallel: waves run outwards from the middle (phi = (0, -pi/2, -pi/2, 0)) on a U-shaped
///             body (c = (pi/6, pi/4, pi/4, pi/6)); the gait is symmetric front-to-back, so
///             x and theta return exactly and the eel moves 0.84 along -y per period.
/// `reverse` runs a primitive the other way: forward swims tail first (phi_k -> -phi_k, the
/// wave runs tail -> head); turn and parallel are mirrored (psi -> -psi), turning
/// counter-clockwise and moving towards +y. For n != 5 the same phase law is used per joint
/// (forward: (k-1) pi/2; turn and parallel: the front/rear half patterns counted from the
/// middle) with REEL II's offsets reused, not re-tuned: those waves do move the chain, but they
/// were designed and tested for REEL II only (a 7-link turn wave drifts about as far as it
/// turns).

#include <string>

#include <Eigen/Core>

#include "runtime/gait/gait.h"
#include "runtime/model/eel_parameters.h"

namespace anguilla::gait {

enum class Primitive { kForward, kTurn, kParallel };

const char* to_string(Primitive primitive);
/// Parses "forward", "turn" or "parallel"; throws std::invalid_argument naming the value.
Primitive primitive_from_string(const std::string& name);

/// A travelling wave as a gait plus the shape it starts from.
struct TravellingWave {
  Primitive primitive = Primitive::kForward;
  bool reversed = false;
  Gait gait;               ///< first harmonic only; alpha sized for `harmonics`
  Eigen::VectorXd shape0;  ///< r(0) in the paper's joint convention
  double amplitude = 0.0;  ///< a [rad]
};

/// The wave of `primitive` in the basis (harmonics F >= 1, period T), run the other way when
/// `reverse` is set.
TravellingWave travelling_wave(const model::EelParameters& params, Primitive primitive,
                               int harmonics, double period, bool reverse = false);

}  // namespace anguilla::gait
