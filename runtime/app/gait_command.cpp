#include <cstdio>
#include <memory>
#include <optional>
#include <stdexcept>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "runtime/app/cli_common.h"
#include "runtime/app/commands.h"
#include "runtime/app/gait_commands.h"
#include "runtime/gait/basis_solver.h"
#include "runtime/gait/gait.h"
#include "runtime/gait/gait_file.h"
#include "runtime/gait/primitive.h"

namespace anguilla::app {

namespace {

using nlohmann::json;

struct WaveArgs {
  model::EelParameters params;
  std::string drag = "linear";
  std::string primitive = "forward";
  int harmonics = 5;
  double period = gait::kPaperPeriod;
  int periods = 1;
  int steps = 0;
  bool reverse = false;
  bool json = false;
};

void run_wave(const WaveArgs& a) {
  model::EelParameters params = a.params;
  finish_model_options(&params, a.drag);
  const auto wave = gait::travelling_wave(params, gait::primitive_from_string(a.primitive),
                                          a.harmonics, a.period, a.reverse);
  const Eigen::VectorXd z0 = gait::rest_state(params, wave.shape0);
  gait::SimulationOptions options;
  options.periods = a.periods;
  options.steps_per_period = a.steps;
  const Eigen::VectorXd zT = gait::simulate_gait(params, wave.gait, z0, options);
  if (a.json) {
    print_json({{"alpha", gait::to_json(wave.gait.alpha)},
                {"harmonics", a.harmonics},
                {"period", a.period},
                {"periods", a.periods},
                {"primitive", a.primitive},
                {"j", wave.gait.cost()},
                {"z0", gait::to_json(z0)},
                {"zT", gait::to_json(zT)}});
    return;
  }
  std::printf("%s wave, amplitude %.4f rad, F = %d, T = %.4f, J = %.4f\n", a.primitive.c_str(),
              wave.amplitude, a.harmonics, a.period, wave.gait.cost());
  std::printf("z0    = %s\n", format_vector(z0).c_str());
  std::printf("z(%dT) = %s\n", a.periods, format_vector(zT).c_str());
  std::printf("alpha = %s\n", format_vector(wave.gait.alpha, 5).c_str());
}

struct SolveArgs {
  model::EelParameters params;
  std::string drag = "linear";
  std::string primitive = "forward";
  std::optional<double> distance, angle;
  bool target_from_wave = false;
  int periods = 1;
  int harmonics = 5;
  double period = gait::kPaperPeriod;
  int steps = 0;
  double tolerance = 1e-6;
  double time_limit = 30.0;
  std::string z0;
  std::string weights;
  std::string output;
  bool json = false;
};

int run_solve(const SolveArgs& a) {
  model::EelParameters params = a.params;
  finish_model_options(&params, a.drag);
  gait::PrimitiveRequest request;
  request.primitive = gait::primitive_from_string(a.primitive);
  request.distance = a.distance;
  request.angle = a.angle;
  request.target_from_wave = a.target_from_wave;
  request.periods = a.periods;
  request.harmonics = a.harmonics;
  request.period = a.period;
  request.steps_per_period = a.steps;
  if (!a.z0.empty()) request.z0 = parse_vector_option(a.z0, "--z0");
  const gait::PrimitiveProblem problem = gait::make_primitive_problem(params, request);

  gait::SolveOptions options;
  options.periods = a.periods;
  options.steps_per_period = a.steps;
  options.tolerance = a.tolerance;
  options.time_limit_s = a.time_limit;
  options.weights =
      a.weights.empty() ? problem.weights : parse_vector_option(a.weights, "--weights");
  gait::BasisSolver solver(params, problem.wave.gait.basis, options);
  Progress progress("gait solve");
  const gait::SolveReport report = solver.solve(
      problem.z0, problem.z_target, problem.wave.gait.alpha, [&](const gait::SolveProgress& p) {
        progress(fmt::format("{} gamma {:.0e} iteration {}: J {:.5f}, terminal error {:.3g}",
                             p.phase, p.gamma, p.iteration, p.cost_j, p.terminal_error));
      });

  gait::GaitFile file;
  file.gait = gait::Gait{problem.wave.gait.basis, params.shape_dim(), report.alpha};
  file.params = params;
  file.primitive = a.primitive;
  file.periods = a.periods;
  file.steps_per_period = solver.flow().steps_per_period();
  file.z0 = problem.z0;
  file.z_target = problem.z_target;
  file.zT = report.end_state;
  file.weights = options.weights;
  file.component_error = report.component_error;
  file.j = report.j;
  file.terminal_error = report.terminal_error;
  file.j_wave = problem.wave.gait.cost();
  file.gamma = report.gamma;
  file.iterations = report.iterations;
  file.solve_time_s = report.time_s;
  file.success = report.success;
  file.message = report.message;
  file.wave_alpha = problem.wave.gait.alpha;
  file.wave_z0 = problem.z0;
  if (!a.output.empty()) gait::write_gait_file(a.output, file);
  if (a.json) {
    print_json(gait::to_json(file));
  } else {
    std::printf("%s: %s\n", a.primitive.c_str(), report.message.c_str());
    std::printf("J wave %.5f -> J %.5f, terminal error %.3g, %d iterations, %.1f ms\n", file.j_wave,
                report.j, report.terminal_error, report.iterations, 1e3 * report.time_s);
    std::printf("z0       = %s\nz_target = %s\nzT       = %s\n", format_vector(problem.z0).c_str(),
                format_vector(problem.z_target).c_str(), format_vector(report.end_state).c_str());
    if (!a.output.empty()) std::printf("wrote %s\n", a.output.c_str());
  }
  if (!report.success) {
    std::fprintf(stderr, "anguilla gait solve: error: %s\n", report.message.c_str());
    return 3;
  }
  return 0;
}

struct SimulateArgs {
  std::string path;
  bool trajectory = false;
  bool adaptive = false;
  bool json = false;
};

void run_simulate(const SimulateArgs& a) {
  const gait::GaitFile file = gait::read_gait_file(a.path);
  gait::SimulationOptions options;
  options.periods = file.periods;
  options.steps_per_period = file.steps_per_period;
  options.adaptive = a.adaptive;
  json samples = json::array();
  gait::StateObserver observer;
  if (a.trajectory)
    observer = [&](double t, const Eigen::VectorXd& z) {
      json row = gait::to_json(z);
      row.insert(row.begin(), t);
      samples.push_back(row);
    };
  const Eigen::VectorXd zT =
      gait::simulate_gait(file.params, file.gait, file.z0, options, observer);
  if (a.json) {
    json out = {{"alpha", gait::to_json(file.gait.alpha)},
                {"harmonics", file.gait.basis.harmonics()},
                {"period", file.gait.basis.period()},
                {"periods", file.periods},
                {"z0", gait::to_json(file.z0)},
                {"zT", gait::to_json(zT)}};
    if (a.trajectory) out["trajectory"] = samples;  // rows [t, z...]
    print_json(out);
    return;
  }
  std::printf("%s: J = %.5f over %d period(s) of T = %.4f\n", a.path.c_str(), file.gait.cost(),
              file.periods, file.gait.basis.period());
  std::printf("z0 = %s\nzT = %s\n", format_vector(file.z0).c_str(), format_vector(zT).c_str());
  if (a.trajectory)
    for (const json& row : samples) std::printf("%s\n", row.dump().c_str());
}

}  // namespace

void add_gait_command(CLI::App& app) {
  CLI::App* gait =
      app.add_subcommand("gait", "Travelling waves and optimal gaits (Basis Algorithm)");
  gait->require_subcommand(1);

  auto wave_args = std::make_shared<WaveArgs>();
  CLI::App* wave =
      gait->add_subcommand("wave", "A primitive's travelling wave: alpha, z0 and z(T)");
  wave->add_option("--primitive", wave_args->primitive, "forward | turn | parallel")
      ->check(CLI::IsMember({"forward", "turn", "parallel"}))
      ->capture_default_str();
  wave->add_option("--harmonics", wave_args->harmonics, "F: harmonics per joint")
      ->capture_default_str();
  wave->add_option("--period", wave_args->period, "T")->capture_default_str();
  wave->add_option("--periods", wave_args->periods, "Periods to simulate")->capture_default_str();
  wave->add_option("--steps", wave_args->steps, "RK4 steps per period (0: h = 2 pi / 128)")
      ->capture_default_str();
  wave->add_flag("--reverse", wave_args->reverse,
                 "Run the other way (forward: tail first; turn: counter-clockwise; parallel: +y)");
  wave->add_flag("--json", wave_args->json, "Machine-readable output");
  add_model_options(wave, &wave_args->params, &wave_args->drag);
  wave->callback([wave_args] { run_wave(*wave_args); });

  auto solve_args = std::make_shared<SolveArgs>();
  CLI::App* solve = gait->add_subcommand("solve", "Optimal gait for a primitive's target (Ceres)");
  solve->add_option("--primitive", solve_args->primitive, "forward | turn | parallel")
      ->check(CLI::IsMember({"forward", "turn", "parallel"}))
      ->capture_default_str();
  solve->add_option("--distance", solve_args->distance,
                    "forward: towards the head; parallel: towards +y of the body frame");
  solve->add_option("--angle", solve_args->angle,
                    "turn: heading change [rad], counter-clockwise +");
  solve->add_flag("--target-from-wave", solve_args->target_from_wave,
                  "The paper's setting: z_f = the wave's own state after the periods");
  solve->add_option("--periods", solve_args->periods, "Periods of the gait")->capture_default_str();
  solve->add_option("--harmonics", solve_args->harmonics, "F")->capture_default_str();
  solve->add_option("--period", solve_args->period, "T")->capture_default_str();
  solve->add_option("--steps", solve_args->steps, "RK4 steps per period (0: h = 2 pi / 128)")
      ->capture_default_str();
  solve->add_option("--tolerance", solve_args->tolerance, "Terminal error to reach")
      ->capture_default_str();
  solve->add_option("--time-limit", solve_args->time_limit, "Seconds before giving up")
      ->capture_default_str();
  solve->add_option("--z0", solve_args->z0,
                    "Start state as a JSON array [x,y,theta,px,py,ptheta,phi1,phi2,phi4,phi5] "
                    "(default: at rest in the wave's initial shape)");
  solve->add_option("--weights", solve_args->weights,
                    "Per-component weights W as a JSON array over z (0 leaves a component free; "
                    "default: pose only, or everything with --target-from-wave)");
  solve->add_option("-o,--output", solve_args->output, "Write the gait file here");
  solve->add_flag("--json", solve_args->json, "Machine-readable output (the gait file)");
  add_model_options(solve, &solve_args->params, &solve_args->drag);
  solve->callback([solve_args] {
    const int rc = run_solve(*solve_args);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });

  auto sim_args = std::make_shared<SimulateArgs>();
  CLI::App* simulate = gait->add_subcommand("simulate", "Play a gait file on the model: z(T)");
  simulate->add_option("gait", sim_args->path, "Gait file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  simulate->add_flag("--trajectory", sim_args->trajectory, "Also print every step [t, z...]");
  simulate->add_flag("--adaptive", sim_args->adaptive, "Reference integrator (adaptive, 1e-12)");
  simulate->add_flag("--json", sim_args->json, "Machine-readable output");
  simulate->callback([sim_args] { run_simulate(*sim_args); });

  add_gait_study_commands(gait);
}

}  // namespace anguilla::app
