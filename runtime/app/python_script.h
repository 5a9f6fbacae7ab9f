#pragma once
/// \file
/// Running the project's Python plotting scripts (scripts/*.py) with Debian's python3 (the one
/// with matplotlib), in a private temporary folder: their input data, their image, Python's
/// own cache and their log stay there, never beside the user's files.
///
///   plot_with_script("plot_gait.py", {data_path}, "--output", "gait.png");
///   // python3 scripts/plot_gait.py DATA <tmp>/plot.png, then <tmp>/plot.png -> gait.png

#include <filesystem>
#include <string>
#include <vector>

namespace anguilla::app {

/// scripts/<name>: $ANGUILLA_SCRIPTS, else <repo>/scripts beside <repo>/<build>/bin, else the
/// source tree's. Throws std::runtime_error if none exists.
std::filesystem::path find_script(const std::string& name);

/// A folder of our own under $TMPDIR (mkdtemp, mode 0700), removed with everything in it on
/// destruction.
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

/// Runs /usr/bin/python3 scripts/<script_name> ARGS... IMAGE, IMAGE in a private temporary
/// folder, then writes the image to `output` (given with `option`). A script that fails leaves
/// `output` as it was and throws std::runtime_error with the script's last output line (no
/// traceback reaches the terminal); a write of `output` that fails (a full disk, /dev/full)
/// throws naming it and the reason: matplotlib's savefig reports neither on its own.
void plot_with_script(const std::string& script_name, const std::vector<std::string>& args,
                      const std::string& option, const std::string& output);

}  // namespace anguilla::app
