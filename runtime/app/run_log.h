#pragma once
/// \file
/// RunLog: the run log of `anguilla run` (and teleop): JSON lines, one event per line, written
/// and flushed line by line by a thread of its own, so the control loop only queues (it never
/// waits on a file) and a crash loses at most the lines still queued.
/// Every line has "t" (run time [s]) and "event"; docs/cli.md "Run log" lists the events.
///
///   RunLog log("run.jsonl");                       // throws naming the path if unwritable
///   log.write({{"t", 1.5}, {"event", "fault"}, {"reason", "..."}});

#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

namespace anguilla::app {

class RunLog {
 public:
  /// Opens (truncates) `path`; throws std::runtime_error naming it and errno's text.
  explicit RunLog(const std::string& path);
  /// Writes what is queued, then closes; a write error is reported by close() or here (stderr).
  ~RunLog();
  RunLog(const RunLog&) = delete;
  RunLog& operator=(const RunLog&) = delete;

  /// Queues one event (any thread).
  void write(nlohmann::json event);
  /// Waits for the queue to drain, closes the file; throws std::runtime_error on a write error.
  void close();
  std::uint64_t lines() const;

 private:
  void run();
  std::string path_;
  std::FILE* file_ = nullptr;
  mutable std::mutex mutex_;
  std::condition_variable wake_, drained_;
  std::deque<std::string> queue_;
  bool stop_ = false;
  bool failed_ = false;
  std::string error_;
  std::uint64_t lines_ = 0;
  std::thread thread_;
};

}  // namespace anguilla::app
