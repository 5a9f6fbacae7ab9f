#pragma once
/// \file
/// SafetyStateFile: the safety supervisor's state kept on disk, so that a safe stop survives
/// the process. The service keeps it in its StateDirectory (systemd's $STATE_DIRECTORY,
/// /var/lib/anguilla; `--state-dir DIR` elsewhere) as <dir>/<robot>.safety.json:
///   {"robot": "eel", "state": "STOPPED", "reasons": [...], "stopped_at": "2026-12-24T05:20:00Z"}
/// Every change of state is written (beside the file and renamed over it: a crash leaves the
/// old state or the new one, never half a file) by a thread of its own, so the control loop
/// only queues. At start a kept STOPPED brings the robot up with its drives disabled until the
/// operator's `anguilla recover` (ExecutorOptions::start_stopped): a crash followed by
/// Restart=on-failure, or a reboot, does not re-enable a stopped robot. A file that cannot be
/// read as a state counts as STOPPED (the safe reading), saying why.
///
/// Example:
///   SafetyStateFile kept(dir, "eel");
///   executor_options.start_stopped = kept.kept_stop();   // "" when it was not stopped
///   observer.on_safety = [&](double, const SafetyStatus& s) { kept.put(s); };

#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "runtime/control/supervisor.h"

namespace anguilla::app {

class SafetyStateFile {
 public:
  /// Reads the kept state of `robot` in `directory` (created if missing). Throws
  /// std::runtime_error naming the folder if it cannot be created.
  SafetyStateFile(const std::string& directory, const std::string& robot);
  ~SafetyStateFile();  ///< writes what is queued, then stops the writer
  SafetyStateFile(const SafetyStateFile&) = delete;
  SafetyStateFile& operator=(const SafetyStateFile&) = delete;

  /// "" if the robot was not stopped when the file was last written (or there is no file);
  /// else the stop reason for ExecutorOptions::start_stopped ("kept from before the restart
  /// (STOPPED at ...): <reasons>; anguilla recover to go on").
  const std::string& kept_stop() const { return kept_stop_; }
  const std::string& path() const { return path_; }

  /// Queues `status` to be written (any thread; never waits on the disk).
  void put(const control::SafetyStatus& status);
  /// Blocks until everything queued is written (tests; the destructor does it too).
  void flush();

 private:
  void run();
  std::string path_, robot_, kept_stop_;
  std::mutex mutex_;
  std::condition_variable wake_, written_;
  std::optional<std::string> pending_;  ///< the next file's text
  bool writing_ = false, stop_ = false;
  std::string last_error_;
  std::thread writer_;
};

/// The folder of the kept safety state: `--state-dir` when given, else $STATE_DIRECTORY (its
/// first entry), else "" (not kept).
std::string safety_state_directory(const std::string& option);

}  // namespace anguilla::app
