#pragma once
/// \file
/// What the in-process runtime tests share (runtime_core_test, safety_test, drive_step_test):
/// the options of `anguilla run --sim --fast --no-dds --no-cache --quiet`, a private folder for
/// their logs and robot files, and the run log read back as JSON events.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "runtime/app/run_session.h"

namespace anguilla::testing {

/// The stepped simulated session of the tests: no bus, no cache, no progress line.
inline app::RunSessionOptions fast_sim_options(const std::string& log_path = "") {
  app::RunSessionOptions o;
  o.sim = true;
  o.fast = true;
  o.no_dds = true;
  o.no_cache = true;
  o.quiet = true;
  o.log_path = log_path;
  return o;
}

/// A run log's events (JSON lines), in order.
inline std::vector<nlohmann::json> read_run_log(const std::string& path) {
  std::vector<nlohmann::json> events;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) events.push_back(nlohmann::json::parse(line));
  return events;
}

/// The events of one kind ("period", "step_end", "safety", ...).
inline std::vector<nlohmann::json> events_of(const std::vector<nlohmann::json>& events,
                                             const std::string& kind) {
  std::vector<nlohmann::json> out;
  for (const nlohmann::json& e : events)
    if (e["event"] == kind) out.push_back(e);
  return out;
}

/// A test fixture with a private folder (removed after the test) for logs and robot files.
class SimSessionTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("anguilla_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  /// fast_sim_options() logging to `log_name` in the test's folder.
  app::RunSessionOptions options(const std::string& log_name) const {
    return fast_sim_options((dir_ / log_name).string());
  }
  /// Writes a robot file (or any text) into the test's folder; returns its path.
  std::string write_config(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::filesystem::path dir_;
};

}  // namespace anguilla::testing
