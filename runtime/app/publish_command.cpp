/// \file
/// `anguilla publish TOPIC JSON`: writes a sample on an Anguilla topic, like
/// `ros2 topic pub`; for tests, demos and manual teleop.
///   anguilla publish eel/cmd_vel '{"linear":{"x":0.2}}' --count 50 --rate 10
///   anguilla publish eel/mission/command '{"command":1}' --stamp-now --wait-readers 1
///   anguilla publish eel/mission/status '{"mission":"demo","state":1}' --linger 10
///   anguilla publish --name eel2 cmd_vel '{"linear":{"x":0.1}}'      rt/eel2/cmd_vel
/// JSON fields are the IDL member names (runtime/bus/message_json.h); absent ones are zero.
/// --stamp-now sets header.stamp (on tf: every transforms[i].header.stamp) to the time of
/// each write. --print writes each sample as sent, canonical JSON, one per line, on stdout.

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "runtime/app/bus_cli.h"
#include "runtime/app/cli_common.h"
#include "runtime/app/commands.h"
#include "runtime/bus/bus_time.h"
#include "runtime/bus/topic_json_io.h"

namespace anguilla::app {

namespace {

struct PublishOptions {
  bus::ParticipantOptions participant;
  CLI::Option* name = nullptr;  // --name, to know whether it was given
  std::string topic;
  std::string json;
  int count = 1;
  double rate_hz = 10;
  int wait_readers = 0;
  double settle_s = 0.5;
  double timeout_s = 10;
  double linger_s = 0;
  std::string wait_file;
  bool stamp_now = false;
  bool print = false;
};

// Sets the header stamps of `sample` to `t`: its header, or each transform's for a TFMessage.
void stamp(nlohmann::ordered_json& sample, const bus::TimeMsg& t) {
  const nlohmann::ordered_json stamp_json = {{"sec", t.sec()}, {"nanosec", t.nanosec()}};
  if (sample.contains("transforms") && sample["transforms"].is_array()) {
    for (auto& transform : sample["transforms"]) transform["header"]["stamp"] = stamp_json;
  } else {
    sample["header"]["stamp"] = stamp_json;
  }
}

// Whether the topic's type has a header (Twist has none).
bool writer_has_header(const bus::JsonTopicWriter& writer) {
  return writer.canonical(nlohmann::ordered_json::object()).contains("header");
}

void run_publish(const PublishOptions& options) {
  catch_interrupts();  // before the participant: a Ctrl-C then still says what it ended
  bus::ParticipantOptions participant_options = options.participant;
  const bus::ResolvedTopic topic =
      resolve_topic_argument(options.topic, participant_options, options.name->count() > 0);
  const bus::TopicSpec& spec = *topic.spec;
  nlohmann::ordered_json sample;
  try {
    sample = nlohmann::ordered_json::parse(options.json);
  } catch (const nlohmann::json::exception& e) {  // also a number beyond a double (1e400)
    throw std::invalid_argument(fmt::format("the sample (JSON argument) '{}' is not JSON: {}",
                                            model::abbreviate(options.json), json_error_text(e)));
  }
  participant_options.name = "anguilla publish";
  bus::Participant participant(participant_options);
  bus::JsonTopicWriter writer(participant, spec);
  try {  // reject a bad sample before waiting
    nlohmann::ordered_json stamped = sample;
    if (options.stamp_now) stamped["header"]["stamp"] = {{"sec", 0}, {"nanosec", 0}};
    writer.canonical(stamped);
  } catch (const std::invalid_argument& e) {
    if (options.stamp_now && !writer_has_header(writer))
      throw std::invalid_argument(
          fmt::format("--stamp-now: {} has no header to stamp", topic.name));
    throw;
  }
  if (options.wait_readers > 0 &&
      !wait_for([&] { return writer.matched_readers() >= options.wait_readers; },
                std::chrono::duration<double>(options.timeout_s),
                fmt::format("interrupted while waiting for readers of {}", topic.name))) {
    throw std::runtime_error(fmt::format("{}: {} of {} readers matched within {} s", topic.name,
                                         writer.matched_readers(), options.wait_readers,
                                         options.timeout_s));
  }
  if (options.wait_readers > 0) {
    std::fprintf(stderr, "anguilla publish: %s: %d reader(s) matched\n", topic.name.c_str(),
                 writer.matched_readers());
    std::fflush(stderr);
  }
  // The writer learns of a reader before the reader learns of the writer; a volatile reader
  // can miss what is written in between (Fast DDS issues #2641, #3009). Let it settle.
  if (options.wait_readers > 0 && options.settle_s > 0)
    wait_out(std::chrono::duration<double>(options.settle_s),
             fmt::format("{}: interrupted before writing", topic.name));
  // A go signal from outside (a test that saw the reader side match, which this writer cannot
  // see): nothing is written before the file exists.
  if (!options.wait_file.empty()) {
    std::error_code ec;
    // A file (of any kind but a folder) made there is the signal.
    if (!wait_for([&] {
          return std::filesystem::exists(options.wait_file, ec) &&
                 !std::filesystem::is_directory(options.wait_file, ec);
        },
                  std::chrono::duration<double>(options.timeout_s),
                  fmt::format("{}: interrupted while waiting for --wait-file {}", topic.name,
                              options.wait_file)))
      throw std::runtime_error(fmt::format("{}: --wait-file {} did not appear within {} s",
                                           topic.name, options.wait_file, options.timeout_s));
  }
  const auto period = std::chrono::duration<double>(1.0 / options.rate_hz);
  auto next = std::chrono::steady_clock::now();
  for (int i = 0; i < options.count; ++i) {
    if (options.stamp_now) stamp(sample, bus::to_time_msg(bus::now_ns()));
    writer.write(sample);
    if (options.print) {
      write_stdout(writer.canonical(sample).dump() + "\n");
    }
    next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
    if (i + 1 < options.count)
      sleep_until(next, fmt::format("{}: interrupted after writing {} of {} samples", topic.name,
                                    i + 1, options.count));
  }
  // Reliable samples in flight need the writer alive until the matched readers have them.
  if (!wait_for_acknowledgments(
          writer, std::chrono::duration<double>(options.timeout_s),
          fmt::format("{}: interrupted while waiting for the readers to acknowledge the samples",
                      topic.name))) {
    throw std::runtime_error(fmt::format("{}: samples not acknowledged by every reader within {} s",
                                         topic.name, options.timeout_s));
  }
  // Transient-local late joiners need the writer alive (no wait at all without --linger: a
  // Ctrl-C after the samples were acknowledged is no interrupted linger).
  if (options.linger_s > 0)
    wait_out(std::chrono::duration<double>(options.linger_s),
           fmt::format("{}: interrupted during --linger {}", topic.name, options.linger_s));
}

}  // namespace

void add_publish_command(CLI::App& app) {
  auto options = std::make_shared<PublishOptions>();
  CLI::App* publish = app.add_subcommand("publish", "Write JSON-described samples on a DDS topic");
  publish
      ->add_option(
          "topic", options->topic,
          "topic: cmd_vel, eel2/cmd_vel, /eel2/cmd_vel, rt/eel2/cmd_vel, tf (bare: --name's)")
      ->required();
  publish->add_option("json", options->json, "the sample as JSON (IDL member names)")->required();
  add_integer_option(publish, "--count,-n", &options->count, 1, 1'000'000'000, "samples to write");
  add_real_option(publish, "--rate", &options->rate_hz, 0.001, 10000.0, "samples per second");
  add_integer_option(publish, "--wait-readers", &options->wait_readers, 0, 1000,
                     "wait for N matched readers first");
  publish
      ->add_option("--wait-file", options->wait_file,
                   "after --wait-readers, write only once this file exists (within --timeout): "
                   "a script's signal that the reader side matched too")
      ->check(not_empty());
  add_real_option(publish, "--settle", &options->settle_s, 0.0, 3600.0,
                  "seconds to wait after --wait-readers matched, before the first write");
  add_real_option(publish, "--timeout", &options->timeout_s, 0.01, kMaxWaitSeconds,
                  "seconds to wait for readers, and for reliable samples to be acknowledged");
  add_real_option(publish, "--linger", &options->linger_s, 0.0, kMaxWaitSeconds,
                  "stay on the bus S seconds after the last write");
  publish->add_flag("--stamp-now", options->stamp_now, "set header.stamp to the write time");
  publish->add_flag("--print", options->print, "print each sample as sent (canonical JSON)");
  add_participant_options(publish, options->participant);
  options->name = add_robot_name_option(publish, options->participant);
  publish->callback([options] { run_publish(*options); });
}

}  // namespace anguilla::app
