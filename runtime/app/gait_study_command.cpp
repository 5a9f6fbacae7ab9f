// `anguilla gait paper | plot | bench`.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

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

#include "runtime/app/python_script.h"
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
  std::string out =
      "Paper reproduction (Cortés et al. sec. 5: z0 at rest, z_f = the wave's z(T), F = 5)\n";
  out += fmt::format("{:<9} {:>9} {:>9} {:>12} {:>12} {:>12} {:>8}\n", "primitive", "J wave",
                     "J opt", "term. error", "paper J wave", "paper J opt", "ms");
  auto opt = [](const std::optional<double>& v) {
    return v ? fmt::format("{:.4f}", *v) : std::string("-");
  };
  for (const auto& r : rows)
    out += fmt::format("{:<9} {:>9.4f} {:>9.4f} {:>12.2e} {:>12} {:>12} {:>8.1f}\n",
                       gait::to_string(r.primitive), r.j_wave, r.j_opt, r.terminal_error,
                       opt(r.paper_j_wave), opt(r.paper_j_opt), 1e3 * r.solve_time_s);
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

// A private folder under $TMPDIR (mkdtemp, mode 0700), removed with its contents when the
// object goes: the plot's data and the image are made there, never next to the user's files.
class TemporaryFolder {
 public:
  TemporaryFolder() {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "anguilla-plot-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error(
          fmt::format("cannot make a temporary folder {}: {}", pattern, std::strerror(errno)));
    path_ = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The last non-empty line of a file (a Python error's own line, not its traceback).
std::string last_line(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return model::abbreviate(last, 200);
}

// Runs `args` (args[0] is the program) with stdout and stderr going to `log`; the exit status.
int run_program(std::vector<std::string> args, const std::filesystem::path& log,
                const std::vector<std::string>& extra_env) {
  std::vector<char*> argv;
  for (auto& arg : args) argv.push_back(arg.data());
  argv.push_back(nullptr);
  std::vector<std::string> env_strings(extra_env);
  for (char** e = environ; *e != nullptr; ++e) env_strings.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& e : env_strings) envp.push_back(e.data());
  envp.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int spawn_error = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0)
    throw std::runtime_error(fmt::format("cannot run {}: {}", args[0], std::strerror(spawn_error)));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

void run_plot(const PlotArgs& a) {
  check_output_path("--output", a.output);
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
  const std::filesystem::path script = find_script("plot_gait.py");
  const TemporaryFolder folder;
  const std::filesystem::path data_path = folder.path() / "plot.json";
  const std::filesystem::path image_path = folder.path() / "plot.png";
  const std::filesystem::path log_path = folder.path() / "python.log";
  {
    std::ofstream out(data_path);
    out << data.dump();
    if (!out.flush())
      throw std::runtime_error(fmt::format("cannot write the plot data in {}: {}",
                                           folder.path().string(), std::strerror(errno)));
  }
  // Debian's python3 (with matplotlib), not whatever python3 is first on PATH. Matplotlib's
  // cache and Python's bytecode stay in the private folder too.
  const std::string python = "/usr/bin/python3";
  const int status =
      run_program({python, script.string(), data_path.string(), image_path.string()}, log_path,
                  {"MPLCONFIGDIR=" + folder.path().string(), "PYTHONDONTWRITEBYTECODE=1"});
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string why = last_line(log_path);
    throw std::runtime_error(
        fmt::format("plotting failed: {} {} {}{}", python, script.string(),
                    WIFEXITED(status) ? fmt::format("exited with code {}", WEXITSTATUS(status))
                                      : fmt::format("died of signal {}", WTERMSIG(status)),
                    why.empty() ? "" : ": " + why));
  }
  std::error_code ec;
  std::filesystem::copy_file(image_path, a.output,
                             std::filesystem::copy_options::overwrite_existing, ec);
  if (ec) throw std::runtime_error(fmt::format("cannot write {}: {}", a.output, ec.message()));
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
  write_stdout(
      fmt::format("medians on this machine (one thread):\n"
                  "  one-period simulation (RK4, {} steps)   {:10.1f} us\n"
                  "  one Jacobian dz(T)/dalpha (sensitivities) {:8.1f} us\n"
                  "  paper forward solve to 1e-6             {:10.2f} ms (terminal error {:.2g})\n",
                  steps, sim, jacobian, solve / 1e3, error));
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
      gait->add_subcommand("bench", "Median times: simulation, Jacobian, paper forward solve");
  bench->add_flag("--json", *bench_json, "Machine-readable output");
  add_integer_option(bench, "--repeats", bench_repeats.get(), 1, 1000,
                     "Solves to time (simulations x10, Jacobians x4)");
  bench->callback([bench_json, bench_repeats] { run_bench(*bench_json, *bench_repeats); });
}

}  // namespace anguilla::app
