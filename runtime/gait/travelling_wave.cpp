#include "runtime/gait/travelling_wave.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "runtime/model/field_error.h"
#include "runtime/model/link_kinematics.h"

namespace anguilla::gait {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kAmplitude = kPi / 6.0;
}  // namespace

const char* to_string(Primitive primitive) {
  switch (primitive) {
    case Primitive::kForward:
      return "forward";
    case Primitive::kTurn:
      return "turn";
    case Primitive::kParallel:
      return "parallel";
  }
  return "?";
}

Primitive primitive_from_string(const std::string& name) {
  if (name == "forward") return Primitive::kForward;
  if (name == "turn") return Primitive::kTurn;
  if (name == "parallel") return Primitive::kParallel;
  throw std::invalid_argument(
      fmt::format("primitive '{}' is not one of: forward, turn, parallel", name));
}

TravellingWave travelling_wave(const model::EelParameters& params, Primitive primitive,
                               int harmonics, double period, bool reverse, double phase_lag) {
  params.validate();
  if (!(phase_lag > 0.0 && phase_lag <= kPi))
    throw model::FieldError("phase_lag",
                            fmt::format("`phase_lag` = {} rad is not in (0, pi]", phase_lag));
  const int s = params.shape_dim();
  // Phase and offset per relative angle psi_k, k = 0..s-1 (head to tail). For chains other
  // than REEL II the front half takes the first entries of the pattern, the rear half the last.
  std::vector<double> phase(s), offset(s, 0.0);
  const int front = s / 2;
  for (int k = 0; k < s; ++k) {
    const bool in_front = k < front;
    const int from_middle = in_front ? front - 1 - k : k - front;  // 0 next to the middle
    switch (primitive) {
      case Primitive::kForward:
        phase[k] = k * phase_lag;
        break;
      case Primitive::kTurn: {
        // REEL II: phi = (0, pi/2 | pi/2, 0), c = (pi/4, pi/4 | 5pi/24, pi/24).
        phase[k] = from_middle % 2 == 0 ? kPi / 2.0 : 0.0;
        const double front_c[2] = {kPi / 4.0, kPi / 4.0};
        const double rear_c[2] = {5.0 * kPi / 24.0, kPi / 24.0};
        offset[k] = in_front ? front_c[std::min(from_middle, 1)] : rear_c[std::min(from_middle, 1)];
        break;
      }
      case Primitive::kParallel: {
        // REEL II: phi = (0, -pi/2 | -pi/2, 0), c = (pi/6, pi/4 | pi/4, pi/6).
        phase[k] = from_middle % 2 == 0 ? -kPi / 2.0 : 0.0;
        offset[k] = from_middle == 0 ? kPi / 4.0 : kPi / 6.0;
        break;
      }
    }
  }
  if (reverse && primitive == Primitive::kForward)
    for (double& ph : phase) ph = -ph;
  const double sign = reverse && primitive != Primitive::kForward ? -1.0 : 1.0;
  const double w = 2.0 * kPi / period;
  const double c = std::sqrt(2.0 / period);  // basis normalisation (fourier_basis.h)
  TravellingWave wave{
      primitive, reverse,
      Gait{FourierBasis(harmonics, period), s, Eigen::VectorXd::Zero(s * 2 * harmonics)},
      Eigen::VectorXd::Zero(s), kAmplitude};
  std::vector<double> psi0(s), u_sin(s), u_cos(s);
  for (int k = 0; k < s; ++k) {
    // psi = c_k + a sin(w t - phi) => psi_dot = a w (cos(w t) cos(phi) + sin(w t) sin(phi)).
    psi0[k] = sign * (offset[k] - kAmplitude * std::sin(phase[k]));
    u_sin[k] = sign * kAmplitude * w * std::sin(phase[k]) / c;
    u_cos[k] = sign * kAmplitude * w * std::cos(phase[k]) / c;
  }
  std::vector<double> r_sin(s), r_cos(s);
  model::joint_angles_from_relative(params, psi0.data(), wave.shape0.data());
  model::joint_angles_from_relative(params, u_sin.data(), r_sin.data());
  model::joint_angles_from_relative(params, u_cos.data(), r_cos.data());
  const int m = 2 * harmonics;
  for (int j = 0; j < s; ++j) {
    wave.gait.alpha[j * m] = r_sin[j];
    wave.gait.alpha[j * m + harmonics] = r_cos[j];
  }
  return wave;
}

TravellingWave paper_turn_reconstruction(const model::EelParameters& params, int harmonics,
                                         double period) {
  params.validate();
  if (params.n_links != 5)
    throw model::FieldError(
        "n_links", fmt::format("the paper's turning wave is REEL II's (5 links), not {} links",
                               params.n_links));
  constexpr double kTurnAmplitude = 0.52343;
  const double phase[4] = {kPi, 2.0 * kPi / 3.0, kPi, 1.5 * kPi};
  const double offset[4] = {kPi / 4.0, kPi / 4.0, -kPi / 4.0, -kPi / 4.0};
  const double w = 2.0 * kPi / period;
  const double c = std::sqrt(2.0 / period);  // basis normalisation (fourier_basis.h)
  TravellingWave wave{
      Primitive::kTurn, false,
      Gait{FourierBasis(harmonics, period), 4, Eigen::VectorXd::Zero(8 * harmonics)},
      Eigen::VectorXd::Zero(4), kTurnAmplitude};
  const int m = 2 * harmonics;
  for (int j = 0; j < 4; ++j) {
    // phi = c + a sin(w t + ph) => phi_dot = a w (cos(w t) cos(ph) - sin(w t) sin(ph)).
    wave.shape0[j] = offset[j] + kTurnAmplitude * std::sin(phase[j]);
    wave.gait.alpha[j * m] = -kTurnAmplitude * w * std::sin(phase[j]) / c;
    wave.gait.alpha[j * m + harmonics] = kTurnAmplitude * w * std::cos(phase[j]) / c;
  }
  return wave;
}

}  // namespace anguilla::gait
