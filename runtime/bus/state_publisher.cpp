#include "runtime/bus/state_publisher.h"

#include <chrono>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "runtime/bus/bus_time.h"
#include "runtime/bus/conversions.h"

namespace anguilla::bus {
namespace dds = eprosima::fastdds::dds;

StatePublisher::StatePublisher(Participant& participant, StatePublisherOptions options)
    : participant_(participant), options_(std::move(options)) {
  if (!(options_.rate_hz > 0.0 && options_.rate_hz <= 10000.0)) {
    throw std::invalid_argument(
        fmt::format("state publish rate {} Hz out of range (0, 10000]", options_.rate_hz));
  }
  pose_writer_ = participant.create_writer(find_topic(kPoseTopic));
  joint_writer_ = participant.create_writer(find_topic(kJointStatesTopic));
  state_writer_ = participant.create_writer(find_topic(kBodyStateTopic));
  status_writer_ = participant.create_writer(find_topic(kMissionStatusTopic));
  thread_ = std::thread([this] { run(); });
}

StatePublisher::~StatePublisher() {
  {
    std::lock_guard lock(stop_mutex_);
    stop_ = true;
  }
  stop_cv_.notify_all();
  thread_.join();
  for (dds::DataWriter* writer : {pose_writer_, joint_writer_, state_writer_, status_writer_}) {
    participant_.delete_writer(writer);
  }
}

void StatePublisher::run() {
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double>(1.0 / options_.rate_hz));
  auto next = clock::now();
  std::unique_lock lock(stop_mutex_);
  while (!stop_) {
    lock.unlock();
    write_tick();
    lock.lock();
    next += period;
    // After a stall (e.g. a slow reliable write) skip the missed ticks rather than burst.
    if (const auto now = clock::now(); next < now) next = now;
    stop_cv_.wait_until(lock, next, [this] { return stop_; });
  }
  lock.unlock();
  write_tick();  // the last status put before destruction still goes out
}

void StatePublisher::write_tick() {
  auto write = [this](dds::DataWriter* writer, void* msg) {
    if (!writer->write(msg)) {  // write(void*) returns bool in Fast DDS 2.9
      if (write_failures_.fetch_add(1) == 0) {
        spdlog::warn("bus: write on {} failed", writer->get_topic()->get_name());
      }
      return false;
    }
    return true;
  };
  if (std::optional<EelStateSample> s = state_.take()) {
    auto pose = to_pose_msg(*s, options_.world_frame);
    auto joints = to_joint_state_msg(*s, options_.joint_names);
    auto body = to_body_state_msg(*s, sequence_number_++, options_.world_frame);
    const bool ok =
        write(pose_writer_, &pose) & write(joint_writer_, &joints) & write(state_writer_, &body);
    if (ok) states_written_.fetch_add(1);
  }
  if (std::optional<MissionStatusSample> st = status_.take()) {
    if (!last_status_ || !(*last_status_ == *st)) {
      auto msg = to_mission_status_msg(*st, now_ns());
      if (write(status_writer_, &msg)) {
        status_written_.fetch_add(1);
        last_status_ = std::move(st);
      } else {
        status_.put_if_empty(std::move(*st));  // retry next tick unless a newer one came
      }
    }
  }
}

PublisherStats StatePublisher::stats() const {
  return {states_written_.load(), status_written_.load(), write_failures_.load()};
}

int StatePublisher::matched_state_readers() const {
  dds::PublicationMatchedStatus status;
  state_writer_->get_publication_matched_status(status);
  return status.current_count;
}

}  // namespace anguilla::bus
