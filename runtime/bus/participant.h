#pragma once
/// \file
/// The process's one DDS DomainParticipant, created from Anguilla's XML profiles.
///
/// Profiles (runtime/bus/profiles/anguilla_profiles.xml, embedded at build time):
///   - "anguilla_localhost" (default): loopback UDPv4 + shared memory, unicast discovery on
///     127.0.0.1, builtin transports off: no packet leaves the machine;
///   - "anguilla_network" (ParticipantOptions::network, `--dds-network`): Fast DDS defaults,
///     UDPv4 on every interface with multicast discovery.
/// The profiles are loaded before any QoS is read (Fast DDS ignores a profile loaded later).
///
/// Shared memory: Fast DDS's SHM transport and data sharing live in /dev/shm. Where it is
/// missing, read-only or full (a locked-down robot computer, the UML guest), the participant
/// leaves shared memory out and the bus runs on UDP (loopback only by default), with one
/// warning that names the cause ("DDS: shared memory unusable (/dev/shm: No such file or
/// directory (stat)): the bus uses UDP on the loopback interface instead");
/// ANGUILLA_DDS_SHM=off does the same on purpose (a service whose /dev/shm other users cannot
/// share), with an info line.
///
/// Types: the participant registers each Anguilla type (runtime/bus/message_types.h) on
/// first use, wrapped in CountingPubSubType so that payloads which do not deserialize are
/// counted (malformed_samples) instead of vanishing silently.
///
/// The participant also records what discovery reports about other participants' writers
/// and readers (topic, type, endpoint GUID): `anguilla topics` lists it.
///
/// Topic names: the participant belongs to one robot (ParticipantOptions::robot_name), and
/// its writers and readers of robot topics are in that robot's namespace (runtime/bus/topics.h):
/// with robot_name "eel2", create_writer(find_topic(kPoseTopic)) writes rt/eel2/pose. Global
/// topics (rt/tf) are the same for every robot.
///
///   bus::ParticipantOptions options;
///   options.domain_id = 7;
///   options.robot_name = "eel2";
///   bus::Participant participant(options);
///   auto* writer = participant.create_writer(find_topic(kPoseTopic));  // rt/eel2/pose

#include <atomic>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include "runtime/bus/topics.h"

namespace anguilla::bus {

/// Why shared memory in `folder` (Fast DDS: /dev/shm) cannot carry the bus, naming the folder,
/// the reason and the operation ("/dev/shm: Read-only file system (shm_open)"); "" if it can.
std::string shared_memory_problem(const std::string& folder);

struct ParticipantOptions {
  /// DDS domain id, 0..232 (ROS_DOMAIN_ID's range is 0..101 on Linux; 0..232 is legal DDS).
  int domain_id = 0;
  /// Open the participant to other hosts (profile "anguilla_network").
  bool network = false;
  /// Load profiles from this XML file instead of the embedded ones ("" = embedded). The file
  /// must define "anguilla_localhost" and "anguilla_network".
  std::string profile_file;
  /// Participant name seen by discovery tools.
  std::string name = "anguilla";
  /// The robot whose topics this participant writes and reads: the topic namespace,
  /// rt/<robot_name>/... Must match [a-z][a-z0-9_]{0,31} (validate_robot_name).
  std::string robot_name = std::string(kDefaultRobotName);
};

/// One writer or reader endpoint seen by discovery on another participant.
struct DiscoveredEndpoint {
  std::string topic;
  std::string type;
  bool is_writer = false;
  std::string guid;
};

/// True if a Fast DDS call succeeded (ReturnCode_t's comparisons are ambiguous in C++20).
inline bool dds_ok(eprosima::fastrtps::types::ReturnCode_t rc) {
  return rc() == static_cast<std::uint32_t>(eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK);
}

/// Some Fast DDS calls return bool (DataWriter::write(void*)); a bool would convert to a
/// ReturnCode_t silently, so it is refused here.
bool dds_ok(bool) = delete;

/// The embedded profiles XML (runtime/bus/profiles/anguilla_profiles.xml).
std::string_view embedded_profiles_xml();

class Participant {
 public:
  /// Creates the participant. Throws std::invalid_argument for a domain id out of range or
  /// an invalid robot name (naming the value), std::runtime_error if the profiles do not
  /// load, a Participant already exists in this process, or (localhost
  /// profile) ROS_DISCOVERY_SERVER / FASTDDS_ENVIRONMENT_FILE is set: Fast DDS would then
  /// make it a discovery-server client reaching the server's address.
  explicit Participant(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// A writer on `spec` with the spec's QoS; the participant registers the topic's type
  /// (runtime/bus/message_types.h) on first use. Owned by the participant.
  eprosima::fastdds::dds::DataWriter* create_writer(const TopicSpec& spec);
  /// A reader on `spec` with the spec's QoS, calling `listener` (not owned; delete the reader
  /// with delete_reader before the listener goes).
  eprosima::fastdds::dds::DataReader* create_reader(
      const TopicSpec& spec, eprosima::fastdds::dds::DataReaderListener* listener);
  /// A writer with a TypeSupport of the caller's for spec.type_name (tests: a type with the
  /// same name but another wire format). Throws std::logic_error if the name is registered.
  eprosima::fastdds::dds::DataWriter* create_writer(const TopicSpec& spec,
                                                    eprosima::fastdds::dds::TypeSupport custom);

  /// Samples of `type_name` that arrived at this participant's readers but did not
  /// deserialize (truncated or corrupt payloads); Fast DDS drops them before any listener.
  std::uint64_t malformed_samples(std::string_view type_name) const;

  /// Deletes a writer or reader made by create_writer / create_reader (its listener is
  /// detached first, so no callback runs after this returns).
  void delete_writer(eprosima::fastdds::dds::DataWriter* writer);
  void delete_reader(eprosima::fastdds::dds::DataReader* reader);

  /// Endpoints of other participants currently known (removed ones are dropped).
  std::vector<DiscoveredEndpoint> discovered_endpoints() const;
  /// Number of other participants currently known.
  int discovered_participants() const;

  eprosima::fastdds::dds::DomainParticipant& dds() { return *participant_; }
  int domain_id() const { return options_.domain_id; }
  const std::string& robot_name() const { return options_.robot_name; }
  /// The DDS name of `spec` for this participant's robot, e.g. "rt/eel/pose", "rt/tf".
  std::string topic_name(const TopicSpec& spec) const;
  const std::string& profile_name() const { return profile_name_; }
  /// Whether the bus carries data through shared memory (false: UDP only; see the class doc).
  bool shared_memory() const { return shared_memory_; }

 private:
  class Listener;
  eprosima::fastdds::dds::Topic* topic(const TopicSpec& spec);
  void register_type(std::string_view type_name, eprosima::fastdds::dds::TypeSupport type);

  ParticipantOptions options_;
  std::string profile_name_;
  bool shared_memory_ = true;
  void use_shared_memory(eprosima::fastdds::dds::DomainParticipantQos& qos);
  std::unique_ptr<Listener> listener_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  mutable std::mutex mutex_;  // guards topics_, malformed_ and entity creation
  std::map<std::string, eprosima::fastdds::dds::Topic*, std::less<>> topics_;
  // Per registered type name: deserialisation failures (CountingPubSubType).
  std::map<std::string, std::shared_ptr<std::atomic<std::uint64_t>>, std::less<>> malformed_;
};

}  // namespace anguilla::bus
