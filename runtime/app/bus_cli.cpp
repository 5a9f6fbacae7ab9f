#include "runtime/app/bus_cli.h"

#include <atomic>
#include <csignal>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

namespace anguilla::app {

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted = true; }
}  // namespace

void add_participant_options(CLI::App* command, bus::ParticipantOptions& options) {
  // Domain id: --domain, else ANGUILLA_DDS_DOMAIN, else ROS_DOMAIN_ID (so that the tools see
  // the ROS 2 nodes of this shell), else 0. CLI11 reads one variable per option, so
  // ROS_DOMAIN_ID goes through a hidden option declared first: CLI11 runs option callbacks in
  // declaration order, and --domain, when given or set from ANGUILLA_DDS_DOMAIN, overwrites
  // it (tests/dds/cli.sh checks the order).
  command->add_option("--ros-domain-id", options.domain_id)
      ->envname("ROS_DOMAIN_ID")
      ->check(CLI::Range(0, 232))
      ->group("");
  command
      ->add_option("--domain", options.domain_id,
                   "DDS domain id (default: $ANGUILLA_DDS_DOMAIN, else $ROS_DOMAIN_ID, else 0)")
      ->envname("ANGUILLA_DDS_DOMAIN")
      ->check(CLI::Range(0, 232));
  command->add_flag("--dds-network", options.network,
                    "open DDS to other hosts (default: loopback and shared memory only)");
  command
      ->add_option("--dds-profile", options.profile_file,
                   "Fast DDS XML profiles file (default: the embedded profiles)")
      ->check(CLI::ExistingFile);
}

CLI::Option* add_robot_name_option(CLI::App* command, bus::ParticipantOptions& options) {
  return command
      ->add_option("--name", options.robot_name, "robot name: the topic namespace rt/NAME/...")
      ->capture_default_str()
      ->check([](const std::string& name) {
        try {
          bus::validate_robot_name(name);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      });
}

bus::ResolvedTopic resolve_topic_argument(const std::string& argument,
                                          bus::ParticipantOptions& options, bool name_given) {
  bus::ResolvedTopic topic = bus::resolve_topic(argument, options.robot_name);
  if (topic.robot_named && name_given && topic.robot != options.robot_name) {
    throw std::invalid_argument(fmt::format("topic '{}' names robot '{}' but --name is '{}'",
                                            argument, topic.robot, options.robot_name));
  }
  if (!topic.robot.empty()) options.robot_name = topic.robot;
  return topic;
}

bool wait_for(const std::function<bool()>& done, std::chrono::duration<double> timeout) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(timeout);
  while (!done()) {
    if (g_interrupted) return false;
    if (timeout.count() > 0 && std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace anguilla::app
