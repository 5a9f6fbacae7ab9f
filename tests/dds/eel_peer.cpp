/// \file
/// dds_eel_peer: the eel side of the DDS tests, a real process with a real participant.
/// Runs bus::StatePublisher and bus::CommandSubscriber for --duration seconds (or until
/// SIGTERM/SIGINT):
///   - publishes a fixed EelStateSample (awkward doubles, see kState) at --rate Hz, and the
///     mission statuses given by --status JSON (repeatable) one after another, at least 0.2 s
///     apart and each once the one before it was written (consecutive ones must differ: the
///     publisher skips a repeat), printing {"status_written":k} when k of them were written
///     (so a test waits for that, not for a time);
///   - prints one JSON line per command that passed validation and reached the handler:
///       {"cmd_vel":{...}} {"pose_fix":{...}} {"mission_command":{...}}
///   - prints {"matched":{"topic":..,"writers":n,"total":k}} whenever a writer of an inbound
///     topic matches or goes (the reader side's view: tests wait for it, not a settle time);
///   - prints at exit {"counts":[{"topic":..,"accepted":..,"rejected":{reason:n,...}},...]}.
/// --print-state prints the pose/joint_states/state/odom/tf messages it publishes (as echo
/// prints them) before it starts, so a test can compare them with what a subscriber received.
/// --name sets the robot (topic namespace), --x the state's x (to tell robots apart),
/// --odom-frame / --base-frame the odometry frames, --covariance-size N a covariance of N
/// entries instead of 100 (a wrong size: the odometry is then not written).

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "runtime/bus/command_subscriber.h"
#include "runtime/bus/conversions.h"
#include "runtime/bus/message_json.h"
#include "runtime/bus/state_publisher.h"

namespace bus = anguilla::bus;
using json = nlohmann::ordered_json;

namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

std::mutex g_out_mutex;
void print_line(const json& j) {
  std::lock_guard lock(g_out_mutex);
  std::printf("%s\n", j.dump().c_str());
  std::fflush(stdout);
}

bus::EelStateSample test_state() {
  bus::EelStateSample s;
  s.stamp_ns = 1'765'500'000'123'456'789;  // 2025-12-12, a fixed stamp: exact comparison
  s.x = 0.1 + 0.2;                         // 0.30000000000000004
  s.y = -1e-300;
  s.theta = 3.141592653589793;
  s.px = std::numeric_limits<double>::max();
  s.py = std::numeric_limits<double>::denorm_min();
  s.ptheta = -0.0;
  s.shape = {0.5, -0.25, 1.0 / 3.0, -2.0 / 3.0};
  s.shape_velocity = {1e-9, -1e9, 12345.678901234567, 0.0};
  // Not symmetric, so that a transposed copy into the odometry covariance shows.
  for (int i = 0; i < 100; ++i) s.covariance.push_back(i == 0 ? 1.0 : 1.0 / (i + 1));
  s.vx = 1.0 / 3.0;
  s.vy = -std::numeric_limits<double>::denorm_min();
  s.omega = 0.1 + 0.7;  // 0.7999999999999999
  s.body_velocity_covariance = {1e-4, 2.5e-5, -1e-6, 3.5e-5, 4e-4, 0.0, -2e-6, 1e-300, 9e-3};
  return s;
}

bus::MissionStatusSample status_from_json(const json& j) {
  anguilla_msgs::msg::dds_::MissionStatus_ msg;
  bus::from_json(j, msg);
  bus::MissionStatusSample s;
  s.mission = msg.mission();
  s.step = msg.step();
  s.primitive = msg.primitive();
  s.progress = msg.progress();
  s.state = static_cast<bus::MissionState>(msg.state());
  s.last_error = msg.last_error();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS test peer: the eel side (state publisher + validated commands)"};
  bus::ParticipantOptions participant_options;
  double rate_hz = 100, duration_s = 5;
  std::vector<std::string> statuses;
  bool print_state = false;
  double x = std::nan("");
  int covariance_size = -1;
  bus::StatePublisherOptions publisher_options;
  app.add_option("--domain", participant_options.domain_id);
  app.add_option("--name", participant_options.robot_name);
  app.add_option("--x", x, "the state's x instead of 0.1 + 0.2");
  app.add_option("--covariance-size", covariance_size, "entries of the state's covariance");
  app.add_option("--odom-frame", publisher_options.odom_frame);
  app.add_option("--base-frame", publisher_options.base_frame);
  app.add_flag("--dds-network", participant_options.network);
  app.add_option("--rate", rate_hz);
  app.add_option("--duration", duration_s);
  app.add_option("--status", statuses, "mission status JSON, published in order");
  app.add_flag("--print-state", print_state);
  CLI11_PARSE(app, argc, argv);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);  // stop early, still printing the counts
  spdlog::set_default_logger(spdlog::stderr_color_mt("dds_eel_peer"));  // stdout is JSON

  bus::EelStateSample state = test_state();
  if (!std::isnan(x)) state.x = x;
  if (covariance_size >= 0) state.covariance.resize(static_cast<std::size_t>(covariance_size), 0.5);
  publisher_options.rate_hz = rate_hz;
  if (print_state) {
    const auto& o = publisher_options;
    print_line({{"pose", bus::to_json(bus::to_pose_msg(state, o.world_frame))},
                {"joint_states", bus::to_json(bus::to_joint_state_msg(state, o.joint_names))},
                {"state", bus::to_json(bus::to_body_state_msg(state, 0, o.world_frame))},
                {"odom", bus::to_json(bus::to_odometry_msg(state, o.odom_frame, o.base_frame,
                                                           o.planar_variance))},
                {"tf", bus::to_json(bus::to_tf_msg(state, o.odom_frame, o.base_frame))},
                // The inputs odometry is made from that BodyState_ does not carry, so that a test
                // can recompute the odometry on its own.
                {"sample",
                 {{"vx", state.vx},
                  {"vy", state.vy},
                  {"omega", state.omega},
                  {"body_velocity_covariance", state.body_velocity_covariance},
                  {"planar_variance", o.planar_variance}}}});
  }

  bus::Participant participant(participant_options);
  bus::CommandHandlers handlers;
  handlers.on_cmd_vel = [](const bus::VelocityCommand& c) {
    print_line(
        {{"cmd_vel", {{"forward", c.forward}, {"lateral", c.lateral}, {"yaw_rate", c.yaw_rate}}}});
  };
  handlers.on_pose_fix = [](const bus::PoseFix& f) {
    print_line(
        {{"pose_fix", {{"x", f.x}, {"y", f.y}, {"theta", f.theta}, {"stamp_ns", f.stamp_ns}}}});
  };
  handlers.on_mission_command = [](const bus::MissionCommand& c) {
    print_line({{"mission_command", {{"kind", static_cast<int>(c.kind)}, {"reason", c.reason}}}});
  };
  handlers.on_writers_changed = [](const std::string& topic, int writers, std::uint64_t total) {
    print_line({{"matched", {{"topic", topic}, {"writers", writers}, {"total", total}}}});
  };
  bus::CommandSubscriber commands(participant, handlers);
  {
    bus::StatePublisher publisher(participant, publisher_options);
    const auto start = std::chrono::steady_clock::now();
    const auto end = start + std::chrono::duration<double>(duration_s);
    std::size_t next_status = 0;  // statuses handed to the publisher
    std::uint64_t reported = 0;   // statuses written, as last printed
    auto next_status_time = start;
    while (!g_stop && std::chrono::steady_clock::now() < end) {
      publisher.publish_state(state);
      // The publisher writes statuses from a one-sample mailbox (a newer one replaces one not
      // yet written), so the next is handed over only once the one before it was written:
      // every status is written, in order, however slow this host.
      const std::uint64_t written = publisher.stats().status_written;
      if (written > reported) {
        reported = written;
        print_line({{"status_written", written}});
      }
      if (next_status < statuses.size() && written == next_status &&
          std::chrono::steady_clock::now() >= next_status_time) {
        publisher.publish_mission_status(status_from_json(json::parse(statuses[next_status++])));
        next_status_time += std::chrono::milliseconds(200);
      }
      std::this_thread::sleep_for(std::chrono::duration<double>(0.5 / rate_hz));
    }
  }
  json counts = json::array();
  for (const bus::InboundCounts& c : commands.stats()) {
    json rejected = json::object();
    for (int i = 0; i < bus::kRejectReasonCount; ++i) {
      rejected[std::string(bus::to_string(static_cast<bus::RejectReason>(i)))] = c.rejected[i];
    }
    counts.push_back({{"topic", c.topic}, {"accepted", c.accepted}, {"rejected", rejected}});
  }
  print_line({{"counts", counts}});
  return 0;
}
