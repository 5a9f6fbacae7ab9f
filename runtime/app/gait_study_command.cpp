// `anguilla gait paper | plot | bench`.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "runtime/app/cli_common.h"
#include "runtime/app/gait_commands.h"
#include "runtime/app/python_script.h"
#include "runtime/config/robot_config.h"
#include "runtime/gait/gait_file.h"
#include "runtime/gait/gait_flow.h"
#include "runtime/gait/gait_limits.h"
#include "runtime/gait/nominal_gaits.h"
#include "runtime/gait/paper_reproduction.h"
#include "runtime/gait/plain_paper_method.h"
#include "runtime/gait/primitive.h"
#include "runtime/model/link_kinematics.h"
#include "runtime/model/replace_file.h"

namespace anguilla::app {

namespace {

using nlohmann::json;

json optional_json(const std::optional<double>& v) { return v ? json(*v) : json(nullptr); }

struct PaperArgs {
  bool json = false;
  bool skip_convergence = false;
};

void run_paper(const PaperArgs& a) {
  const model::EelParameters params;
  gait::SolveOptions options;
  Progress progress("gait paper");
  auto line = [&](const std::string& s) { progress(s); };
  const auto rows = gait::reproduce_paper(params, options, line);
  std::vector<gait::ConvergenceRow> conv;
  if (!a.skip_convergence)
    conv = gait::convergence_study(params, {1, 2, 3, 4, 5, 6, 7},
                                   {10, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8}, options, line);
  if (a.json) {
    json out = {{"rows", json::array()}, {"convergence", json::array()}};
    for (const auto& r : rows)
      out["rows"].push_back({{"primitive", gait::to_string(r.primitive)},
                             {"wave", r.wave},
                             {"exact_error", r.exact_error},
                             {"j_wave", r.j_wave},
                             {"j_opt", r.j_opt},
                             {"terminal_error", r.terminal_error},
                             {"success", r.success},
                             {"solve_time_s", r.solve_time_s},
                             {"iterations", r.iterations},
                             {"paper_j_wave", optional_json(r.paper_j_wave)},
                             {"paper_j_opt", optional_json(r.paper_j_opt)}});
    for (const auto& c : conv)
      out["convergence"].push_back({{"harmonics", c.harmonics},
                                    {"gamma", c.gamma},
                                    {"j", c.j},
                                    {"terminal_error", c.terminal_error}});
    print_json(out);
    return;
  }
  std::string out =
      "Paper reproduction (Cortés et al. sec. 5: z0 at rest, z_f = the wave's z(T), F = 5)\n";
  out += fmt::format("{:<28} {:>9} {:>9} {:>12} {:>12} {:>12} {:>12} {:>8}\n", "wave", "J wave",
                     "J opt", "term. error", "exact error", "paper J wave", "paper J opt", "ms");
  auto opt = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.4f}", *v) : std::string("-");
  };
  for (const auto& r : rows)
    out += fmt::format("{:<28} {:>9.4f} {:>9.4f} {:>12.2e} {:>12.2e} {:>12} {:>12} {:>8.1f}\n",
                       r.wave, r.j_wave, r.j_opt, r.terminal_error, r.exact_error,
                       opt(r.paper_j_wave), opt(r.paper_j_opt), 1e3 * r.solve_time_s);
  out +=
      "(forward: beta = pi/3; the turn is a reconstruction of the paper's wave, one of several "
      "that match its J values: it is not unique. term. error: the solver's model (rk8); exact "
      "error: both end states by the adaptive reference at 1e-12)\n";
  if (!conv.empty()) {
    out += "\nConvergence (Theorem 4.1), forward problem: J / terminal error of P(N, gamma)\n";
    out += fmt::format("{:>3}", "F");
    std::vector<double> gammas;
    for (const auto& c : conv)
      if (c.harmonics == conv.front().harmonics) gammas.push_back(c.gamma);
    for (double g : gammas) out += fmt::format(" {:>18}", fmt::format("gamma={:.0e}", g));
    out += "\n";
    for (size_t i = 0; i < conv.size(); i += gammas.size()) {
      out += fmt::format("{:>3}", conv[i].harmonics);
      for (size_t k = 0; k < gammas.size(); ++k)
        out += fmt::format(" {:>18}",
                           fmt::format("{:.4f}/{:.1e}", conv[i + k].j, conv[i + k].terminal_error));
      out += "\n";
    }
  }
  write_stdout(out);
}

// Samples of a gait for plotting: t, z, u and the world pose of every link.
json trajectory_json(const gait::GaitFile& file, const Eigen::VectorXd& alpha,
                     const Eigen::VectorXd& z0, const std::string& label) {
  const gait::Gait g{file.gait.basis, file.params.shape_dim(), alpha};
  json t = json::array(), z = json::array(), u = json::array(), links = json::array();
  gait::SimulationOptions options;
  options.periods = file.periods;
  options.steps_per_period = file.steps_per_period;
  // At most ~2000 samples: a plot shows no more, and Python would choke on a 250000-step JSON.
  const long steps = static_cast<long>(file.periods) * file.steps_per_period;
  const long stride = std::max(1L, steps / 2000);
  long sample = 0;
  gait::simulate_gait(file.params, g, z0, options, [&](double time, const Eigen::VectorXd& state) {
    if (sample++ % stride != 0 && sample != steps + 1) return;
    t.push_back(time);
    z.push_back(gait::to_json(state));
    u.push_back(gait::to_json(g.velocity(std::fmod(time, g.basis.period()))));
    const auto poses =
        model::link_poses_in_body_frame(file.params, state.data() + model::state_index::kR);
    const double c = std::cos(state[2]), s = std::sin(state[2]);
    json row = json::array();
    for (int i = 0; i < poses.n; ++i)
      row.push_back({state[0] + c * poses.cx[i] - s * poses.cy[i],
                     state[1] + s * poses.cx[i] + c * poses.cy[i], state[2] + poses.beta[i]});
    links.push_back(row);
  });
  return {{"label", label}, {"j", g.cost()}, {"t", t}, {"z", z}, {"u", u}, {"links", links}};
}

struct PlotArgs {
  std::string path;
  std::string output = "gait.png";
  bool json = false;
};

void run_plot(const PlotArgs& a) {
  check_output_path("--output", a.output);
  check_files_apart({{"the gait file", a.path}}, {{"--output", a.output}});
  const gait::GaitFile file = gait::read_gait_file(a.path);
  json data = {
      {"title", fmt::format("{} gait, J = {:.3f}", file.primitive.empty() ? "a" : file.primitive,
                            file.gait.cost())},
      {"half_length", file.params.half_length},
      {"series", json::array()}};
  try {
    data["series"].push_back(trajectory_json(file, file.gait.alpha, file.z0, "optimal"));
    if (file.wave_alpha.size() > 0)
      data["series"].push_back(
          trajectory_json(file, file.wave_alpha, file.wave_z0, "travelling wave"));
  } catch (const model::FieldError& e) {
    throw e.prefixed(a.path + ": ");
  }
  const PrivateTempDir folder;  // the plot's data, never beside the user's files
  const std::filesystem::path data_path = folder.path() / "plot.json";
  {
    std::ofstream out(data_path);
    out << data.dump();
    if (!out.flush())
      throw std::runtime_error(fmt::format("cannot write the plot data in {}: {}",
                                           folder.path().string(), std::strerror(errno)));
  }
  plot_with_script("plot_gait.py", {data_path.string()}, "--output", a.output);
  if (a.json) {
    print_json({{"gait", a.path}, {"output", a.output}, {"series", data["series"].size()}});
  } else {
    write_stdout(fmt::format("wrote {}\n", a.output));
  }
}

template <typename F>
double median_us(int repeats, F&& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto start = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
                    .count());
  }
  std::nth_element(t.begin(), t.begin() + t.size() / 2, t.end());
  return t[t.size() / 2];
}

// The exact end state of a gait from z0: the adaptive reference at 1e-12.
Eigen::VectorXd reference_end(const model::EelParameters& params, const gait::Gait& g,
                              const Eigen::VectorXd& z0) {
  gait::SimulationOptions reference;
  reference.adaptive = true;
  return gait::simulate_gait(params, g, z0, reference);
}

void run_bench(bool as_json, int repeats) {
  const model::EelParameters params;
  gait::PrimitiveRequest request;
  request.target_from_wave = true;
  const auto problem = gait::make_primitive_problem(params, request);
  const gait::Gait& wave = problem.wave.gait;
  const Eigen::VectorXd wave_exact = reference_end(params, wave, problem.z0);

  // Error per cost of the fixed-step methods on the forward wave (one period from rest).
  struct Method {
    model::Integrator integrator;
    int steps;
  };
  const Method methods[] = {{model::Integrator::kRk4, 64},  {model::Integrator::kRk4, 128},
                            {model::Integrator::kRk4, 256}, {model::Integrator::kRk4, 512},
                            {model::Integrator::kRk6, 64},  {model::Integrator::kRk6, 128},
                            {model::Integrator::kRk6, 256}, {model::Integrator::kRk8, 32},
                            {model::Integrator::kRk8, 48},  {model::Integrator::kRk8, 64},
                            {model::Integrator::kRk8, 96}};
  json integrators = json::array();
  std::string table;
  Eigen::VectorXd end;
  Eigen::MatrixXd jac;
  for (const Method& m : methods) {
    const gait::GaitFlow flow(params, wave.basis, 1, m.steps, m.integrator);
    const double us = median_us(repeats * 4, [&] { end = flow.end_state(wave.alpha, problem.z0); });
    const double error = gait::BasisSolver::state_error(end, wave_exact).norm();
    const int evaluations = m.steps * model::butcher_tableau(m.integrator).stages;
    integrators.push_back({{"integrator", model::to_string(m.integrator)},
                           {"steps", m.steps},
                           {"evaluations", evaluations},
                           {"time_us", us},
                           {"error", error}});
    table += fmt::format("  {:<4} {:>4} steps {:>5} evaluations {:9.1f} us  error {:.2g}\n",
                         model::to_string(m.integrator), m.steps, evaluations, us, error);
  }
  // Jacobians: the coarse model (rk4 64: the solver's), rk4 128, the model itself (rk8 96).
  json jacobians = json::array();
  std::string jac_table;
  for (const Method& m : {Method{model::Integrator::kRk4, 64}, Method{model::Integrator::kRk4, 128},
                          Method{model::Integrator::kRk8, 96}}) {
    gait::GaitFlow flow(params, wave.basis, 1, m.steps, m.integrator);
    const double us = median_us(
        repeats * 2, [&] { flow.end_state_and_jacobian(wave.alpha, problem.z0, &end, &jac); });
    jacobians.push_back(
        {{"integrator", model::to_string(m.integrator)}, {"steps", m.steps}, {"time_us", us}});
    jac_table += fmt::format("  {:<4} {:>4} steps {:9.1f} us\n", model::to_string(m.integrator),
                             m.steps, us);
  }

  // The paper's forward solve: Anguilla's solver against the plain method, in turns.
  gait::SolveReport ours;
  gait::PlainResult plain;
  std::vector<double> ours_us, plain_us;
  // One untimed pair first: the first solve of a process pays for its first allocations
  // and cold caches (measured: a first pair of 3.9x among pairs of 5.5x).
  for (int i = -1; i < repeats; ++i) {
    ours_us.push_back(median_us(1, [&] {
      gait::SolveOptions options;
      options.weights = problem.weights;
      gait::BasisSolver solver(params, wave.basis, options);
      ours = solver.solve(problem.z0, problem.z_target, wave.alpha);
    }));
    plain_us.push_back(median_us(1, [&] {
      plain = gait::solve_plain_paper_method(params, wave.basis, problem.z0, problem.z_target,
                                             wave.alpha);
    }));
    if (i < 0) {
      ours_us.clear();
      plain_us.clear();
    }
  }
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double solve = median(ours_us) / 1e3, baseline = median(plain_us) / 1e3;
  // The speed-up of each pair run back to back: its spread is the machine's noise.
  std::vector<double> ratios;
  for (int i = 0; i < repeats; ++i) ratios.push_back(plain_us[i] / ours_us[i]);
  const auto [ratio_min, ratio_max] = std::minmax_element(ratios.begin(), ratios.end());
  auto exact_error = [&](const Eigen::VectorXd& alpha) {
    const gait::Gait g{wave.basis, params.shape_dim(), alpha};
    return gait::BasisSolver::state_error(reference_end(params, g, problem.z0), wave_exact).norm();
  };
  const double ours_exact = exact_error(ours.alpha), plain_exact = exact_error(plain.alpha);

  // A run-time solve: forward 3 from a moving start state (pose target, momentum free).
  gait::PrimitiveRequest run_request;
  run_request.distance = 3.0;
  Eigen::VectorXd moving = gait::rest_state(
      params, gait::travelling_wave(params, gait::Primitive::kForward, 5, request.period).shape0);
  moving.segment<3>(model::state_index::kP) << -0.8, 0.1, 0.05;
  run_request.z0 = moving;
  const auto run_problem = gait::make_primitive_problem(params, run_request);
  gait::SolveReport run_report;
  const double run_solve =
      median_us(repeats,
                [&] {
                  gait::SolveOptions options;
                  options.weights = run_problem.weights;
                  gait::BasisSolver solver(params, run_problem.wave.gait.basis, options);
                  run_report = solver.solve(run_problem.z0, run_problem.z_target,
                                            run_problem.wave.gait.alpha);
                }) /
      1e3;

  if (as_json) {
    print_json({{"simulate_period_us", integrators[10]["time_us"]},  // rk8 96, the default
                {"jacobian_us", jacobians[0]["time_us"]},            // rk4 64, the solver's
                {"forward_solve_ms", solve},
                {"forward_terminal_error", ours.terminal_error},
                {"forward_exact_error", ours_exact},
                {"forward_j", ours.j},
                {"baseline_solve_ms", baseline},
                {"baseline_terminal_error", plain.terminal_error},
                {"baseline_exact_error", plain_exact},
                {"baseline_j", plain.j},
                {"speedup", baseline / solve},
                {"speedup_min", *ratio_min},
                {"speedup_max", *ratio_max},
                {"forward_jacobians", ours.coarse_work.jacobians + ours.model_work.jacobians},
                {"forward_integrations", ours.coarse_work.end_states},
                {"forward_model_integrations", ours.model_work.end_states},
                {"baseline_iterations", plain.iterations},
                {"runtime_solve_ms", run_solve},
                {"runtime_terminal_error", run_report.terminal_error},
                {"integrators", integrators},
                {"jacobians", jacobians},
                {"repeats", repeats}});
    return;
  }
  write_stdout(fmt::format(
      "medians on this machine (one thread), REEL II forward wave, F = 5, T = 2 pi\n"
      "one-period simulation: error against the adaptive reference at 1e-12\n{}"
      "one Jacobian dz(T)/dalpha (forward sensitivities)\n{}"
      "paper forward solve (exact error: the optimum's true end state from the wave's)\n"
      "  Anguilla (rk4 64 steering, SQP to rk8 96)  {:8.2f} ms  J {:.4f}, error {:.2g}, "
      "exact {:.2g}\n"
      "    work: {} Jacobians and {} integrations (rk4 64), {} integrations (rk8 96)\n"
      "  plain paper method (LM gamma 1e4, rk4 128) {:8.2f} ms  J {:.4f}, error {:.2g}, "
      "exact {:.2g}\n"
      "    work: {} iterations (a Jacobian, rk4 128, per accepted step)\n"
      "  speed-up {:.1f}x (medians; pairs run back to back: {:.1f}x - {:.1f}x)\n"
      "run-time solve, forward 3 from a moving start    {:8.2f} ms  terminal error {:.2g}\n",
      table, jac_table, solve, ours.j, ours.terminal_error, ours_exact,
      ours.coarse_work.jacobians + ours.model_work.jacobians, ours.coarse_work.end_states,
      ours.model_work.end_states, baseline, plain.j, plain.terminal_error, plain_exact,
      plain.iterations, baseline / solve, *ratio_min, *ratio_max, run_solve,
      run_report.terminal_error));
}

// `gait nominal`: solves the nominal table (nominal_gaits.h) with REEL II's built-in
// configuration (planning model, period, harmonics, joint limits, tolerance) and prints each
// entry; with --cpp writes the table's source (runtime/gait/nominal_gaits_table.inc).
void run_nominal(const std::string& cpp_path) {
  // The path is checked first (a folder, a missing folder fail before seconds of solving);
  // the file is replaced only once the whole table is there, so an interrupted or failed run
  // leaves the old table (which the build compiles) as it was.
  if (!cpp_path.empty()) check_output_path("--cpp", cpp_path);
  const config::RobotConfig c = config::default_robot_config();
  model::EelParameters planning = c.model;
  planning.drag = model::DragLaw::kLinear;
  const gait::FourierBasis basis(c.gait.harmonics, c.model_period());
  gait::SolveOptions options;
  options.tolerance = c.solver.tolerance;
  options.limits = gait::shape_limits_from(c.limits, c.units);
  std::string out =
      fmt::format("{:9s} {:>9s} {:>8s} {:>9s} {:>6s}\n", "primitive", "amount", "J", "ms", "ok");
  const auto table = gait::solve_nominal_table(
      planning, basis, options, [&](const gait::NominalGait& e, const gait::SolveReport& r) {
        out += fmt::format("{:9s} {:9.4f} {:8.4f} {:9.1f} {:>6s}{}\n", gait::to_string(e.primitive),
                           e.amount, e.j, 1e3 * r.time_s, r.success ? "yes" : "no",
                           r.success ? "" : "  " + r.message);
      });
  write_stdout(out);
  // An entry none of whose solves succeeded is left out by solve_nominal_table: a table with
  // holes is not written.
  std::size_t expected = 0;
  for (gait::Primitive p :
       {gait::Primitive::kForward, gait::Primitive::kTurn, gait::Primitive::kParallel})
    expected += gait::nominal_amounts(p).size();
  for (const gait::NominalGait& e : table)
    if (e.alpha.size() != gait::kNominalTableAlpha)
      throw std::runtime_error(fmt::format(
          "gait nominal: an entry has {} coefficients, the table's rows hold {} (F = {}, 4 "
          "joints): the built-in configuration no longer matches nominal_gaits.h",
          e.alpha.size(), gait::kNominalTableAlpha, gait::kNominalTableHarmonics));
  if (table.size() != expected)
    throw std::runtime_error(fmt::format(
        "gait nominal: {} of {} entries solved (the failures are listed above); {}",
        table.size(), expected, cpp_path.empty() ? "no table" : "--cpp " + cpp_path + " left as it was"));
  if (cpp_path.empty()) return;
  std::string src =
      "// Generated by `anguilla gait nominal --cpp` (runtime/gait/nominal_gaits.h): the solver's\n"
      "// optima from a straight body at rest, REEL II's built-in configuration. Do not edit.\n"
      "// {primitive, amount, J, alpha (joint-major, 2F per joint)}\n";
  for (const gait::NominalGait& e : table) {
    const char* name = e.primitive == gait::Primitive::kForward ? "kForward"
                       : e.primitive == gait::Primitive::kTurn  ? "kTurn"
                                                                : "kParallel";
    src += fmt::format("{{Primitive::{}, {:.17g}, {:.17g},\n {{", name, e.amount, e.j);
    for (int i = 0; i < e.alpha.size(); ++i)
      src += fmt::format("{}{:.17g}", i == 0 ? "" : (i % 4 == 0 ? ",\n  " : ", "), e.alpha[i]);
    src += "}},\n";
  }
  model::replace_file(cpp_path, src);
}

}  // namespace

void add_gait_study_commands(CLI::App* gait) {
  auto paper_args = std::make_shared<PaperArgs>();
  CLI::App* paper = gait->add_subcommand(
      "paper", "Reproduce the paper: optimal vs wave, and the convergence table");
  paper->add_flag("--json", paper_args->json, "Machine-readable output");
  paper->add_flag("--no-convergence", paper_args->skip_convergence, "Only the reproduction table");
  paper->callback([paper_args] { run_paper(*paper_args); });

  auto plot_args = std::make_shared<PlotArgs>();
  CLI::App* plot =
      gait->add_subcommand("plot", "Plot a gait file against its travelling wave (PNG)");
  plot->add_option("gait", plot_args->path, "Gait file (JSON)")
      ->required()
      ->check(CLI::ExistingFile);
  plot->add_option("-o,--output", plot_args->output,
                   "PNG to write (exactly this file; nothing else is written)")
      ->capture_default_str();
  plot->add_flag("--json", plot_args->json, "Machine-readable output");
  plot->callback([plot_args] { run_plot(*plot_args); });

  auto bench_json = std::make_shared<bool>(false);
  auto bench_repeats = std::make_shared<int>(15);
  CLI::App* bench =
      gait->add_subcommand("bench",
                           "Median times and errors: integrators, Jacobians, the paper forward "
                           "solve against the plain paper method, a run-time solve");
  bench->add_flag("--json", *bench_json, "Machine-readable output");
  add_integer_option(bench, "--repeats", bench_repeats.get(), 1, 1000,
                     "Solves to time (simulations x4, Jacobians x2)");
  bench->callback([bench_json, bench_repeats] { run_bench(*bench_json, *bench_repeats); });

  auto nominal_cpp = std::make_shared<std::string>();
  CLI::App* nominal = gait->add_subcommand(
      "nominal", "Solve the nominal table (the run-time solver's warm starts) for REEL II");
  nominal
      ->add_option("--cpp", *nominal_cpp,
                   "Also write the table's source (runtime/gait/nominal_gaits_table.inc), "
                   "replaced only once every entry is solved")
      ->check(not_empty());
  nominal->callback([nominal_cpp] { run_nominal(*nominal_cpp); });
}

}  // namespace anguilla::app
