#include "runtime/app/bus_cli.h"

#include <algorithm>
#include <atomic>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <mutex>
#include <thread>

#include <fmt/format.h>

#include "runtime/app/cli_common.h"

namespace anguilla::app {

namespace {
constexpr int kMaxDomainId = 232;  // bus::Participant's range (legal DDS domain ids)
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted = true; }
}  // namespace

void catch_interrupts() {
  // SIGINT and SIGTERM blocked in this thread, so in every thread made after it (Fast DDS's:
  // one interrupted inside a blocking call at start-up, where a handler would run, was seen to
  // hang the process under load), and taken by a thread of their own with sigwait.
  // Once per process: a forked child (a test's death test) has the mask but not the thread.
  static std::mutex mutex;
  static pid_t installed_for = 0;
  std::lock_guard lock(mutex);
  if (installed_for == ::getpid()) return;
  installed_for = ::getpid();
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::thread([set] {
    int signal = 0;
    while (sigwait(&set, &signal) == 0) on_signal(signal);
  }).detach();
}

void add_participant_options(CLI::App* command, bus::ParticipantOptions& options) {
  // Domain id: --domain, else ANGUILLA_DDS_DOMAIN, else ROS_DOMAIN_ID (so that the tools see
  // the ROS 2 nodes of this shell), else 0; each parsed strictly and named in its error
  // ("ROS_DOMAIN_ID=999 is out of range [0, 232]"). An empty variable counts as unset, as in
  // ROS 2. tests/dds/cli.sh checks the order.
  CLI::Option* domain =
      add_integer_option(command, "--domain", &options.domain_id, 0, kMaxDomainId,
                         "DDS domain id (default: $ANGUILLA_DDS_DOMAIN, else $ROS_DOMAIN_ID, "
                         "else 0)");
  command->parse_complete_callback([domain, &options] {
    if (domain->count() > 0) return;
    for (const char* variable : {"ANGUILLA_DDS_DOMAIN", "ROS_DOMAIN_ID"}) {
      const char* value = std::getenv(variable);
      if (value == nullptr || *value == '\0') continue;
      options.domain_id =
          static_cast<int>(parse_integer(variable + std::string("="), value, 0, kMaxDomainId));
      return;
    }
  });
  command->add_flag("--dds-network", options.network,
                    "open DDS to other hosts (default: loopback and shared memory only)");
  command
      ->add_option("--dds-profile", options.profile_file,
                   "Fast DDS XML profiles file (default: the embedded profiles)")
      ->check(CLI::ExistingFile);
}

CLI::Validator robot_name_check() {
  return CLI::Validator(
      [](const std::string& name) {
        try {
          bus::validate_robot_name(name);
          return std::string();
        } catch (const std::invalid_argument& e) {
          return std::string(e.what());
        }
      },
      "NAME");
}

CLI::Option* add_robot_name_option(CLI::App* command, bus::ParticipantOptions& options) {
  return command
      ->add_option("--name", options.robot_name, "robot name: the topic namespace rt/NAME/...")
      ->capture_default_str()
      ->check(robot_name_check());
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

bool wait_for(const std::function<bool()>& done, std::chrono::duration<double> timeout,
              const std::string& interrupted) {
  catch_interrupts();
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(timeout);
  while (!done()) {
    if (g_interrupted) throw Interrupted(interrupted);
    if (timeout.count() > 0 && std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

bool wait_for_acknowledgments(bus::JsonTopicWriter& writer, std::chrono::duration<double> timeout,
                              const std::string& interrupted) {
  constexpr double kSlice_s = 0.05;
  return wait_for([&] { return writer.wait_for_acknowledgments(kSlice_s); }, timeout, interrupted);
}

void wait_out(std::chrono::duration<double> duration, const std::string& interrupted) {
  sleep_until(std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(duration),
              interrupted);
}

void sleep_until(std::chrono::steady_clock::time_point until, const std::string& interrupted) {
  catch_interrupts();
  constexpr auto kSlice = std::chrono::milliseconds(10);
  while (!g_interrupted) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= until) return;
    std::this_thread::sleep_until(std::min(until, now + kSlice));
  }
  throw Interrupted(interrupted);
}

}  // namespace anguilla::app
