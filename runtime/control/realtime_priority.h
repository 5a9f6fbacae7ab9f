#pragma once
/// \file
/// Real-time scheduling for the threads that must meet the control period: the control loop
/// and (with `--sim` in real time) the simulated driver. SCHED_FIFO at `priority` when the
/// process may (root or CAP_SYS_NICE); otherwise the thread keeps its normal priority and the
/// reason is logged once. Measured on the 2-core development machines at load 6: without it,
/// the simulated drives missed their heartbeat (156 ms > 150 ms) within seconds; the threads
/// sleep every period, so they cannot starve the machine.

#include <string>

namespace anguilla::control {

/// Applies SCHED_FIFO `priority` (1..99) to the calling thread; returns false (and logs, once
/// per `what`) if the system refuses.
bool try_realtime_priority(int priority, const std::string& what);

}  // namespace anguilla::control
