/// \file
/// `anguilla recover [--name NAME] [--reason TEXT] [--timeout S]`: the operator's explicit
/// recovery of a robot that the safety supervisor stopped. It reads the robot's safety status
/// (rt/<name>/safety, latched), sends the mission command RECOVER (rt/<name>/mission/command)
/// and waits until the robot reports the outcome: the drives' faults reset and every drive
/// operation enabled again (exit 0, "recovered"), or the recovery failed (exit 1, with the
/// robot's reasons). A robot that is not stopped is left alone (exit 0, "nothing to recover").
/// No robot on the bus within --timeout: exit 1 naming the topic.
///   anguilla recover                      # robot eel
///   anguilla recover --name eel2 --reason "cable re-seated"

#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "runtime/app/bus_cli.h"
#include "runtime/app/cli_common.h"
#include "runtime/app/commands.h"
#include "runtime/bus/bus_time.h"
#include "runtime/bus/topic_json_io.h"
#include "runtime/bus/topics.h"

namespace anguilla::app {

namespace {

struct RecoverOptions {
  bus::ParticipantOptions participant;
  std::string reason = "anguilla recover";
  double timeout_s = 15.0;
};

struct Safety {
  int state = -1;  // SafetyStatus_Constants
  std::uint32_t stops = 0, recoveries = 0;
  bool recovering = false;
  std::string reasons;
};

const char* state_name(int state) {
  switch (state) {
    case 0:
      return "OK";
    case 1:
      return "DEGRADED";
    case 2:
      return "STOPPED";
  }
  return "?";
}

int run_recover(const RecoverOptions& options) {
  catch_interrupts();  // before the participant: a Ctrl-C then still says what it ended
  bus::ParticipantOptions po = options.participant;
  po.name = "anguilla recover";
  bus::Participant participant(po);
  const std::string safety_topic =
      bus::topic_name(bus::find_topic(bus::kSafetyTopic), po.robot_name);
  std::mutex mutex;
  std::optional<Safety> latest;
  bool seen_recovering = false;  // a status with `recovering` came (any, not only the latest)
  bus::JsonTopicReader reader(
      participant, bus::find_topic(bus::kSafetyTopic),
      [&](const nlohmann::ordered_json& j, const bus::SampleMeta&) {
        Safety s;
        s.state = j.value("state", -1);
        s.stops = j.value("stops", 0u);
        s.recoveries = j.value("recoveries", 0u);
        s.recovering = j.value("recovering", false);
        for (const auto& r : j.value("reasons", nlohmann::ordered_json::array()))
          if (r.is_string()) s.reasons += (s.reasons.empty() ? "" : "; ") + r.get<std::string>();
        std::lock_guard lock(mutex);
        latest = s;
        if (s.recovering) seen_recovering = true;
      });
  auto current = [&] {
    std::lock_guard lock(mutex);
    return latest;
  };
  const auto timeout = std::chrono::duration<double>(options.timeout_s);
  // Progress for a person at a terminal; a script gets the outcome only.
  const bool tty = ::isatty(2) != 0;
  if (tty) std::fprintf(stderr, "anguilla recover: waiting for %s ...\n", safety_topic.c_str());
  if (!wait_for([&] { return current().has_value(); }, timeout,
                "interrupted while waiting for " + safety_topic)) {
    throw std::runtime_error(fmt::format(
        "no safety status on {} within {:g} s: is the robot '{}' running (anguilla run, anguilla "
        "teleop) on this DDS domain?",
        safety_topic, options.timeout_s, po.robot_name));
  }
  const Safety before = *current();
  if (before.state != 2) {
    std::printf("nothing to recover: %s is %s%s\n", po.robot_name.c_str(), state_name(before.state),
                before.reasons.empty() ? "" : (": " + before.reasons).c_str());
    return 0;
  }
  if (tty)
    std::fprintf(stderr, "anguilla recover: %s is STOPPED: %s\n", po.robot_name.c_str(),
                 before.reasons.c_str());
  bus::JsonTopicWriter writer(participant, bus::find_topic(bus::kMissionCommandTopic));
  if (!wait_for([&] { return writer.matched_readers() > 0; }, timeout,
                "interrupted while waiting for the robot's command reader")) {
    throw std::runtime_error(
        fmt::format("{} takes no commands: no reader on {} within {:g} s", po.robot_name,
                    bus::topic_name(bus::find_topic(bus::kMissionCommandTopic), po.robot_name),
                    options.timeout_s));
  }
  // RECOVER again every second until the robot shows it took it (recovering, or a recovery
  // counted): the writer sees the robot's reader before that reader sees the writer, and a
  // volatile reader loses what comes in between (Fast DDS #2641). The robot ignores a RECOVER
  // while one runs or once it is no longer stopped, so a repeat is harmless.
  auto took_it = [&] {
    std::lock_guard lock(mutex);
    return seen_recovering || (latest && latest->recoveries > before.recoveries);
  };
  const auto deadline =
      std::chrono::steady_clock::now() +
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(timeout);
  for (int sent = 0;; ++sent) {
    const bus::TimeMsg now = bus::to_time_msg(bus::now_ns());
    writer.write({{"header", {{"stamp", {{"sec", now.sec()}, {"nanosec", now.nanosec()}}}}},
                  {"command", 4},  // MissionCommand_Constants::RECOVER
                  {"reason", options.reason}});
    if (wait_for(took_it, std::chrono::seconds(1),
                 "interrupted while waiting for the robot to take RECOVER"))
      break;
    if (std::chrono::steady_clock::now() >= deadline) break;  // the outcome's wait says why
    if (tty && sent == 0)
      std::fprintf(stderr, "anguilla recover: no answer yet; sending RECOVER again ...\n");
  }
  if (tty)
    std::fprintf(stderr,
                 "anguilla recover: RECOVER sent; resetting faults, re-enabling drives ...\n");
  // The outcome: a new recovery counted (recovered), or the recovery ended still stopped.
  bool started = false;
  const bool ended = wait_for(
      [&] {
        const Safety s = *current();
        if (s.recoveries > before.recoveries) return true;
        if (s.recovering || took_it()) started = true;
        return started && !s.recovering;
      },
      timeout, "interrupted while waiting for the recovery's outcome");
  const Safety after = *current();
  if (after.recoveries > before.recoveries && after.state != 2) {
    std::printf("recovered: %s is %s%s\n", po.robot_name.c_str(), state_name(after.state),
                after.reasons.empty() ? "" : (": " + after.reasons).c_str());
    return 0;
  }
  if (!ended)
    throw std::runtime_error(
        fmt::format("{} did not report the recovery's outcome within {:g} s "
                    "(still {}: {})",
                    po.robot_name, options.timeout_s, state_name(after.state), after.reasons));
  throw std::runtime_error(
      fmt::format("recovery failed: {} is still STOPPED: {}", po.robot_name, after.reasons));
}

}  // namespace

void add_recover_command(CLI::App& app) {
  auto options = std::make_shared<RecoverOptions>();
  CLI::App* cmd = app.add_subcommand(
      "recover",
      "After a safe stop: reset the drives' faults and re-enable them (the operator's explicit "
      "recovery of a running anguilla run / teleop, over DDS)");
  cmd->add_option("--reason", options->reason, "why, for the robot's log")
      ->check([](const std::string& v) {
        return v.size() <= 256 ? std::string() : std::string("at most 256 characters");
      });
  add_real_option(cmd, "--timeout", &options->timeout_s, 0.1, kMaxWaitSeconds,
                  "seconds to wait for the robot and for the outcome");
  add_participant_options(cmd, options->participant);
  add_robot_name_option(cmd, options->participant);
  cmd->callback([options] {
    const int rc = run_recover(*options);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace anguilla::app
