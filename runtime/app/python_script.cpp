#include "runtime/app/python_script.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

extern char** environ;

namespace anguilla::app {

namespace fs = std::filesystem;

fs::path find_script(const std::string& name) {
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

void run_python_script(const fs::path& script, const std::vector<std::string>& args) {
  const std::string python = "/usr/bin/python3";
  PrivateTempDir tmp;
  const fs::path err = tmp.path() / "stderr.txt";
  std::vector<std::string> all = {python, script.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  pid_t pid = 0;
  const int spawn_error =
      posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (spawn_error != 0)
    throw std::runtime_error(fmt::format("cannot run {}: {}", python, std::strerror(spawn_error)));
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  std::ifstream in(err);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  throw std::runtime_error(fmt::format("{} failed ({}){}", script.filename().string(),
                                       WIFEXITED(status)
                                           ? fmt::format("exit code {}", WEXITSTATUS(status))
                                           : fmt::format("signal {}", WTERMSIG(status)),
                                       last.empty() ? "" : ": " + last));
}

}  // namespace anguilla::app
