#pragma once
/// \file
/// CommandSubscriber: the robot's inbound topics, validated before they reach the controller.
/// Topics are in the participant's robot namespace (<name> = ParticipantOptions::robot_name):
///
///   rt/<name>/cmd_vel          geometry_msgs Twist_       reliable, keep last 10 -> on_cmd_vel
///   rt/<name>/pose_fix         geometry_msgs PoseStamped_ best effort, keep last 5
///                                                          -> on_pose_fix
///   rt/<name>/mission/command  anguilla_msgs MissionCommand_ reliable, keep last 10
///                                                          -> on_mission_command
/// Each sample goes through runtime/bus/validation.h; a pose fix older than the last accepted
/// one is rejected as out_of_order. A rejected sample is counted (per topic
/// and reason, see stats()), logged with spdlog (warn, with the offending field and value;
/// after the first 10 of a topic only every 100th is logged) and never reaches a handler.
/// Payloads that do not deserialize are counted as kMalformed: Fast DDS drops them before any
/// listener, so the count is the participant's per type (Participant::malformed_samples;
/// in the eel each inbound type has one inbound topic). A handler that throws is logged
/// (error) and does not stop the reader.
///
/// Handlers run on Fast DDS's listener thread: they must be quick and must not block (hand
/// the sample to the controller through a LatestSlot or a queue).
///
///   bus::CommandHandlers handlers;
///   handlers.on_cmd_vel = [&](const bus::VelocityCommand& c) { teleop_slot.put(c); };
///   bus::CommandSubscriber commands(participant, handlers);

#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "runtime/bus/participant.h"
#include "runtime/bus/samples.h"
#include "runtime/bus/validation.h"

namespace anguilla::bus {

struct CommandHandlers {
  std::function<void(const VelocityCommand&)> on_cmd_vel;
  std::function<void(const PoseFix&)> on_pose_fix;
  std::function<void(const MissionCommand&)> on_mission_command;
  /// A writer of an inbound topic matched this side's reader, or went (DDS subscription
  /// matched): `writers` matched now, `matched_total` ever matched. The reader side's own
  /// view, which a writer cannot see: a sample written before it is counted may be lost to a
  /// volatile reader (Fast DDS #2641), so a test waits for it instead of a fixed settle time.
  std::function<void(const std::string& topic, int writers, std::uint64_t matched_total)>
      on_writers_changed;
};

/// Counts of one inbound topic since construction.
struct InboundCounts {
  std::string topic;  ///< DDS name, e.g. "rt/eel/cmd_vel"
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kRejectReasonCount> rejected{};  ///< by RejectReason
  int writers = 0;                 ///< writers matched now
  std::uint64_t writers_total = 0;  ///< writers ever matched
  std::uint64_t rejected_total() const;
};

class CommandSubscriber {
 public:
  /// Creates the three readers. A handler left empty still validates and counts.
  CommandSubscriber(Participant& participant, CommandHandlers handlers,
                    ValidationLimits limits = {});
  ~CommandSubscriber();
  CommandSubscriber(const CommandSubscriber&) = delete;
  CommandSubscriber& operator=(const CommandSubscriber&) = delete;

  /// cmd_vel, pose_fix, mission command, in that order.
  std::vector<InboundCounts> stats() const;

 private:
  class Inbound;
  template <typename Msg, typename Plain, typename Validate>
  std::unique_ptr<Inbound> make_inbound(Participant& participant, std::string_view topic,
                                        std::function<void(const Plain&)> handler,
                                        Validate validate);

  Participant& participant_;
  ValidationLimits limits_;
  std::function<void(const std::string&, int, std::uint64_t)> on_writers_;
  std::vector<std::unique_ptr<Inbound>> inbound_;
};

}  // namespace anguilla::bus
