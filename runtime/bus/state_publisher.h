#pragma once
/// \file
/// StatePublisher: the robot's outbound topics, written by a publisher thread of its own.
/// Topics are in the participant's robot namespace, <name> = ParticipantOptions::robot_name.
///
/// The control loop calls publish_state() / publish_mission_status() at any rate; each call
/// only moves the sample into a one-sample mailbox (a LatestSlot, latest_slot.h: a mutex held
/// for a move, never while serialising or writing) and wakes the publisher thread, so DDS
/// (serialisation, a reliable write waiting for history space) never blocks the control loop. The
/// publisher thread writes the latest state on rt/<name>/pose, rt/<name>/joint_states,
/// rt/<name>/state, rt/<name>/odom (best effort) and rt/tf (reliable, as tf2_ros) as soon as
/// it arrives, but on average at most rate_hz states per second: a faster control loop is
/// decimated (newer states replace unwritten ones), the same for all five topics.
/// It writes rt/<name>/mission/status (reliable, transient local) as soon as a status that
/// differs from the last one written arrives, and rt/<name>/safety (the same QoS) likewise.
/// No sample is written twice.
/// Odometry and tf conventions (frames, covariance layout): runtime/bus/conversions.h.
///
///   bus::Participant participant(bus::ParticipantOptions{});
///   bus::StatePublisher publisher(participant, bus::StatePublisherOptions{});  // 100 Hz
///   publisher.publish_state(sample);   // from the control loop, any rate
///
/// Several robots on one domain share rt/tf, so their frames must differ: give each its own
/// prefix, e.g. for robot "eel2" odom_frame = "eel2/odom", base_frame = "eel2/base_link".

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "runtime/bus/latest_slot.h"
#include "runtime/bus/participant.h"
#include "runtime/bus/samples.h"

namespace anguilla::bus {

struct StatePublisherOptions {
  double rate_hz = 100.0;  ///< maximum state publish rate (average), (0, 10000] Hz
  std::string world_frame = "world";
  /// Names on rt/<name>/joint_states, in shape order (REEL II: phi1, phi2, phi4, phi5).
  std::vector<std::string> joint_names = {"phi1", "phi2", "phi4", "phi5"};
  /// REP 105 frames of rt/<name>/odom and rt/tf: header.frame_id and child_frame_id. Neither
  /// empty, nor starting with '/' (tf2 refuses it), nor equal to the other.
  std::string odom_frame = "odom";
  std::string base_frame = "base_link";  ///< the middle link
  /// Variance of the unestimated z, roll, pitch (pose) and vz, wx, wy (twist) on the odometry
  /// diagonals, m^2 / rad^2 / (m/s)^2 / (rad/s)^2; >= 0 and finite. 1e-6 is what
  /// robot_localization's two_d_mode uses for them.
  double planar_variance = 1e-6;
};

/// Throws std::invalid_argument naming the offending value if `options` is not usable (rate,
/// frames, planar variance as documented above). The StatePublisher constructor calls it.
void validate_options(const StatePublisherOptions& options);

/// Counts since construction.
struct PublisherStats {
  /// Ticks that wrote pose + joint states + body state + odometry + tf.
  std::uint64_t states_written = 0;
  std::uint64_t status_written = 0;
  std::uint64_t write_failures = 0;  ///< DataWriter::write returned an error
  /// BodyState_.sequence_number the next state taken for writing will carry (= states taken
  /// so far, written or failed): samples taken between two stats() calls a, b carry
  /// a.next_sequence_number .. b.next_sequence_number - 1.
  std::uint64_t next_sequence_number = 0;
  /// States whose covariance had the wrong size (not 0 or (6 + n)^2): their odometry was not
  /// written (the other four topics were), and the first and every 100th is logged.
  std::uint64_t invalid_states = 0;
};

class StatePublisher {
 public:
  /// Creates the writers and starts the publisher thread. Throws std::invalid_argument for a
  /// rate outside (0, 10000] Hz, a bad frame name or planar variance (naming the value),
  /// std::runtime_error if DDS entities cannot be created.
  StatePublisher(Participant& participant, StatePublisherOptions options);
  ~StatePublisher();
  StatePublisher(const StatePublisher&) = delete;
  StatePublisher& operator=(const StatePublisher&) = delete;

  /// Never blocks on DDS; safe from the control thread.
  void publish_state(EelStateSample sample);
  /// Written at once if it differs from the last status written.
  void publish_mission_status(MissionStatusSample status);
  /// rt/<name>/safety (reliable, transient local): written at once if it differs from the last.
  void publish_safety_status(SafetyStatusSample status);

  PublisherStats stats() const;
  /// Readers currently matched on rt/<name>/state.
  int matched_state_readers() const;

 private:
  void run();
  void wake();
  void write_state(const EelStateSample& state, std::uint64_t sequence_number);
  void write_status(MissionStatusSample status);
  void write_safety(SafetyStatusSample status);
  bool write(eprosima::fastdds::dds::DataWriter* writer, void* msg);

  Participant& participant_;
  StatePublisherOptions options_;
  eprosima::fastdds::dds::DataWriter* pose_writer_;
  eprosima::fastdds::dds::DataWriter* joint_writer_;
  eprosima::fastdds::dds::DataWriter* state_writer_;
  eprosima::fastdds::dds::DataWriter* odom_writer_;
  eprosima::fastdds::dds::DataWriter* tf_writer_;
  eprosima::fastdds::dds::DataWriter* status_writer_;
  eprosima::fastdds::dds::DataWriter* safety_writer_;
  std::optional<SafetyStatusSample> last_safety_;   // publisher thread only
  std::optional<MissionStatusSample> last_status_;  // publisher thread only
  std::uint64_t sequence_number_ = 0;               // guarded by mutex_: taken with the sample
  std::atomic<std::uint64_t> states_written_{0}, status_written_{0}, write_failures_{0},
      invalid_states_{0};
  mutable std::mutex mutex_;  // guards sequence_number_ and stop_; the thread waits on it
  std::condition_variable wake_;
  LatestSlot<EelStateSample> state_slot_;
  LatestSlot<MissionStatusSample> status_slot_;
  LatestSlot<SafetyStatusSample> safety_slot_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace anguilla::bus
