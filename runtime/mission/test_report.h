#pragma once
/// \file
/// The results of `anguilla test` (one TestFileResult per test file, one TestCaseResult per
/// test) and their JUnit XML form for CI (`--junit FILE.xml`): one <testsuite> per file, one
/// <testcase> per test, <failure> for a failed expectation, <error> for any other end
/// (a Lua error, a budget, an abort), the test's log lines in <system-out>.
///
/// Example:
///   std::vector<TestFileResult> files = {run_test_file(options, make_backend)};
///   write_junit_file("results.xml", files);

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace anguilla::mission {

enum class TestVerdict { kPassed, kFailed, kError };
const char* to_string(TestVerdict verdict);

struct TestCaseResult {
  std::string name;
  TestVerdict verdict = TestVerdict::kError;
  std::string message;  ///< "" when passed; else "where: why"
  std::string traceback;
  double seconds = 0.0;  ///< wall time
  int expectations = 0;  ///< expectations that held
  std::vector<std::string> log_lines;
};

struct TestFileResult {
  std::string path;
  std::vector<TestCaseResult> cases;
  double seconds = 0.0;
  int count(TestVerdict verdict) const;
  bool passed() const { return count(TestVerdict::kPassed) == static_cast<int>(cases.size()); }
};

/// Escapes & < > " ' and drops control characters XML 1.0 cannot hold.
std::string xml_escape(std::string_view text);

void write_junit(std::ostream& out, const std::vector<TestFileResult>& files);
/// Throws std::runtime_error naming the path if it cannot be written.
void write_junit_file(const std::string& path, const std::vector<TestFileResult>& files);

}  // namespace anguilla::mission
