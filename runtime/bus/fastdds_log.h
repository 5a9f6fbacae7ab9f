#pragma once
/// \file
/// Fast DDS's own log, routed through ours. Its default consumer prints errors on stdout, which
/// carries data (`anguilla echo --json`, `anguilla topics`); route_fastdds_log() replaces it:
/// every Fast DDS line goes to spdlog at debug level (SPDLOG_LEVEL=debug shows them), and the
/// last error is kept so that an exception of ours can say what Fast DDS said.
///
///   route_fastdds_log();        // once, before the first Fast DDS call (Participant does it)
///   if (!ok) throw std::runtime_error("cannot load the profiles" + fastdds_error_suffix());

#include <string>

namespace anguilla::bus {

/// Replaces Fast DDS's log consumers by ours (idempotent, thread-safe).
void route_fastdds_log();

/// ": <the last error Fast DDS logged>" (capped at 200 characters), or "" if it logged none
/// since the last call; waits for Fast DDS's log thread to deliver what is queued.
std::string fastdds_error_suffix();

}  // namespace anguilla::bus
