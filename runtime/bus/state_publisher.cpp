#include "runtime/bus/state_publisher.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "runtime/bus/bus_time.h"
#include "runtime/bus/conversions.h"

namespace anguilla::bus {
namespace dds = eprosima::fastdds::dds;

namespace {

void check_frame(const std::string& what, const std::string& frame) {
  if (frame.empty() || frame.front() == '/' || frame.find_first_of(" \t\n") != std::string::npos) {
    throw std::invalid_argument(fmt::format(
        "{} '{}' is not a tf2 frame name: not empty, no leading '/', no whitespace", what, frame));
  }
}

}  // namespace

void validate_options(const StatePublisherOptions& o) {
  if (!(o.rate_hz > 0.0 && o.rate_hz <= 10000.0)) {
    throw std::invalid_argument(
        fmt::format("state publish rate {} Hz out of range (0, 10000]", o.rate_hz));
  }
  check_frame("odom_frame", o.odom_frame);
  check_frame("base_frame", o.base_frame);
  if (o.odom_frame == o.base_frame) {
    throw std::invalid_argument(
        fmt::format("odom_frame and base_frame are both '{}'; they must differ", o.odom_frame));
  }
  if (!(std::isfinite(o.planar_variance) && o.planar_variance >= 0.0)) {
    throw std::invalid_argument(
        fmt::format("planar_variance {} must be finite and >= 0", o.planar_variance));
  }
}

StatePublisher::StatePublisher(Participant& participant, StatePublisherOptions options)
    : participant_(participant), options_(std::move(options)) {
  validate_options(options_);
  pose_writer_ = participant.create_writer(find_topic(kPoseTopic));
  joint_writer_ = participant.create_writer(find_topic(kJointStatesTopic));
  state_writer_ = participant.create_writer(find_topic(kBodyStateTopic));
  odom_writer_ = participant.create_writer(find_topic(kOdomTopic));
  tf_writer_ = participant.create_writer(find_topic(kTfTopic));
  status_writer_ = participant.create_writer(find_topic(kMissionStatusTopic));
  safety_writer_ = participant.create_writer(find_topic(kSafetyTopic));
  thread_ = std::thread([this] { run(); });
}

StatePublisher::~StatePublisher() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
  for (dds::DataWriter* writer : {pose_writer_, joint_writer_, state_writer_, odom_writer_,
                                  tf_writer_, status_writer_, safety_writer_}) {
    participant_.delete_writer(writer);
  }
}

// The slot's value is put before the (empty) critical section on mutex_: a publisher thread
// that found the slots empty under mutex_ is then already waiting and gets the notification.
void StatePublisher::wake() {
  { std::lock_guard lock(mutex_); }
  wake_.notify_one();
}

void StatePublisher::publish_state(EelStateSample sample) {
  state_slot_.put(std::move(sample));  // replaces one the thread has not written yet
  wake();
}

void StatePublisher::publish_mission_status(MissionStatusSample status) {
  status_slot_.put(std::move(status));
  wake();
}

void StatePublisher::publish_safety_status(SafetyStatusSample status) {
  safety_slot_.put(std::move(status));
  wake();
}

void StatePublisher::run() {
  using clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<clock::duration>(
      std::chrono::duration<double>(1.0 / options_.rate_hz));
  auto next_state = clock::now();  // earliest time the next state may be written
  std::unique_lock lock(mutex_);
  while (true) {
    // Wake for a new status at once; for a new state once the rate allows it.
    if (state_slot_.has_value() && clock::now() < next_state) {
      wake_.wait_until(lock, next_state, [this] {
        return stop_ || status_slot_.has_value() || safety_slot_.has_value();
      });
    } else {
      wake_.wait(lock, [this] {
        return stop_ || status_slot_.has_value() || safety_slot_.has_value() ||
               state_slot_.has_value();
      });
    }
    std::optional<MissionStatusSample> status = status_slot_.take();
    std::optional<SafetyStatusSample> safety = safety_slot_.take();
    std::optional<EelStateSample> state;
    std::uint64_t sequence_number = 0;
    const auto now = clock::now();
    if (now >= next_state) {
      // Numbered as it leaves the mailbox, under mutex_, so that stats() and the sample agree
      // on which number is next.
      state = state_slot_.take();
      if (state) sequence_number = sequence_number_++;
    }
    const bool stop = stop_;
    lock.unlock();
    if (status) write_status(std::move(*status));
    if (safety) write_safety(std::move(*safety));
    if (state) {
      write_state(*state, sequence_number);
      // On average at most rate_hz states per second; after an idle spell at most one
      // extra write, never a burst.
      next_state = std::max(next_state + period, now - period);
    }
    lock.lock();
    if (stop) break;
  }
}

void StatePublisher::write_state(const EelStateSample& s, std::uint64_t sequence_number) {
  auto pose = to_pose_msg(s, options_.world_frame);
  auto joints = to_joint_state_msg(s, options_.joint_names);
  auto body = to_body_state_msg(s, sequence_number, options_.world_frame);
  auto tf = to_tf_msg(s, options_.odom_frame, options_.base_frame);
  bool ok = write(pose_writer_, &pose) & write(joint_writer_, &joints) &
            write(state_writer_, &body) & write(tf_writer_, &tf);
  try {
    auto odom =
        to_odometry_msg(s, options_.odom_frame, options_.base_frame, options_.planar_variance);
    ok = write(odom_writer_, &odom) && ok;
  } catch (const std::invalid_argument& e) {
    ok = false;
    const std::uint64_t n = invalid_states_.fetch_add(1) + 1;
    if (n == 1 || n % 100 == 0) {
      spdlog::warn("bus: odometry not written ({} states so far): {}", n, e.what());
    }
  }
  if (ok) states_written_.fetch_add(1);
}

void StatePublisher::write_status(MissionStatusSample status) {
  if (last_status_ && *last_status_ == status) return;
  auto msg = to_mission_status_msg(status, now_ns());
  if (write(status_writer_, &msg)) {
    status_written_.fetch_add(1);
    last_status_ = std::move(status);
    return;
  }
  // A reliable write timed out (history full of unacknowledged samples): retry with the
  // next wake-up unless a newer status arrived meanwhile.
  status_slot_.put_if_empty(std::move(status));
}

void StatePublisher::write_safety(SafetyStatusSample status) {
  if (last_safety_ && *last_safety_ == status) return;
  auto msg = to_safety_status_msg(status, now_ns());
  if (write(safety_writer_, &msg)) {
    last_safety_ = std::move(status);
    return;
  }
  safety_slot_.put_if_empty(std::move(status));  // as write_status: retried on the next wake
}

bool StatePublisher::write(dds::DataWriter* writer, void* msg) {
  if (writer->write(msg)) return true;  // write(void*) returns bool in Fast DDS 2.9
  if (write_failures_.fetch_add(1) == 0) {
    spdlog::warn("bus: write on {} failed", writer->get_topic()->get_name());
  }
  return false;
}

PublisherStats StatePublisher::stats() const {
  std::lock_guard lock(mutex_);
  return {states_written_.load(), status_written_.load(), write_failures_.load(), sequence_number_,
          invalid_states_.load()};
}

int StatePublisher::matched_state_readers() const {
  dds::PublicationMatchedStatus status;
  state_writer_->get_publication_matched_status(status);
  return status.current_count;
}

}  // namespace anguilla::bus
