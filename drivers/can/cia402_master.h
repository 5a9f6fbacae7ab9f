#pragma once
/// \file
/// Cia402Master: CANopen master for N CiA 402 drives in cyclic synchronous position mode
/// (one drive per joint), over any CanChannel.
///
/// Life cycle, all driven by cycle() at the control rate (nothing blocks):
///   start()   NMT reset communication to each node; on its boot-up message the start-up
///             SDO writes (master_config.h: 0x6060 = 8, 0x60C2, 0x607D, 0x1017) run, then
///             NMT start. Each node then answers every SYNC with TPDO1 (statusword,
///             position actual) and TPDO2 (velocity actual).
///   enable()  drives to operation enabled through the power state machine. Until a drive
///             reports operation enabled its target is held at its actual position, and
///             commanded targets move at most max_joint_velocity * period per cycle.
///   set_target_positions() joint setpoints [rad], clamped to the configured limits.
///   quick_stop() every drive to quick stop active (the runtime's safe stop);
///   fault_reset() resets faulted drives to switch on disabled and sets every drive's goal to
///             disabled: nothing moves again before the next enable().
/// A drive that leaves operation enabled without being told to (it reports quick stop
/// active, switch on disabled, ... while the goal is enabled) is not driven back up: its goal
/// becomes quick stop (disabled if it faulted) and kLeftOperationEnabled (or kDriveFault) is
/// reported, both requiring a safe stop. Only an explicit enable() re-enables it. An EMCY
/// 0x8130 (the drive lost the master's heartbeat and reacted per 0x6007) lowers that node's
/// goal to quick stop at once, before its new statusword arrives.
///
/// Each cycle(): drain received frames, supervise (boot and SDO timeouts, heartbeat consumer,
/// one TPDO1 per drive per SYNC, following error), send the master's own heartbeat when due
/// (0x700 + master_node_id, every master_heartbeat_time), RPDO1 to every operational node,
/// then SYNC (last in the batch). The drives consume the master's heartbeat (0x1016, written
/// at start-up): a master that stops cycling makes them quick-stop on their own. A cycle()
/// coming so late that they may have (more than drive_heartbeat_consumer_time -
/// master_heartbeat_time - control_period after the previous one) reports kMasterStalled and
/// lowers every goal to quick stop: its last statuswords are stale, and enabling on them would
/// re-enable a quick-stopped drive (CiA 402 T16) before its new state is seen.
/// A silent drive, EMCY, fault or bus-off is therefore reported by the next cycle(), i.e. within
/// one control period. Malformed or unexpected frames are counted and dropped; they never change a setpoint or
/// feedback.
///
/// Example (stepped, in-process; see tests/integration):
///   Cia402Master master(*channel, clock, MasterConfig::with_nodes({1, 2, 3, 4}));
///   master.start();
///   master.enable();
///   for (...) { master.set_target_positions(r); master.cycle(); sim.run_for(5ms); ... }
///   for (const MasterEvent& e : master.take_events()) if (e.requires_safe_stop())
///   master.quick_stop();

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "drivers/can/can_channel.h"
#include "drivers/can/canopen_frames.h"
#include "runtime/clock/clock.h"
#include "drivers/can/master_config.h"
#include "drivers/can/master_event.h"
#include "drivers/can/sdo_client.h"

namespace anguilla::can {

/// Where the master is with one node's start-up.
enum class NodePhase {
  kIdle,  ///< start() not called
  kAwaitBootUp,
  kConfiguring,  ///< start-up SDO writes in progress
  kStarting,     ///< NMT start sent, waiting for it to be operational
  kOperational,  ///< NMT operational, PDOs flowing
  kFailed,       ///< start-up failed (see events); start() again to retry
};
const char* to_string(NodePhase p);

/// Latest feedback of one joint (TPDO1 / TPDO2), in joint units.
struct JointFeedback {
  double position = 0.0;            ///< position actual [rad]
  double velocity = 0.0;            ///< velocity actual [rad/s]
  double commanded_position = 0.0;  ///< the target sent with the last SYNC [rad]
  std::uint16_t statusword = 0;
  std::optional<cia402::PowerState> power_state;
  std::optional<canopen::NmtState> nmt_state;  ///< from the last heartbeat
  NodePhase phase = NodePhase::kIdle;
  bool has_position = false;  ///< at least one TPDO1 received since start()
  bool heartbeat_lost = false;
  int missed_syncs = 0;  ///< consecutive SYNCs without TPDO1
  Nanoseconds last_feedback_time{0};
};

struct MasterCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_rejected = 0;    ///< malformed or out of protocol (e.g. stray SDO)
  std::uint64_t frames_unexpected = 0;  ///< COB-IDs the master does not consume
  std::uint64_t syncs_sent = 0;
  std::uint64_t send_failures = 0;
  std::uint64_t events_dropped = 0;  ///< events not taken before the queue filled up
};

class Cia402Master {
 public:
  /// `channel` and `clock` must outlive the master. Throws std::invalid_argument if the
  /// configuration is invalid (see MasterConfig::validate).
  Cia402Master(CanChannel& channel, const Clock& clock, MasterConfig config);
  ~Cia402Master();
  Cia402Master(const Cia402Master&) = delete;
  Cia402Master& operator=(const Cia402Master&) = delete;

  void start();
  /// Sends an NMT command to `node` (0 = every node), e.g. stop or enter pre-operational. A
  /// node taken out of operational by it is reported (kUnexpectedNmtState) by its heartbeat:
  /// the master only commands NMT states itself during start().
  void send_nmt(canopen::NmtCommand command, int node = 0);
  /// Queues an expedited SDO transfer to joint `joint`'s drive, run once the node is
  /// configured (requests made during start-up run as part of it), one at a time with the
  /// configured timeout. Reported as kSdoCompleted (read value in sdo_value), kSdoAborted
  /// (abort code) or kSdoTimedOut. Throws std::invalid_argument for a bad joint or size.
  ///   master.request_sdo(2, SdoTransfer::upload({0x603F, 0}));   // drive 3's error code
  void request_sdo(std::size_t joint, const SdoTransfer& transfer);
  void enable();
  void disable();
  void quick_stop();
  void fault_reset();
  /// Joint setpoints [rad], one per drive; throws std::invalid_argument for a wrong count or
  /// a non-finite value (naming joint and value). Values outside the limits are clamped.
  void set_target_positions(std::span<const double> radians);

  /// One control period: see the file comment.
  void cycle();
  /// Drains the frames received so far (cycle() does this first).
  void process_received();
  /// Receives until every operational node has answered the last SYNC, or `timeout`
  /// elapses (returns false then). With a stepped clock this only drains.
  bool wait_for_feedback(Nanoseconds timeout);

  /// All drives NMT operational, operation enabled, and answering every SYNC.
  bool all_operation_enabled() const;
  /// All nodes NMT operational (PDOs flowing), whatever their power state.
  bool all_operational() const;
  std::size_t joint_count() const { return joints_.size(); }
  const JointFeedback& joint(std::size_t k) const { return joints_.at(k); }
  const MasterConfig& config() const { return config_; }
  const MasterCounters& counters() const { return counters_; }
  /// Time the last SYNC was sent and the delay from it to the last TPDO1 answering it
  /// (nullopt until every operational node answered), for latency figures.
  Nanoseconds last_sync_time() const { return last_sync_time_; }
  std::optional<Nanoseconds> last_feedback_latency() const;
  bool bus_off() const { return bus_off_; }

  /// Events since the last call, oldest first.
  std::vector<MasterEvent> take_events();

 private:
  struct Node;
  void handle(const CanFrame& f);
  void handle_heartbeat(Node& n, const CanFrame& f);
  void handle_tpdo1(Node& n, const CanFrame& f);
  void handle_sdo(Node& n, const CanFrame& f);
  void supervise(Nanoseconds now);
  void check_stall(Nanoseconds now);
  void advance_startup(Node& n, Nanoseconds now);
  void send_setpoints(std::vector<CanFrame>& out);
  void send(const CanFrame& f);
  void send_all(std::span<const CanFrame> frames);
  void emit(MasterEvent e);
  void reject(const std::string& why);
  MasterEvent event(MasterEvent::Kind kind, const Node& n, std::string message) const;

  CanChannel& channel_;
  const Clock& clock_;
  MasterConfig config_;
  std::vector<JointFeedback> joints_;
  std::vector<Node> nodes_;
  std::vector<double> targets_;
  std::vector<MasterEvent> events_;
  std::vector<CanFrame> tx_frames_;  ///< cycle()'s batch, kept to reuse its capacity
  MasterCounters counters_;
  void set_goal(cia402::PowerGoal goal);
  bool fault_reset_requested_ = false;
  bool started_ = false;
  bool bus_off_ = false;
  Nanoseconds last_sync_time_{0};
  Nanoseconds next_master_heartbeat_{0};
  std::optional<Nanoseconds> last_cycle_time_;  ///< cleared by start()
};

}  // namespace anguilla::can
