#pragma once
/// \file
/// What the bus subcommands (echo, topics, publish) share: the participant options on the
/// command line, the robot name, topic arguments and waiting that Ctrl-C interrupts.
///   --domain N       DDS domain id (default $ANGUILLA_DDS_DOMAIN, else $ROS_DOMAIN_ID, else 0)
///   --dds-network    open the participant to other hosts (default: this machine only)
///   --dds-profile F  Fast DDS XML file defining anguilla_localhost / anguilla_network
///   --name NAME      the robot, i.e. the topic namespace rt/NAME/... (default eel)

#include <chrono>
#include <functional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "runtime/bus/participant.h"

namespace anguilla::app {

/// Longest wait a bus tool accepts (--timeout, --linger) [s]: 1e6 s, 11.6 days; the
/// deadlines (steady_clock ns, Fast DDS's int32 seconds) hold it without overflow.
inline constexpr double kMaxWaitSeconds = 1e6;

void add_participant_options(CLI::App* command, bus::ParticipantOptions& options);

/// The check of a --name option: bus::validate_robot_name's message for a bad name.
CLI::Validator robot_name_check();

/// Adds --name NAME, setting options.robot_name (checked: [a-z][a-z0-9_]{0,31}). Returns the
/// option, so a command can tell whether it was given (count() > 0).
CLI::Option* add_robot_name_option(CLI::App* command, bus::ParticipantOptions& options);

/// Resolves a topic argument (bus::resolve_topic) for options.robot_name and points
/// options.robot_name at the robot it names, so that the participant's reader or writer is
/// on that topic: "pose" -> rt/<--name>/pose, "eel2/pose", "/eel2/pose", "rt/eel2/pose" ->
/// robot eel2, "tf" -> rt/tf. Throws std::invalid_argument if the argument names a robot
/// other than an explicitly given --name (`name_given`), naming both.
bus::ResolvedTopic resolve_topic_argument(const std::string& argument,
                                          bus::ParticipantOptions& options, bool name_given);

/// Waits until `done()` is true, `timeout` has passed (zero: no timeout) or SIGINT/SIGTERM
/// arrives; polls every 10 ms. Returns true if done() became true.
bool wait_for(const std::function<bool()>& done, std::chrono::duration<double> timeout);

/// Sleeps until `until`, in slices of at most 10 ms so that SIGINT/SIGTERM (caught as by
/// wait_for) ends it; false if interrupted. A long --rate period is no uninterruptible sleep.
bool sleep_until(std::chrono::steady_clock::time_point until);

/// True once SIGINT or SIGTERM arrived during wait_for or sleep_until.
bool interrupted();
/// After a wait that gave up: throws std::runtime_error("interrupted while `doing`") if it was
/// Ctrl-C, so that the error says so instead of "... within 10 s".
void throw_if_interrupted(std::string_view doing);

}  // namespace anguilla::app
