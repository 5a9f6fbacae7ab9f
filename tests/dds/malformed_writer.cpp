/// \file
/// dds_malformed_writer: writes payloads that cannot be MissionCommand_ on
/// rt/eel/mission/command. It registers a type with the same DDS type name whose
/// serialisation is only a CDR encapsulation header and two bytes: a reader's
/// deserialisation runs out of data (header.stamp alone needs 8 bytes).
///   dds_malformed_writer --count 5 --wait-readers 1

#include <chrono>
#include <cstdio>
#include <cstring>
#include <thread>

#include <CLI/CLI.hpp>
#include <fastdds/dds/topic/TopicDataType.hpp>

#include "tests/dds/writer_start.h"
#include "runtime/bus/participant.h"

namespace bus = anguilla::bus;
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

struct Junk {
  unsigned char bytes[2] = {0xde, 0xad};
};

class TruncatedMissionCommandType : public fdds::TopicDataType {
 public:
  TruncatedMissionCommandType() {
    setName(std::string(bus::kMissionCommandType).c_str());
    m_typeSize = 4 + sizeof(Junk) + 4;  // encapsulation + data, with slack
    m_isGetKeyDefined = false;
  }
  bool serialize(void* data, rtps::SerializedPayload_t* payload) override {
    // CDR little-endian encapsulation (0x00 0x01, options 0x0000), then the junk bytes.
    const unsigned char encapsulation[4] = {0x00, 0x01, 0x00, 0x00};
    std::memcpy(payload->data, encapsulation, 4);
    std::memcpy(payload->data + 4, static_cast<Junk*>(data)->bytes, sizeof(Junk));
    payload->length = 4 + sizeof(Junk);
    payload->encapsulation = CDR_LE;
    return true;
  }
  bool deserialize(rtps::SerializedPayload_t*, void*) override { return false; }
  std::function<uint32_t()> getSerializedSizeProvider(void*) override {
    return [] { return static_cast<uint32_t>(4 + sizeof(Junk)); };
  }
  void* createData() override { return new Junk(); }
  void deleteData(void* data) override { delete static_cast<Junk*>(data); }
  bool getKey(void*, rtps::InstanceHandle_t*, bool) override { return false; }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes malformed MissionCommand_ payloads"};
  bus::ParticipantOptions options;
  int count = 5, wait_readers = 1;
  app.add_option("--domain", options.domain_id);
  app.add_option("--count", count);
  app.add_option("--wait-readers", wait_readers);
  std::string go_file;
  app.add_option("--wait-file", go_file, "write once this file exists (after --wait-readers)");
  CLI11_PARSE(app, argc, argv);

  bus::Participant participant(options);
  fdds::DataWriter* writer =
      participant.create_writer(bus::find_topic(bus::kMissionCommandTopic),
                                fdds::TypeSupport(new TruncatedMissionCommandType()));
  if (!anguilla::testing::start_writing(writer, wait_readers, go_file, "dds_malformed_writer")) return 1;
  Junk junk;
  for (int i = 0; i < count; ++i) {
    if (!writer->write(&junk)) {
      std::fprintf(stderr, "dds_malformed_writer: write %d failed\n", i);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Reliable: the samples must reach the reader before this participant leaves.
  if (!bus::dds_ok(writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(10.0)))) {
    std::fprintf(stderr, "dds_malformed_writer: samples not acknowledged within 10 s\n");
    return 1;
  }
  participant.delete_writer(writer);
  return 0;
}
