#pragma once
/// \file
/// How the DDS test writers (dds_malformed_writer, dds_stale_twist_writer) start writing, as
/// `anguilla publish --wait-readers N --wait-file F` does: wait (bounded, 120 s) until N readers
/// matched, then until the file F exists (the script's signal that the reader side matched
/// this writer too: tests/dds/lib.sh publish_matched); without F, a 0.5 s settle.

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include <fastdds/dds/publisher/DataWriter.hpp>

namespace anguilla::testing {

/// False (after printing why, naming `program`) if a wait ran out.
inline bool start_writing(eprosima::fastdds::dds::DataWriter* writer, int readers,
                          const std::string& go_file, const char* program) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::seconds(120);
  for (;;) {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer->get_publication_matched_status(status);
    if (status.current_count >= readers) break;
    if (Clock::now() > deadline) {
      std::fprintf(stderr, "%s: %d of %d readers matched within 120 s\n", program,
                   status.current_count, readers);
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (go_file.empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    return true;
  }
  while (!std::filesystem::exists(go_file)) {
    if (Clock::now() > deadline) {
      std::fprintf(stderr, "%s: --wait-file %s did not appear within 120 s\n", program,
                   go_file.c_str());
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace anguilla::testing
