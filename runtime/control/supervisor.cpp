#include "runtime/control/supervisor.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::control {

const char* to_string(SafetyState state) {
  switch (state) {
    case SafetyState::kOk:
      return "OK";
    case SafetyState::kDegraded:
      return "DEGRADED";
    case SafetyState::kStopped:
      return "STOPPED";
  }
  return "?";
}

Supervisor::Supervisor(SupervisorOptions options) : options_(options) {
  if (options_.fallback_streak < 0)
    throw std::invalid_argument(
        fmt::format("fallback_streak = {} must be >= 0", options_.fallback_streak));
  if (!(options_.fix_timeout_s >= 0.0))
    throw std::invalid_argument(
        fmt::format("fix_timeout_s = {:g} must be >= 0", options_.fix_timeout_s));
  if (options_.deadline_miss_streak < 0)
    throw std::invalid_argument(
        fmt::format("deadline_miss_streak = {} must be >= 0", options_.deadline_miss_streak));
}

void Supervisor::start(double t) {
  status_ = SafetyStatus{};
  status_.since = t;
  now_ = t;
  fallbacks_in_a_row_ = 0;
  late_in_a_row_ = 0;
  last_fix_.reset();
  if (options_.expect_fixes) last_fix_ = t;
  reported_streak_ = 0;
  reported_no_fixes_ = false;
  changed_ = true;
}

void Supervisor::stop(double t, const std::string& reason) {
  now_ = std::max(now_, t);
  if (status_.state != SafetyState::kStopped) {
    status_.state = SafetyState::kStopped;
    status_.reasons.clear();
    reported_streak_ = 0;
    reported_no_fixes_ = false;
    status_.since = t;
    ++status_.stops;
  }
  status_.recovering = false;  // a stop ends a recovery (failed, or a new fault)
  if (std::find(status_.reasons.begin(), status_.reasons.end(), reason) == status_.reasons.end())
    status_.reasons.push_back(reason);
  changed_ = true;
}

void Supervisor::recovery_started(double t) {
  now_ = std::max(now_, t);
  if (status_.state != SafetyState::kStopped || status_.recovering) return;
  status_.recovering = true;
  changed_ = true;
}

void Supervisor::recovered(double t) {
  if (status_.state != SafetyState::kStopped) return;
  ++status_.recoveries;
  status_.recovering = false;
  status_.state = SafetyState::kOk;
  status_.reasons.clear();
  status_.since = t;
  fallbacks_in_a_row_ = 0;
  late_in_a_row_ = 0;
  if (last_fix_) last_fix_ = std::max(*last_fix_, t);  // the watch restarts with the drives
  changed_ = true;
  reevaluate(t);
}

void Supervisor::period_started(double t, bool fallback) {
  fallbacks_in_a_row_ = fallback ? fallbacks_in_a_row_ + 1 : 0;
  reevaluate(t);
}

void Supervisor::fix_received(double t) {
  last_fix_ = last_fix_ ? std::max(*last_fix_, t) : t;
  reevaluate(t);
}

std::optional<std::string> Supervisor::cycle(double t, bool deadline_missed) {
  late_in_a_row_ = deadline_missed ? late_in_a_row_ + 1 : 0;
  reevaluate(t);
  if (options_.deadline_miss_streak > 0 && late_in_a_row_ >= options_.deadline_miss_streak &&
      !stopped())
    return fmt::format("the control loop missed its deadline {} cycles in a row", late_in_a_row_);
  return std::nullopt;
}

void Supervisor::reevaluate(double t) {
  now_ = std::max(now_, t);
  if (status_.state == SafetyState::kStopped) return;
  // Called every control cycle: what holds is two flags and a count; the reasons (strings) are
  // built only when those change, never while a degradation merely lasts.
  const int streak = options_.fallback_streak > 0 && fallbacks_in_a_row_ >= options_.fallback_streak
                         ? fallbacks_in_a_row_
                         : 0;
  const bool no_fixes =
      options_.fix_timeout_s > 0.0 && last_fix_ && now_ - *last_fix_ > options_.fix_timeout_s;
  if (streak == reported_streak_ && no_fixes == reported_no_fixes_) return;
  reported_streak_ = streak;
  reported_no_fixes_ = no_fixes;
  std::vector<std::string> reasons;
  if (streak > 0)
    reasons.push_back(
        fmt::format("the solver fell back {} periods in a row (cached or wave gaits)", streak));
  if (no_fixes)
    reasons.push_back(fmt::format("no pose fix for over {:g} s: the estimate dead-reckons",
                                  options_.fix_timeout_s));
  const SafetyState state = reasons.empty() ? SafetyState::kOk : SafetyState::kDegraded;
  if (state != status_.state) {
    status_.state = state;
    status_.since = now_;
    changed_ = true;
  }
  if (reasons != status_.reasons) {
    status_.reasons = std::move(reasons);
    changed_ = true;
  }
}

bool Supervisor::take_changed() {
  const bool c = changed_;
  changed_ = false;
  return c;
}

}  // namespace anguilla::control
