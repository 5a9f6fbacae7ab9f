#pragma once
/// \file
/// The gait file (JSON), written by `anguilla gait solve`, read by `gait simulate`/`gait plot`
/// and the mission runtime. Fields (docs/cli.md "Gait file"):
///   alpha          joint-major coefficients (fourier_basis.h), 2F per joint
///   harmonics      F
///   period         T
///   z0             start state [x, y, theta, px, py, ptheta, phi1, phi2, phi4, phi5]
///   z_target       target state (components with weight 0 are free)
///   zT             z(periods T) of the gait from z0
///   j              |alpha|^2
///   terminal_error |W (zT - z_target)|
///   integrator     the fixed-step method of zT and of `gait simulate` (model/runge_kutta.h;
///                  default rk8)
/// and further: success, message, primitive, periods, steps_per_period, weights,
/// component_error, iterations, solve_time_s, gamma, j_wave, wave {alpha, z0}, model.

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "runtime/gait/gait.h"
#include "runtime/model/eel_parameters.h"

namespace anguilla::gait {

struct GaitFile {
  Gait gait;
  model::EelParameters params;
  std::string primitive;  ///< may be empty
  int periods = 1;
  int steps_per_period = 0;  ///< 0 = default_steps_per_period(period, integrator)
  model::Integrator integrator = kDefaultIntegrator;
  Eigen::VectorXd z0, z_target, zT, weights, component_error;
  double j = 0.0, terminal_error = 0.0, j_wave = 0.0, gamma = 0.0, solve_time_s = 0.0;
  int iterations = 0;
  /// The reference travelling wave (plots compare against it); empty when unknown.
  Eigen::VectorXd wave_alpha, wave_z0;
  bool success = true;
  std::string message;
};

nlohmann::json to_json(const Eigen::VectorXd& v);
/// Reads a numeric array; throws model::FieldError naming the field `what` and the bad entry
/// (quoted at most 40 characters long).
Eigen::VectorXd vector_from_json(const nlohmann::json& j, const std::string& what);
/// A JSON library error as one line for a user: without nlohmann's "[json.exception...]"
/// tag, capped at 200 characters (a parse error quotes the token it stopped at).
std::string json_error_text(const nlohmann::json::exception& e);

nlohmann::json model_to_json(const model::EelParameters& params);
model::EelParameters model_from_json(const nlohmann::json& j);

/// steps_per_period 0 is written as the count it stands for.
nlohmann::json to_json(const GaitFile& file);
/// Throws model::FieldError naming the field that is missing, malformed or out of the ranges
/// every gait command shares (gait_limits.h: harmonics, period, periods, steps_per_period,
/// alpha, z0, the model).
GaitFile gait_file_from_json(const nlohmann::json& j);

/// File I/O; errors name the path (and the JSON parser's line and column). A file that would
/// not read back (gait_file_from_json) is not written. An existing regular file is replaced
/// whole (a temporary file beside it renamed over it): a failed write leaves it as it was.
GaitFile read_gait_file(const std::string& path);
void write_gait_file(const std::string& path, const GaitFile& file);

}  // namespace anguilla::gait
