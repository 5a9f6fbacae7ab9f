#include "runtime/app/run_log.h"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace anguilla::app {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() /
          ("anguilla_run_log_" + name + "_" + std::to_string(::getpid()) + ".jsonl"))
      .string();
}

std::vector<std::string> read_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Waits (without assuming any speed: up to a minute) until the writer thread has written n
// lines.
bool wait_for_lines(const RunLog& log, std::uint64_t n) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(1);
  while (log.lines() < n) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

TEST(RunLog, LinesAreReadableWhileTheLogIsOpen) {
  const std::string path = temp_path("open");
  {
    std::ofstream(path) << "stale content from an earlier run\n";  // truncated on open
  }
  RunLog log(path);
  for (int k = 0; k < 5; ++k) log.write({{"t", 0.5 * k}, {"event", "tick"}, {"k", k}});
  ASSERT_TRUE(wait_for_lines(log, 5));
  // Another reader, while the log is still open: every line is there, whole.
  const std::vector<std::string> lines = read_lines(path);
  ASSERT_EQ(lines.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    const nlohmann::json j = nlohmann::json::parse(lines[k]);
    EXPECT_EQ(j.at("k").get<int>(), k);
    EXPECT_EQ(j.at("event").get<std::string>(), "tick");
    EXPECT_DOUBLE_EQ(j.at("t").get<double>(), 0.5 * k);
  }
  log.write({{"t", 9.0}, {"event", "late"}});
  ASSERT_TRUE(wait_for_lines(log, 6));
  EXPECT_EQ(read_lines(path).size(), 6u);
  log.close();
  log.close();  // twice is harmless
  fs::remove(path);
}

TEST(RunLog, EveryQueuedLineLandsInOrderPerWriter) {
  const std::string path = temp_path("all");
  constexpr int kThreads = 4, kPerThread = 2500;
  {
    RunLog log(path);
    std::vector<std::thread> writers;
    for (int w = 0; w < kThreads; ++w)
      writers.emplace_back([&log, w] {
        for (int k = 0; k < kPerThread; ++k)
          log.write({{"t", 0.0}, {"event", "w"}, {"writer", w}, {"k", k}});
      });
    for (auto& t : writers) t.join();
    log.close();  // drains the queue
    EXPECT_EQ(log.lines(), static_cast<std::uint64_t>(kThreads * kPerThread));
  }
  const std::vector<std::string> lines = read_lines(path);
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kThreads * kPerThread));
  std::vector<int> next(kThreads, 0);
  for (const std::string& line : lines) {
    const nlohmann::json j = nlohmann::json::parse(line);
    const int w = j.at("writer").get<int>();
    ASSERT_EQ(j.at("k").get<int>(), next[w]) << "writer " << w << "'s lines out of order";
    ++next[w];
  }
  for (int w = 0; w < kThreads; ++w) EXPECT_EQ(next[w], kPerThread);
  fs::remove(path);
}

TEST(RunLog, LinesQueuedAtDestructionAreWritten) {
  const std::string path = temp_path("destructor");
  {
    RunLog log(path);
    for (int k = 0; k < 1000; ++k) log.write({{"t", 0.0}, {"event", "e"}, {"k", k}});
  }
  EXPECT_EQ(read_lines(path).size(), 1000u);
  fs::remove(path);
}

TEST(RunLog, InvalidUtf8IsReplacedNotFatal) {
  const std::string path = temp_path("utf8");
  {
    RunLog log(path);
    log.write({{"t", 1.0}, {"event", "fault"}, {"reason", std::string("bad \xff\xfe byte")}});
    log.close();
  }
  const std::vector<std::string> lines = read_lines(path);
  ASSERT_EQ(lines.size(), 1u);
  const nlohmann::json j = nlohmann::json::parse(lines[0]);
  EXPECT_EQ(j.at("event").get<std::string>(), "fault");
  EXPECT_NE(j.at("reason").get<std::string>().find("bad "), std::string::npos);
  fs::remove(path);
}

TEST(RunLog, CloseReportsAWriteError) {
  RunLog log("/dev/full");
  log.write({{"t", 0.0}, {"event", "start"}});
  try {
    log.close();
    ADD_FAILURE() << "a write to /dev/full was not reported";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("/dev/full"), std::string::npos) << what;
    EXPECT_NE(what.find("No space left"), std::string::npos) << what;
  }
  // The destructor of a log with a write error reports it on stderr, never throws.
  testing::internal::CaptureStderr();
  {
    RunLog other("/dev/full");
    other.write({{"t", 0.0}, {"event", "start"}});
  }
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("/dev/full"), std::string::npos) << err;
}

TEST(RunLog, AnUnwritablePathThrowsNamingIt) {
  const std::string missing = "/nonexistent_anguilla_dir/run.jsonl";
  try {
    RunLog log(missing);
    ADD_FAILURE() << "opened " << missing;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(missing), std::string::npos) << what;
    EXPECT_NE(what.find("No such file"), std::string::npos) << what;
  }
  const std::string folder = fs::temp_directory_path().string();
  try {
    RunLog log(folder);
    ADD_FAILURE() << "opened the folder " << folder;
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(folder), std::string::npos) << e.what();
  }
  try {
    RunLog log("");
    ADD_FAILURE() << "opened an empty path";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("empty"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace anguilla::app
