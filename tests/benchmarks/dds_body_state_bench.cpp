/// \file
/// dds_body_state_bench: rt/eel/state (BodyState_, 4 joints, 10x10 covariance) at 1 kHz from
/// a publisher process to a subscriber process over Anguilla's default (localhost) profile.
/// Reports, over --duration seconds after a warm-up:
///   - DDS loss: 1 - received / written, by BodyState_.sequence_number (best effort QoS);
///   - decimated: states the control thread put that a newer one replaced before the
///     publisher thread wrote them (puts closer together than 1/rate; not a DDS loss);
///   - one-way latency, median and p99, of two spans on the same system clock:
///       dds: DataWriter::write (DDS source timestamp) -> subscriber callback,
///       end-to-end: control thread's publish_state() (header.stamp) -> subscriber callback
///       (adds the hand-over to the publisher thread and the rate limit's waits);
///   - publisher CPU: user + system time of the publisher process / wall time (% of a core).
/// Run it inside a private network namespace (run_dds_bench.sh does).
///   dds_body_state_bench [--rate 1000] [--duration 10]

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <nlohmann/json.hpp>

#include "idl/anguilla_msgsPubSubTypes.h"
#include "runtime/bus/bus_time.h"
#include "runtime/bus/state_publisher.h"

namespace bus = anguilla::bus;
namespace fdds = eprosima::fastdds::dds;
using json = nlohmann::ordered_json;
using steady = std::chrono::steady_clock;

namespace {

double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto s = [](const timeval& t) {
    return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
  };
  return s(usage.ru_utime) + s(usage.ru_stime);
}

bus::EelStateSample sample_at(std::int64_t stamp_ns) {
  bus::EelStateSample s;
  s.stamp_ns = stamp_ns;
  s.x = 0.1;
  s.y = 0.2;
  s.theta = 0.3;
  s.shape = {0.1, 0.2, 0.3, 0.4};
  s.shape_velocity = {0.0, 0.1, 0.0, -0.1};
  s.covariance.assign(100, 1e-3);
  return s;
}

/// Publisher role: a 1 kHz "control thread" puts samples; StatePublisher writes at --rate.
int run_publisher(double rate_hz, double warmup_s, double duration_s) {
  bus::ParticipantOptions participant_options;
  participant_options.name = "bench publisher";
  bus::Participant participant(participant_options);
  bus::StatePublisherOptions publisher_options;
  publisher_options.rate_hz = rate_hz;
  bus::StatePublisher publisher(participant, publisher_options);
  const auto match_deadline = steady::now() + std::chrono::seconds(10);
  while (publisher.matched_state_readers() < 1) {
    if (steady::now() > match_deadline) {
      std::fprintf(stderr, "bench publisher: no subscriber matched within 10 s\n");
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const auto period =
      std::chrono::duration_cast<steady::duration>(std::chrono::duration<double>(1.0 / rate_hz));
  auto next = steady::now();
  auto run_for = [&](double seconds, std::uint64_t& puts) {
    const auto end = steady::now() + std::chrono::duration_cast<steady::duration>(
                                         std::chrono::duration<double>(seconds));
    while (steady::now() < end) {
      publisher.publish_state(sample_at(bus::now_ns()));
      ++puts;
      next += period;
      std::this_thread::sleep_until(next);
    }
  };
  std::uint64_t warmup_puts = 0, puts = 0;
  run_for(warmup_s, warmup_puts);
  const bus::PublisherStats before = publisher.stats();
  const double cpu0 = cpu_seconds();
  const auto t0 = steady::now();
  run_for(duration_s, puts);
  const double wall = std::chrono::duration<double>(steady::now() - t0).count();
  const double cpu = cpu_seconds() - cpu0;
  const bus::PublisherStats after = publisher.stats();
  // The window's samples carry before.next_sequence_number .. after.next_sequence_number - 1
  // (numbered under the publisher's lock; states_written would drift from the numbers after
  // a failed write, and is read without the lock mid-tick).
  std::printf("%s\n", json{{"first_seq", before.next_sequence_number},
                           {"last_seq", after.next_sequence_number - 1},
                           {"puts", puts},
                           {"written", after.states_written - before.states_written},
                           {"write_failures", after.write_failures},
                           {"cpu_s", cpu},
                           {"wall_s", wall}}
                          .dump()
                          .c_str());
  std::fflush(stdout);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // let the last samples land
  return 0;
}

struct Received {
  std::uint64_t seq;
  std::int64_t stamp_ns, source_ns, callback_ns;
};

class BenchReader : public fdds::DataReaderListener {
 public:
  void on_data_available(fdds::DataReader* reader) override {
    anguilla_msgs::msg::dds_::BodyState_ msg;
    fdds::SampleInfo info;
    while (bus::dds_ok(reader->take_next_sample(&msg, &info))) {
      const std::int64_t now = bus::now_ns();
      if (!info.valid_data) continue;
      std::lock_guard lock(mutex);
      samples.push_back({msg.sequence_number(), bus::to_ns(msg.header().stamp()),
                         info.source_timestamp.to_ns(), now});
    }
  }
  std::mutex mutex;
  std::vector<Received> samples;
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5)];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS benchmark: BodyState_ at 1 kHz between two processes"};
  std::string role = "both";
  double rate_hz = 1000, duration_s = 10, warmup_s = 1;
  app.add_option("--role", role)->check(CLI::IsMember({"both", "publisher"}));
  app.add_option("--rate", rate_hz);
  app.add_option("--duration", duration_s);
  app.add_option("--warmup", warmup_s);
  CLI11_PARSE(app, argc, argv);
  if (role == "publisher") return run_publisher(rate_hz, warmup_s, duration_s);

  // Subscriber role, with the publisher as a child process whose stdout is its report.
  bus::ParticipantOptions participant_options;
  participant_options.name = "bench subscriber";
  bus::Participant participant(participant_options);
  BenchReader listener;
  listener.samples.reserve(static_cast<std::size_t>(rate_hz * (duration_s + warmup_s + 5)));
  fdds::DataReader* reader =
      participant.create_reader(bus::find_topic(bus::kBodyStateTopic), &listener);
  const std::string command = "'" + std::string(argv[0]) + "' --role publisher --rate " +
                              std::to_string(rate_hz) + " --duration " +
                              std::to_string(duration_s) + " --warmup " + std::to_string(warmup_s);
  FILE* child = popen(command.c_str(), "r");
  if (child == nullptr) {
    std::perror("popen");
    return 1;
  }
  std::string report;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, child) != nullptr) report += buffer;
  if (pclose(child) != 0 || report.empty()) {
    std::fprintf(stderr, "bench: publisher failed\n");
    return 1;
  }
  participant.delete_reader(reader);
  const json pub = json::parse(report);
  const std::uint64_t first = pub["first_seq"], last = pub["last_seq"];
  std::vector<double> dds_us, e2e_us;
  std::uint64_t received = 0;
  for (const Received& r : listener.samples) {
    if (r.seq < first || r.seq > last) continue;
    ++received;
    dds_us.push_back(1e-3 * static_cast<double>(r.callback_ns - r.source_ns));
    e2e_us.push_back(1e-3 * static_cast<double>(r.callback_ns - r.stamp_ns));
  }
  const double written = static_cast<double>(last - first + 1);
  const double loss = 1.0 - static_cast<double>(received) / written;
  const double decimated = 1.0 - written / pub["puts"].get<double>();
  const double cpu_percent = 100.0 * pub["cpu_s"].get<double>() / pub["wall_s"].get<double>();
  std::printf(
      "rt/eel/state BodyState_ at %.0f Hz for %.1f s, publisher and subscriber in two processes\n",
      rate_hz, pub["wall_s"].get<double>());
  std::printf("  written %.0f, received %llu, DDS loss %.3f %%, decimated %.3f %%\n", written,
              static_cast<unsigned long long>(received), 100 * loss, 100 * decimated);
  std::printf("  one-way latency dds (write -> callback):        median %.1f us, p99 %.1f us\n",
              percentile(dds_us, 0.5), percentile(dds_us, 0.99));
  std::printf(
      "  one-way latency end-to-end (publish_state -> callback): median %.1f us, p99 %.1f us\n",
      percentile(e2e_us, 0.5), percentile(e2e_us, 0.99));
  std::printf("  publisher CPU %.1f %% of one core (control thread + publisher thread + DDS)\n",
              cpu_percent);
  std::printf("%s\n", json{{"rate_hz", rate_hz},
                           {"written", written},
                           {"received", received},
                           {"loss", loss},
                           {"decimated", decimated},
                           {"dds_latency_us_median", percentile(dds_us, 0.5)},
                           {"dds_latency_us_p99", percentile(dds_us, 0.99)},
                           {"e2e_latency_us_median", percentile(e2e_us, 0.5)},
                           {"e2e_latency_us_p99", percentile(e2e_us, 0.99)},
                           {"publisher_cpu_percent", cpu_percent}}
                          .dump()
                          .c_str());
  return 0;
}
