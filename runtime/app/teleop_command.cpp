// `anguilla teleop`: drive the eel from the terminal (keys) and from DDS (geometry_msgs Twist
// on rt/<name>/cmd_vel), on the simulated eel or the robot; docs/teleop.md.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "runtime/app/cli_common.h"
#include "runtime/app/commands.h"
#include "runtime/app/mission_commands.h"
#include "runtime/app/run_session.h"
#include "runtime/bus/bus_time.h"
#include "runtime/bus/validation.h"
#include "runtime/control/realtime_priority.h"
#include "runtime/mission/engine.h"
#include "runtime/mission/executor_backend.h"
#include "runtime/mission/transcript.h"
#include "runtime/teleop/executor_drive_sink.h"
#include "runtime/teleop/key_decoder.h"
#include "runtime/teleop/teleop_controller.h"
#include "runtime/teleop/teleop_screen.h"
#include "runtime/teleop/terminal.h"

namespace anguilla::app {

using json = nlohmann::json;

namespace {

struct TeleopArgs {
  RunSessionOptions session;
  bool headless = false;
  std::string
      mission;  ///< --mission FILE.lua: runs first; teleop takes over when it pauses or ends
  std::vector<std::string> params;
  std::string transcript;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string short_state(const std::string& s) {
  if (s == "operation enabled") return "enabled";
  if (s == "quick stop active") return "QUICK STOP";
  if (s == "switch on disabled") return "disabled";
  if (s == "fault" || s == "fault reaction active") return "FAULT";
  return s;
}

json triple(double a, double b, double c) { return json::array({a, b, c}); }

/// The teleop state for the screen (one place; the supervisor's state goes here too).
teleop::TeleopView make_view(RunSession& session, const teleop::TeleopController& teleop,
                             double now, const std::optional<control::PeriodEvent>& last_period,
                             int periods, const std::string& message) {
  control::Executor& x = session.executor();
  const control::CycleSample c = x.latest();
  const control::ExecutorStatus st = x.status();
  const SessionHealth h = session.health();
  teleop::TeleopView v;
  v.robot = session.config().name;
  v.mode = h.mode;
  v.t = c.t;
  v.estimate = {c.z_estimate[0], c.z_estimate[1], c.z_estimate[2]};
  v.truth = c.truth;
  v.speed = std::hypot(c.body_velocity[0], c.body_velocity[1]);
  v.yaw_rate = c.body_velocity[2];
  if (last_period) {
    v.gait_primitive = control::to_string(last_period->kind);
    v.gait_source = gait::to_string(last_period->source);
    v.gait_solve_ms = last_period->solve_ms;
    v.gait_note = last_period->note;
  }
  v.periods = periods;
  v.solver = fmt::format("{} submitted, {} solved, {} cache hits, {} failed, {} fallbacks",
                         h.gaits.submitted, h.gaits.solved, h.gaits.cache_hits, h.gaits.failed,
                         h.gaits.fallbacks);
  for (const DriveHealth& d : h.drives)
    v.drives.push_back(
        {short_state(d.state), d.position, d.setpoint, d.heartbeat_lost, d.missed_syncs});
  // The safety supervisor's state and reasons, and the executor's own state.
  // The hint first: a long reason is cut at the screen's edge.
  const bool stopped = st.safety.state == control::SafetyState::kStopped;
  v.supervisor = fmt::format("{}{}  (executor {})", control::to_string(st.safety.state),
                             st.safety.recovering ? ", recovering"
                             : stopped            ? "  [R: recover]"
                                                  : "",
                             control::to_string(st.state));
  for (const std::string& r : st.safety.reasons)
    v.supervisor_reason += (v.supervisor_reason.empty() ? "" : "; ") + r;
  if (v.supervisor_reason.empty()) v.supervisor_reason = st.last_error;
  v.last_fault = h.last_fault;
  v.dds = h.dds;
  v.dds_peers = h.dds_peers;
  if (!h.inbound.empty()) {
    v.cmd_vel_accepted = h.inbound[0].accepted;
    v.cmd_vel_rejected = h.inbound[0].rejected_total();
  }
  v.teleop = teleop.state();
  v.now = now;
  v.max_velocity = teleop.options().limits.max_velocity();
  v.message = message;
  return v;
}

json inbound_json(const bus::InboundCounts& n) {
  json rejected = json::object();
  for (int r = 0; r < bus::kRejectReasonCount; ++r)
    if (n.rejected[r] > 0)
      rejected[std::string(bus::to_string(static_cast<bus::RejectReason>(r)))] = n.rejected[r];
  return {{"topic", n.topic}, {"accepted", n.accepted}, {"rejected", rejected}};
}

int run_teleop(const TeleopArgs& args) {
  RunSessionOptions o = args.session;
  o.program = "teleop";
  o.quiet = true;
  if (args.headless && o.no_dds)
    throw std::invalid_argument("--headless takes its commands from DDS: it excludes --no-dds");
  check_session_outputs(o, {{"the mission", args.mission}}, {{"--transcript", args.transcript}});
  std::optional<mission::MissionOptions> mission_options;
  if (!args.mission.empty()) {
    // The mission's waits run the stepped simulation in its own thread; the screen's would
    // race them.
    if (o.fast) throw std::invalid_argument("--mission runs in real time: it excludes --fast");
    mission_options = mission_file_options(args.mission, args.params);
  } else if (!args.params.empty() || !args.transcript.empty()) {
    throw std::invalid_argument("-p and --transcript need --mission FILE.lua");
  }
  // The screen owns the terminal: log lines go to a ring buffer (the last one is shown, all
  // are printed once the terminal is restored).
  std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> ring;
  std::vector<spdlog::sink_ptr> saved_sinks;
  if (!args.headless) {
    if (!::isatty(STDIN_FILENO) || !::isatty(STDOUT_FILENO))
      throw std::invalid_argument(
          "the teleop screen needs a terminal on stdin and stdout (or --headless: DDS only)");
    ring = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(64);
    saved_sinks = spdlog::default_logger()->sinks();
    spdlog::default_logger()->sinks() = {ring};
  }
  struct RestoreSinks {
    std::vector<spdlog::sink_ptr>* saved;
    std::shared_ptr<spdlog::sinks::ringbuffer_sink_mt> ring;
    ~RestoreSinks() {
      if (!ring) return;
      spdlog::default_logger()->sinks() = *saved;
      for (const std::string& line : ring->last_formatted()) std::fputs(line.c_str(), stderr);
    }
  } restore{&saved_sinks, ring};

  const auto wall0 = std::chrono::steady_clock::now();
  std::atomic<teleop::TeleopController*> controller{nullptr};
  std::mutex period_mutex;
  std::optional<control::PeriodEvent> last_period;
  int periods = 0;
  // Latency probe (docs/teleop.md "Speed", benchmark): from a command that starts the eel from rest
  // (a key as read, a Twist as its DDS source timestamp says it was written) to the first
  // control cycle whose joint setpoint differs from the one before.
  struct Probe {
    std::atomic<std::int64_t> armed_ns{0};
    std::atomic<int> source{0};
    Eigen::VectorXd last;  // control thread only
  };
  Probe probe;
  std::atomic<RunSession*> live{nullptr};  // set once the session is up
  RunSessionHooks hooks;
  hooks.on_cmd_vel = [&](const bus::VelocityCommand& c) {
    if (teleop::TeleopController* t = controller.load()) {
      const bool from_rest = t->state().velocity.zero();
      if (t->velocity({c.forward, c.lateral, c.yaw_rate}, seconds_since(wall0)) && from_rest &&
          !(c.forward == 0.0 && c.lateral == 0.0 && c.yaw_rate == 0.0) && probe.armed_ns == 0) {
        probe.source = 2;
        probe.armed_ns = c.stamp_ns;
      }
    }
  };
  hooks.on_cycle = [&](const control::CycleSample& c) {
    const std::int64_t armed = probe.armed_ns.load();
    if (armed != 0 && probe.last.size() == c.setpoints.size() &&
        (c.setpoints - probe.last).cwiseAbs().maxCoeff() > 1e-9) {
      probe.armed_ns = 0;
      if (RunSession* s = live.load())
        s->log_event({{"t", c.t},
                      {"event", "latency"},
                      {"source", probe.source == 2 ? "dds" : "keys"},
                      {"ms", static_cast<double>(bus::now_ns() - armed) * 1e-6}});
    }
    probe.last = c.setpoints;
  };
  hooks.on_period = [&](const control::PeriodEvent& p) {
    std::lock_guard lock(period_mutex);
    last_period = p;
    ++periods;
  };
  // DDS mission commands act on the mission (so a DDS pause hands the eel to teleop too).
  std::atomic<mission::MissionEngine*> mission_engine{nullptr};
  hooks.on_mission_command = [&](const bus::MissionCommand& m) {
    mission::MissionEngine* e = mission_engine.load();
    RunSession* s = live.load();
    if (e == nullptr) {  // no mission: the executor's own (as anguilla run)
      if (s == nullptr) return;
      if (m.kind == bus::MissionCommandKind::kPause) s->executor().pause();
      if (m.kind == bus::MissionCommandKind::kResume) s->executor().resume();
      if (m.kind == bus::MissionCommandKind::kAbort)
        s->executor().abort(m.reason.empty() ? "DDS mission command" : m.reason);
      return;
    }
    if (m.kind == bus::MissionCommandKind::kPause) e->request_pause();
    if (m.kind == bus::MissionCommandKind::kResume) {
      if (teleop::TeleopController* t = controller.load())
        t->stop("the mission resumed", teleop::CommandSource::kDds, seconds_since(wall0));
      e->request_resume();
    }
    if (m.kind == bus::MissionCommandKind::kAbort)
      e->request_abort(m.reason.empty() ? "DDS mission command" : m.reason);
  };
  RunSession session(o, hooks);
  control::Executor& x = session.executor();
  const config::RobotConfig& cfg = session.config();

  teleop::TeleopOptions to;
  to.limits.reach = control::wave_displacement_per_period(
      cfg.model, gait::FourierBasis(cfg.gait.harmonics, cfg.model_period()), cfg.units);
  to.limits.reach_fraction = cfg.teleop.reach_fraction;
  to.limits.period_s = cfg.gait.period_s;
  to.key_deadman_s = cfg.teleop.key_deadman_s;
  to.dds_deadman_s = cfg.teleop.deadman_s;
  teleop::ExecutorDriveSink sink(x);
  std::mutex message_mutex;
  std::string message = "ready: W/Up to swim, Space to stop, Esc to quit";
  teleop::TeleopController teleop(sink, to, [&](const teleop::CommandEvent& e) {
    json ev = {{"t", x.now()},
               {"event", "command"},
               {"source", teleop::to_string(e.source)},
               {"command", e.what}};
    if (e.stop) {
      ev["reason"] = e.reason;
    } else {
      ev["requested"] = triple(e.requested.forward, e.requested.left, e.requested.yaw_rate);
      ev["velocity"] = triple(e.velocity.forward, e.velocity.left, e.velocity.yaw_rate);
      ev["per_period"] = triple(e.drive.forward, e.drive.sideways, e.drive.turn);
      ev["clamped"] = e.clamped;
    }
    session.log_event(ev);
    std::lock_guard lock(message_mutex);
    if (e.stop)
      message = "stopped: " + e.reason;
    else if (e.what != "cmd_vel")
      message = fmt::format("{}: {:+.2f} m/s, {:+.2f} m/s left, {:+.2f} rad/s{}", e.what,
                            e.velocity.forward, e.velocity.left, e.velocity.yaw_rate,
                            e.clamped ? " (clamped)" : "");
  });
  controller = &teleop;
  live = &session;

  // The mission (--mission): teleop is refused while it runs, takes over while it is paused
  // (P, or a DDS mission command) and after it ended (executor.h: a drive step takes over
  // from a paused step; resume() hands the eel back).
  std::unique_ptr<mission::Transcript> transcript;
  std::unique_ptr<mission::ExecutorBackend> backend;
  std::unique_ptr<mission::MissionEngine> engine;
  std::thread mission_thread;
  std::atomic<bool> mission_done{false};
  mission::MissionOutcome mission_outcome;
  if (mission_options) {
    if (!args.transcript.empty())
      transcript = std::make_unique<mission::Transcript>(args.transcript);
    backend = std::make_unique<mission::ExecutorBackend>(
        x, [&session, &x](const std::string& level, const std::string& text) {
          session.log_event({{"t", x.now()}, {"event", "log"}, {"level", level}, {"text", text}});
        });
    engine = std::make_unique<mission::MissionEngine>(*mission_options, *backend, transcript.get());
    mission_engine = engine.get();
    mission_thread = std::thread([&] {
      mission_outcome = engine->run();
      mission_done = true;
    });
  }
  struct JoinMission {  // on every way out (an exception too): the mission ends first
    std::unique_ptr<mission::MissionEngine>& engine;
    std::thread& thread;
    ~JoinMission() {
      if (!thread.joinable()) return;
      engine->request_abort("teleop ended");
      thread.join();
    }
  } join_mission{engine, mission_thread};

  // The screen thread takes the executor's lock (status, latest sample) several times a
  // second; preempted while holding it by ordinary processes on a loaded machine, it would
  // stall the SCHED_FIFO control loop behind it (std::mutex has no priority inheritance). A
  // low real-time priority keeps it ahead of them; it sleeps in poll() most of the time.
  if (!x.stepped()) control::try_realtime_priority(10, "teleop screen");
  teleop::signals().hangup = false;
  teleop::signals().interrupted = false;
  teleop::install_signal_flags(!args.headless);
  std::unique_ptr<teleop::RawTerminal> term;
  if (!args.headless) term = std::make_unique<teleop::RawTerminal>();
  teleop::KeyDecoder keys;
  std::string quit_reason;
  bool lost = false;
  double last_paint = -1.0;
  double paced_offset = 0.0;  ///< --fast: wall time given up to solves [s]
  for (;;) {
    if (x.stepped()) {
      // --fast: the stepped simulation runs in this thread, paced to the wall clock. A late
      // cycle delays simulated time instead of missing a deadline (no real-time threads), and
      // a solve the stepped run waits for is caught up by at most 0.5 s (the rest is dropped).
      const double behind = seconds_since(wall0) - x.now() - paced_offset;
      if (behind > 0.5) paced_offset += behind - 0.5;
      if (behind > 0.0) x.wait_for(std::min(behind, 0.05));
    }
    const double now = seconds_since(wall0);
    if (term) {
      const teleop::RawTerminal::Input in = term->read(x.stepped() ? 0.005 : 0.05);
      std::vector<teleop::Key> got = keys.feed(in.bytes, now);
      for (teleop::Key k : keys.flush(now)) got.push_back(k);
      for (teleop::Key k : got) {
        if (k == teleop::Key::kQuit) {
          quit_reason = "quit (Esc or Ctrl-C)";
          break;
        }
        if (k == teleop::Key::kRecover) {
          if (x.status().safety.state == control::SafetyState::kStopped) {
            teleop.stop("recovery", teleop::CommandSource::kKeys, now);
            x.recover("teleop key R");
          }
          continue;
        }
        if (k == teleop::Key::kMission && engine && !mission_done) {
          const auto state = engine->status().state;
          if (state == mission::EngineStatus::State::kPaused) {
            teleop.stop("the mission resumed", teleop::CommandSource::kKeys, now);
            engine->request_resume();
          } else if (state == mission::EngineStatus::State::kRunning) {
            engine->request_pause();
          }
          continue;
        }
        const bool from_rest = teleop.state().velocity.zero();
        const auto e = teleop.key(k, now);
        if (e && !e->stop && !e->drive.zero() && from_rest && probe.armed_ns == 0) {
          probe.source = 1;
          probe.armed_ns = bus::now_ns();
        }
      }
      if (in.closed && quit_reason.empty()) {
        quit_reason = "the terminal closed (end of input)";
        lost = true;
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(x.stepped() ? 5 : 50));
    }
    if (teleop::signals().hangup && quit_reason.empty()) {
      quit_reason = "the terminal hung up (SIGHUP)";
      lost = true;
    }
    if (teleop::signals().interrupted && quit_reason.empty()) quit_reason = "SIGINT or SIGTERM";
    if (!quit_reason.empty()) break;
    teleop.tick(now);
    // The mission gate, and the mission status on DDS: the mission's while it runs or is
    // paused (saying who has the eel), teleop's after it ended or without one.
    std::optional<bus::MissionStatusSample> mission_status;
    if (engine) {
      const mission::EngineStatus e = engine->status();
      using S = mission::EngineStatus::State;
      const std::string name = e.mission.empty() ? args.mission : e.mission;
      if (mission_done ||
          (e.state != S::kRunning && e.state != S::kPaused && e.state != S::kIdle)) {
        teleop.set_gate(true, "mission " + name + " ended (" + mission::to_string(e.state) + ")",
                        now);
      } else if (e.state == S::kPaused) {
        teleop.set_gate(true, "mission " + name + " paused (P resumes it)", now);
        mission_status = mission_status_sample(e, x.status().progress);
        mission_status->last_error = "paused: teleop has control";
      } else {
        teleop.set_gate(false, "mission " + name + " running; P pauses it", now);
        mission_status = mission_status_sample(e, x.status().progress);
        if (mission_status->last_error.empty())
          mission_status->last_error = "teleop refused while the mission runs";
      }
    }
    if (mission_status) {
      session.publish_status(*mission_status);
    } else {
      const control::ExecutorStatus st = x.status();
      const teleop::TeleopState ts = teleop.state();
      bus::MissionStatusSample ms;
      ms.mission = "teleop";
      ms.primitive = st.kind == control::StepKind::kDrive ? "drive" : "";
      ms.state = st.state == control::ExecutorState::kFaulted   ? bus::MissionState::kFailed
                 : st.state == control::ExecutorState::kRunning ? bus::MissionState::kRunning
                                                                : bus::MissionState::kIdle;
      ms.last_error = st.state == control::ExecutorState::kFaulted ? st.last_error
                      : engine ? "teleop has control: " + ts.gate_reason
                               : "teleop has control";
      session.publish_status(ms);
    }
    const bool resized = teleop::signals().resized.exchange(false);
    if (term && (resized || now - last_paint >= 0.1)) {
      if (resized) term->update_size();  // and repaint from blank
      last_paint = now;
      std::optional<control::PeriodEvent> p;
      int n = 0;
      {
        std::lock_guard lock(period_mutex);
        p = last_period;
        n = periods;
      }
      std::string msg;
      {
        std::lock_guard lock(message_mutex);
        msg = message;
      }
      if (ring) {
        const auto lines = ring->last_formatted(1);
        if (!lines.empty()) msg += "  | " + lines.back().substr(0, lines.back().find('\n'));
      }
      term->paint(teleop::render_screen(make_view(session, teleop, now, p, n, msg), term->columns(),
                                        term->rows()));
    }
  }
  // Stop at once, let the joints be seen held while the body glides, then end.
  controller = nullptr;
  live = nullptr;
  teleop.stop(quit_reason, teleop::CommandSource::kKeys, seconds_since(wall0));
  term.reset();
  teleop::restore_default_signals();
  if (engine) {
    if (!mission_done) engine->request_abort("teleop quit: " + quit_reason);
    mission_thread.join();
    mission_engine = nullptr;
    session.log_event({{"t", x.now()},
                       {"event", "mission_end"},
                       {"status", mission::to_string(mission_outcome.status)},
                       {"reason", mission_outcome.reason},
                       {"where", mission_outcome.where}});
  }
  x.wait_for(1.0);
  if (lost) {
    // The operator is gone: every drive is stopped (quick stop), not only held.
    x.quick_stop(quit_reason);
    x.wait_for(0.2);
  }
  const SessionHealth h = session.health();
  json summary = {{"t", x.now()}, {"event", "teleop"}, {"end", quit_reason}};
  const teleop::TeleopState ts = teleop.state();
  summary["accepted"] = ts.accepted;
  summary["refused"] = ts.refused;
  summary["stops"] = ts.stops;
  summary["deadman_stops"] = ts.deadman_stops;
  json inbound = json::array();
  for (const bus::InboundCounts& n : h.inbound) inbound.push_back(inbound_json(n));
  summary["inbound"] = inbound;
  json drives = json::array();
  for (const DriveHealth& d : h.drives) drives.push_back(d.state);
  summary["drives"] = drives;
  session.log_event(summary);
  const bool faulted = x.status().state == control::ExecutorState::kFaulted && !lost;
  session.finish(faulted ? "failed"
                 : lost  ? "aborted"
                         : "succeeded",
                 static_cast<std::size_t>(periods), periods);
  std::fprintf(stderr, "anguilla teleop: %s; %llu commands accepted, %llu stops (%llu deadman)\n",
               quit_reason.c_str(), static_cast<unsigned long long>(ts.accepted),
               static_cast<unsigned long long>(ts.stops),
               static_cast<unsigned long long>(ts.deadman_stops));
  check_transcript(transcript.get());
  return faulted ? 1 : lost ? 129 : 0;
}

}  // namespace

void add_teleop_command(CLI::App& app) {
  auto args = std::make_shared<TeleopArgs>();
  CLI::App* cmd = app.add_subcommand(
      "teleop",
      "Drive the eel from this terminal (keys) and from DDS (geometry_msgs Twist on "
      "rt/<name>/cmd_vel), on the simulated eel (default) or the robot");
  std::string keys;
  for (const std::string& line : teleop::key_map_lines()) keys += "  " + line + "\n";
  cmd->footer(
      "Keys:\n" + keys +
      "A key sets the motion at the speed level (1..10, start 5; each level is a tenth of what\n"
      "a one-period gait can do); a change takes effect at the next gait period boundary.\n"
      "Space stops at once: the joints are held where they are, the body glides to rest.\n"
      "DDS: rt/<name>/cmd_vel, geometry_msgs Twist: linear.x forward (towards the head) [m/s],\n"
      "linear.y to the eel's left [m/s], angular.z counter-clockwise [rad/s]; each period swims\n"
      "velocity x period, clamped to the eel's reach. A zero Twist ends the motion when the\n"
      "playing period ends. Deadman: no command for teleop.deadman_s (DDS, default 0.5 s) or\n"
      "teleop.key_deadman_s (keys, default 1 s; keys repeat while held) stops as on Space; so\n"
      "does a terminal that goes away (SIGHUP, end of input; then every drive is quick-stopped).\n"
      "--headless: no screen, DDS commands only, until SIGINT or SIGTERM.\n"
      "--mission FILE.lua: the mission runs first; keys and cmd_vel are refused while it runs,\n"
      "accepted while it is paused (P, or a DDS mission command) and after it ended.\n"
      "--sim --fast: the stepped simulation runs in teleop's thread, paced to the wall clock (a\n"
      "late cycle delays simulated time instead of missing a deadline: no real-time threads).");
  add_session_options(cmd, args->session);
  cmd->add_flag("--headless", args->headless,
                "No terminal interface: DDS commands only (a robot computer run as a service)");
  cmd->add_option("--mission", args->mission,
                  "Run this Lua mission first: teleop is refused while it runs and takes over "
                  "while it is paused (P) or after it ended (real time only)")
      ->check(not_empty());
  cmd->add_option("-p,--param", args->params, "A mission parameter name=value (repeat)");
  cmd->add_option("--transcript", args->transcript, "Write the mission transcript (JSON lines)")
      ->check(not_empty());
  cmd->callback([args] {
    const int code = run_teleop(*args);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace anguilla::app
