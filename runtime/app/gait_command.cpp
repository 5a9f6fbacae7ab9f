#include <cstdio>
#include <memory>
#include <numbers>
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
#include "runtime/gait/gait_ranges.h"
#include "runtime/gait/primitive.h"

namespace anguilla::app {

namespace {

using nlohmann::json;

// Library fields -> the options of `gait wave` and `gait solve`.
const OptionNames& gait_option_names() {
  static const OptionNames names = [] {
    OptionNames n = model_option_names();
    n.insert({{"harmonics", "--harmonics"},
              {"period", "--period"},
              {"periods", "--periods"},
              {"steps_per_period", "--steps"},
              {"integrator", "--integrator"},
              {"phase_lag", "--phase-lag"},
              {"distance", "--distance"},
              {"angle", "--angle"},
              {"target_from_wave", "--target-from-wave"},
              {"z0", "--z0"},
              {"weights", "--weights"},
              {"tolerance", "--tolerance"},
              {"time_limit_s", "--time-limit"},
              {"max_jacobians", "--max-jacobians"}});
    return n;
  }();
  return names;
}

// The steps a command will use (--steps, else the integrator's default for the period),
// checked with the ranges every gait command shares.
int checked_steps(double period, int periods, int steps, model::Integrator integrator) {
  const int resolved = steps > 0 ? steps : gait::default_steps_per_period(period, integrator);
  gait::check_integration(period, periods, resolved, integrator);
  return resolved;
}

// The options every gait-producing command shares.
struct GaitShapeArgs {
  model::EelParameters params;
  std::string drag = "linear";
  std::string primitive = "forward";
  int harmonics = 5;
  double period = gait::kPaperPeriod;
  int periods = 1;
  int steps = 0;  ///< 0: not given (the default for the period)
  std::string integrator = "rk8";
  double phase_lag = gait::kForwardPhaseLag;
  model::Integrator method() const { return model::integrator_from_string(integrator); }
};

void add_gait_shape_options(CLI::App* cmd, GaitShapeArgs* a) {
  add_choice_option(cmd, "--primitive", &a->primitive, {"forward", "turn", "parallel"},
                    "Primitive");
  add_integer_option(cmd, "--harmonics", &a->harmonics, gait::kMinHarmonics, gait::kMaxHarmonics,
                     "F: harmonics per joint");
  add_real_option(cmd, "--period", &a->period, gait::kMinPeriod, gait::kMaxPeriod, "T");
  add_integer_option(cmd, "--periods", &a->periods, gait::kMinPeriods, gait::kMaxPeriods,
                     "Periods of the gait");
  add_integer_option(cmd, "--steps", &a->steps, gait::kMinStepsPerPeriod, gait::kMaxStepsPerPeriod,
                     "Integrator steps per period (step T / steps at most 2 pi / 32 for rk8, "
                     "2 pi / 64 for rk4 and rk6; periods x steps at most 250000)")
      ->default_str("T / (2 pi / 96) for rk8, T / (2 pi / 128) for rk4 and rk6");
  add_choice_option(cmd, "--integrator", &a->integrator, {"rk8", "rk6", "rk4"},
                    "Fixed-step method: rk8 (DOP853's eighth-order formula, ~1e-8 from the exact "
                    "solution at the default steps), rk6, or rk4 (the earlier ~2e-5)");
  add_real_option(cmd, "--phase-lag", &a->phase_lag, 1e-9, std::numbers::pi,
                  "forward: phase lag beta between joints [rad] (pi/3 reproduces the paper; "
                  "1.5707963 is the earlier pi/2)");
  add_model_options(cmd, &a->params, &a->drag);
}

struct WaveArgs : GaitShapeArgs {
  bool reverse = false;
  bool json = false;
};

void run_wave(const WaveArgs& a) {
  model::EelParameters params = a.params;
  finish_model_options(&params, a.drag);
  gait::SimulationOptions options;
  options.periods = a.periods;
  options.integrator = a.method();
  options.steps_per_period = checked_steps(a.period, a.periods, a.steps, options.integrator);
  const auto wave = gait::travelling_wave(params, gait::primitive_from_string(a.primitive),
                                          a.harmonics, a.period, a.reverse, a.phase_lag);
  const Eigen::VectorXd z0 = gait::rest_state(params, wave.shape0);
  const Eigen::VectorXd zT = gait::simulate_gait(params, wave.gait, z0, options);
  if (a.json) {
    print_json({{"alpha", gait::to_json(wave.gait.alpha)},
                {"harmonics", a.harmonics},
                {"period", a.period},
                {"periods", a.periods},
                {"primitive", a.primitive},
                {"integrator", model::to_string(options.integrator)},
                {"steps_per_period", options.steps_per_period},
                {"j", wave.gait.cost()},
                {"z0", gait::to_json(z0)},
                {"zT", gait::to_json(zT)}});
    return;
  }
  write_stdout(fmt::format("{} wave, amplitude {:.4f} rad, F = {}, T = {:.4f}, J = {:.4f}\n",
                           a.primitive, wave.amplitude, a.harmonics, a.period, wave.gait.cost()));
  write_stdout(fmt::format("z0    = {}\nz({}T) = {}\nalpha = {}\n", format_vector(z0), a.periods,
                           format_vector(zT), format_vector(wave.gait.alpha, 5)));
}

struct SolveArgs : GaitShapeArgs {
  std::optional<double> distance, angle;
  bool target_from_wave = false;
  double tolerance = 1e-6;
  double time_limit = 30.0;
  int max_jacobians = 0;
  std::optional<std::string> z0;
  std::optional<std::string> weights;
  std::optional<std::string> output;
  bool json = false;
};

int run_solve(const SolveArgs& a) {
  const auto started = std::chrono::steady_clock::now();  // --time-limit counts from here
  model::EelParameters params = a.params;
  finish_model_options(&params, a.drag);
  const model::Integrator integrator = a.method();
  const int steps = checked_steps(a.period, a.periods, a.steps, integrator);
  if (a.output) check_output_path("--output", *a.output);
  gait::PrimitiveRequest request;
  request.primitive = gait::primitive_from_string(a.primitive);
  request.distance = a.distance;
  request.angle = a.angle;
  request.target_from_wave = a.target_from_wave;
  request.periods = a.periods;
  request.harmonics = a.harmonics;
  request.period = a.period;
  request.steps_per_period = steps;
  request.integrator = integrator;
  request.phase_lag = a.phase_lag;
  if (a.z0) request.z0 = parse_vector_option(*a.z0, "--z0");
  const gait::PrimitiveProblem problem = gait::make_primitive_problem(params, request);

  gait::SolveOptions options;
  options.periods = a.periods;
  options.steps_per_period = steps;
  options.integrator = integrator;
  options.tolerance = a.tolerance;
  options.time_limit_s = a.time_limit;
  options.max_jacobians = a.max_jacobians;
  options.clock_start = started;
  options.weights = problem.weights;
  if (a.weights) {
    options.weights = parse_vector_option(*a.weights, "--weights");
    if (options.weights.size() != params.state_dim())  // the library's "empty = all ones"
      throw model::FieldError("weights", fmt::format("`weights` has {} entries, expected {}",
                                                     options.weights.size(), params.state_dim()));
  }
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
  file.integrator = solver.flow().integrator();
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
  if (a.output) gait::write_gait_file(*a.output, file);
  if (a.json) {
    print_json(gait::to_json(file));
  } else {
    std::string out = fmt::format("{}: {}\n", a.primitive, report.message);
    out += fmt::format(
        "J wave {:.5f} -> J {:.5f}, terminal error {:.3g}, {} iterations, {:.1f} ms\n", file.j_wave,
        report.j, report.terminal_error, report.iterations, 1e3 * report.time_s);
    out += fmt::format("z0       = {}\nz_target = {}\nzT       = {}\n", format_vector(problem.z0),
                       format_vector(problem.z_target), format_vector(report.end_state));
    if (a.output) out += fmt::format("wrote {}\n", *a.output);
    write_stdout(out);
  }
  if (!report.success) {
    std::fprintf(stderr, "anguilla gait solve: error: %s\n", error_line(report.message).c_str());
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

void simulate_file(const SimulateArgs& a, const gait::GaitFile& file);

void run_simulate(const SimulateArgs& a) {
  const gait::GaitFile file = gait::read_gait_file(a.path);
  try {
    simulate_file(a, file);
  } catch (const model::FieldError& e) {  // the file's fields: name the file too
    throw e.prefixed(a.path + ": ");
  }
}

void simulate_file(const SimulateArgs& a, const gait::GaitFile& file) {
  gait::SimulationOptions options;
  options.periods = file.periods;
  options.steps_per_period = file.steps_per_period;
  options.integrator = file.integrator;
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
                {"integrator", a.adaptive ? "adaptive" : model::to_string(file.integrator)},
                {"steps_per_period", file.steps_per_period},
                {"z0", gait::to_json(file.z0)},
                {"zT", gait::to_json(zT)}};
    if (a.trajectory) out["trajectory"] = samples;  // rows [t, z...]
    print_json(out);
    return;
  }
  std::string out = fmt::format("{}: J = {:.5f} over {} period(s) of T = {:.4f}\n", a.path,
                                file.gait.cost(), file.periods, file.gait.basis.period());
  out += fmt::format("z0 = {}\nzT = {}\n", format_vector(file.z0), format_vector(zT));
  if (a.trajectory)
    for (const json& row : samples) out += row.dump() + "\n";
  write_stdout(out);
}

}  // namespace

void add_gait_command(CLI::App& app) {
  CLI::App* gait =
      app.add_subcommand("gait", "Travelling waves and optimal gaits (Basis Algorithm)");
  gait->require_subcommand(1);

  auto wave_args = std::make_shared<WaveArgs>();
  CLI::App* wave =
      gait->add_subcommand("wave", "A primitive's travelling wave: alpha, z0 and z(T)");
  add_gait_shape_options(wave, wave_args.get());
  wave->add_flag("--reverse", wave_args->reverse,
                 "Run the other way (forward: tail first; turn: counter-clockwise; parallel: +y)");
  wave->add_flag("--json", wave_args->json, "Machine-readable output");
  wave->callback(
      [wave_args] { with_option_names(gait_option_names(), [&] { run_wave(*wave_args); }); });

  auto solve_args = std::make_shared<SolveArgs>();
  CLI::App* solve = gait->add_subcommand("solve", "Optimal gait for a primitive's target (Ceres)");
  add_gait_shape_options(solve, solve_args.get());
  add_real_option(solve, "--distance", &solve_args->distance, -gait::kMaxDistance,
                  gait::kMaxDistance,
                  "forward: towards the head; parallel: towards +y of the body frame");
  add_real_option(solve, "--angle", &solve_args->angle, -gait::kMaxTurnAngle, gait::kMaxTurnAngle,
                  "turn: heading change [rad], counter-clockwise + (beyond +-pi: split it)");
  solve->add_flag("--target-from-wave", solve_args->target_from_wave,
                  "The paper's setting: z_f = the wave's own state after the periods");
  add_real_option(solve, "--tolerance", &solve_args->tolerance, gait::kMinTolerance,
                  gait::kMaxTolerance, "Terminal error to reach");
  add_real_option(solve, "--time-limit", &solve_args->time_limit, gait::kMinTimeLimit,
                  gait::kMaxTimeLimit, "Seconds before giving up");
  add_integer_option(solve, "--max-jacobians", &solve_args->max_jacobians, 0,
                     static_cast<int>(gait::kMaxJacobians),
                     "Work before giving up, in end-state Jacobians (0: no cap); unlike "
                     "--time-limit, the same result on any host");
  solve->add_option("--z0", solve_args->z0,
                    "Start state as a JSON array [x,y,theta,px,py,ptheta,phi1,phi2,phi4,phi5] "
                    "(default: at rest in the wave's initial shape)");
  solve->add_option("--weights", solve_args->weights,
                    "Per-component weights W as a JSON array over z, each in [0, 1e+06] (0 leaves "
                    "a component free; default: pose only, or everything with "
                    "--target-from-wave)");
  solve->add_option("-o,--output", solve_args->output, "Write the gait file here");
  solve->add_flag("--json", solve_args->json, "Machine-readable output (the gait file)");
  solve->callback([solve_args] {
    int rc = 0;
    with_option_names(gait_option_names(), [&] { rc = run_solve(*solve_args); });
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
