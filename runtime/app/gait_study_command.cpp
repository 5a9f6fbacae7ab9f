// `anguilla gait paper | plot | bench`.
#include <spawn.h>
#include <sys/wait.h>
#include <algorithm>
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
#include "runtime/gait/gait_file.h"
#include "runtime/gait/gait_flow.h"
#include "runtime/gait/paper_reproduction.h"
#include "runtime/gait/primitive.h"
#include "runtime/model/link_kinematics.h"

extern char** environ;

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
  std::printf(
      "Paper reproduction (Cortés et al. sec. 5: z0 at rest, z_f = the wave's z(T), F = 5)\n");
  std::printf("%-9s %9s %9s %12s %12s %12s %8s\n", "primitive", "J wave", "J opt", "term. error",
              "paper J wave", "paper J opt", "ms");
  auto opt = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.4f}", *v) : std::string("-");
  };
  for (const auto& r : rows)
    std::printf("%-9s %9.4f %9.4f %12.2e %12s %12s %8.1f\n", gait::to_string(r.primitive), r.j_wave,
                r.j_opt, r.terminal_error, opt(r.paper_j_wave).c_str(), opt(r.paper_j_opt).c_str(),
                1e3 * r.solve_time_s);
  if (conv.empty()) return;
  std::printf("\nConvergence (Theorem 4.1), forward problem: J / terminal error of P(N, gamma)\n");
  std::printf("%3s", "F");
  std::vector<double> gammas;
  for (const auto& c : conv)
    if (c.harmonics == conv.front().harmonics) gammas.push_back(c.gamma);
  for (double g : gammas) std::printf(" %18s", fmt::format("gamma={:.0e}", g).c_str());
  std::printf("\n");
  for (size_t i = 0; i < conv.size(); i += gammas.size()) {
    std::printf("%3d", conv[i].harmonics);
    for (size_t k = 0; k < gammas.size(); ++k)
      std::printf(" %18s",
                  fmt::format("{:.4f}/{:.1e}", conv[i + k].j, conv[i + k].terminal_error).c_str());
    std::printf("\n");
  }
}

// Samples of a gait for plotting: t, z, u and the world pose of every link.
json trajectory_json(const gait::GaitFile& file, const Eigen::VectorXd& alpha,
                     const Eigen::VectorXd& z0, const std::string& label) {
  const gait::Gait g{file.gait.basis, file.params.shape_dim(), alpha};
  json t = json::array(), z = json::array(), u = json::array(), links = json::array();
  gait::SimulationOptions options;
  options.periods = file.periods;
  options.steps_per_period = file.steps_per_period;
  gait::simulate_gait(file.params, g, z0, options, [&](double time, const Eigen::VectorXd& state) {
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

std::filesystem::path find_script(const std::string& name) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (const char* dir = std::getenv("ANGUILLA_SCRIPTS")) candidates.push_back(fs::path(dir) / name);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec)  // <repo>/<build>/bin/anguilla -> <repo>/scripts
    candidates.push_back(exe.parent_path().parent_path().parent_path() / "scripts" / name);
  candidates.push_back(fs::path(ANGUILLA_SOURCE_DIR) / "scripts" / name);
  for (const auto& c : candidates)
    if (fs::exists(c)) return c;
  throw std::runtime_error(fmt::format("cannot find scripts/{} (set ANGUILLA_SCRIPTS)", name));
}

struct PlotArgs {
  std::string path;
  std::string output = "gait.png";
  bool json = false;
};

void run_plot(const PlotArgs& a) {
  const gait::GaitFile file = gait::read_gait_file(a.path);
  json data = {
      {"title", fmt::format("{} gait, J = {:.3f}", file.primitive.empty() ? "a" : file.primitive,
                            file.gait.cost())},
      {"half_length", file.params.half_length},
      {"series", json::array()}};
  data["series"].push_back(trajectory_json(file, file.gait.alpha, file.z0, "optimal"));
  if (file.wave_alpha.size() > 0)
    data["series"].push_back(
        trajectory_json(file, file.wave_alpha, file.wave_z0, "travelling wave"));
  const std::string data_path = a.output + ".json";
  std::ofstream(data_path) << data.dump();
  const std::filesystem::path script = find_script("plot_gait.py");
  // Debian's python3 (with matplotlib), not whatever python3 is first on PATH.
  const std::string python = "/usr/bin/python3";
  std::vector<std::string> args = {python, script.string(), data_path, a.output};
  std::vector<char*> argv;
  for (auto& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawn_error = posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ);
  int status = 0;
  if (spawn_error == 0) waitpid(pid, &status, 0);
  std::filesystem::remove(data_path);
  if (spawn_error != 0)
    throw std::runtime_error(fmt::format("cannot run {}: {}", python, std::strerror(spawn_error)));
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(
        fmt::format("plotting failed: {} {} exited with {}", python, script.string(),
                    WIFEXITED(status) ? fmt::format("code {}", WEXITSTATUS(status))
                                      : fmt::format("signal {}", WTERMSIG(status))));
  if (a.json) {
    print_json({{"gait", a.path}, {"output", a.output}, {"series", data["series"].size()}});
  } else {
    std::printf("wrote %s\n", a.output.c_str());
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

void run_bench(bool as_json, int repeats) {
  const model::EelParameters params;
  gait::PrimitiveRequest request;
  request.target_from_wave = true;
  const auto problem = gait::make_primitive_problem(params, request);
  const int steps = gait::default_steps_per_period(request.period);
  gait::GaitFlow flow(params, problem.wave.gait.basis, 1, steps);
  Eigen::VectorXd end;
  Eigen::MatrixXd jac;
  const double sim =
      median_us(repeats * 10, [&] { end = flow.end_state(problem.wave.gait.alpha, problem.z0); });
  const double jacobian = median_us(repeats * 4, [&] {
    flow.end_state_and_jacobian(problem.wave.gait.alpha, problem.z0, &end, &jac);
  });
  gait::SolveOptions options;
  options.weights = problem.weights;
  double error = 0.0;
  const double solve = median_us(repeats, [&] {
    gait::BasisSolver solver(params, problem.wave.gait.basis, options);
    error = solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha).terminal_error;
  });
  if (as_json) {
    print_json({{"simulate_period_us", sim},
                {"jacobian_us", jacobian},
                {"forward_solve_ms", solve / 1e3},
                {"forward_terminal_error", error},
                {"repeats", repeats}});
    return;
  }
  std::printf("medians on this machine (one thread):\n");
  std::printf("  one-period simulation (RK4, %d steps)   %10.1f us\n", steps, sim);
  std::printf("  one Jacobian dz(T)/dalpha (sensitivities) %8.1f us\n", jacobian);
  std::printf("  paper forward solve to 1e-6             %10.2f ms (terminal error %.2g)\n",
              solve / 1e3, error);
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
  plot->add_option("-o,--output", plot_args->output, "PNG to write")->capture_default_str();
  plot->add_flag("--json", plot_args->json, "Machine-readable output");
  plot->callback([plot_args] { run_plot(*plot_args); });

  auto bench_json = std::make_shared<bool>(false);
  auto bench_repeats = std::make_shared<int>(15);
  CLI::App* bench =
      gait->add_subcommand("bench", "Median times: simulation, Jacobian, paper forward solve");
  bench->add_flag("--json", *bench_json, "Machine-readable output");
  bench->add_option("--repeats", *bench_repeats, "Solves to time (simulations x10, Jacobians x4)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  bench->callback([bench_json, bench_repeats] { run_bench(*bench_json, *bench_repeats); });
}

}  // namespace anguilla::app
