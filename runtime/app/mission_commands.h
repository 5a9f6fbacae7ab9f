#pragma once
/// \file
/// Lua missions on the runtime (runtime/mission over runtime/control): `anguilla run
/// mission.lua`, `anguilla check`, `anguilla test`.

#include <string>
#include <vector>

#include "runtime/app/run_session.h"
#include "runtime/bus/samples.h"
#include "runtime/mission/mission_types.h"
#include "runtime/mission/transcript.h"

namespace anguilla::app {

/// `anguilla run mission.lua [-p k=v]... [--transcript FILE]`: returns the exit code (0 only
/// when the mission completed).
int run_mission_file(const std::string& path, const std::vector<std::string>& params,
                     const std::string& transcript_path, const RunSessionOptions& options);

/// Throws std::runtime_error ("--transcript run.jsonl: No space left on device") if a line
/// of `transcript` (may be null) could not be written: a transcript with holes is no record,
/// and a run that lost it did not succeed.
void check_transcript(const mission::Transcript* transcript);

/// The options of mission file `path` with `-p name=value` items (checked: the file exists,
/// each item once and well formed); require() reads scripts/missions/lib.
mission::MissionOptions mission_file_options(const std::string& path,
                                             const std::vector<std::string>& params);
/// The same for a test file (`anguilla test`): the test API (test, expect, sim) is on.
mission::MissionOptions test_file_options(const std::string& path,
                                          const std::vector<std::string>& params);
/// The mission status sample (rt/<name>/mission/status) of an engine status.
bus::MissionStatusSample mission_status_sample(const mission::EngineStatus& status,
                                               double progress);

}  // namespace anguilla::app
