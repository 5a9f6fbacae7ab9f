#include "runtime/app/run_session.h"
#include "runtime/app/safety_state_file.h"

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <nlohmann/json.hpp>

#include "drivers/can/cia402_power_state.h"
#include "drivers/sim/fault_injection.h"
#include "runtime/app/bus_cli.h"
#include "runtime/app/cli_common.h"
#include "runtime/app/python_script.h"
#include "runtime/app/run_log.h"
#include "runtime/bus/bus_time.h"
#include "runtime/bus/command_subscriber.h"
#include "runtime/bus/conversions.h"
#include "runtime/bus/state_publisher.h"
#include "runtime/bus/topics.h"
#include "runtime/control/joints.h"
#include "runtime/estimate/state_estimator.h"
#include "runtime/gait/gait_service.h"

namespace anguilla::app {

using json = nlohmann::json;
namespace si = model::state_index;

namespace {

std::atomic<int> g_interrupts{0};
std::atomic<int> g_signal{0};  ///< the first signal that asked for the stop
extern "C" void on_sigint(int signal) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal);
  g_interrupts.fetch_add(1);
}

json pose_json(const control::Pose2& p) { return json::array({p[0], p[1], p[2]}); }
json vec_json(const Eigen::VectorXd& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

}  // namespace

void add_session_options(CLI::App* cmd, RunSessionOptions& o) {
  cmd->add_flag("--sim", o.sim, "The simulated eel in-process (the default)");
  cmd->add_flag("--fast", o.fast,
                "With --sim: stepped simulated time, as fast as the CPU allows (deterministic)");
  cmd->add_option("--can", o.can_interface, "The robot's drives on this SocketCAN interface")
      ->check(not_empty());
  cmd->add_flag("--robot", o.robot,
                "The robot's drives on the CAN interface its robot file names (can.interface): "
                "never the simulator (the service's choice)");
  add_config_option(cmd, &o.config_path);
  cmd->add_option("--state-dir", o.state_dir,
                  "Keep the safety state here, so that a safe stop survives a crash or a restart "
                  "(default: $STATE_DIRECTORY, the service's; else not kept)")
      ->check(not_empty());
  // Checked with or without DDS: a name the bus would refuse is refused with --no-dds too.
  cmd->add_option("--name", o.name, "Robot name: the DDS topic namespace rt/<name>/...")
      ->check(robot_name_check());
  cmd->add_flag("--open-loop", o.open_loop,
                "Solve every gait from the nominal state, without the estimator (baseline)");
  cmd->add_flag("--no-cache", o.no_cache, "Solve every gait afresh (no gait cache)");
  add_real_option(cmd, "--fixes", &o.fixes_hz, 0.0, 100.0,
                  "Simulated pose-fix rate [Hz] (0: none; default: the config's)");
  cmd->add_option("--log", o.log_path, "Write the run log (JSON lines) here")->check(not_empty());
  add_real_option(cmd, "--log-rate", &o.log_rate_hz, 0.1, 1000.0,
                  "Rate of the log's state lines [Hz]");
  cmd->add_option("--plot", o.plot_path, "Plot the path and the estimate's error to FILE.png")
      ->check(not_empty());
  cmd->add_option_function<std::string>(
      "--seed", [&o](const std::string& text) { o.seed = parse_unsigned("--seed", text); },
      "Seed of the simulated noise (encoders, tracker), 0..2^64-1");
  cmd->add_flag("--no-dds", o.no_dds, "Run without the DDS bus");
  cmd->add_flag("--quiet", o.quiet, "No progress line");
  cmd->add_option("--fault", o.faults,
                  "Simulated driver only: inject KIND on JOINT (1-based) at SECONDS of run time, "
                  "e.g. fault:2@4 (kinds: " +
                      sim::fault_kind_list() + ")");
  add_participant_options(cmd, o.participant);
}

struct RunSession::Impl {
  RunSessionOptions options;
  config::RobotConfig config;
  std::unique_ptr<control::Joints> joints;
  std::unique_ptr<estimate::StateEstimator> estimator;
  std::unique_ptr<gait::GaitService> gaits;
  std::unique_ptr<bus::Participant> participant;
  std::unique_ptr<bus::StatePublisher> publisher;
  std::unique_ptr<bus::CommandSubscriber> commands;
  eprosima::fastdds::dds::DataWriter* fix_writer = nullptr;
  std::unique_ptr<RunLog> log;
  std::unique_ptr<PrivateTempDir> plot_tmp;
  std::unique_ptr<SafetyStateFile> kept;  ///< the safety state on disk (--state-dir)
  std::unique_ptr<control::Executor> executor;
  std::int64_t t0_ns = 0;  ///< bus time of run time 0
  double last_state_log = -1e9;
  double last_publish = -1e9;
  double publish_period = 0.01;  ///< 1 / dds.state_rate_hz
  std::chrono::steady_clock::time_point wall_start;
  bus::MissionStatusSample last_status;
  RunSessionHooks hooks;
  mutable std::mutex health_mutex;  // guards drives, last_fault
  std::vector<DriveHealth> drives;
  std::string last_fault;
  double last_health = -1e9;
  std::string mode;

  std::int64_t stamp(double t) const { return t0_ns + static_cast<std::int64_t>(t * 1e9); }
  void log_event(json e) {
    if (log) log->write(std::move(e));
  }
};

void check_session_outputs(const RunSessionOptions& o, const std::vector<NamedFile>& inputs,
                           const std::vector<NamedFile>& outputs) {
  std::vector<NamedFile> all_inputs = {{"--config", o.config_path}};
  all_inputs.insert(all_inputs.end(), inputs.begin(), inputs.end());
  std::vector<NamedFile> all_outputs = {{"--log", o.log_path}, {"--plot", o.plot_path}};
  all_outputs.insert(all_outputs.end(), outputs.begin(), outputs.end());
  for (const NamedFile& f : all_outputs)
    if (!f.path.empty()) check_output_path(f.name, f.path);
  check_files_apart(all_inputs, all_outputs);
}

RunSession::RunSession(const RunSessionOptions& requested, RunSessionHooks hooks)
    : impl_(std::make_unique<Impl>()) {
  RunSessionOptions options = requested;  // --robot gets its interface from the robot file
  if (options.robot && (options.sim || options.fast || !options.can_interface.empty()))
    throw std::invalid_argument("--robot excludes --sim, --fast and --can (it takes can.interface)");
  Impl& s = *impl_;
  s.options = options;
  s.hooks = std::move(hooks);
  s.wall_start = std::chrono::steady_clock::now();
  check_session_outputs(options);
  if (!options.can_interface.empty() && (options.sim || options.fast))
    throw std::invalid_argument("--can and --sim/--fast exclude each other");
  if (options.fast && !options.can_interface.empty())
    throw std::invalid_argument("--fast needs the simulated eel (--sim)");
  s.config = options.config_path.empty() ? config::default_robot_config()
                                         : config::load_robot_config(options.config_path);
  if (!options.name.empty()) s.config.name = options.name;
  if (options.robot) options.can_interface = s.config.can.interface;
  s.options = options;
  if (options.seed) s.config.sim.seed = *options.seed;
  const config::RobotConfig& c = s.config;
  const model::Units& units = c.units;
  // The kept safety state (safety_state_file.h): read, and its folder proven writable, before
  // anything else is opened; no output may be it.
  if (const std::string dir = safety_state_directory(options.state_dir); !dir.empty()) {
    const std::string kept_path =
        (std::filesystem::path(dir) / (c.name + ".safety.json")).string();
    check_files_apart({}, {{"--log", options.log_path},
                           {"--plot", options.plot_path},
                           {"the kept safety state", kept_path}});
    s.kept = std::make_unique<SafetyStateFile>(dir, c.name);
  }
  std::vector<control::ScheduledInjection> faults;  // --fault, scheduled at bring-up
  for (const std::string& spec : options.faults) {
    // KIND:JOINT@SECONDS, strictly: a known kind, a joint 1..joints, a time in [0, 1e6] s.
    const FaultSpec parsed = parse_fault_spec(spec, "joint", 1, c.model.shape_dim(), 1e6);
    control::ScheduledInjection f;
    f.kind = parsed.kind;
    f.joint = static_cast<int>(parsed.target);
    f.at = parsed.seconds;
    f.apply = [kind = f.kind, joint = f.joint](sim::SimulatedJointDriver& d) {
      sim::apply_fault(d, static_cast<std::size_t>(joint - 1), kind);
    };
    if (!options.can_interface.empty())
      throw std::invalid_argument("--fault needs the simulated driver (--sim)");
    faults.push_back(std::move(f));
  }

  // The simulated drives run whole servo periods per control period: a servo period longer
  // than the control period never advanced the stepped clock (start-up spun while memory grew
  // by gigabytes), and one that does not divide it ran the plant slower than the clock said.
  // (The robot's own drives have no such period: --can takes any rate the file allows.)
  if (options.can_interface.empty()) {
    const double control_period_s = 1.0 / c.control_rate_hz;
    const double servo_steps = control_period_s / c.sim.servo_period_s;
    if (!(servo_steps >= 1.0 - 1e-9 &&
          std::abs(servo_steps - std::round(servo_steps)) <= 1e-9 * servo_steps))
      throw std::invalid_argument(fmt::format(
          "{}: control.rate_hz = {:g} Hz and sim.servo_period_s = {:g} s: the simulated drives "
          "need the control period ({:g} s) to be a whole multiple (1 or more times) of the "
          "servo period; change either key",
          c.source, c.control_rate_hz, c.sim.servo_period_s, control_period_s));
  }

  // Joints.
  can::MasterConfig master = config::master_config(c);
  sim::SimulatedJointDriverConfig simc = config::sim_driver_config(c);
  if (!options.can_interface.empty()) {
    s.joints = std::make_unique<control::SocketCanJoints>(options.can_interface, master);
  } else if (options.fast) {
    sim::InProcessJointsConfig in;
    in.master = master;
    in.sim = simc;
    s.joints = std::make_unique<control::SimulatedJoints>(in);
  } else {
    s.joints = std::make_unique<control::RealtimeSimulatedJoints>(master, simc);
  }

  // Estimator (model units).
  estimate::EstimatorOptions eo;
  eo.drag = model::DragLaw::kQuadratic;
  eo.pose_process_noise = c.estimator.pose_process_noise;
  eo.momentum_process_noise = c.estimator.momentum_process_noise;
  eo.fix_position_std = units.length_from_si(c.estimator.fix_position_std_m);
  eo.fix_heading_std = c.estimator.fix_heading_std_rad;
  eo.joint_angle_std = c.estimator.joint_angle_std_rad;
  eo.outlier_gate = c.estimator.outlier_gate;
  eo.history = units.time_from_si(c.estimator.history_s);
  s.estimator = std::make_unique<estimate::StateEstimator>(c.model, eo);

  // Gait service: the plan uses the linear drag of the paper's simulations.
  model::EelParameters planning = c.model;
  planning.drag = model::DragLaw::kLinear;
  gait::SolveOptions so;
  so.tolerance = c.solver.tolerance;
  // Stepped runs (--fast: run, check, test) are capped by work alone, so the same query gives
  // the same gait on any host; real time keeps the wall-clock limit (the next period will not
  // wait) as well.
  so.max_jacobians = c.solver.max_jacobians;
  so.time_limit_s = options.fast ? gait::kMaxTimeLimit : c.solver.time_limit_s;
  gait::GaitCacheOptions cache;
  cache.enabled = c.cache_enabled && !options.no_cache;
  if (cache.enabled) {
    const config::CacheLocation where = config::cache_location(c.cache_dir);
    if (!where.warning.empty()) spdlog::warn("{}", where.warning);
    cache.directory = where.directory;
  }
  s.gaits = std::make_unique<gait::GaitService>(
      planning, gait::FourierBasis(c.gait.harmonics, c.model_period()), so, c.limits, units, cache);

  // DDS. The command readers start once the log and the executor exist (their handlers use
  // both, on Fast DDS's threads).
  std::optional<bus::CommandHandlers> command_handlers;
  s.t0_ns = bus::now_ns();
  if (!options.no_dds) {
    bus::ParticipantOptions po = options.participant;
    po.name = "anguilla " + options.program + " " + c.name;
    po.robot_name = c.name;
    s.participant = std::make_unique<bus::Participant>(po);
    bus::StatePublisherOptions spo;
    spo.rate_hz = c.dds.state_rate_hz;
    s.publish_period = 1.0 / c.dds.state_rate_hz;
    if (c.name != bus::kDefaultRobotName) {  // several robots share rt/tf: frames of their own
      spo.odom_frame = c.name + "/odom";
      spo.base_frame = c.name + "/base_link";
    }
    s.publisher = std::make_unique<bus::StatePublisher>(*s.participant, spo);
    bus::CommandHandlers handlers;
    handlers.on_cmd_vel = s.hooks.on_cmd_vel;
    // Who is talking to the robot: each writer of an inbound topic that comes or goes, in the
    // run log (a test waits for it before it publishes; an operator sees a teleop join).
    handlers.on_writers_changed = [&s](const std::string& topic, int writers,
                                       std::uint64_t total) {
      s.log_event({{"t", s.executor ? s.executor->now() : 0.0},
                   {"event", "bus"},
                   {"topic", topic},
                   {"writers", writers},
                   {"matched_total", total}});
    };
    handlers.on_pose_fix = [&s, units](const bus::PoseFix& f) {
      const double t = static_cast<double>(f.stamp_ns - s.t0_ns) * 1e-9;
      s.estimator->submit_fix(
          units.time_from_si(t),
          Eigen::Vector3d(units.length_from_si(f.x), units.length_from_si(f.y), f.theta));
    };
    handlers.on_mission_command = [&s](const bus::MissionCommand& m) {
      // A recovery is the executor's whatever runs on it (a mission, teleop): the safety
      // supervisor's stop is the executor's.
      if (m.kind == bus::MissionCommandKind::kRecover) {
        if (s.executor) s.executor->recover(m.reason.empty() ? "DDS mission command" : m.reason);
        return;
      }
      if (s.hooks.on_mission_command) {
        s.hooks.on_mission_command(m);
        return;
      }
      if (!s.executor) return;
      switch (m.kind) {
        case bus::MissionCommandKind::kPause:
          s.executor->pause();
          break;
        case bus::MissionCommandKind::kResume:
          s.executor->resume();
          break;
        case bus::MissionCommandKind::kAbort:
          s.executor->abort(m.reason.empty() ? "DDS mission command" : m.reason);
          break;
        case bus::MissionCommandKind::kRecover:
          s.executor->recover(m.reason.empty() ? "DDS mission command" : m.reason);
          break;
      }
    };
    command_handlers = std::move(handlers);
    if (!options.fast)
      s.fix_writer = s.participant->create_writer(bus::find_topic(bus::kPoseFixTopic));
  }

  // Log and plot.
  if (!options.plot_path.empty() && options.log_path.empty()) {
    s.plot_tmp = std::make_unique<PrivateTempDir>();
    s.options.log_path = (s.plot_tmp->path() / "run.jsonl").string();
  }
  if (!s.options.log_path.empty()) s.log = std::make_unique<RunLog>(s.options.log_path);

  // Executor.
  control::ExecutorOptions xo;
  xo.planning_model = planning;
  xo.units = units;
  xo.limits = c.limits;
  xo.open_loop = options.open_loop;
  // At least two SYNCs: one SYNC without an answer is no silence.
  xo.max_missed_syncs =
      std::max(2, static_cast<int>(std::ceil(c.feedback_timeout_s * c.control_rate_hz - 1e-9)));
  xo.tracker.rate_hz = options.fixes_hz.value_or(c.tracker.rate_hz);
  xo.tracker.position_std = c.tracker.position_std_m;
  xo.tracker.heading_std = c.tracker.heading_std_rad;
  xo.tracker.latency = c.tracker.latency_s;
  xo.tracker.seed = c.sim.seed + 1000;
  xo.supervisor.fallback_streak = c.supervisor.fallback_streak;
  xo.supervisor.fix_timeout_s = c.supervisor.fix_timeout_s;
  xo.supervisor.deadline_miss_streak = c.supervisor.deadline_miss_streak;
  xo.supervisor.expect_fixes = options.can_interface.empty() && xo.tracker.rate_hz > 0.0;
  if (s.fix_writer) {
    xo.fix_sink = [&s](double t, const Eigen::Vector3d& pose) {
      bus::EelStateSample fix;
      fix.stamp_ns = s.stamp(t);
      fix.x = pose[0];
      fix.y = pose[1];
      fix.theta = pose[2];
      auto msg = bus::to_pose_msg(fix, "world");
      s.fix_writer->write(&msg);
    };
  }
  const bool sim_truth = options.can_interface.empty();
  control::ExecutorObserver ob;
  const double log_period = 1.0 / options.log_rate_hz;
  ob.on_cycle = [&s, log_period, sim_truth](const control::CycleSample& c) {
    if (c.t - s.last_health >= 0.1) {  // the drives as the control thread sees them, 10 Hz
      s.last_health = c.t;
      const can::Cia402Master& m = s.joints->master();
      // Written in place (the strings keep their capacity): no allocation on the control
      // thread once every state name has been seen; health() copies under the same lock.
      std::lock_guard lock(s.health_mutex);
      std::vector<DriveHealth>& drives = s.drives;
      drives.resize(m.joint_count());
      for (std::size_t j = 0; j < drives.size(); ++j) {
        const can::JointFeedback& f = m.joint(j);
        drives[j].state =
            f.power_state ? can::cia402::to_string(*f.power_state) : can::to_string(f.phase);
        drives[j].position = f.position;
        drives[j].setpoint =
            j < static_cast<std::size_t>(c.setpoints.size()) ? c.setpoints[j] : 0.0;
        drives[j].heartbeat_lost = f.heartbeat_lost;
        drives[j].missed_syncs = f.missed_syncs;
      }
    }
    if (s.hooks.on_cycle) s.hooks.on_cycle(c);
    // The publisher writes at most dds.state_rate_hz: build a sample only when one is due
    // (not on every 200 Hz cycle, whose vectors the publisher would discard).
    if (s.publisher && c.t - s.last_publish >= s.publish_period - 1e-9) {
      s.last_publish = c.t;
      bus::EelStateSample st;
      st.stamp_ns = s.stamp(c.t);
      st.x = c.z_estimate[si::kX];
      st.y = c.z_estimate[si::kY];
      st.theta = c.z_estimate[si::kTheta];
      st.px = c.z_estimate[si::kP];
      st.py = c.z_estimate[si::kP + 1];
      st.ptheta = c.z_estimate[si::kP + 2];
      st.vx = c.body_velocity[0];
      st.vy = c.body_velocity[1];
      st.omega = c.body_velocity[2];
      for (int i = 0; i < 9; ++i)
        st.body_velocity_covariance[i] = c.body_velocity_covariance(i / 3, i % 3);
      st.shape.assign(c.joints.data(), c.joints.data() + c.joints.size());
      st.shape_velocity.assign(c.joint_velocities.data(),
                               c.joint_velocities.data() + c.joint_velocities.size());
      st.covariance.assign(c.covariance.data(), c.covariance.data() + c.covariance.size());
      s.publisher->publish_state(std::move(st));
    }
    if (s.log && c.t - s.last_state_log >= log_period - 1e-9) {
      s.last_state_log = c.t;
      json e = {{"t", c.t},
                {"event", "state"},
                {"estimate", json::array({c.z_estimate[0], c.z_estimate[1], c.z_estimate[2]})},
                {"joints", vec_json(c.joints)},
                {"setpoints", vec_json(c.setpoints)}};
      if (sim_truth && c.truth) e["truth"] = pose_json(*c.truth);
      s.log->write(std::move(e));
    }
  };
  ob.on_period = [&s, sim_truth](const control::PeriodEvent& p) {
    json e = {{"t", p.t},
              {"event", "period"},
              {"step", p.step},
              {"primitive", control::to_string(p.kind)},
              {"period", p.period},
              {"source", gait::to_string(p.source)},
              {"solve_ms", p.solve_ms},
              {"j", p.j},
              {"estimate", pose_json(p.estimate)},
              {"target", pose_json(p.target)}};
    if (sim_truth && p.truth) e["truth"] = pose_json(*p.truth);
    if (!p.note.empty()) e["note"] = p.note;
    if (p.source == gait::GaitSource::kFallback || p.source == gait::GaitSource::kWave)
      spdlog::warn("step {} period {}: {}", p.step, p.period + 1, p.note);
    s.log_event(std::move(e));
    if (s.hooks.on_period) s.hooks.on_period(p);
  };
  ob.on_step_end = [&s, sim_truth](const control::StepResult& r) {
    json e = {{"t", r.t_end},
              {"event", "step_end"},
              {"step", r.id},
              {"label", r.request.label},
              {"primitive", control::to_string(r.request.kind)},
              {"outcome", control::to_string(r.outcome)},
              {"reason", r.reason},
              {"estimate", pose_json(r.estimate)},
              {"target", pose_json(r.target)},
              {"position_error", r.position_error},
              {"heading_error", r.heading_error},
              {"periods", r.periods},
              {"energy", r.energy}};
    if (sim_truth && r.truth) e["truth"] = pose_json(*r.truth);
    if (!r.injections.empty()) {
      json list = json::array();
      for (const control::Injection& i : r.injections) {
        json one = {{"t", i.t}, {"kind", i.kind}};
        if (i.joint > 0) one["joint"] = i.joint;
        list.push_back(std::move(one));
      }
      e["injections"] = std::move(list);
    }
    if (r.fault_detected_at) e["fault_detected_at"] = *r.fault_detected_at;
    s.log_event(std::move(e));
    if (s.hooks.on_step_end) s.hooks.on_step_end(r);
  };
  ob.on_injection = [&s](const control::Injection& i) {
    json e = {{"t", i.t}, {"event", "injected"}, {"kind", i.kind}};
    if (i.joint > 0) e["joint"] = i.joint;
    s.log_event(std::move(e));
  };
  ob.on_fault = [&s](double t, const std::string& reason) {
    {
      std::lock_guard lock(s.health_mutex);
      s.last_fault = fmt::format("t {:.3f} s: {}", t, reason);
    }
    spdlog::error("fault at t = {:.3f} s: {}; every drive quick-stopped", t, reason);
    s.log_event({{"t", t}, {"event", "fault"}, {"reason", reason}});
  };
  if (s.kept) xo.start_stopped = s.kept->kept_stop();
  ob.on_safety = [&s](double t, const control::SafetyStatus& st) {
    if (s.kept) s.kept->put(st);
    std::string reasons;
    json list = json::array();
    for (const std::string& r : st.reasons) {
      reasons += (reasons.empty() ? "" : "; ") + r;
      list.push_back(r);
    }
    if (st.state == control::SafetyState::kOk) {
      if (st.stops > 0 || st.since > 0.0) spdlog::info("safety OK at t = {:.3f} s", t);
    } else {
      spdlog::warn("safety {}{} at t = {:.3f} s: {}", control::to_string(st.state),
                   st.recovering ? " (recovering: faults reset, drives being re-enabled)" : "", t,
                   reasons);
    }
    s.log_event({{"t", t},
                 {"event", "safety"},
                 {"state", control::to_string(st.state)},
                 {"reasons", list},
                 {"stops", st.stops},
                 {"recoveries", st.recoveries},
                 {"recovering", st.recovering}});
    if (s.publisher) {
      bus::SafetyStatusSample m;
      m.state = static_cast<std::uint8_t>(st.state);
      m.reasons = st.reasons;
      m.since = st.since;
      m.stops = static_cast<std::uint32_t>(st.stops);
      m.recoveries = static_cast<std::uint32_t>(st.recoveries);
      m.recovering = st.recovering;
      s.publisher->publish_safety_status(std::move(m));
    }
  };
  s.executor = std::make_unique<control::Executor>(*s.joints, *s.estimator, *s.gaits, xo, ob);
  if (command_handlers)
    s.commands = std::make_unique<bus::CommandSubscriber>(*s.participant, *command_handlers);
  s.mode = !options.can_interface.empty() ? "can " + options.can_interface
           : options.fast                 ? std::string("sim fast")
                                          : std::string("sim");
  s.log_event({{"t", 0.0},
               {"event", "start"},
               {"robot", c.name},
               {"config", c.source},
               {"mode", s.mode},
               {"n_links", c.model.n_links},
               {"body_link", c.model.body()},
               {"half_length_m", units.length_to_si(c.model.half_length)},
               {"period_s", c.gait.period_s},
               {"open_loop", options.open_loop}});
  // Applied by the control cycle at their times, to the cycle (Executor::schedule_injection).
  for (control::ScheduledInjection& f : faults) s.executor->schedule_injection(std::move(f));
  s.executor->bring_up();
  if (!s.joints->stepped()) s.executor->run_realtime();
}

RunSession::~RunSession() {
  if (impl_->executor) impl_->executor->stop_realtime();
}

control::Executor& RunSession::executor() { return *impl_->executor; }

SessionHealth RunSession::health() const {
  const Impl& s = *impl_;
  SessionHealth h;
  {
    std::lock_guard lock(s.health_mutex);
    h.drives = s.drives;
    h.last_fault = s.last_fault;
  }
  h.dds = s.participant != nullptr;
  if (s.participant) h.dds_peers = s.participant->discovered_participants();
  if (s.commands) h.inbound = s.commands->stats();
  h.gaits = s.gaits->stats();
  h.mode = s.mode;
  return h;
}
const config::RobotConfig& RunSession::config() const { return impl_->config; }

int RunSession::run_steps(const std::vector<control::StepRequest>& steps) {
  Impl& s = *impl_;
  control::Executor& x = *s.executor;
  g_interrupts = 0;
  g_signal = 0;
  // Every signal that would end the process (an ssh connection that drops: SIGHUP) brings
  // the robot to its controlled stop and the log to its summary first.
  for (int sig : kStoppingSignals) std::signal(sig, on_sigint);
  std::vector<std::uint64_t> ids;
  for (const control::StepRequest& r : steps) ids.push_back(x.start_step(r));
  int succeeded = 0;
  std::string first_failure;
  auto last_progress = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point first_interrupt{};
  bool aborted = false, quick = false;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    for (;;) {
      const auto r = x.wait(ids[k], 0.1);
      // Ctrl-C: abort with a controlled stop; a second one within a second: quick stop.
      const int interrupts = g_interrupts.load();
      if (interrupts >= 1 && !aborted) {
        aborted = true;
        first_interrupt = std::chrono::steady_clock::now();
        std::fprintf(stderr,
                     "\nanguilla run: %s: aborting (controlled stop; Ctrl-C again to "
                     "quick-stop)\n",
                     signal_name(g_signal.load()).c_str());
        x.abort(signal_name(g_signal.load()));
      }
      if (interrupts >= 2 && !quick &&
          std::chrono::steady_clock::now() - first_interrupt < std::chrono::seconds(1)) {
        quick = true;
        x.quick_stop("second Ctrl-C");
      }
      const control::ExecutorStatus st = x.status();
      if (s.publisher) {
        bus::MissionStatusSample ms;
        ms.mission = "--do";
        ms.step = static_cast<std::uint32_t>(k + 1);
        ms.primitive = control::to_string(steps[k].kind);
        ms.progress = st.progress;
        ms.state = st.state == control::ExecutorState::kPaused    ? bus::MissionState::kPaused
                   : st.state == control::ExecutorState::kFaulted ? bus::MissionState::kFailed
                   : aborted                                      ? bus::MissionState::kAborted
                                                                  : bus::MissionState::kRunning;
        ms.last_error = st.last_error;
        if (!(ms == s.last_status)) {
          s.last_status = ms;
          s.publisher->publish_mission_status(ms);
        }
      }
      if (!s.options.quiet &&
          std::chrono::steady_clock::now() - last_progress > std::chrono::seconds(1)) {
        last_progress = std::chrono::steady_clock::now();
        const control::CycleSample c = x.latest();
        std::fprintf(
            stderr, "t %7.1f s  step %zu/%zu %-14s %3.0f%%  %-8s estimate (%.2f, %.2f, %.2f)%s\n",
            c.t, k + 1, ids.size(), steps[k].label.c_str(), 100.0 * st.progress,
            control::to_string(st.state), c.z_estimate[0], c.z_estimate[1], c.z_estimate[2],
            c.truth ? fmt::format("  truth ({:.2f}, {:.2f}, {:.2f})", (*c.truth)[0], (*c.truth)[1],
                                  (*c.truth)[2])
                          .c_str()
                    : "");
      }
      if (r) {
        const bool ok = r->outcome == control::StepOutcome::kSucceeded;
        if (ok)
          ++succeeded;
        else if (first_failure.empty())
          first_failure = fmt::format("step {} ({}) {}: {}", k + 1, steps[k].label,
                                      control::to_string(r->outcome), r->reason);
        std::fprintf(stderr, "step %zu/%zu %s: %s%s%s  error %.3f m, %.3f rad, %d periods\n", k + 1,
                     ids.size(), steps[k].label.c_str(), control::to_string(r->outcome),
                     r->reason.empty() ? "" : ": ", r->reason.c_str(), r->position_error,
                     r->heading_error, r->periods);
        break;
      }
    }
  }
  // Let an abort's straightening finish before the summary.
  for (int k = 0; k < 100 && x.status().state == control::ExecutorState::kStopping; ++k)
    x.wait_for(0.05);
  for (int sig : kStoppingSignals) std::signal(sig, SIG_DFL);
  const std::string outcome = succeeded == static_cast<int>(ids.size()) ? "succeeded"
                              : aborted                                 ? "aborted"
                                                                        : "failed";
  finish(outcome, ids.size(), succeeded);
  if (!first_failure.empty())
    std::fprintf(stderr, "anguilla run: %s\n", error_line(first_failure).c_str());
  return outcome == "succeeded" ? 0 : (aborted ? 128 + g_signal.load() : 1);
}

void RunSession::log_event(const nlohmann::json& event) { impl_->log_event(event); }

void RunSession::publish_status(const bus::MissionStatusSample& status) {
  Impl& s = *impl_;
  if (!s.publisher || status == s.last_status) return;
  s.last_status = status;
  s.publisher->publish_mission_status(status);
}

void RunSession::finish(const std::string& outcome, std::size_t steps, int succeeded) {
  Impl& s = *impl_;
  control::Executor& x = *s.executor;
  const control::ExecutorCounters n = x.counters();
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - s.wall_start).count();
  json summary = {{"t", x.now()},
                  {"event", "summary"},
                  {"outcome", outcome},
                  {"steps", steps},
                  {"succeeded", succeeded},
                  {"periods", n.periods},
                  {"deadline_misses", n.deadline_misses},
                  {"fallbacks", n.fallbacks},
                  {"faults", n.faults},
                  {"wall_s", wall},
                  {"sim_s", x.now()},
                  {"max_velocity_jump", n.max_velocity_jump},
                  {"max_velocity_change", n.max_velocity_change}};
  const control::CycleHistogram cpu = s.executor->cycle_cpu();
  if (cpu.count() > 0) {
    summary["cycle_cpu_us_median"] = cpu.quantile(0.5);
    summary["cycle_cpu_us_p99"] = cpu.quantile(0.99);
    summary["cycle_cpu_us_max"] = cpu.max();
  }
  s.log_event(summary);
  if (!s.options.quiet || outcome != "succeeded")
    std::fprintf(stderr,
                 "%s: %d/%zu steps succeeded, %llu periods, %llu fallbacks, %.1f s simulated in "
                 "%.1f s\n",
                 outcome.c_str(), succeeded, steps, static_cast<unsigned long long>(n.periods),
                 static_cast<unsigned long long>(n.fallbacks), x.now(), wall);
  if (s.log) s.log->close();
  if (!s.options.plot_path.empty()) {
    plot_with_script("plot_run.py", {s.options.log_path}, "--plot", s.options.plot_path);
    std::fprintf(stderr, "wrote %s\n", s.options.plot_path.c_str());
  }
}

}  // namespace anguilla::app
