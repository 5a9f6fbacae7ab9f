#include "runtime/mission/test_runner.h"

#include <chrono>

#include "runtime/mission/engine.h"

namespace anguilla::mission {

namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string located(const MissionOutcome& o) {
  return o.where.empty() ? o.reason : o.where + ": " + o.reason;
}

}  // namespace

TestFileResult run_test_file(const MissionOptions& options, const BackendFactory& make_backend,
                             Transcript* transcript) {
  const auto file_start = std::chrono::steady_clock::now();
  TestFileResult file;
  file.path = options.path;

  MissionOptions collect = options;
  collect.tests = MissionOptions::TestSelection{};
  MissionOutcome listed;
  {
    auto backend = make_backend();
    listed = run_mission(collect, *backend, transcript);
  }
  if (listed.status != OutcomeStatus::kCompleted || listed.tests.empty()) {
    TestCaseResult load;
    load.name = "(load)";
    load.verdict = TestVerdict::kError;
    load.message = listed.status != OutcomeStatus::kCompleted
                       ? located(listed)
                       : options.path +
                             ": no tests (define them with test(\"name\", function() "
                             "... end))";
    load.traceback = listed.traceback;
    load.seconds = seconds_since(file_start);
    file.cases.push_back(load);
    file.seconds = load.seconds;
    return file;
  }

  for (std::size_t i = 0; i < listed.tests.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    TestCaseResult result;
    result.name = listed.tests[i];
    if (transcript != nullptr) {
      transcript->write("test", {{"event", "start"}, {"name", result.name}, {"index", i}});
    }
    MissionOptions one = options;
    one.tests = MissionOptions::TestSelection{i};
    MissionOutcome outcome;
    {
      auto backend = make_backend();
      outcome = run_mission(one, *backend, transcript);
    }
    if (outcome.tests.size() != listed.tests.size() || outcome.tests[i] != result.name) {
      result.verdict = TestVerdict::kError;
      result.message = options.path + ": the file defines different tests on each run (test " +
                       std::to_string(i + 1) + " was \"" + result.name + "\")";
    } else if (!outcome.expectation_failures.empty()) {
      result.verdict = TestVerdict::kFailed;
      result.message = outcome.expectation_failures.front();
      if (outcome.expectation_failures.size() > 1) {
        result.message +=
            " (and " + std::to_string(outcome.expectation_failures.size() - 1) + " more)";
      }
      result.traceback = outcome.traceback;
    } else if (outcome.status == OutcomeStatus::kCompleted) {
      result.verdict = TestVerdict::kPassed;
    } else {
      result.verdict = TestVerdict::kError;
      result.message = located(outcome);
      result.traceback = outcome.traceback;
    }
    result.expectations = outcome.expectations_passed;
    result.log_lines = outcome.log_lines;
    result.seconds = seconds_since(start);
    if (transcript != nullptr) {
      transcript->write("test", {{"event", "end"},
                                 {"name", result.name},
                                 {"verdict", to_string(result.verdict)},
                                 {"message", result.message}});
    }
    file.cases.push_back(std::move(result));
  }
  file.seconds = seconds_since(file_start);
  return file;
}

}  // namespace anguilla::mission
