#include "runtime/app/python_script.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/model/field_error.h"
#include "runtime/model/replace_file.h"

extern char** environ;

namespace anguilla::app {

namespace fs = std::filesystem;

namespace {

// The last non-empty line of a file (a Python error's own line, not its traceback).
std::string last_line(const fs::path& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return model::abbreviate(last, 200);
}

// Runs `args` (args[0] is the program) with stdout and stderr going to `log` and `extra_env`
// before the environment; the wait status.
int run_program(std::vector<std::string> args, const fs::path& log,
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

}  // namespace

fs::path find_script(const std::string& name) {
  std::vector<fs::path> candidates;
  if (const char* dir = std::getenv("ANGUILLA_SCRIPTS")) candidates.push_back(fs::path(dir) / name);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // Installed: <prefix>/bin/anguilla -> <prefix>/share/anguilla (the package's /usr/share).
    candidates.push_back(exe.parent_path().parent_path() / "share" / "anguilla" / name);
    // A build: <repo>/<build>/bin/anguilla -> <repo>/scripts
    candidates.push_back(exe.parent_path().parent_path().parent_path() / "scripts" / name);
  }
  candidates.push_back(fs::path(ANGUILLA_SOURCE_DIR) / "scripts" / name);
  for (const auto& c : candidates)
    if (fs::exists(c)) return c;
  throw std::runtime_error(fmt::format("cannot find scripts/{} (set ANGUILLA_SCRIPTS)", name));
}

PrivateTempDir::PrivateTempDir() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern = fmt::format("{}/anguilla.XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(pattern.data()))
    throw std::runtime_error(
        fmt::format("cannot create a temporary folder {}: {}", pattern, std::strerror(errno)));
  path_ = pattern;
}

PrivateTempDir::~PrivateTempDir() {
  std::error_code ec;
  fs::remove_all(path_, ec);
}

void plot_with_script(const std::string& script_name, const std::vector<std::string>& args,
                      const std::string& option, const std::string& output) {
  const fs::path script = find_script(script_name);
  const PrivateTempDir folder;
  const fs::path image = folder.path() / "plot.png";
  const fs::path log = folder.path() / "python.log";
  // Debian's python3 (with matplotlib), not whatever python3 is first on PATH. Matplotlib's
  // cache and Python's bytecode stay in the private folder too.
  const std::string python = "/usr/bin/python3";
  std::vector<std::string> command = {python, script.string()};
  command.insert(command.end(), args.begin(), args.end());
  command.push_back(image.string());
  const int status = run_program(
      command, log, {"MPLCONFIGDIR=" + folder.path().string(), "PYTHONDONTWRITEBYTECODE=1"});
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const std::string why = last_line(log);
    throw std::runtime_error(
        fmt::format("plotting failed: {} {} {}{}", python, script.string(),
                    WIFEXITED(status) ? fmt::format("exited with code {}", WEXITSTATUS(status))
                                      : fmt::format("died of signal {}", WTERMSIG(status)),
                    why.empty() ? "" : ": " + why));
  }
  std::ifstream in(image, std::ios::binary);
  const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!in.good() && !in.eof())
    throw std::runtime_error(fmt::format("{} did not write its image", script_name));
  // Replaced whole (model/replace_file.h): a failed copy leaves an earlier image as it was.
  if (const std::string why = model::try_replace_file(output, bytes); !why.empty())
    throw std::runtime_error(fmt::format("{} {}: cannot write the plot: {}", option, output, why));
}

}  // namespace anguilla::app
