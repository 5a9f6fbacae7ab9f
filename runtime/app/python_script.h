#pragma once
/// \file
/// Running the project's Python plotting scripts (scripts/*.py) with Debian's python3 (the one
/// with matplotlib), and a private temporary folder for their input data.

#include <filesystem>
#include <string>
#include <vector>

namespace anguilla::app {

/// scripts/<name>: $ANGUILLA_SCRIPTS, else <repo>/scripts beside <repo>/<build>/bin, else the
/// source tree's. Throws std::runtime_error if none exists.
std::filesystem::path find_script(const std::string& name);

/// Runs /usr/bin/python3 <script> <args...>; throws std::runtime_error with the script's last
/// stderr line if it fails (no traceback reaches the terminal).
void run_python_script(const std::filesystem::path& script, const std::vector<std::string>& args);

/// A folder of our own under $TMPDIR (mkdtemp), removed with everything in it on destruction.
class PrivateTempDir {
 public:
  PrivateTempDir();
  ~PrivateTempDir();
  PrivateTempDir(const PrivateTempDir&) = delete;
  PrivateTempDir& operator=(const PrivateTempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace anguilla::app
