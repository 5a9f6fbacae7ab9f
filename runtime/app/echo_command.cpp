/// \file
/// `anguilla echo TOPIC`: prints the samples of an Anguilla topic, like `ros2 topic echo`.
///   anguilla echo rt/eel/state                 text, "field.path: value" lines, "---" between
///   anguilla echo eel/pose --json --count 10   one JSON object per line, exit after 10
///   anguilla echo eel/mission/status --timeout 5
///   anguilla echo --name eel2 odom             robot eel2's rt/eel2/odom (also "/eel2/odom")
///   anguilla echo tf                           rt/tf, shared by every robot
/// A status topic is read transient local: the latest status written before echo started
/// is printed first. Exit status: 0; 1 if --count samples did not arrive within --timeout.

#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "runtime/app/bus_cli.h"
#include "runtime/app/cli_common.h"
#include "runtime/app/commands.h"
#include "runtime/bus/message_json.h"
#include "runtime/bus/topic_json_io.h"

namespace anguilla::app {

namespace {

struct EchoOptions {
  bus::ParticipantOptions participant;
  CLI::Option* name = nullptr;  // --name, to know whether it was given
  std::string topic;
  bool json = false;
  int count = 0;
  double timeout_s = 0;
};

void run_echo(const EchoOptions& options) {
  catch_interrupts();  // before the participant: a Ctrl-C then still says what it ended
  bus::ParticipantOptions participant_options = options.participant;
  const bus::ResolvedTopic topic =
      resolve_topic_argument(options.topic, participant_options, options.name->count() > 0);
  const bus::TopicSpec& spec = *topic.spec;
  bus::Participant participant(participant_options);
  std::mutex mutex;
  int received = 0;
  std::string output_error;  // a sample that could not be written ends the command
  bus::JsonTopicReader reader(
      participant, spec, [&](const nlohmann::ordered_json& sample, const bus::SampleMeta&) {
        std::lock_guard lock(mutex);
        if ((options.count > 0 && received >= options.count) || !output_error.empty()) return;
        try {
          write_stdout(options.json ? sample.dump() + "\n" : bus::to_text(sample) + "---\n");
        } catch (const std::exception& e) {
          output_error = e.what();
          return;
        }
        ++received;
      });
  bool done = false;
  try {
    done = wait_for(
        [&] {
          std::lock_guard lock(mutex);
          return (options.count > 0 && received >= options.count) || !output_error.empty();
        },
        std::chrono::duration<double>(options.timeout_s), "interrupted");
  } catch (const Interrupted&) {
    std::lock_guard lock(mutex);
    if (!output_error.empty()) throw std::runtime_error(output_error);
    // Without --count, Ctrl-C is how echo is meant to end.
    if (options.count == 0) return;
    throw Interrupted(fmt::format("{}: interrupted after receiving {} of {} samples", topic.name,
                                  received, options.count));
  }
  std::lock_guard lock(mutex);
  if (!output_error.empty()) throw std::runtime_error(output_error);
  if (!done && options.count > 0) {
    throw std::runtime_error(fmt::format("{}: received {} of {} samples within {} s", topic.name,
                                         received, options.count, options.timeout_s));
  }
}

}  // namespace

void add_echo_command(CLI::App& app) {
  auto options = std::make_shared<EchoOptions>();
  CLI::App* echo =
      app.add_subcommand("echo", "Print the samples of a DDS topic (text or JSON lines)");
  echo->add_option("topic", options->topic,
                   "topic: state, eel2/state, /eel2/state, rt/eel2/state, tf (bare: --name's)")
      ->required();
  echo->add_flag("--json", options->json, "one JSON object per line");
  add_integer_option(echo, "--count,-n", &options->count, 0, 1'000'000'000,
                     "exit after N samples (0: run until Ctrl-C)");
  add_real_option(echo, "--timeout", &options->timeout_s, 0.0, kMaxWaitSeconds,
                  "give up after S seconds (0: never)");
  add_participant_options(echo, options->participant);
  options->name = add_robot_name_option(echo, options->participant);
  echo->callback([options] { run_echo(*options); });
}

}  // namespace anguilla::app
