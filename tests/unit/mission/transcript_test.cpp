// The transcript: JSON lines, one write per line (readable while the mission still runs),
// safe from several threads, never fatal.
#include "runtime/mission/transcript.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "tests/support/mission_runs.h"

namespace anguilla::mission {
namespace {

namespace fs = std::filesystem;

std::vector<nlohmann::json> read_lines(const fs::path& path) {
  std::vector<nlohmann::json> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) out.push_back(nlohmann::json::parse(line));
  return out;
}

fs::path temp_file(const std::string& name) {
  return fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".jsonl");
}

TEST(Transcript, WritesOneJsonObjectPerLineWithSeqKindAndWallTime) {
  const fs::path path = temp_file("anguilla_transcript");
  {
    Transcript t(path.string());
    t.write("gait", {{"t", 12.5}, {"primitive", "forward"}});
    t.write("note", nlohmann::json(42));
    EXPECT_EQ(t.lines(), 2u);
  }
  const auto lines = read_lines(path);
  fs::remove(path);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0]["seq"], 1);
  EXPECT_EQ(lines[0]["kind"], "gait");
  EXPECT_EQ(lines[0]["t"], 12.5);
  EXPECT_EQ(lines[0]["primitive"], "forward");
  EXPECT_GE(lines[0]["wall_s"].get<double>(), 0.0);
  EXPECT_EQ(lines[1]["seq"], 2);
  EXPECT_EQ(lines[1]["value"], 42);
  EXPECT_LE(lines[0]["wall_s"].get<double>(), lines[1]["wall_s"].get<double>());
}

TEST(Transcript, LinesAreOnDiskWhileTheMissionStillRuns) {
  const fs::path path = temp_file("anguilla_transcript_live");
  testing::ScriptedBackend b;
  std::vector<std::string> seen_during_turn;
  int waits = 0;
  b.on_wait = [&] {
    // Called by the engine while it waits for a motion: the file must already hold the
    // lines of everything before, without the transcript being closed or flushed by us.
    if (++waits == 2) {
      for (const auto& l : read_lines(path)) {
        seen_during_turn.push_back(l["kind"].get<std::string>() +
                                   (l.contains("fn") ? " " + l["fn"].get<std::string>() : ""));
      }
    }
  };
  MissionOutcome outcome;
  {
    Transcript t(path.string());
    outcome = run_mission(
        testing::source_options("log.info('go')\neel.forward{distance = 1}\neel.turn{angle = 1}\n"),
        b, &t);
  }
  ASSERT_EQ(outcome.status, OutcomeStatus::kCompleted) << outcome.reason;
  const std::vector<std::string> expected = {"mission",
                                             "log",
                                             "call eel.forward",
                                             "step_start eel.forward",
                                             "step_end eel.forward",
                                             "call eel.turn",
                                             "step_start eel.turn"};
  EXPECT_EQ(seen_during_turn, expected);
  const auto all = read_lines(path);
  fs::remove(path);
  ASSERT_GE(all.size(), expected.size() + 3);
  for (std::size_t i = 0; i < all.size(); ++i) EXPECT_EQ(all[i]["seq"], i + 1);
  EXPECT_EQ(all.back()["kind"], "mission");
  EXPECT_EQ(all.back()["event"], "end");
  EXPECT_EQ(all.back()["status"], "completed");
  // step lines carry the state; calls their arguments and where.
  for (const auto& l : all) {
    if (l["kind"] == "step_start") {
      EXPECT_TRUE(l["state"].contains("x"));
      EXPECT_TRUE(l["request"].contains("kind"));
    }
    if (l["kind"] == "call" && l["fn"] == "eel.forward") {
      EXPECT_EQ(l["args"]["distance"], 1);
      EXPECT_EQ(l["where"], "mission.lua:2");
    }
  }
}

TEST(Transcript, ThreadsWriteWholeLines) {
  const fs::path path = temp_file("anguilla_transcript_threads");
  {
    Transcript t(path.string());
    std::vector<std::thread> threads;
    for (int k = 0; k < 4; ++k) {
      threads.emplace_back([&t, k] {
        for (int i = 0; i < 500; ++i)
          t.write("gait", {{"thread", k}, {"i", i}, {"pad", std::string(200, 'x')}});
      });
    }
    for (auto& th : threads) th.join();
  }
  const auto lines = read_lines(path);  // parse() throws on a torn line
  fs::remove(path);
  ASSERT_EQ(lines.size(), 2000u);
  std::set<int> seqs;
  for (const auto& l : lines) seqs.insert(l["seq"].get<int>());
  EXPECT_EQ(seqs.size(), 2000u);
  EXPECT_EQ(*seqs.rbegin(), 2000);
}

TEST(Transcript, InvalidUtf8IsReplacedNotFatal) {
  std::vector<std::string> lines;
  Transcript t([&](const std::string& l) { lines.push_back(l); });
  t.write("log", {{"message", std::string("bad \xff\xfe bytes")}});
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NO_THROW(nlohmann::json::parse(lines[0]));
  // ...also when a mission logs them.
  testing::ScriptedBackend b;
  const auto run = testing::run_source("log.info('\\255\\254')", b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kCompleted);
}

TEST(Transcript, WriteErrorsAreKeptNotThrown) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  Transcript t("/dev/full");
  EXPECT_NO_THROW(t.write("log", {{"message", "x"}}));
  EXPECT_NE(t.error().find("No space left on device"), std::string::npos) << t.error();
}

TEST(Transcript, AnUnwritablePathIsAClearError) {
  try {
    Transcript t("/nonexistent_dir_xyz/run.jsonl");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_xyz/run.jsonl"), std::string::npos);
  }
}

}  // namespace
}  // namespace anguilla::mission
