#pragma once
/// \file
/// SimulatedDrive: one CiA 402 servo drive as seen from the bus: NMT slave with boot-up and
/// heartbeat producer (0x1017), SDO server on DriveObjectDictionary, RPDO1 / TPDO1 / TPDO2
/// (canopen_frames.h mapping), the power state machine, cyclic synchronous position mode,
/// following-error monitoring (0x6065, 20 ms) with EMCY 0x8611, and fault injection.
///
/// Transport-free: on_frame() and step() append the frames the drive transmits to `out`
/// (SimulatedJointDriver sends them). Behaviour on the bus:
/// - SYNC (NMT operational only): the target of the last RPDO1 becomes the servo target, with
///   feedforward velocity (new - old) / interpolation period (0x60C2); TPDO1 and TPDO2 answer
///   with the actual position and velocity.
/// - RPDO1 (operational only): controlword applied at once; target clamped to 0x607D. A target
///   is only taken while operation enabled; entering operation enabled holds the actual
///   position. Malformed frames are counted and ignored: they never move the joint.
/// - The servo follows its target only in operation enabled; otherwise (and in quick stop)
///   it holds the position it has when the drive leaves operation enabled.
/// - Heartbeat consumer (0x1016:01, CiA 301): monitoring of the producer named there starts
///   with its first heartbeat after the entry is written; no heartbeat for the entry's time
///   sends EMCY 0x8130 (error register 0x11: generic + communication) and reacts as 0x6007
///   says (CiA 402 abort connection option: 0 none, 1 fault, 2 disable voltage, 3 quick
///   stop). Monitoring resumes with the producer's next heartbeat.
///
/// Fault injection (scriptable from tests): drop_heartbeat, stick the joint, refuse SDO
/// (abort 0x08000022 or no answer at all), bus-off (neither sends nor receives), corrupt the
/// next n transmitted frames (one byte short), send an EMCY (optionally entering fault).

#include <cstdint>
#include <random>
#include <vector>

#include "drivers/can/can_frame.h"
#include "drivers/can/canopen_frames.h"
#include "drivers/can/cia402_power_state.h"
#include "drivers/can/joint_scaling.h"
#include "drivers/sim/drive_object_dictionary.h"
#include "drivers/sim/servo_axis.h"

namespace anguilla::sim {

struct EncoderModel {
  double noise_std = 0.0;   ///< white noise on reported positions [rad], 0 = off
  double resolution = 0.0;  ///< quantisation step of reported positions [rad], 0 = counts only
};

struct DriveCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_rejected = 0;  ///< malformed or out-of-state frames, ignored
  std::uint64_t syncs = 0;
  std::uint64_t sdo_requests = 0;
};

class SimulatedDrive {
 public:
  SimulatedDrive(int node, const ServoParameters& servo, const can::JointScaling& scaling,
                 const EncoderModel& encoder = {}, std::uint64_t seed = 1,
                 double initial_position = 0.0);

  /// Power on: boot-up message, NMT pre-operational.
  void power_on(can::Nanoseconds now, std::vector<can::CanFrame>& out);
  /// One received frame (any COB-ID; the drive picks what is addressed to it).
  void on_frame(const can::CanFrame& f, can::Nanoseconds now, std::vector<can::CanFrame>& out);
  /// Advances the servo by dt [s] and produces heartbeats and fault reactions due at `now`.
  void step(can::Nanoseconds now, double dt, std::vector<can::CanFrame>& out);

  // Fault injection.
  void set_heartbeat_dropped(bool dropped) { drop_heartbeat_ = dropped; }
  void set_stuck(bool stuck) { servo_.set_stuck(stuck); }
  /// refuse = true: every SDO request is aborted with 0x08000022; silent = true: unanswered.
  void set_sdo_refused(bool refuse, bool silent = false) {
    refuse_sdo_ = refuse;
    silent_sdo_ = silent;
  }
  void set_bus_off(bool off) { bus_off_ = off; }
  void corrupt_next_frames(int n) { corrupt_frames_ = n; }
  /// Sends EMCY `code` now; with enter_fault the drive goes to fault (servo holds).
  void inject_emergency(std::uint16_t code, bool enter_fault, std::vector<can::CanFrame>& out);

  int node() const { return node_; }
  double position() const { return servo_.position(); }  ///< true joint angle [rad]
  double velocity() const { return servo_.velocity(); }  ///< true joint velocity [rad/s]
  double target() const { return target_; }              ///< servo target [rad]
  can::cia402::PowerState power_state() const { return power_; }
  can::canopen::NmtState nmt_state() const { return nmt_; }
  const DriveCounters& counters() const { return counters_; }
  const DriveObjectDictionary& object_dictionary() const { return od_; }

 private:
  void transmit(can::CanFrame f, std::vector<can::CanFrame>& out);
  void handle_nmt(const can::CanFrame& f, can::Nanoseconds now, std::vector<can::CanFrame>& out);
  void handle_sdo(const can::CanFrame& f, std::vector<can::CanFrame>& out);
  void handle_rpdo(const can::CanFrame& f);
  void handle_sync(can::Nanoseconds now, std::vector<can::CanFrame>& out);
  void apply_controlword(std::uint16_t cw);
  void apply(can::cia402::Command command);  ///< state transition, holding on leaving enabled
  void on_master_heartbeat_lost(std::vector<can::CanFrame>& out);
  void enter_fault(std::uint16_t code, std::vector<can::CanFrame>& out);
  void update_objects();
  double interpolation_period() const;  ///< [s]
  std::int32_t reported_position_counts();

  int node_;
  ServoParameters servo_params_;
  ServoAxis servo_;
  can::JointScaling scaling_;
  EncoderModel encoder_;
  std::mt19937_64 rng_;
  DriveObjectDictionary od_;
  can::canopen::NmtState nmt_ = can::canopen::NmtState::kBootUp;
  can::cia402::PowerState power_ = can::cia402::PowerState::kSwitchOnDisabled;
  std::uint16_t last_controlword_ = 0;
  double pending_target_ = 0.0;   ///< from the last RPDO1 [rad]
  double target_ = 0.0;           ///< servo target since the last SYNC [rad]
  double target_velocity_ = 0.0;  ///< feedforward while interpolating [rad/s]
  double segment_start_ = 0.0;    ///< target before the last SYNC [rad]
  can::Nanoseconds segment_start_time_{0};
  bool powered_ = false;
  can::Nanoseconds next_heartbeat_{0};
  can::Nanoseconds following_error_since_{-1};
  bool heartbeat_consumer_active_ = false;  ///< producer heard since 0x1016 was set
  can::Nanoseconds last_consumed_heartbeat_{0};
  bool drop_heartbeat_ = false;
  bool refuse_sdo_ = false;
  bool silent_sdo_ = false;
  bool bus_off_ = false;
  int corrupt_frames_ = 0;
  DriveCounters counters_;
};

}  // namespace anguilla::sim
