#pragma once
/// \file
/// The mission transcript: one JSON object per line (JSON Lines), written with one write(2)
/// per line, so a crash of the process loses nothing already recorded. The engine records
/// every API call, each step's start and end (with the state), log lines, checkpoints,
/// control requests and errors; the backend may add its own lines (e.g. each gait it plays)
/// through the same object. Thread-safe.
///
/// Every line has
///   seq     1, 2, ... (the order lines were written)
///   kind    mission | call | step_start | step_end | log | checkpoint | control | error |
///           abort_handler | expect | test | <the backend's kinds, e.g. gait>
///   wall_s  wall time since the transcript was opened [s]
/// and the fields of its kind (docs/missions.md "Transcript").
///
/// Example:
///   Transcript transcript("run.jsonl");
///   transcript.write("gait", {{"t", 12.5}, {"primitive", "forward"}, {"cost", 3.2}});
///   // {"seq":7,"kind":"gait","wall_s":0.41,"t":12.5,"primitive":"forward","cost":3.2}

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace anguilla::mission {

class Transcript {
 public:
  /// Creates (truncates) the file. Throws std::runtime_error naming the path and the reason.
  explicit Transcript(const std::string& path);
  /// Lines go to `sink` (one call per line, without the newline); for tests and embedding.
  explicit Transcript(std::function<void(const std::string&)> sink);
  ~Transcript();
  Transcript(const Transcript&) = delete;
  Transcript& operator=(const Transcript&) = delete;

  /// Writes one line: {"seq", "kind", "wall_s"} then `fields` (an object; other JSON is put
  /// under "value"). Invalid UTF-8 in strings is replaced, never fatal. Never throws on I/O
  /// errors: the first one is kept (error()) and later lines are still attempted.
  void write(std::string_view kind, const nlohmann::json& fields = nlohmann::json::object());

  /// Writes a line another Transcript wrote (a test's own process under `anguilla test -j`):
  /// its fields as they are, its seq replaced by this transcript's next, so the merged file
  /// reads as if one process had written it (wall_s stays the other process's).
  void relay(const nlohmann::json& line);

  std::uint64_t lines() const;
  /// "" or the first write error ("run.jsonl: No space left on device").
  std::string error() const;

 private:
  void emit(const nlohmann::json& line);  ///< one line out, mutex_ held
  mutable std::mutex mutex_;
  int fd_ = -1;
  std::string path_;
  std::function<void(const std::string&)> sink_;
  std::uint64_t seq_ = 0;
  std::string error_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

}  // namespace anguilla::mission
