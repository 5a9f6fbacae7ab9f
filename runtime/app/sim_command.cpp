// `anguilla sim`: the simulated joint driver as its own process on a SocketCAN interface.
#include <net/if.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>

#include "drivers/can/socket_can_channel.h"
#include "drivers/sim/simulated_joint_driver.h"
#include "runtime/app/cli_common.h"
#include "runtime/config/robot_config.h"
#include "drivers/sim/fault_injection.h"
#include "runtime/app/commands.h"
#include "runtime/clock/clock.h"

namespace anguilla::app {

namespace {

std::atomic<bool> g_stop{false};
void request_stop(int) { g_stop.store(true); }

struct SimOptions {
  std::string config;  ///< --config FILE; empty = REEL II's built-in file
  std::string robot_line;  ///< "robot NAME from FILE, CAN interface IFACE", printed once checked
  /// The robot config's simulated driver: what no option sets (servo inertia and damping,
  /// link mass, inertia, length, body link) comes from here.
  sim::SimulatedJointDriverConfig base;
  std::string interface;
  std::vector<int> nodes{1, 2, 3, 4};
  double counts_per_radian = can::JointScaling{}.counts_per_radian;
  double servo_period_us = 1000.0;
  double bandwidth_hz = sim::ServoParameters{}.bandwidth_hz;
  double max_velocity = sim::ServoParameters{}.max_velocity;
  double max_torque = sim::ServoParameters{}.max_torque;
  double encoder_noise = 0.0;
  double encoder_resolution = 0.0;
  model::EelParameters body = sim::default_plant_parameters();  ///< quadratic drag
  std::string drag = "quadratic";
  double duration = 0.0;
  double report_period = 1.0;
  std::vector<std::string> faults;
  std::uint64_t seed = 1;
};

/// A scheduled fault: "<kind>:<node>@<seconds>", e.g. "drop-heartbeat:2@3.5".
struct ScheduledFault {
  std::string kind;
  int node = 0;
  std::size_t joint = 0;  ///< index of `node` in --nodes
  double at = 0.0;        ///< seconds after every drive was first operation enabled
  bool done = false;
};

std::string fault_kinds() { return sim::fault_kind_list(); }

// Longest run and latest fault time [s] (11.6 days): beyond, the nanosecond clock arithmetic
// of the report schedule would lose its resolution long before any use.
constexpr double kMaxSeconds = 1e6;

// "<kind>:<node>@<seconds>", every part parsed strictly (no trailing characters).
ScheduledFault parse_fault(const std::string& spec) {
  const FaultSpec parsed = parse_fault_spec(spec, "node", can::canopen::kMinNodeId,
                                            can::canopen::kMaxNodeId, kMaxSeconds);
  ScheduledFault f;
  f.kind = parsed.kind;
  f.node = parsed.target;
  f.at = parsed.seconds;
  return f;
}

// A name Linux accepts for a network interface (dev_valid_name): 1..15 characters, not "."
// or "..", no '/', ':' or white space.
void check_interface_name(const std::string& name) {
  const bool ok = !name.empty() && name.size() < IFNAMSIZ && name != "." && name != ".." &&
                  name.find_first_of("/: \t\n") == std::string::npos;
  if (!ok)
    throw std::invalid_argument(fmt::format(
        "--can '{}' is not a network interface name (1 to {} characters, no '/', ':' or "
        "spaces)",
        model::abbreviate(name), IFNAMSIZ - 1));
}

void apply_fault(sim::SimulatedJointDriver& driver, const ScheduledFault& f) {
  sim::apply_fault(driver, f.joint, f.kind);  // the one list of kinds: fault_injection.h
  std::fprintf(stderr, "anguilla sim: injected %s on node %d\n", f.kind.c_str(), f.node);
}

/// Every option the command line left out takes the robot config's value (`--config FILE`,
/// else REEL II's); a bad file throws config::ConfigError here, before any socket is opened.
void apply_robot_config(const CLI::App& cmd, SimOptions* o) {
  const config::RobotConfig robot = config::load_robot_config_or_default(o->config);
  const sim::SimulatedJointDriverConfig& s = o->base = config::sim_driver_config(robot);
  const auto unset = [&](const char* flag) { return cmd.count(flag) == 0; };
  if (unset("--can")) o->interface = robot.can.interface;
  if (unset("--nodes")) o->nodes = s.node_ids;
  if (unset("--counts-per-radian")) o->counts_per_radian = s.scaling.counts_per_radian;
  if (unset("--servo-period-us")) o->servo_period_us = robot.sim.servo_period_s * 1e6;
  if (unset("--bandwidth-hz")) o->bandwidth_hz = s.servo.bandwidth_hz;
  if (unset("--max-velocity")) o->max_velocity = s.servo.max_velocity;
  if (unset("--max-torque")) o->max_torque = s.servo.max_torque;
  if (unset("--encoder-noise")) o->encoder_noise = s.encoder.noise_std;
  if (unset("--encoder-resolution")) o->encoder_resolution = s.encoder.resolution;
  model::EelParameters body = s.body;
  if (!unset("--links")) body.n_links = o->body.n_links;
  if (!unset("--mu-perp")) body.mu_perp = o->body.mu_perp;
  if (!unset("--mu-par")) body.mu_par = o->body.mu_par;
  o->body = body;
  if (unset("--drag")) o->drag = model::to_string(s.body.drag);
  if (unset("--seed")) o->seed = s.seed;
  o->robot_line = fmt::format("anguilla sim: robot '{}' from {}, CAN interface {}", robot.name,
                              robot.source, o->interface);
}

void run_sim(const SimOptions& o) {
  // Everything is checked before the CAN socket is opened.
  check_interface_name(o.interface);
  if (o.counts_per_radian == 0.0)
    throw std::invalid_argument("--counts-per-radian 0: a drive needs a non-zero scale");
  // The servo's PD loop is integrated explicitly at the servo period: it is stable only while
  // 2 pi bandwidth x period stays below 2; 1 keeps the discrete loop close to the continuous.
  const double loop_gain = 2.0 * M_PI * o.bandwidth_hz * o.servo_period_us * 1e-6;
  if (loop_gain > 1.0)
    throw std::invalid_argument(fmt::format(
        "--bandwidth-hz {:g} with --servo-period-us {:g}: 2 pi x bandwidth x period = {:.3g} "
        "> 1 makes the discrete servo loop unstable; lower the bandwidth or the period",
        o.bandwidth_hz, o.servo_period_us, loop_gain));
  if (static_cast<int>(o.nodes.size()) != o.body.shape_dim())
    throw std::invalid_argument(fmt::format("--nodes {} names {} drives, --links {} has {} joints",
                                            fmt::join(o.nodes, ","), o.nodes.size(), o.body.n_links,
                                            o.body.shape_dim()));
  sim::SimulatedJointDriverConfig config = o.base;
  config.node_ids = o.nodes;
  config.scaling.counts_per_radian = o.counts_per_radian;
  config.servo.bandwidth_hz = o.bandwidth_hz;
  config.servo.max_velocity = o.max_velocity;
  config.servo.max_torque = o.max_torque;
  config.encoder.noise_std = o.encoder_noise;
  config.encoder.resolution = o.encoder_resolution;
  model::EelParameters body = o.body;
  finish_model_options(&body, o.drag);
  config.body = body;
  config.seed = o.seed;
  config.servo_period = can::Nanoseconds{std::llround(o.servo_period_us * 1000.0)};
  // The robot file's physics period, in whole servo periods of --servo-period-us.
  const double physics_period_s =
      1e-9 * static_cast<double>(o.base.servo_period.count()) * o.base.servo_steps_per_body_step;
  config.servo_steps_per_body_step = sim::SimulatedJointDriverConfig::servo_steps_for(
      physics_period_s, o.servo_period_us * 1e-6);
  config.validate();
  std::vector<ScheduledFault> faults;
  for (const std::string& spec : o.faults) {
    ScheduledFault& f = faults.emplace_back(parse_fault(spec));
    const auto node = std::find(o.nodes.begin(), o.nodes.end(), f.node);
    if (node == o.nodes.end())
      throw std::invalid_argument(fmt::format("--fault '{}': node {} is not one of --nodes {}",
                                              spec, f.node, fmt::join(o.nodes, ",")));
    if (o.duration > 0.0 && f.at >= o.duration)
      throw std::invalid_argument(
          fmt::format("--fault '{}': at {:g} s it would never fire within --duration {:g}", spec,
                      f.at, o.duration));
    f.joint = static_cast<std::size_t>(node - o.nodes.begin());
  }

  // The robot line is said once the socket is open; a socket that fails gets it in its one-line
  // error instead.
  std::unique_ptr<can::SocketCanChannel> socket;
  try {
    socket = std::make_unique<can::SocketCanChannel>(o.interface);
  } catch (const std::exception& e) {
    if (o.robot_line.empty()) throw;
    throw std::runtime_error(o.robot_line.substr(std::string("anguilla sim: ").size()) + ": " +
                             e.what());
  }
  can::SocketCanChannel& channel = *socket;
  if (!o.robot_line.empty()) std::fprintf(stderr, "%s\n", o.robot_line.c_str());
  SteadyClock clock;
  sim::SimulatedJointDriver driver(channel, clock, config);
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  driver.power_on();
  std::fprintf(stderr, "anguilla sim: %zu drives (nodes %s) on %s, servo %.0f us, %s drag\n",
               o.nodes.size(), fmt::format("{}", fmt::join(o.nodes, ",")).c_str(),
               o.interface.c_str(), o.servo_period_us, o.drag.c_str());

  // Faults, reports and the duration are handled between servo steps, in the driver's thread.
  const auto start = clock.now();
  auto next_report = start;
  std::string output_error;
  // Fault times count from the moment every drive is first operation enabled (the robot is
  // up), not from the start: a master's bring-up takes as long as its host makes it, and a
  // fault meant for a swimming robot must not strike a booting one.
  std::optional<can::Nanoseconds> enabled_at;
  driver.run_realtime(g_stop, [&](can::Nanoseconds now) {
    const double t = std::chrono::duration<double>(now - start).count();
    if (o.duration > 0.0 && t >= o.duration) g_stop.store(true);
    if (!enabled_at && !faults.empty()) {
      bool all = true;
      for (std::size_t k = 0; k < driver.joint_count() && all; ++k)
        all = driver.drive(k).power_state() == can::cia402::PowerState::kOperationEnabled;
      if (all) {
        enabled_at = now;
        std::fprintf(stderr,
                     "anguilla sim: every drive operation enabled at t=%.3f s; --fault times "
                     "count from here\n",
                     t);
      }
    }
    for (ScheduledFault& f : faults) {
      if (f.done || !enabled_at ||
          std::chrono::duration<double>(now - *enabled_at).count() < f.at)
        continue;
      f.done = true;
      apply_fault(driver, f);
    }
    if (o.report_period > 0.0 && now >= next_report) {
      next_report += can::Nanoseconds{static_cast<std::int64_t>(o.report_period * 1e9)};
      const sim::BodyPose pose = driver.body_pose();
      std::string line =
          fmt::format("t={:.2f} sim_t={:.2f} pose x={:.4f} y={:.4f} theta={:.4f} joints", t,
                      static_cast<double>(driver.steps()) * o.servo_period_us * 1e-6, pose.x,
                      pose.y, pose.theta);
      for (double q : driver.joint_positions()) line += fmt::format(" {:.4f}", q);
      try {
        write_stdout(line + "\n");
      } catch (const std::exception& e) {  // reports nobody receives: stop, and say so
        output_error = e.what();
        g_stop.store(true);
      }
    }
  });
  if (!output_error.empty()) throw std::runtime_error(output_error);
  // Resyncs (more than 1 s behind) and frames the kernel dropped because this process did not
  // read them in time are the marks of a starved process (tests/uml/guest reads them).
  std::fprintf(stderr,
               "anguilla sim: stopped after %llu servo steps (send failures %llu, resyncs %llu, "
               "dropped on reception %llu)\n",
               static_cast<unsigned long long>(driver.steps()),
               static_cast<unsigned long long>(driver.send_failures()),
               static_cast<unsigned long long>(driver.resyncs()),
               static_cast<unsigned long long>(channel.rx_dropped()));
}

}  // namespace

void add_sim_command(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* cmd = app.add_subcommand(
      "sim", "Simulated REEL II joint driver: CiA 402 drives + eel physics on a CAN interface");
  cmd->footer(
      "Answers a CiA 402 master (e.g. the runtime) on the interface like the robot's four drives: "
      "NMT, SDO, SYNC-driven PDOs, heartbeat, EMCY. Prints the simulated eel's ground-truth pose "
      "every --report-period seconds. Example: anguilla sim --can vcan0 --fault "
      "drop-heartbeat:2@3\n"
      "Defaults come from the robot configuration (--config FILE, else REEL II's built-in "
      "file; the defaults shown are REEL II's); a flag given overrides it.\n");
  add_config_option(cmd, &o->config);
  cmd->add_option("--can", o->interface,
                  "CAN interface (SocketCAN), e.g. vcan0 or can0; default: the config's "
                  "can.interface");
  add_integer_list_option(cmd, "--nodes", &o->nodes, can::canopen::kMinNodeId,
                          can::canopen::kMaxNodeId,
                          "node ids of the joints' drives, in joint order (e.g. 1,2,3,4)");
  add_real_option(cmd, "--counts-per-radian", &o->counts_per_radian, -1e9, 1e9,
                  "drive position units per radian (not 0)");
  add_real_option(cmd, "--servo-period-us", &o->servo_period_us, 10.0, 100000.0,
                  "servo and physics step [us]");
  add_real_option(cmd, "--bandwidth-hz", &o->bandwidth_hz, 0.01, 10000.0,
                  "position loop natural frequency [Hz] (2 pi x bandwidth x servo period <= 1)");
  add_real_option(cmd, "--max-velocity", &o->max_velocity, 1e-3, 1e3,
                  "joint velocity limit [rad/s]");
  add_real_option(cmd, "--max-torque", &o->max_torque, 1e-3, 1e6, "joint torque limit [N m]");
  add_real_option(cmd, "--encoder-noise", &o->encoder_noise, 0.0, 1.0,
                  "std. dev. of encoder noise [rad]");
  add_real_option(cmd, "--encoder-resolution", &o->encoder_resolution, 0.0, 1.0,
                  "encoder quantisation [rad], 0 = counts");
  add_model_options(cmd, &o->body, &o->drag);  // the simulated body (--links = number of nodes)
  add_real_option(cmd, "--duration", &o->duration, 0.0, kMaxSeconds,
                  "stop after this many seconds (0 = until SIGINT/SIGTERM)");
  add_real_option(cmd, "--report-period", &o->report_period, 0.0, 3600.0,
                  "seconds between pose reports on stdout (0 = off)");
  cmd->add_option("--fault", o->faults,
                  fmt::format("schedule a fault <kind>:<node>@<seconds> (seconds in [0, 1e+06], counted from "
                              "the moment every drive is operation enabled); "
                              "kinds: {}",
                              fault_kinds()));
  add_unsigned_option(cmd, "--seed", &o->seed, "seed of the encoder noise");
  cmd->callback([o, cmd] {
    apply_robot_config(*cmd, o.get());
    run_sim(*o);
  });
}

}  // namespace anguilla::app
