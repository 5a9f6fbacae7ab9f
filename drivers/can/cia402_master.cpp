#include "drivers/can/cia402_master.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/canopen_frames.h"
#include "drivers/can/cia402_master_node.h"

namespace anguilla::can {

namespace co = canopen;
using cia402::PowerState;
using K = MasterEvent::Kind;

namespace {
constexpr std::size_t kMaxQueuedEvents = 4096;
}

const char* to_string(NodePhase p) {
  switch (p) {
    case NodePhase::kIdle:
      return "idle";
    case NodePhase::kAwaitBootUp:
      return "awaiting boot-up";
    case NodePhase::kConfiguring:
      return "configuring";
    case NodePhase::kStarting:
      return "starting";
    case NodePhase::kOperational:
      return "operational";
    case NodePhase::kFailed:
      return "failed";
  }
  return "unknown";
}

Cia402Master::Cia402Master(CanChannel& channel, const Clock& clock, MasterConfig config)
    : channel_(channel), clock_(clock), config_(std::move(config)) {
  config_.validate();
  for (std::size_t k = 0; k < config_.drives.size(); ++k) {
    nodes_.push_back(Node{k, config_.drives[k].node_id,
                          SdoClient(config_.drives[k].node_id, config_.sdo_timeout)});
    joints_.emplace_back();
  }
  targets_.assign(nodes_.size(), 0.0);
  tx_frames_.reserve(nodes_.size() + 2);  // heartbeat, one RPDO1 per node, SYNC
}

Cia402Master::~Cia402Master() = default;

MasterEvent Cia402Master::event(K kind, const Node& n, std::string message) const {
  MasterEvent e;
  e.kind = kind;
  e.time = clock_.now();
  e.node = n.id;
  e.joint = static_cast<int>(n.joint);
  e.message =
      fmt::format("node {} (joint {}): {}", n.id, n.joint + 1, message);  // 1-based, as users count
  return e;
}

void Cia402Master::emit(MasterEvent e) {
  if (events_.size() >= kMaxQueuedEvents) {
    ++counters_.events_dropped;
    return;
  }
  events_.push_back(std::move(e));
}

void Cia402Master::reject(const std::string& why) {
  ++counters_.frames_rejected;
  MasterEvent e;
  e.kind = K::kFrameRejected;
  e.time = clock_.now();
  e.message = why;
  emit(std::move(e));
}

std::vector<MasterEvent> Cia402Master::take_events() {
  std::vector<MasterEvent> out;
  out.swap(events_);
  return out;
}

void Cia402Master::send(const CanFrame& f) { send_all(std::span(&f, 1)); }

void Cia402Master::send_all(std::span<const CanFrame> frames) {
  const std::size_t sent = channel_.send_batch(frames);
  if (sent == frames.size()) return;
  counters_.send_failures += frames.size() - sent;
  MasterEvent e;
  e.kind = K::kSendFailed;
  e.time = clock_.now();
  e.message = fmt::format("{}: cannot send {} ({} frames not sent): {}", channel_.name(),
                          frames[sent].to_string(), frames.size() - sent, channel_.last_error());
  emit(std::move(e));
}

void Cia402Master::start() {
  process_received();  // frames from before the start (e.g. power-on boot-ups) are stale
  started_ = true;
  bus_off_ = false;
  set_goal(cia402::PowerGoal::kDisabled);
  const Nanoseconds now = clock_.now();
  next_master_heartbeat_ = now;  // first one with the next cycle
  last_cycle_time_.reset();
  for (Node& n : nodes_) {
    n.sdo.clear();
    n.heartbeat_monitored = false;
    n.answered_sync = true;
    n.following_error = false;
    n.deadline = now + config_.boot_timeout;
    JointFeedback& j = joints_[n.joint];
    j = JointFeedback{};
    j.phase = NodePhase::kAwaitBootUp;
    send(co::encode_nmt(co::NmtCommand::kResetCommunication, n.id));
  }
}

void Cia402Master::request_sdo(std::size_t joint, const SdoTransfer& transfer) {
  if (joint >= nodes_.size())
    throw std::invalid_argument(
        fmt::format("request_sdo: joint {} of {} joints", joint, nodes_.size()));
  if (transfer.is_download && transfer.size != 1 && transfer.size != 2 && transfer.size != 4)
    throw std::invalid_argument(fmt::format("request_sdo: {} byte write of {}, must be 1, 2 or 4",
                                            transfer.size, transfer.address.to_string()));
  nodes_[joint].sdo.enqueue(transfer);
}

void Cia402Master::send_nmt(co::NmtCommand command, int node) {
  send(co::encode_nmt(command, node));
}

void Cia402Master::set_goal(cia402::PowerGoal goal) {
  for (Node& n : nodes_) n.goal = goal;
}
void Cia402Master::enable() { set_goal(cia402::PowerGoal::kOperationEnabled); }
void Cia402Master::disable() { set_goal(cia402::PowerGoal::kDisabled); }
void Cia402Master::quick_stop() { set_goal(cia402::PowerGoal::kQuickStop); }
void Cia402Master::fault_reset() {
  fault_reset_requested_ = true;
  set_goal(cia402::PowerGoal::kDisabled);  // a reset drive stays off until enable()
}

void Cia402Master::set_target_positions(std::span<const double> radians) {
  if (radians.size() != targets_.size())
    throw std::invalid_argument(fmt::format("set_target_positions: {} values for {} joints",
                                            radians.size(), targets_.size()));
  for (std::size_t k = 0; k < radians.size(); ++k) {
    if (!std::isfinite(radians[k]))
      throw std::invalid_argument(
          fmt::format("set_target_positions: joint {} target {} is not finite", k, radians[k]));
    const DriveConfig& d = config_.drives[k];
    targets_[k] = std::clamp(radians[k], d.min_position_rad, d.max_position_rad);
  }
}

void Cia402Master::process_received() {
  while (auto f = channel_.receive(Nanoseconds{0})) handle(*f);
}

bool Cia402Master::wait_for_feedback(Nanoseconds timeout) {
  const Nanoseconds deadline = clock_.now() + timeout;
  auto done = [this] {
    return std::all_of(nodes_.begin(), nodes_.end(), [this](const Node& n) {
      return joints_[n.joint].phase != NodePhase::kOperational || n.answered_sync;
    });
  };
  process_received();
  while (!done()) {
    if (clock_.is_stepped()) return false;
    const Nanoseconds left = deadline - clock_.now();
    if (left <= Nanoseconds{0}) return false;
    if (auto f = channel_.receive(left)) handle(*f);
  }
  return true;
}

void Cia402Master::advance_startup(Node& n, Nanoseconds now) {
  JointFeedback& j = joints_[n.joint];
  if (j.phase == NodePhase::kAwaitBootUp && now >= n.deadline) {
    j.phase = NodePhase::kFailed;
    emit(event(K::kStartupFailed, n,
               fmt::format("no boot-up within {} ms", config_.boot_timeout.count() / 1'000'000)));
    return;
  }
  const bool configuring = j.phase == NodePhase::kConfiguring;
  if (!configuring && j.phase != NodePhase::kStarting && j.phase != NodePhase::kOperational) return;
  if (auto r = n.sdo.check_timeout(now)) {
    send(n.sdo.timeout_abort_frame());
    MasterEvent e =
        event(K::kSdoTimedOut, n,
              fmt::format(
                  "SDO {} of {} timed out after {} ms", r->transfer.is_download ? "write" : "read",
                  r->transfer.address.to_string(), config_.sdo_timeout.count() / 1'000'000));
    e.address = r->transfer.address;
    e.sdo_abort_code = r->abort_code;
    emit(std::move(e));
    if (!configuring) return;
    n.sdo.clear();
    j.phase = NodePhase::kFailed;
    emit(event(K::kStartupFailed, n, "configuration timed out"));
    return;
  }
  if (auto f = n.sdo.next_request(now)) {
    send(*f);
    return;
  }
  if (!configuring) return;
  if (n.sdo.idle()) {
    j.phase = NodePhase::kStarting;
    n.heartbeat_monitored = true;  // 0x1017 is written now
    n.last_heartbeat = now;
    send(co::encode_nmt(co::NmtCommand::kStart, n.id));
    emit(event(K::kConfigured, n, "configured, NMT start sent"));
  }
}

void Cia402Master::supervise(Nanoseconds now) {
  for (Node& n : nodes_) {
    JointFeedback& j = joints_[n.joint];
    advance_startup(n, now);
    if (n.heartbeat_monitored && !j.heartbeat_lost &&
        now - n.last_heartbeat > config_.heartbeat_timeout) {
      j.heartbeat_lost = true;
      emit(event(K::kHeartbeatLost, n,
                 fmt::format("no heartbeat for {} ms (timeout {} ms)",
                             (now - n.last_heartbeat).count() / 1'000'000,
                             config_.heartbeat_timeout.count() / 1'000'000)));
    }
    if (j.phase == NodePhase::kOperational && !n.answered_sync) {
      if (++j.missed_syncs == 1)
        emit(event(K::kFeedbackMissing, n, "no TPDO1 answered the last SYNC"));
    }
    const bool enabled = j.power_state == PowerState::kOperationEnabled;
    const bool over = enabled && config_.following_error_limit > 0.0 &&
                      std::abs(j.commanded_position - j.position) > config_.following_error_limit;
    if (over && !n.following_error)
      emit(event(K::kFollowingError, n,
                 fmt::format("commanded {:.4f} rad, actual {:.4f} rad, limit {} rad",
                             j.commanded_position, j.position, config_.following_error_limit)));
    n.following_error = over;
  }
}

void Cia402Master::check_stall(Nanoseconds now) {
  // The last master heartbeat went out at most master_heartbeat_time before the last cycle.
  const Nanoseconds limit = config_.drive_heartbeat_consumer_time - config_.master_heartbeat_time -
                            config_.control_period;
  const std::optional<Nanoseconds> previous = last_cycle_time_;
  last_cycle_time_ = now;
  if (!previous || now - *previous <= limit) return;
  for (Node& n : nodes_)
    if (n.goal == cia402::PowerGoal::kOperationEnabled) n.goal = cia402::PowerGoal::kQuickStop;
  MasterEvent e;
  e.kind = K::kMasterStalled;
  e.time = now;
  e.message = fmt::format(
      "no cycle() for {} ms (the drives quick-stop after {} ms without the master's heartbeat); "
      "goals lowered to quick stop until enable()",
      (now - *previous).count() / 1'000'000,
      config_.drive_heartbeat_consumer_time.count() / 1'000'000);
  emit(std::move(e));
}

void Cia402Master::send_setpoints(std::vector<CanFrame>& out) {
  const double max_step =
      config_.max_joint_velocity * std::chrono::duration<double>(config_.control_period).count();
  for (Node& n : nodes_) {
    JointFeedback& j = joints_[n.joint];
    if (j.phase != NodePhase::kOperational || !j.has_position) continue;
    const PowerState state = j.power_state.value_or(PowerState::kNotReadyToSwitchOn);
    const std::uint16_t cw =
        cia402::next_controlword(state, n.goal, fault_reset_requested_, n.last_controlword);
    // Hold the target at the actual position until the drive follows it, then slew.
    if (state != PowerState::kOperationEnabled) {
      j.commanded_position = j.position;
    } else {
      j.commanded_position +=
          std::clamp(targets_[n.joint] - j.commanded_position, -max_step, max_step);
    }
    const DriveConfig& d = config_.drives[n.joint];
    j.commanded_position = std::clamp(j.commanded_position, d.min_position_rad, d.max_position_rad);
    out.push_back(co::encode_control_pdo(n.id, {cw, d.scaling.to_counts(j.commanded_position)}));
    n.last_controlword = cw;
  }
}

void Cia402Master::cycle() {
  process_received();
  if (!started_) return;
  const Nanoseconds now = clock_.now();
  check_stall(now);
  supervise(now);
  // RPDOs first, then SYNC (the drives take the targets at the SYNC), in one batch.
  std::vector<CanFrame>& frames = tx_frames_;  // reused: no allocation per cycle
  frames.clear();
  if (now >= next_master_heartbeat_) {
    frames.push_back(co::encode_heartbeat(config_.master_node_id, co::NmtState::kOperational));
    next_master_heartbeat_ += config_.master_heartbeat_time;
    if (next_master_heartbeat_ <= now) next_master_heartbeat_ = now + config_.master_heartbeat_time;
  }
  send_setpoints(frames);
  frames.push_back(co::encode_sync());
  // A fault reset request stands until no drive is in fault any more.
  fault_reset_requested_ = fault_reset_requested_ &&
                           std::any_of(joints_.begin(), joints_.end(), [](const JointFeedback& j) {
                             return j.power_state == PowerState::kFault ||
                                    j.power_state == PowerState::kFaultReactionActive;
                           });
  for (Node& n : nodes_) n.answered_sync = joints_[n.joint].phase != NodePhase::kOperational;
  last_sync_time_ = clock_.now();
  send_all(frames);
  ++counters_.syncs_sent;
}

bool Cia402Master::all_operational() const {
  return std::all_of(joints_.begin(), joints_.end(),
                     [](const JointFeedback& j) { return j.phase == NodePhase::kOperational; });
}

bool Cia402Master::all_operation_enabled() const {
  return std::all_of(joints_.begin(), joints_.end(), [](const JointFeedback& j) {
    return j.phase == NodePhase::kOperational && j.power_state == PowerState::kOperationEnabled &&
           j.missed_syncs == 0 && !j.heartbeat_lost;
  });
}

std::optional<Nanoseconds> Cia402Master::last_feedback_latency() const {
  Nanoseconds worst{0};
  bool any = false;
  for (const Node& n : nodes_) {
    if (joints_[n.joint].phase != NodePhase::kOperational) continue;
    if (!n.answered_sync) return std::nullopt;
    worst = std::max(worst, n.latency);
    any = true;
  }
  if (!any) return std::nullopt;
  return worst;
}

}  // namespace anguilla::can
