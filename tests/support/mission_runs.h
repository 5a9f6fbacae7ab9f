#pragma once
/// \file
/// Running a mission given as text in the engine's tests: the source, a ScriptedBackend and an
/// in-memory transcript whose lines come back parsed.
///
/// Example:
///   ScriptedBackend b;
///   MissionRun run = run_source("eel.forward{distance = 1}", b);
///   EXPECT_EQ(run.outcome.status, OutcomeStatus::kCompleted);
///   EXPECT_EQ(run.lines_of("step_end").size(), 1u);

#include <mutex>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runtime/mission/engine.h"
#include "runtime/mission/transcript.h"
#include "tests/support/scripted_backend.h"

namespace anguilla::mission::testing {

/// Lines of an in-memory transcript, parsed.
class CollectedTranscript {
 public:
  CollectedTranscript()
      : transcript([this](const std::string& line) {
          std::lock_guard<std::mutex> lock(mutex);
          lines.push_back(nlohmann::json::parse(line));
        }) {}
  std::vector<nlohmann::json> of(const std::string& kind) const {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<nlohmann::json> out;
    for (const auto& l : lines) {
      if (l["kind"] == kind) out.push_back(l);
    }
    return out;
  }
  mutable std::mutex mutex;
  std::vector<nlohmann::json> lines;
  Transcript transcript;
};

struct MissionRun {
  MissionOutcome outcome;
  std::vector<nlohmann::json> lines;
  std::vector<nlohmann::json> lines_of(const std::string& kind) const {
    std::vector<nlohmann::json> out;
    for (const auto& l : lines) {
      if (l["kind"] == kind) out.push_back(l);
    }
    return out;
  }
};

/// Options for a mission given as text, named `name` (its chunk name in messages).
inline MissionOptions source_options(const std::string& source,
                                     const std::string& name = "mission.lua") {
  MissionOptions o;
  o.path = name;
  o.source = source;
  o.wait_slice_s = 0.01;
  return o;
}

inline MissionRun run_options(const MissionOptions& options, MissionBackend& backend) {
  CollectedTranscript t;
  MissionRun run;
  run.outcome = run_mission(options, backend, &t.transcript);
  run.lines = t.lines;
  return run;
}

inline MissionRun run_source(const std::string& source, MissionBackend& backend) {
  return run_options(source_options(source), backend);
}

}  // namespace anguilla::mission::testing
