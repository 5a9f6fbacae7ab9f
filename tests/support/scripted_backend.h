#pragma once
/// \file
/// ScriptedBackend: the mission engine's tests' edge. A MissionBackend that records every
/// call and answers from a script: each motion gets the next scripted result (default: ok at
/// once), a refusal can be scripted, and `hold` makes motions run until release() (for
/// pause / abort tests from another thread). Thread-safe. Used by tests/unit/mission and
/// tests/benchmarks/mission_benchmark.cpp.
///
/// Example:
///   ScriptedBackend b;
///   b.script({MotionResult{false, "timeout", 0.4, 0.1, 3, 2.0, {}, {}}});  // the first motion fails
///   run_mission(options, b);
///   EXPECT_EQ(b.motions().size(), 2u);

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/mission/mission_backend.h"

namespace anguilla::mission::testing {

class ScriptedBackend : public MissionBackend {
 public:
  // --- scripting (before or during the run) ---
  void script(std::vector<MotionResult> results) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& r : results) script_.push_back(r);
  }
  /// The n-th motion (0-based) is refused by start_motion with std::invalid_argument(why).
  void refuse(int n, std::string why) {
    std::lock_guard<std::mutex> lock(mutex_);
    refusals_.push_back({n, std::move(why)});
  }
  /// Motions run until release() (wait_motion returns nullopt after waiting its slice); each
  /// release() ends one motion, now or (if none is waited for) the next one.
  void hold(bool on) {
    std::lock_guard<std::mutex> lock(mutex_);
    hold_ = on;
  }
  void release() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++released_;
    }
    changed_.notify_all();
  }
  void enable_simulator() { simulator_ = true; }
  /// Called (outside the lock) at every wait_motion, e.g. to read the transcript meanwhile.
  std::function<void()> on_wait;

  // --- what happened ---
  std::vector<MotionRequest> motions() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return motions_;
  }
  std::vector<std::string> events() const {  ///< "start forward", "pause", "stop: why", ...
    std::lock_guard<std::mutex> lock(mutex_);
    return events_;
  }
  int count(const std::string& prefix) const {
    std::lock_guard<std::mutex> lock(mutex_);
    int n = 0;
    for (const auto& e : events_) n += e.rfind(prefix, 0) == 0 ? 1 : 0;
    return n;
  }
  std::vector<std::string> logs() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return logs_;
  }
  std::vector<FaultRequest> faults() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return faults_;
  }
  /// Blocks until `n` motions were started (false after `timeout`, a fail-safe only).
  bool wait_for_motions(std::size_t n, std::chrono::seconds timeout = std::chrono::seconds(60)) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return motions_.size() >= n; });
  }
  /// Blocks until an event starting with `prefix` happened.
  bool wait_for_event(const std::string& prefix,
                      std::chrono::seconds timeout = std::chrono::seconds(60)) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] {
      for (const auto& e : events_) {
        if (e.rfind(prefix, 0) == 0) return true;
      }
      return false;
    });
  }

  // --- MissionBackend ---
  std::uint64_t start_motion(const MotionRequest& request) override {
    std::lock_guard<std::mutex> lock(mutex_);
    const int n = started_++;
    for (const auto& [index, why] : refusals_) {
      if (index == n) {
        events_.push_back(std::string("refused ") + to_string(request.kind));
        throw std::invalid_argument(why);
      }
    }
    motions_.push_back(request);
    events_.push_back(std::string("start ") + to_string(request.kind));
    t_ += 1.0;
    if (request.kind == MotionKind::kForward) x_ += request.distance;
    if (request.kind == MotionKind::kTurn) theta_ += request.angle;
    if (request.kind == MotionKind::kHold || request.kind == MotionKind::kWait) {
      t_ += request.seconds - 1.0;
    }
    changed_.notify_all();
    return static_cast<std::uint64_t>(motions_.size());
  }

  std::optional<MotionResult> wait_motion(std::uint64_t id, double slice_s) override {
    if (on_wait) on_wait();
    std::unique_lock<std::mutex> lock(mutex_);
    ++waits_;
    if (hold_) {
      const bool got = changed_.wait_for(lock, std::chrono::duration<double>(slice_s),
                                         [&] { return released_ > 0; });
      if (!got) return std::nullopt;
      --released_;  // one release ends one motion
    }
    if (id != motions_.size()) throw std::logic_error("wait_motion: not the current motion");
    MotionResult r{true, "", 0.01, 0.002, 2, 1.5, {}, {}};
    if (!script_.empty()) {
      r = script_.front();
      script_.pop_front();
    }
    events_.push_back(std::string("end ") + (r.ok ? "ok" : "fail"));
    return r;
  }

  void stop(const std::string& reason) override { event("stop: " + reason); }
  void quick_stop(const std::string& reason) override { event("quick_stop: " + reason); }
  void pause() override { event("pause"); }
  void resume() override { event("resume"); }

  EelState state() override {
    std::lock_guard<std::mutex> lock(mutex_);
    EelState s;
    s.t = t_;
    s.x = x_;
    s.theta = theta_;
    s.shape = {0.1, 0.2, 0.3, 0.4};
    s.covariance.assign(100, 0.0);
    return s;
  }
  double now() override {
    std::lock_guard<std::mutex> lock(mutex_);
    return t_;
  }
  void log(const std::string& level, const std::string& message,
           const std::string& where) override {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      logs_.push_back(level + "|" + message + "|" + where);
    }
    changed_.notify_all();
  }
  /// Blocks until a log line containing `text` arrived.
  bool wait_for_log(const std::string& text,
                    std::chrono::seconds timeout = std::chrono::seconds(60)) {
    std::unique_lock<std::mutex> lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] {
      for (const auto& l : logs_) {
        if (l.find(text) != std::string::npos) return true;
      }
      return false;
    });
  }
  void checkpoint(const std::string& name, const std::string& where) override {
    event("checkpoint " + name + " " + where);
  }
  std::optional<EelState> truth() override {
    if (!simulator_) return std::nullopt;
    EelState s = state();
    s.x += 0.05;  // the truth differs a little from the estimate
    return s;
  }
  void inject_fault(const FaultRequest& f) override {
    if (!simulator_) MissionBackend::inject_fault(f);
    std::lock_guard<std::mutex> lock(mutex_);
    faults_.push_back(f);
  }
  void disturb(const DisturbRequest& d) override {
    if (!simulator_) MissionBackend::disturb(d);
    event("disturb");
  }

 private:
  void event(std::string e) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      events_.push_back(std::move(e));
    }
    changed_.notify_all();
  }

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<MotionResult> script_;
  std::vector<std::pair<int, std::string>> refusals_;
  bool hold_ = false;
  int released_ = 0;  ///< releases not yet consumed
  bool simulator_ = false;
  int started_ = 0;
  int waits_ = 0;
  std::vector<MotionRequest> motions_;
  std::vector<std::string> events_;
  std::vector<std::string> logs_;
  std::vector<FaultRequest> faults_;
  double t_ = 0.0, x_ = 0.0, theta_ = 0.0;
};

}  // namespace anguilla::mission::testing
