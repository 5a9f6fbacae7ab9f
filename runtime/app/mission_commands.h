#pragma once
/// \file
/// Lua missions on the runtime (runtime/mission over runtime/control): `anguilla run
/// mission.lua`, `anguilla check`, `anguilla test`.

#include <string>
#include <vector>

#include "runtime/app/run_session.h"

namespace anguilla::app {

/// `anguilla run mission.lua [-p k=v]... [--transcript FILE]`: returns the exit code (0 only
/// when the mission completed).
int run_mission_file(const std::string& path, const std::vector<std::string>& params,
                     const std::string& transcript_path, const RunSessionOptions& options);

}  // namespace anguilla::app
