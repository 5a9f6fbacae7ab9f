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

TestListing list_tests(const MissionOptions& options, const BackendFactory& make_backend,
                       Transcript* transcript) {
  const auto start = std::chrono::steady_clock::now();
  MissionOptions collect = options;
  collect.tests = MissionOptions::TestSelection{};
  MissionOutcome listed;
  {
    auto backend = make_backend("");
    listed = run_mission(collect, *backend, transcript);
  }
  TestListing listing;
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
    load.seconds = seconds_since(start);
    listing.error = std::move(load);
    return listing;
  }
  listing.names = listed.tests;
  return listing;
}

TestCaseResult run_test_case(const MissionOptions& options, const BackendFactory& make_backend,
                             const TestListing& listing, std::size_t index,
                             Transcript* transcript) {
  const auto start = std::chrono::steady_clock::now();
  TestCaseResult result;
  result.name = listing.names.at(index);
  if (transcript != nullptr) {
    transcript->write("test", {{"event", "start"}, {"name", result.name}, {"index", index}});
  }
  MissionOptions one = options;
  one.tests = MissionOptions::TestSelection{index};
  MissionOutcome outcome;
  {
    auto backend = make_backend(result.name);
    outcome = run_mission(one, *backend, transcript);
  }
  if (outcome.tests.size() != listing.names.size() || outcome.tests[index] != result.name) {
    result.verdict = TestVerdict::kError;
    result.message = options.path + ": the file defines different tests on each run (test " +
                     std::to_string(index + 1) + " was \"" + result.name + "\")";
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
  return result;
}

TestFileResult run_test_file(const MissionOptions& options, const BackendFactory& make_backend,
                             Transcript* transcript) {
  const auto file_start = std::chrono::steady_clock::now();
  TestFileResult file;
  file.path = options.path;
  const TestListing listing = list_tests(options, make_backend, transcript);
  if (listing.error) {
    file.cases.push_back(*listing.error);
    file.seconds = listing.error->seconds;
    return file;
  }
  for (std::size_t i = 0; i < listing.names.size(); ++i)
    file.cases.push_back(run_test_case(options, make_backend, listing, i, transcript));
  file.seconds = seconds_since(file_start);
  return file;
}

}  // namespace anguilla::mission
