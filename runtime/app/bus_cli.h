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
#include <stdexcept>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "runtime/bus/participant.h"
#include "runtime/bus/topic_json_io.h"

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

/// Takes SIGINT/SIGTERM over for the waits below (once per process; the waits do it too):
/// blocked in the calling thread and every thread made after it, taken by a thread of its own
/// (sigwait). The bus tools call it first thing, so a Ctrl-C that comes while the participant
/// is still being made ends the command with its message, not by the signal.
void catch_interrupts();

/// Thrown by wait_for, wait_out and sleep_until when SIGINT or SIGTERM (Ctrl-C) arrives, with
/// the caller's message (`interrupted`: "interrupted while waiting for readers of rt/eel/pose"). A
/// wait cannot end in an interruption that its caller mistakes for a timeout or for success, so
/// every wait of the bus tools ends the command on Ctrl-C. The handlers are installed by the first
/// wait (before it, Ctrl-C ends the process).
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Waits until `done()` is true (true) or `timeout` has passed (false; zero: no timeout);
/// polls every 10 ms, so `done` may itself block for a short slice (a Fast DDS wait of
/// 50 ms). Throws Interrupted(interrupted) on SIGINT/SIGTERM, unless done() is true by then.
///   if (!wait_for([&] { return writer.matched_readers() > 0; }, 10s,
///                 "interrupted while waiting for a reader"))
///     throw std::runtime_error("no reader within 10 s");
[[nodiscard]] bool wait_for(const std::function<bool()>& done,
                            std::chrono::duration<double> timeout, const std::string& interrupted);

/// Waits until every matched reader acknowledged `writer`'s samples (true) or `timeout` passed
/// (false), as wait_for: Fast DDS's blocking wait is asked in slices of 50 ms, so that Ctrl-C
/// ends it (throws Interrupted(interrupted)).
[[nodiscard]] bool wait_for_acknowledgments(bus::JsonTopicWriter& writer,
                                            std::chrono::duration<double> timeout,
                                            const std::string& interrupted);

/// Waits the whole of `duration` (--linger, topics --wait); throws Interrupted(interrupted) as
/// wait_for.
void wait_out(std::chrono::duration<double> duration, const std::string& interrupted);

/// Sleeps until `until`, in slices of at most 10 ms so that SIGINT/SIGTERM ends it: throws
/// Interrupted(interrupted) as wait_for. A long --rate period is no uninterruptible sleep.
void sleep_until(std::chrono::steady_clock::time_point until, const std::string& interrupted);

}  // namespace anguilla::app
