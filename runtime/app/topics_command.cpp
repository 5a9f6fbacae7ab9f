/// \file
/// `anguilla topics`: lists the topics on the bus, like `ros2 topic list -t -v`: every topic
/// that another participant writes or reads, its DDS type name, and how many writers and
/// readers it has, as found by discovery within --wait seconds.
///   anguilla topics                 table
///   anguilla topics --json          one JSON object per topic
///   anguilla topics --wait 5 --domain 3
///   anguilla topics --name eel2     only robot eel2's topics (rt/eel2/...) and rt/tf

#include <cstdio>
#include <map>
#include <string>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "runtime/app/bus_cli.h"
#include "runtime/app/cli_common.h"
#include "runtime/app/commands.h"

namespace anguilla::app {

namespace {

struct TopicsOptions {
  bus::ParticipantOptions participant;
  CLI::Option* name = nullptr;  // --name: list only that robot's topics and the global ones
  double wait_s = 2.0;
  bool json = false;
};

// True if `topic` is in robot `robot`'s namespace or one of the global Anguilla topics.
bool belongs_to(const std::string& topic, const std::string& robot) {
  if (topic.starts_with(fmt::format("rt/{}/", robot))) return true;
  for (const bus::TopicSpec& spec : bus::all_topics()) {
    if (spec.scope == bus::Scope::kGlobal && topic == bus::topic_name(spec, robot)) return true;
  }
  return false;
}

struct TopicRow {
  std::string type;
  int writers = 0;
  int readers = 0;
};

void run_topics(const TopicsOptions& options) {
  catch_interrupts();  // before the participant: a Ctrl-C then still says what it ended
  bus::ParticipantOptions participant_options = options.participant;
  participant_options.name = "anguilla topics";
  bus::Participant participant(participant_options);
  wait_out(std::chrono::duration<double>(options.wait_s),
           fmt::format("interrupted while waiting {} s for discovery (--wait)", options.wait_s));
  // Keyed by (topic, type): two types on one topic name are two rows (a type mismatch).
  std::map<std::pair<std::string, std::string>, TopicRow> rows;
  const bool filter = options.name->count() > 0;
  for (const bus::DiscoveredEndpoint& e : participant.discovered_endpoints()) {
    if (filter && !belongs_to(e.topic, options.participant.robot_name)) continue;
    TopicRow& row = rows[{e.topic, e.type}];
    row.type = e.type;
    (e.is_writer ? row.writers : row.readers) += 1;
  }
  std::string out;
  if (options.json) {
    for (const auto& [key, row] : rows) {
      out += nlohmann::ordered_json{{"topic", key.first},
                                    {"type", row.type},
                                    {"writers", row.writers},
                                    {"readers", row.readers}}
                 .dump() +
             "\n";
    }
  } else {
    std::size_t width = 5;
    for (const auto& [key, row] : rows) width = std::max(width, key.first.size());
    out += fmt::format("{:<{}}  {:>7}  {:>7}  {}\n", "topic", width, "writers", "readers", "type");
    for (const auto& [key, row] : rows) {
      out += fmt::format("{:<{}}  {:>7}  {:>7}  {}\n", key.first, width, row.writers, row.readers,
                         row.type);
    }
    out += fmt::format("({} other participant(s) on domain {})\n",
                       participant.discovered_participants(), participant.domain_id());
  }
  write_stdout(out);
}

}  // namespace

void add_topics_command(CLI::App& app) {
  auto options = std::make_shared<TopicsOptions>();
  CLI::App* topics = app.add_subcommand(
      "topics", "List the DDS topics on the bus, with types and writer/reader counts");
  add_real_option(topics, "--wait", &options->wait_s, 0.0, 3600.0,
                  "seconds of discovery before listing");
  topics->add_flag("--json", options->json, "one JSON object per topic");
  add_participant_options(topics, options->participant);
  options->name = add_robot_name_option(topics, options->participant);
  topics->callback([options] { run_topics(*options); });
}

}  // namespace anguilla::app
