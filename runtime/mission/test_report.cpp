#include "runtime/mission/test_report.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/model/replace_file.h"

namespace anguilla::mission {

const char* to_string(TestVerdict verdict) {
  switch (verdict) {
    case TestVerdict::kPassed:
      return "passed";
    case TestVerdict::kFailed:
      return "failed";
    case TestVerdict::kError:
      return "error";
  }
  return "?";
}

int TestFileResult::count(TestVerdict verdict) const {
  return static_cast<int>(std::count_if(
      cases.begin(), cases.end(), [&](const TestCaseResult& c) { return c.verdict == verdict; }));
}

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        if (c < 0x20 && ch != '\n' && ch != '\t' && ch != '\r') break;  // not allowed in XML 1.0
        out += ch;
    }
  }
  return out;
}

void write_junit(std::ostream& out, const std::vector<TestFileResult>& files) {
  int tests = 0, failures = 0, errors = 0;
  double seconds = 0.0;
  for (const auto& f : files) {
    tests += static_cast<int>(f.cases.size());
    failures += f.count(TestVerdict::kFailed);
    errors += f.count(TestVerdict::kError);
    seconds += f.seconds;
  }
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out << fmt::format(
      "<testsuites name=\"anguilla test\" tests=\"{}\" failures=\"{}\" "
      "errors=\"{}\" time=\"{:.3f}\">\n",
      tests, failures, errors, seconds);
  for (const auto& f : files) {
    const std::string suite = std::filesystem::path(f.path).stem().string();
    out << fmt::format(
        "  <testsuite name=\"{}\" file=\"{}\" tests=\"{}\" failures=\"{}\" "
        "errors=\"{}\" skipped=\"0\" time=\"{:.3f}\">\n",
        xml_escape(suite), xml_escape(f.path), f.cases.size(), f.count(TestVerdict::kFailed),
        f.count(TestVerdict::kError), f.seconds);
    for (const auto& c : f.cases) {
      out << fmt::format("    <testcase name=\"{}\" classname=\"{}\" time=\"{:.3f}\"",
                         xml_escape(c.name), xml_escape(suite), c.seconds);
      const bool has_log = !c.log_lines.empty();
      if (c.verdict == TestVerdict::kPassed && !has_log) {
        out << "/>\n";
        continue;
      }
      out << ">\n";
      if (c.verdict != TestVerdict::kPassed) {
        const char* tag = c.verdict == TestVerdict::kFailed ? "failure" : "error";
        out << fmt::format("      <{} message=\"{}\" type=\"{}\">{}</{}>\n", tag,
                           xml_escape(c.message), to_string(c.verdict),
                           xml_escape(c.message + (c.traceback.empty() ? "" : "\n" + c.traceback)),
                           tag);
      }
      if (has_log) {
        std::string log;
        for (const auto& line : c.log_lines) log += line + "\n";
        out << "      <system-out>" << xml_escape(log) << "</system-out>\n";
      }
      out << "    </testcase>\n";
    }
    out << "  </testsuite>\n";
  }
  out << "</testsuites>\n";
}

void write_junit_file(const std::string& path, const std::vector<TestFileResult>& files) {
  std::ostringstream text;
  write_junit(text, files);
  model::replace_file(path, text.str());  // a failed write leaves an earlier report as it was
}

}  // namespace anguilla::mission
