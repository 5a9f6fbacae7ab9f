#pragma once
/// \file
/// Runs a test file (`anguilla test FILE.lua...`). A test file is a Lua file whose top level
/// registers tests with test("name", function() ... end) (test_api.h); it may declare
/// parameters and on_abort handlers there too, but not move. Each test runs alone: a fresh
/// backend from `make_backend`, a fresh Lua state, the file's top level again, then that
/// test's function as the mission body. A test passes if its function returns and every
/// expectation held; it fails on a failed expectation; any other end (a Lua error, a failed
/// motion, a budget) is an error. A file that does not load, or defines no test, gives one
/// error case named "(load)".
///
/// Example:
///   TestFileResult r = run_test_file(options, [&](const std::string&) { return make_sim_backend(config); });
///   for (const auto& c : r.cases) std::cout << to_string(c.verdict) << " " << c.name << "\n";

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runtime/mission/mission_backend.h"
#include "runtime/mission/mission_types.h"
#include "runtime/mission/test_report.h"
#include "runtime/mission/transcript.h"

namespace anguilla::mission {

/// Makes the backend of one run of the file: `test_name` is the test it will run ("" for the
/// run that lists the tests), so that a backend can be seeded from the test's name alone
/// (`anguilla test --seed`: a test's result does not depend on which others ran).
using BackendFactory =
    std::function<std::unique_ptr<MissionBackend>(const std::string& test_name)>;

/// The tests a file defines, in order (its top level run once), or the "(load)" error case
/// when it does not load or defines none.
struct TestListing {
  std::vector<std::string> names;
  std::optional<TestCaseResult> error;
};
TestListing list_tests(const MissionOptions& options, const BackendFactory& make_backend,
                       Transcript* transcript = nullptr);

/// Runs test `index` of `listing` alone (a fresh backend and Lua state). The transcript (may
/// be null) gets its lines between "test" start and end lines.
TestCaseResult run_test_case(const MissionOptions& options, const BackendFactory& make_backend,
                             const TestListing& listing, std::size_t index,
                             Transcript* transcript = nullptr);

/// `options.path` names the test file; options.tests is set by the runner. The transcript
/// (may be null) gets every test's lines between "test" start and end lines.
TestFileResult run_test_file(const MissionOptions& options, const BackendFactory& make_backend,
                             Transcript* transcript = nullptr);

}  // namespace anguilla::mission
