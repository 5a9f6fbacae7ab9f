/// \file
/// dds_stale_twist_writer: writes geometry_msgs Twist samples on rt/eel/cmd_vel whose DDS
/// source timestamp lies `--age` seconds in the past (write_w_timestamp), i.e. commands that
/// arrive stale. `anguilla publish` stamps every sample with its write time.
///   dds_stale_twist_writer --age 2 --count 3 --wait-readers 1

#include <chrono>
#include <cstdio>
#include <thread>

#include <CLI/CLI.hpp>

#include "idl/geometry_msgs.h"
#include "tests/dds/writer_start.h"
#include "runtime/bus/bus_time.h"
#include "runtime/bus/participant.h"
#include "runtime/bus/topics.h"

namespace bus = anguilla::bus;
namespace fdds = eprosima::fastdds::dds;

int main(int argc, char** argv) {
  CLI::App app{"Writes stale Twist samples on rt/eel/cmd_vel"};
  bus::ParticipantOptions options;
  int count = 3, wait_readers = 1;
  double age_s = 2.0, x = 0.1;
  app.add_option("--domain", options.domain_id);
  app.add_option("--count", count);
  app.add_option("--age", age_s);
  app.add_option("--x", x, "linear.x [m/s]");
  app.add_option("--wait-readers", wait_readers);
  std::string go_file;
  app.add_option("--wait-file", go_file, "write once this file exists (after --wait-readers)");
  CLI11_PARSE(app, argc, argv);

  bus::Participant participant(options);
  fdds::DataWriter* writer = participant.create_writer(bus::find_topic(bus::kCmdVelTopic));
  if (!anguilla::testing::start_writing(writer, wait_readers, go_file, "dds_stale_twist_writer")) return 1;
  geometry_msgs::msg::dds_::Twist_ twist;
  twist.linear().x(x);
  for (int i = 0; i < count; ++i) {
    const std::int64_t stamp = bus::now_ns() - static_cast<std::int64_t>(age_s * 1e9);
    const eprosima::fastrtps::Time_t t(static_cast<std::int32_t>(stamp / 1000000000),
                                       static_cast<std::uint32_t>(stamp % 1000000000));
    if (!bus::dds_ok(writer->write_w_timestamp(&twist, fdds::HANDLE_NIL, t))) {
      std::fprintf(stderr, "dds_stale_twist_writer: write %d failed\n", i);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  return 0;
}
