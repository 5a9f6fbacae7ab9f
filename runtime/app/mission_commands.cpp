// Lua missions on the runtime: `anguilla run mission.lua`, `anguilla check` (`anguilla test`:
// test_command.cpp).
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "runtime/app/cli_common.h"
#include "runtime/app/commands.h"
#include "runtime/app/mission_commands.h"
#include "runtime/app/python_script.h"
#include "runtime/app/run_session.h"
#include "runtime/app/session_backend.h"
#include "runtime/mission/engine.h"
#include "runtime/mission/executor_backend.h"
#include "runtime/mission/test_report.h"
#include "runtime/mission/test_runner.h"
#include "runtime/mission/transcript.h"

namespace anguilla::app {

using json = nlohmann::json;

namespace {

std::atomic<int> g_mission_interrupts{0};
std::atomic<int> g_mission_signal{0};  ///< the first signal that asked for the stop
extern "C" void on_mission_sigint(int signal) {
  int none = 0;
  g_mission_signal.compare_exchange_strong(none, signal);
  g_mission_interrupts.fetch_add(1);
}

std::map<std::string, std::string> parse_params(const std::vector<std::string>& items) {
  std::map<std::string, std::string> out;
  for (const std::string& item : items) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument(fmt::format("-p '{}': expected name=value", item));
    const std::string name = item.substr(0, eq);
    if (out.count(name)) throw std::invalid_argument(fmt::format("-p {}: given twice", name));
    out[name] = item.substr(eq + 1);
  }
  return out;
}

mission::MissionOptions mission_options(const std::string& path,
                                        const std::vector<std::string>& params, bool test_api) {
  // One stat: its error says why a path that is not "not there" cannot be reached (a folder
  // without permission, a loop of links), instead of "no such mission file".
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found)
    throw std::invalid_argument(fmt::format("{}: no such mission file", path));
  if (ec)
    throw std::invalid_argument(
        fmt::format("{}: cannot read the mission file: {}", path, ec.message()));
  if (fs::is_directory(status))
    throw std::invalid_argument(fmt::format("{}: is a folder, not a mission file", path));
  if (!fs::is_regular_file(status))
    throw std::invalid_argument(
        fmt::format("{}: is not a regular file (a mission is a .lua file)", path));
  mission::MissionOptions o;
  o.path = path;
  o.params = parse_params(params);
  o.test_api = test_api;
  // require(): the mission's own folder's lib/ first, then the installed (or source tree's)
  // missions/lib; "" when neither can be found (require then refuses every module, saying so).
  std::vector<std::string> folders;
  const fs::path own = fs::absolute(fs::path(path), ec).parent_path() / "lib";
  if (!ec && fs::is_directory(own, ec)) folders.push_back(fs::weakly_canonical(own, ec).string());
  try {
    const std::string shipped = fs::weakly_canonical(find_script("missions/lib"), ec).string();
    if (folders.empty() || folders.front() != shipped) folders.push_back(shipped);
  } catch (const std::exception&) {
  }
  for (const std::string& f : folders) o.lib_dir += (o.lib_dir.empty() ? "" : ":") + f;
  return o;
}

std::string describe(const mission::MissionOutcome& o) {
  return fmt::format("{}{}{}", o.where, o.where.empty() ? "" : ": ", o.reason);
}

/// Records every motion (start, end, result) around another backend, for `anguilla check`.
class RecordingBackend final : public mission::MissionBackend {
 public:
  struct Record {
    mission::MotionRequest request;
    mission::EelState start, end;
    mission::MotionResult result;
  };
  explicit RecordingBackend(mission::MissionBackend& inner) : inner_(inner) {}
  std::uint64_t start_motion(const mission::MotionRequest& r) override {
    const std::uint64_t id = inner_.start_motion(r);
    open_[id] = Record{r, inner_.truth().value_or(inner_.state()), {}, {}};
    return id;
  }
  std::optional<mission::MotionResult> wait_motion(std::uint64_t id, double slice) override {
    auto r = inner_.wait_motion(id, slice);
    if (r) {
      Record rec = open_[id];
      rec.end = inner_.truth().value_or(inner_.state());
      rec.result = *r;
      records.push_back(rec);
      open_.erase(id);
    }
    return r;
  }
  void stop(const std::string& reason) override { inner_.stop(reason); }
  void quick_stop(const std::string& reason) override { inner_.quick_stop(reason); }
  void pause() override { inner_.pause(); }
  void resume() override { inner_.resume(); }
  mission::EelState state() override { return inner_.state(); }
  double now() override { return inner_.now(); }
  void log(const std::string& l, const std::string& m, const std::string& w) override {
    inner_.log(l, m, w);
  }
  void checkpoint(const std::string& n, const std::string& w) override { inner_.checkpoint(n, w); }
  std::optional<mission::EelState> truth() override { return inner_.truth(); }
  void inject_fault(const mission::FaultRequest& f) override { inner_.inject_fault(f); }
  void disturb(const mission::DisturbRequest& d) override { inner_.disturb(d); }
  std::vector<Record> records;

 private:
  mission::MissionBackend& inner_;
  std::map<std::uint64_t, Record> open_;
};

}  // namespace

mission::MissionOptions mission_file_options(const std::string& path,
                                             const std::vector<std::string>& params) {
  return mission_options(path, params, false);
}

mission::MissionOptions test_file_options(const std::string& path,
                                          const std::vector<std::string>& params) {
  return mission_options(path, params, true);
}

bus::MissionStatusSample mission_status_sample(const mission::EngineStatus& e, double progress) {
  using S = mission::EngineStatus::State;
  bus::MissionStatusSample m;
  m.mission = e.mission;
  m.step = static_cast<std::uint32_t>(e.step + 1);
  m.primitive = e.primitive;
  m.progress = progress;
  m.state = e.state == S::kRunning     ? bus::MissionState::kRunning
            : e.state == S::kPaused    ? bus::MissionState::kPaused
            : e.state == S::kSucceeded ? bus::MissionState::kSucceeded
            : e.state == S::kFailed    ? bus::MissionState::kFailed
            : e.state == S::kAborted   ? bus::MissionState::kAborted
                                       : bus::MissionState::kIdle;
  m.last_error = e.last_error;
  return m;
}

void check_transcript(const mission::Transcript* transcript) {
  if (transcript != nullptr && !transcript->error().empty())
    throw std::runtime_error("--transcript " + transcript->error());
}

int run_mission_file(const std::string& path, const std::vector<std::string>& params,
                     const std::string& transcript_path, const RunSessionOptions& options) {
  mission::MissionOptions mo = mission_options(path, params, false);
  check_session_outputs(options, {{"the mission", path}}, {{"--transcript", transcript_path}});
  std::unique_ptr<mission::Transcript> transcript;
  if (!transcript_path.empty()) transcript = std::make_unique<mission::Transcript>(transcript_path);
  // DDS mission commands act on the mission engine (its state, its on_abort), not only on the
  // executor underneath: a DDS pause shows as the mission's PAUSED. RECOVER stays the
  // executor's (run_session.cpp).
  std::atomic<mission::MissionEngine*> live_engine{nullptr};
  RunSessionHooks hooks;
  hooks.on_mission_command = [&live_engine](const bus::MissionCommand& m) {
    mission::MissionEngine* e = live_engine.load();
    if (e == nullptr) return;
    if (m.kind == bus::MissionCommandKind::kPause) e->request_pause();
    if (m.kind == bus::MissionCommandKind::kResume) e->request_resume();
    if (m.kind == bus::MissionCommandKind::kAbort)
      e->request_abort(m.reason.empty() ? "DDS mission command" : m.reason);
  };
  SessionBackend sb(options, std::move(hooks));
  sb.quiet = options.quiet;
  mission::MissionEngine engine(mo, sb.backend, transcript.get());
  live_engine = &engine;
  // The mission's status (name, step, primitive, state, last error) on rt/<name>/mission/status;
  // the progress of the running step comes from the executor.
  engine.set_status_listener([&sb](const mission::EngineStatus& e) {
    sb.session.publish_status(mission_status_sample(e, sb.session.executor().status().progress));
  });
  // Ctrl-C: abort with a controlled stop; a second one within a second: quick stop. The
  // handler only counts; a watcher thread acts (the engine's calls are not signal-safe).
  g_mission_interrupts = 0;
  g_mission_signal = 0;
  for (int sig : kStoppingSignals) std::signal(sig, on_mission_sigint);
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    int seen = 0;
    auto first = std::chrono::steady_clock::now();
    while (!done) {
      const int n = g_mission_interrupts.load();
      if (n >= 1 && seen == 0) {
        seen = 1;
        first = std::chrono::steady_clock::now();
        const std::string name = signal_name(g_mission_signal.load());
        std::fprintf(stderr,
                     "\nanguilla run: %s: aborting the mission (Ctrl-C again to quick-stop)\n",
                     name.c_str());
        engine.request_abort(name);
      }
      if (n >= 2 && seen == 1) {
        seen = 2;
        if (std::chrono::steady_clock::now() - first < std::chrono::seconds(1))
          engine.quick_stop("second Ctrl-C");
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  const mission::MissionOutcome outcome = engine.run();
  live_engine = nullptr;
  done = true;
  watcher.join();
  for (int sig : kStoppingSignals) std::signal(sig, SIG_DFL);
  const bool ok = outcome.status == mission::OutcomeStatus::kCompleted;
  const std::string label = ok                                                   ? "succeeded"
                            : outcome.status == mission::OutcomeStatus::kAborted ? "aborted"
                                                                                 : "failed";
  sb.session.finish(label, static_cast<std::size_t>(outcome.motions), ok ? outcome.motions : 0);
  if (!ok)
    std::fprintf(stderr, "anguilla run: mission %s: %s\n", label.c_str(),
                 error_line(describe(outcome)).c_str());
  check_transcript(transcript.get());
  if (!ok)
    return outcome.status == mission::OutcomeStatus::kAborted && g_mission_signal.load() != 0
               ? 128 + g_mission_signal.load()
               : (outcome.status == mission::OutcomeStatus::kAborted ? 130 : 1);
  std::fprintf(stderr, "anguilla run: mission %s completed (%d motions)\n", path.c_str(),
               outcome.motions);
  return 0;
}

namespace {

struct CheckArgs {
  std::string path;
  std::vector<std::string> params;
  bool json = false;
  RunSessionOptions session;
};

int run_check(const CheckArgs& a) {
  mission::MissionOptions mo = mission_options(a.path, a.params, false);
  RunSessionOptions o = a.session;
  o.sim = true;
  o.fast = true;
  o.no_dds = true;
  o.quiet = true;
  SessionBackend sb(o);
  sb.quiet = true;
  RecordingBackend rec(sb.backend);
  const auto wall0 = std::chrono::steady_clock::now();
  const mission::MissionOutcome outcome = mission::run_mission(mo, rec);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  bool ok = outcome.status == mission::OutcomeStatus::kCompleted;
  json steps = json::array();
  for (const auto& r : rec.records) {
    ok = ok && r.result.ok;
    steps.push_back({{"motion", mission::to_string(r.request.kind)},
                     {"where", r.request.where},
                     {"t", r.start.t},
                     {"seconds", r.end.t - r.start.t},
                     {"distance", std::hypot(r.end.x - r.start.x, r.end.y - r.start.y)},
                     {"energy", r.result.energy},
                     {"ok", r.result.ok},
                     {"reason", r.result.reason},
                     {"position_error", r.result.position_error},
                     {"heading_error", r.result.heading_error},
                     {"pose", json::array({r.end.x, r.end.y, r.end.theta})}});
  }
  const mission::EelState end = sb.backend.truth().value_or(sb.backend.state());
  json out = {{"mission", a.path},
              {"ok", ok},
              {"outcome", ok ? "completed" : describe(outcome)},
              {"steps", steps},
              {"final_pose", json::array({end.x, end.y, end.theta})},
              {"mission_s", end.t},
              {"check_wall_s", wall}};
  if (a.json) {
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("%-10s %-22s %8s %8s %9s %8s  %s\n", "motion", "where", "t [s]", "dt [s]",
                "dist [m]", "energy", "result");
    for (const json& s : steps)
      std::printf("%-10s %-22s %8.1f %8.1f %9.3f %8.3f  %s\n",
                  s["motion"].get<std::string>().c_str(), s["where"].get<std::string>().c_str(),
                  s["t"].get<double>(), s["seconds"].get<double>(), s["distance"].get<double>(),
                  s["energy"].get<double>(),
                  s["ok"].get<bool>() ? "ok" : s["reason"].get<std::string>().c_str());
    std::printf("final pose (%.3f, %.3f, %.3f) after %.1f s of mission time (checked in %.1f s)\n",
                end.x, end.y, end.theta, end.t, wall);
  }
  flush_stdout();
  if (!ok) {
    std::fprintf(stderr, "anguilla check: %s\n",
                 error_line(fmt::format("{}: {}", a.path,
                                        outcome.status == mission::OutcomeStatus::kCompleted
                                            ? "a motion failed"
                                            : describe(outcome)))
                     .c_str());
    return 1;
  }
  return 0;
}

}  // namespace

void add_check_command(CLI::App& app) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Check a Lua mission: syntax, parameters and a dry run on the simulated eel at full speed");
  cmd->add_option("mission", a->path, "The mission file (.lua)")->required();
  cmd->add_option("-p,--param", a->params, "A mission parameter name=value (repeat)");
  cmd->add_flag("--json", a->json, "Machine-readable output");
  add_config_option(cmd, &a->session.config_path);
  cmd->add_option_function<std::string>(
      "--seed", [a](const std::string& text) { a->session.seed = parse_unsigned("--seed", text); },
      "Seed of the simulated noise, 0..2^64-1");
  cmd->callback([a] {
    const int code = run_check(*a);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace anguilla::app
