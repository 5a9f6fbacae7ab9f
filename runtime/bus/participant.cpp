#include "runtime/bus/participant.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include "runtime/bus/counting_type_support.h"
#include "runtime/bus/fastdds_log.h"
#include "runtime/bus/message_types.h"

namespace anguilla::bus {
namespace dds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

std::atomic<bool> g_participant_exists{false};

std::string guid_string(const rtps::GUID_t& guid) {
  std::string out;
  for (auto octet : guid.guidPrefix.value) out += fmt::format("{:02x}", octet);
  out += '.';
  for (auto octet : guid.entityId.value) out += fmt::format("{:02x}", octet);
  return out;
}

// Loads the profiles once per process; later calls check that the same source is used.
void load_profiles(const std::string& profile_file) {
  static std::mutex mutex;
  static std::string loaded;  // "" = nothing yet, "<embedded>" or the file path
  std::lock_guard lock(mutex);
  const std::string source = profile_file.empty() ? "<embedded>" : profile_file;
  if (loaded == source) return;
  if (!loaded.empty()) {
    throw std::runtime_error("DDS profiles already loaded from " + loaded + ", cannot load " +
                             source);
  }
  auto* factory = dds::DomainParticipantFactory::get_instance();
  const std::string_view xml = embedded_profiles_xml();
  if (!dds_ok(profile_file.empty() ? factory->load_XML_profiles_string(xml.data(), xml.size())
                                   : factory->load_XML_profiles_file(profile_file))) {
    throw std::runtime_error("cannot load DDS XML profiles from " + source +
                             fastdds_error_suffix());
  }
  loaded = source;
}

}  // namespace

std::string shared_memory_problem(const std::string& folder) {
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0)
    return fmt::format("{}: {} (stat)", folder, std::strerror(errno));
  if (!S_ISDIR(st.st_mode)) return fmt::format("{} is not a folder", folder);
  // Fast DDS makes its segments with shm_open, which lives in /dev/shm: make one ourselves.
  static std::atomic<unsigned> probes{0};
  const std::string name = fmt::format("/anguilla_probe_{}_{}", ::getpid(), probes++);
  const bool standard = folder == "/dev/shm";
  const std::string file = folder + name;
  const int fd = standard ? ::shm_open(name.c_str(), O_CREAT | O_EXCL | O_RDWR, 0600)
                          : ::open(file.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC, 0600);
  if (fd < 0)
    return fmt::format("{}: cannot create a shared memory segment: {} ({})", folder,
                       std::strerror(errno), standard ? "shm_open" : "open");
  ::close(fd);
  if (standard)
    ::shm_unlink(name.c_str());
  else
    ::unlink(file.c_str());
  // Room for the segments: a participant's port and its segment take ~1 MiB; a full tmpfs
  // ends in SIGBUS when Fast DDS touches the pages, so less than 8 MiB free counts as none.
  struct statvfs vfs {};
  constexpr unsigned long long kNeeded = 8ull << 20;
  if (::statvfs(folder.c_str(), &vfs) == 0 &&
      static_cast<unsigned long long>(vfs.f_bavail) * vfs.f_frsize < kNeeded)
    return fmt::format("{}: only {} KiB free (statvfs), {} MiB needed", folder,
                       static_cast<unsigned long long>(vfs.f_bavail) * vfs.f_frsize / 1024,
                       kNeeded >> 20);
  return "";
}

class Participant::Listener : public dds::DomainParticipantListener {
 public:
  void on_participant_discovery(dds::DomainParticipant*,
                                rtps::ParticipantDiscoveryInfo&& info) override {
    std::lock_guard lock(mutex_);
    const std::string guid = guid_string(info.info.m_guid);
    if (info.status == rtps::ParticipantDiscoveryInfo::DISCOVERED_PARTICIPANT) {
      participants_[guid] = info.info.m_participantName.to_string();
    } else if (info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
               info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
      participants_.erase(guid);
      // The endpoints of a participant that left go with it (their GUIDs share its prefix).
      const std::string prefix = guid.substr(0, guid.find('.'));
      std::erase_if(endpoints_, [&](const auto& e) { return e.first.starts_with(prefix); });
    }
  }

  void on_publisher_discovery(dds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    update(guid_string(info.info.guid()), info.info.topicName().to_string(),
           info.info.typeName().to_string(), /*is_writer=*/true,
           info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER);
  }

  void on_subscriber_discovery(dds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    update(guid_string(info.info.guid()), info.info.topicName().to_string(),
           info.info.typeName().to_string(), /*is_writer=*/false,
           info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER);
  }

  std::vector<DiscoveredEndpoint> endpoints() const {
    std::lock_guard lock(mutex_);
    std::vector<DiscoveredEndpoint> out;
    for (const auto& [guid, endpoint] : endpoints_) out.push_back(endpoint);
    return out;
  }

  int participants() const {
    std::lock_guard lock(mutex_);
    return static_cast<int>(participants_.size());
  }

 private:
  void update(const std::string& guid, std::string topic, std::string type, bool is_writer,
              bool removed) {
    std::lock_guard lock(mutex_);
    if (removed) {
      endpoints_.erase(guid);
    } else {
      endpoints_[guid] = DiscoveredEndpoint{std::move(topic), std::move(type), is_writer, guid};
    }
  }

  mutable std::mutex mutex_;
  std::map<std::string, DiscoveredEndpoint> endpoints_;
  std::map<std::string, std::string> participants_;
};

Participant::Participant(const ParticipantOptions& options)
    : options_(options),
      profile_name_(options.network ? "anguilla_network" : "anguilla_localhost"),
      listener_(std::make_unique<Listener>()) {
  route_fastdds_log();  // Fast DDS would print its errors on stdout
  if (options.domain_id < 0 || options.domain_id > 232) {
    throw std::invalid_argument(
        fmt::format("DDS domain id {} out of range 0..232", options.domain_id));
  }
  validate_robot_name(options.robot_name);
  // Fast DDS turns a participant into a discovery-server client when these are set, sending
  // discovery to the server's address whatever the profile: refuse them unless opened.
  for (const char* variable : {"ROS_DISCOVERY_SERVER", "FASTDDS_ENVIRONMENT_FILE"}) {
    const char* raw = std::getenv(variable);
    if (!options.network && raw != nullptr && *raw != '\0') {
      const std::string_view value = raw;
      throw std::runtime_error(fmt::format(
          "{}={} would make Fast DDS send discovery beyond this machine; unset it, or open the "
          "participant to the network (ParticipantOptions::network)",
          variable, value.substr(0, 200)));
    }
  }
  if (g_participant_exists.exchange(true)) {
    throw std::runtime_error("a DDS participant already exists in this process (one per process)");
  }
  try {
    load_profiles(options.profile_file);
    auto* factory = dds::DomainParticipantFactory::get_instance();
    dds::DomainParticipantQos qos;
    if (!dds_ok(factory->get_participant_qos_from_profile(profile_name_, qos))) {
      throw std::runtime_error("DDS profile '" + profile_name_ + "' not found in the profiles");
    }
    qos.name(options.name);
    use_shared_memory(qos);
    // Discovery callbacks are always delivered; no data status goes to this listener.
    participant_ = factory->create_participant(static_cast<dds::DomainId_t>(options.domain_id), qos,
                                               listener_.get(), dds::StatusMask::none());
    if (participant_ == nullptr) {
      throw std::runtime_error(
          fmt::format("cannot create the DDS participant (domain {}, profile {}){}",
                      options.domain_id, profile_name_, fastdds_error_suffix()));
    }
    publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
    subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
    if (publisher_ == nullptr || subscriber_ == nullptr) {
      throw std::runtime_error("cannot create the DDS publisher/subscriber");
    }
  } catch (...) {
    if (participant_ != nullptr) {
      participant_->delete_contained_entities();
      dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
    }
    g_participant_exists = false;
    throw;
  }
  spdlog::debug("DDS participant up: domain {}, profile {}", options.domain_id, profile_name_);
}

void Participant::use_shared_memory(dds::DomainParticipantQos& qos) {
  // ANGUILLA_DDS_SHM=off: UDP on purpose (a service whose /dev/shm other users cannot share);
  // else shared memory where /dev/shm can hold it, and UDP with one warning where it cannot
  // (no /dev/shm, a read-only or full one: a locked-down robot computer).
  const char* env = std::getenv("ANGUILLA_DDS_SHM");
  std::string setting = env != nullptr ? env : "";  // unset or empty: on
  for (char& ch : setting) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (!setting.empty() && setting != "on" && setting != "off")
    throw std::invalid_argument(fmt::format("ANGUILLA_DDS_SHM={} must be on or off (any case)",
                                            std::string(env).substr(0, 60)));
  std::string why;
  if (setting == "off") {
    why = "ANGUILLA_DDS_SHM=off";
  } else {
    why = shared_memory_problem("/dev/shm");
    if (why.empty()) return;
  }
  shared_memory_ = false;
  auto& transport = qos.transport();
  if (transport.use_builtin_transports) {  // the network profile: UDPv4 on every interface
    transport.use_builtin_transports = false;
    transport.user_transports.push_back(
        std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>());
  }
  std::erase_if(transport.user_transports, [](const auto& t) {
    return std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(t) !=
           nullptr;
  });
  const char* udp = options_.network ? "UDP" : "UDP on the loopback interface";
  if (setting == "off")
    spdlog::info("DDS: shared memory off ({}): the bus uses {}", why, udp);
  else
    spdlog::warn("DDS: shared memory unusable ({}): the bus uses {} instead", why, udp);
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  g_participant_exists = false;
}

void Participant::register_type(std::string_view type_name, dds::TypeSupport type) {
  if (type.get_type_name() != type_name) {
    throw std::logic_error(
        fmt::format("type support for {} names itself {}", type_name, type.get_type_name()));
  }
  if (!dds_ok(type.register_type(participant_))) {
    throw std::runtime_error(fmt::format("cannot register DDS type {}", type_name));
  }
}

std::string Participant::topic_name(const TopicSpec& spec) const {
  return bus::topic_name(spec, options_.robot_name);
}

dds::Topic* Participant::topic(const TopicSpec& spec) {
  const std::string name = topic_name(spec);
  auto it = topics_.find(name);
  if (it != topics_.end()) return it->second;
  if (!malformed_.contains(spec.type_name)) {
    auto counter = std::make_shared<std::atomic<std::uint64_t>>(0);
    register_type(spec.type_name, with_message_types(spec.type_name, [&](auto types) {
                    using PubSub = typename decltype(types)::PubSub;
                    return dds::TypeSupport(new CountingPubSubType<PubSub>(counter));
                  }));
    malformed_.emplace(std::string(spec.type_name), std::move(counter));
  }
  dds::Topic* topic =
      participant_->create_topic(name, std::string(spec.type_name), dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) {
    throw std::runtime_error(fmt::format("cannot create DDS topic {}", name));
  }
  topics_.emplace(name, topic);
  return topic;
}

dds::DataWriter* Participant::create_writer(const TopicSpec& spec) {
  std::lock_guard lock(mutex_);
  dds::DataWriterQos qos = writer_qos(spec.qos);
  if (!shared_memory_) qos.data_sharing().off();  // data sharing lives in /dev/shm too
  dds::DataWriter* writer = publisher_->create_datawriter(topic(spec), qos);
  if (writer == nullptr) {
    throw std::runtime_error(fmt::format("cannot create a DDS writer on {}", topic_name(spec)));
  }
  return writer;
}

dds::DataWriter* Participant::create_writer(const TopicSpec& spec, dds::TypeSupport custom) {
  {
    std::lock_guard lock(mutex_);
    if (malformed_.contains(spec.type_name)) {
      throw std::logic_error(fmt::format("DDS type {} is already registered", spec.type_name));
    }
    register_type(spec.type_name, custom);
    malformed_.emplace(std::string(spec.type_name),
                       std::make_shared<std::atomic<std::uint64_t>>(0));  // never counts
  }
  return create_writer(spec);
}

dds::DataReader* Participant::create_reader(const TopicSpec& spec,
                                            dds::DataReaderListener* listener) {
  std::lock_guard lock(mutex_);
  dds::DataReaderQos qos = reader_qos(spec.qos);
  if (!shared_memory_) qos.data_sharing().off();
  dds::DataReader* reader = subscriber_->create_datareader(
      topic(spec), qos, listener,
      listener != nullptr ? dds::StatusMask::all() : dds::StatusMask::none());
  if (reader == nullptr) {
    throw std::runtime_error(fmt::format("cannot create a DDS reader on {}", topic_name(spec)));
  }
  return reader;
}

std::uint64_t Participant::malformed_samples(std::string_view type_name) const {
  std::lock_guard lock(mutex_);
  auto it = malformed_.find(type_name);
  return it == malformed_.end() ? 0 : it->second->load();
}

void Participant::delete_writer(dds::DataWriter* writer) {
  std::lock_guard lock(mutex_);
  publisher_->delete_datawriter(writer);
}

void Participant::delete_reader(dds::DataReader* reader) {
  std::lock_guard lock(mutex_);
  reader->set_listener(nullptr);
  subscriber_->delete_datareader(reader);
}

std::vector<DiscoveredEndpoint> Participant::discovered_endpoints() const {
  return listener_->endpoints();
}

int Participant::discovered_participants() const { return listener_->participants(); }

}  // namespace anguilla::bus
