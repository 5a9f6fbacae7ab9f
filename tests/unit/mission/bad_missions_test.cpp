// Bad missions (tests/missions/bad/*.lua), one test each. Every file states in its header what
// must happen:
//   -- expect-status: failed | aborted
//   -- expect-reason: <text the reason contains>
//   -- expect-line: <line of the outcome's where, in that file>
//   -- expect-stop: stop | quick_stop            (how the robot was brought to rest)
//   -- expect-motions: <motions started>          (optional)
//   -- expect-traceback: <text the traceback contains>   (optional)
//   -- expect-handler-error: <text an on_abort error contains>  (optional)
//   -- expect-absent: <file the mission tried to create in -p dir=...>  (optional)
//   -- expect-kept: <file the test creates in dir that must survive>  (optional)
//   -- budget-instructions: N, budget-wall: S, budget-memory: B  (optional budget overrides)
// and the test also checks there was exactly one final stop and the process did not crash.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>

#include "tests/support/mission_runs.h"

namespace anguilla::mission {
namespace {

namespace fs = std::filesystem;
using testing::ScriptedBackend;

const fs::path kBadDir = fs::path(ANGUILLA_SOURCE_DIR) / "tests" / "missions" / "bad";

std::vector<std::string> bad_missions() {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(kBadDir)) {
    if (e.path().extension() == ".lua") names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::multimap<std::string, std::string> directives(const fs::path& file) {
  std::multimap<std::string, std::string> out;
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line) && line.rfind("--", 0) == 0) {
    for (const char* prefix : {"-- expect-", "-- budget-"}) {
      if (line.rfind(prefix, 0) != 0) continue;
      const auto colon = line.find(':');
      if (colon == std::string::npos) continue;
      const std::string key = line.substr(3, colon - 3);
      std::string value = line.substr(colon + 1);
      value.erase(0, value.find_first_not_of(' '));
      out.emplace(key, value);
    }
  }
  return out;
}

class BadMission : public ::testing::TestWithParam<std::string> {};

TEST_P(BadMission, FailsClearlyAndEndsStopped) {
  const fs::path file = kBadDir / GetParam();
  const auto d = directives(file);
  ASSERT_TRUE(d.count("expect-status") && d.count("expect-reason") && d.count("expect-line") &&
              d.count("expect-stop"))
      << file << " lacks its expect- header";
  const fs::path dir = fs::temp_directory_path() /
                       ("anguilla_bad_" + std::to_string(::getpid()) + "_" + file.stem().string());
  fs::create_directories(dir);
  for (auto [it, end] = d.equal_range("expect-kept"); it != end; ++it) {
    std::ofstream(dir / it->second) << "keep";
  }

  MissionOptions o;
  o.path = file.string();
  o.lib_dir = std::string(ANGUILLA_SOURCE_DIR) + "/scripts/missions/lib";
  o.params = {{"dir", dir.string()}};
  o.wait_slice_s = 0.01;
  o.budgets.instructions = 5'000'000;  // keep the runaway cases quick
  o.budgets.memory_bytes = 16 << 20;
  o.budgets.abort_instructions = 1'000'000;
  if (d.count("budget-instructions")) {
    o.budgets.instructions = std::stoull(d.find("budget-instructions")->second);
  }
  if (d.count("budget-wall")) o.budgets.wall_s = std::stod(d.find("budget-wall")->second);
  if (d.count("budget-memory")) {
    o.budgets.memory_bytes = std::stoull(d.find("budget-memory")->second);
  }
  // Files that never declare "dir" must not fail on the unknown -p.
  std::ifstream text(file);
  const std::string source((std::istreambuf_iterator<char>(text)), {});
  if (source.find("mission.param(\"dir\"") == std::string::npos) o.params.clear();

  ScriptedBackend b;
  testing::CollectedTranscript t;
  const MissionOutcome out = run_mission(o, b, &t.transcript);

  EXPECT_EQ(to_string(out.status), d.find("expect-status")->second);
  EXPECT_NE(out.reason.find(d.find("expect-reason")->second), std::string::npos)
      << "reason: " << out.reason;
  EXPECT_EQ(out.where, GetParam() + ":" + d.find("expect-line")->second)
      << "reason: " << out.reason;
  const std::string stop = d.find("expect-stop")->second;
  if (stop == "stop") {
    EXPECT_EQ(b.count("stop: mission " + d.find("expect-status")->second), 1);
    EXPECT_EQ(b.count("quick_stop"), 0);
    EXPECT_TRUE(out.stopped);
  } else {
    EXPECT_EQ(stop, "quick_stop");
    EXPECT_EQ(b.count("quick_stop"), 1);
    EXPECT_EQ(b.count("stop:"), 0);
    EXPECT_TRUE(out.quick_stopped);
  }
  const auto events = b.events();
  ASSERT_FALSE(events.empty()) << "the backend was never stopped";
  EXPECT_TRUE(events.back().rfind("stop: ", 0) == 0 || events.back().rfind("quick_stop: ", 0) == 0)
      << "the last thing the backend saw was not a stop: " << events.back();
  if (d.count("expect-motions")) {
    EXPECT_EQ(b.motions().size(), std::stoul(d.find("expect-motions")->second));
  }
  if (d.count("expect-traceback")) {
    EXPECT_NE(out.traceback.find(d.find("expect-traceback")->second), std::string::npos)
        << out.traceback;
  }
  for (auto [it, end] = d.equal_range("expect-handler-error"); it != end; ++it) {
    bool found = false;
    for (const auto& e : out.abort_handler_errors)
      found = found || e.find(it->second) != std::string::npos;
    EXPECT_TRUE(found) << "no on_abort error containing: " << it->second;
  }
  for (auto [it, end] = d.equal_range("expect-absent"); it != end; ++it) {
    EXPECT_FALSE(fs::exists(dir / it->second)) << "the mission created " << it->second;
  }
  for (auto [it, end] = d.equal_range("expect-kept"); it != end; ++it) {
    EXPECT_TRUE(fs::exists(dir / it->second)) << "the mission removed " << it->second;
  }
  // The transcript records the end with the same where.
  const auto errors = t.of("error");
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors[0]["where"], out.where);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Files, BadMission, ::testing::ValuesIn(bad_missions()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return fs::path(info.param).stem().string();
                         });

TEST(BadMissions, TheFolderHoldsEveryCase) { EXPECT_GE(bad_missions().size(), 40u); }

}  // namespace
}  // namespace anguilla::mission
