#include "runtime/control/realtime_priority.h"

#include <pthread.h>
#include <sched.h>

#include <cstring>

#include <spdlog/spdlog.h>

namespace anguilla::control {

bool try_realtime_priority(int priority, const std::string& what) {
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (rc == 0) return true;
  spdlog::warn(
      "{}: no real-time priority (SCHED_FIFO {}: {}); the loop may miss deadlines on a "
      "loaded machine",
      what, priority, std::strerror(rc));
  return false;
}

}  // namespace anguilla::control
