#pragma once
/// \file
/// Travelling waves: the reference gaits of the three primitives, and the primitives' targets.
///
/// Every wave is, in relative angles psi_k = theta_{k+1} - theta_k (k = 1..n-1, head to tail),
///   psi_k(t) = c_k + a sin(w t - phi_k),   a = pi/6, w = 2 pi / T,
/// so u = psi_dot is first-harmonic only and the cost is J = (n-1) a^2 w^2 T / 2
/// (= 4 pi a^2 = 3.445 for REEL II at T = 2 pi). Offsets c_k cost nothing: they are the
/// initial shape. Phases and offsets:
/// - forward:  phi_k = (k-1) beta, c = 0, with the phase lag beta = pi/3 (kForwardPhaseLag;
///             pi/2 was used before and stays available). The wave runs head -> tail, so the
///             eel swims head first: towards -x of the body frame (eel_parameters.h). The paper
///             does not state its lag; pi/3 is the one that reproduces its forward result
///             (docs/design.md "The paper's forward wave"): the optimum of the paper's problem has
///             J = 2.90 (the paper: 2.9; at pi/2 it is 1.95), with the smaller head and tail
///             amplitudes the paper describes.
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
/// (forward: (k-1) beta; turn and parallel: the front/rear half patterns counted from the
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

/// The forward wave's phase lag between neighbouring joints [rad].
inline constexpr double kForwardPhaseLag = 1.0471975511965976;  // pi / 3
/// The lag of the earlier forward wave (and a common textbook choice).
inline constexpr double kQuarterPhaseLag = 1.5707963267948966;  // pi / 2

/// The wave of `primitive` in the basis (harmonics F >= 1, period T), run the other way when
/// `reverse` is set. `phase_lag` is the forward wave's beta (in (0, pi]; the other primitives
/// ignore it); throws model::FieldError (`phase_lag`) outside that range.
TravellingWave travelling_wave(const model::EelParameters& params, Primitive primitive,
                               int harmonics, double period, bool reverse = false,
                               double phase_lag = kForwardPhaseLag);

/// A reconstruction of the paper's turning wave, for `gait paper` only (REEL II: 5 links):
///   phi_j(t) = c_j + a sin(w t + ph_j),  a = 0.52343 (so that J = 3.443, the paper's),
///   ph = (pi, 2pi/3, pi, 3pi/2),  c = (pi/4, pi/4, -pi/4, -pi/4)
/// in the joint angles (phi1, phi2, phi4, phi5) themselves. A C-shaped body that turns 0.97
/// rad per period and drifts ~0.9; its optimum has J = 1.442 against the paper's 1.4414. It is
/// NOT unique: a search of 9,733 turning waves found 19 within 0.002 of 1.4414 (two of them
/// real turns), and J_opt moves 0.003-0.013 per degree of phase, so the paper's wave cannot be
/// pinned down from its J values. The runtime's turn primitive keeps travelling_wave's
/// cleaner turn (it turns without drifting). Throws model::FieldError (`n_links`) for other
/// chains.
TravellingWave paper_turn_reconstruction(const model::EelParameters& params, int harmonics,
                                         double period);

}  // namespace anguilla::gait
