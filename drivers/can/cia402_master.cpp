#include "drivers/can/cia402_master.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/canopen_frames.h"

namespace anguilla::can {

namespace co = canopen;
using cia402::PowerState;
using K = MasterEvent::Kind;

namespace {
constexpr std::size_t kMaxQueuedEvents = 4096;
}

const char* to_string(NodePhase p) {
  switch (p) {
    case NodePhase::kIdle: return "idle";
    case NodePhase::kAwaitBootUp: return "awaiting boot-up";
    case NodePhase::kConfiguring: return "configuring";
    case NodePhase::kStarting: return "starting";
    case NodePhase::kOperational: return "operational";
    case NodePhase::kFailed: return "failed";
  }
  return "unknown";
}

struct Cia402Master::Node {
  std::size_t joint;
  int id;
  SdoClient sdo;
  Nanoseconds deadline{0};        ///< boot-up deadline while awaiting it
  bool heartbeat_monitored = false;
  Nanoseconds last_heartbeat{0};
  bool answered_sync = true;      ///< TPDO1 received since the last SYNC
  Nanoseconds latency{0};         ///< SYNC -> TPDO1 of the last answered SYNC
  bool following_error = false;
  std::uint16_t last_controlword = 0;
};

Cia402Master::Cia402Master(CanChannel& channel, const Clock& clock, MasterConfig config)
    : channel_(channel), clock_(clock), config_(std::move(config)) {
  config_.validate();
  for (std::size_t k = 0; k < config_.drives.size(); ++k) {
    nodes_.push_back(Node{k, config_.drives[k].node_id, SdoClient(config_.drives[k].node_id, config_.sdo_timeout)});
    joints_.emplace_back();
  }
  targets_.assign(nodes_.size(), 0.0);
}

Cia402Master::~Cia402Master() = default;

MasterEvent Cia402Master::event(K kind, const Node& n, std::string message) const {
  MasterEvent e;
  e.kind = kind;
  e.time = clock_.now();
  e.node = n.id;
  e.joint = static_cast<int>(n.joint);
  e.message = fmt::format("node {} (joint {}): {}", n.id, n.joint, message);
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
  goal_ = cia402::PowerGoal::kDisabled;
  const Nanoseconds now = clock_.now();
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

void Cia402Master::send_nmt(co::NmtCommand command, int node) { send(co::encode_nmt(command, node)); }

void Cia402Master::enable() {
  goal_ = cia402::PowerGoal::kOperationEnabled;
}
void Cia402Master::disable() { goal_ = cia402::PowerGoal::kDisabled; }
void Cia402Master::quick_stop() { goal_ = cia402::PowerGoal::kQuickStop; }
void Cia402Master::fault_reset() { fault_reset_requested_ = true; }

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

void Cia402Master::handle(const CanFrame& f) {
  ++counters_.frames_received;
  if (f.is_error) {
    const CanBusError err = decode_bus_error(f);
    if (err.bus_off) bus_off_ = true;
    if (err.restarted) bus_off_ = false;
    MasterEvent e;
    e.kind = K::kBusError;
    e.time = clock_.now();
    e.bus_error = err;
    e.message = fmt::format("{}: {}", channel_.name(), err.to_string());
    emit(std::move(e));
    return;
  }
  if (f.is_extended || f.is_remote) {
    ++counters_.frames_unexpected;
    return;
  }
  const co::CobIdParts parts = co::split_cob_id(f.id);
  auto it = std::find_if(nodes_.begin(), nodes_.end(), [&](const Node& n) { return n.id == parts.node; });
  if (parts.node == 0 || it == nodes_.end()) {
    ++counters_.frames_unexpected;  // NMT/SYNC of another master, or a node we do not own
    return;
  }
  Node& n = *it;
  std::string why;
  switch (parts.function) {
    case co::cob::kHeartbeat: handle_heartbeat(n, f); return;
    case co::cob::kTpdo1: handle_tpdo1(n, f); return;
    case co::cob::kTpdo2:
      if (auto v = co::decode_velocity_pdo(f, n.id, &why)) {
        joints_[n.joint].velocity = config_.drives[n.joint].scaling.to_radians_per_second(v->velocity_actual);
      } else {
        reject(why);
      }
      return;
    case co::cob::kEmcy:
      if (auto em = co::decode_emcy(f, &why)) {
        MasterEvent e = event(K::kEmergency, n, fmt::format("EMCY 0x{:04X} ({}), error register 0x{:02X}",
                                                           em->error_code, co::describe_emcy_code(em->error_code),
                                                           em->error_register));
        e.emergency = *em;
        emit(std::move(e));
      } else {
        reject(why);
      }
      return;
    case co::cob::kSdoTx: handle_sdo(n, f); return;
    default:
      ++counters_.frames_unexpected;  // e.g. our own RPDOs echoed by another master
      return;
  }
}

void Cia402Master::handle_heartbeat(Node& n, const CanFrame& f) {
  std::string why;
  const auto hb = co::decode_heartbeat(f, &why);
  if (!hb) return reject(why);
  JointFeedback& j = joints_[n.joint];
  const Nanoseconds now = clock_.now();
  j.nmt_state = hb->state;
  if (hb->state == co::NmtState::kBootUp) {
    emit(event(K::kBootUp, n, "boot-up"));
    if (j.phase == NodePhase::kAwaitBootUp || j.phase == NodePhase::kConfiguring) {
      // (A reboot during configuration restarts it.)
      n.sdo.clear();
      j.phase = NodePhase::kConfiguring;
      for (const StartupWrite& w : startup_writes(config_, static_cast<int>(n.joint)))
        n.sdo.enqueue(SdoTransfer::download(w.address, w.value, w.size));
      n.sdo.enqueue(SdoTransfer::upload({0x6061, 0x00}));  // modes of operation display
    } else if (j.phase != NodePhase::kIdle) {
      // Rebooted behind our back: it lost its configuration.
      n.heartbeat_monitored = false;
      n.sdo.clear();
      emit(event(K::kUnexpectedNmtState, n, fmt::format("rebooted while {}", to_string(j.phase))));
      j.phase = NodePhase::kFailed;
    }
    return;
  }
  n.last_heartbeat = now;
  if (j.heartbeat_lost) {
    j.heartbeat_lost = false;
    emit(event(K::kHeartbeatResumed, n, "heartbeat resumed"));
  }
  if (j.phase == NodePhase::kStarting && hb->state == co::NmtState::kOperational) {
    j.phase = NodePhase::kOperational;
    emit(event(K::kNodeOperational, n, "NMT operational"));
  } else if (j.phase == NodePhase::kOperational && hb->state != co::NmtState::kOperational) {
    emit(event(K::kUnexpectedNmtState, n, fmt::format("heartbeat reports {}, expected operational",
                                                      co::to_string(hb->state))));
  }
}

void Cia402Master::handle_tpdo1(Node& n, const CanFrame& f) {
  std::string why;
  const auto pdo = co::decode_status_pdo(f, n.id, &why);
  if (!pdo) return reject(why);
  JointFeedback& j = joints_[n.joint];
  if (j.phase != NodePhase::kOperational && j.phase != NodePhase::kStarting) {
    return reject(fmt::format("node {}: TPDO1 while {}", n.id, to_string(j.phase)));
  }
  if (j.phase == NodePhase::kStarting) {
    j.phase = NodePhase::kOperational;
    emit(event(K::kNodeOperational, n, "first TPDO1"));
  }
  const auto state = cia402::decode_statusword(pdo->statusword);
  if (!state) return reject(fmt::format("node {}: statusword 0x{:04X} is no CiA 402 state", n.id, pdo->statusword));
  j.position = config_.drives[n.joint].scaling.to_radians(pdo->position_actual);
  j.statusword = pdo->statusword;
  j.has_position = true;
  j.last_feedback_time = f.timestamp;
  if (j.power_state != state) {
    MasterEvent e = event(K::kPowerStateChanged, n, fmt::format("power state {}", cia402::to_string(*state)));
    e.power_state = *state;
    emit(std::move(e));
    if (*state == PowerState::kFault || *state == PowerState::kFaultReactionActive) {
      MasterEvent fe = event(K::kDriveFault, n, fmt::format("drive {}", cia402::to_string(*state)));
      fe.power_state = *state;
      emit(std::move(fe));
    }
    j.power_state = state;
  }
  if (!n.answered_sync) {
    n.answered_sync = true;
    n.latency = f.timestamp - last_sync_time_;
    if (j.missed_syncs > 0) emit(event(K::kFeedbackResumed, n, fmt::format("feedback resumed after {} SYNCs", j.missed_syncs)));
    j.missed_syncs = 0;
  }
}

void Cia402Master::handle_sdo(Node& n, const CanFrame& f) {
  std::string why;
  const auto r = n.sdo.on_response(f, &why);
  if (!r) return reject(why);
  JointFeedback& j = joints_[n.joint];
  if (r->status == SdoResult::Status::kAborted) {
    MasterEvent e = event(K::kSdoAborted, n, fmt::format("SDO {} of {} aborted: 0x{:08X} ({})",
                                                         r->transfer.is_download ? "write" : "read",
                                                         r->transfer.address.to_string(), r->abort_code,
                                                         co::describe_sdo_abort(r->abort_code)));
    e.address = r->transfer.address;
    e.sdo_abort_code = r->abort_code;
    emit(std::move(e));
    if (j.phase == NodePhase::kConfiguring) {
      n.sdo.clear();
      j.phase = NodePhase::kFailed;
      emit(event(K::kStartupFailed, n, fmt::format("configuration of {} refused", r->transfer.address.to_string())));
    }
    return;
  }
  if (!r->transfer.is_download && r->transfer.address.index == 0x6061 && r->value != 8 &&
      j.phase == NodePhase::kConfiguring) {
    n.sdo.clear();
    j.phase = NodePhase::kFailed;
    emit(event(K::kStartupFailed, n, fmt::format("mode of operation display is {}, expected 8 (CSP)", r->value)));
  }
}

void Cia402Master::advance_startup(Node& n, Nanoseconds now) {
  JointFeedback& j = joints_[n.joint];
  if (j.phase == NodePhase::kAwaitBootUp && now >= n.deadline) {
    j.phase = NodePhase::kFailed;
    emit(event(K::kStartupFailed, n, fmt::format("no boot-up within {} ms", config_.boot_timeout.count() / 1'000'000)));
    return;
  }
  if (j.phase != NodePhase::kConfiguring) return;
  if (auto r = n.sdo.check_timeout(now)) {
    send(n.sdo.timeout_abort_frame());
    MasterEvent e = event(K::kSdoTimedOut, n, fmt::format("SDO {} of {} timed out after {} ms",
                                                          r->transfer.is_download ? "write" : "read",
                                                          r->transfer.address.to_string(),
                                                          config_.sdo_timeout.count() / 1'000'000));
    e.address = r->transfer.address;
    e.sdo_abort_code = r->abort_code;
    emit(std::move(e));
    n.sdo.clear();
    j.phase = NodePhase::kFailed;
    emit(event(K::kStartupFailed, n, "configuration timed out"));
    return;
  }
  if (auto f = n.sdo.next_request(now)) {
    send(*f);
    return;
  }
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
    if (n.heartbeat_monitored && !j.heartbeat_lost && now - n.last_heartbeat > config_.heartbeat_timeout) {
      j.heartbeat_lost = true;
      emit(event(K::kHeartbeatLost, n, fmt::format("no heartbeat for {} ms (timeout {} ms)",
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
      emit(event(K::kFollowingError, n, fmt::format("commanded {:.4f} rad, actual {:.4f} rad, limit {} rad",
                                                    j.commanded_position, j.position, config_.following_error_limit)));
    n.following_error = over;
  }
}

void Cia402Master::send_setpoints(std::vector<CanFrame>& out) {
  const double max_step = config_.max_joint_velocity * std::chrono::duration<double>(config_.control_period).count();
  for (Node& n : nodes_) {
    JointFeedback& j = joints_[n.joint];
    if (j.phase != NodePhase::kOperational || !j.has_position) continue;
    const PowerState state = j.power_state.value_or(PowerState::kNotReadyToSwitchOn);
    const std::uint16_t cw = cia402::next_controlword(state, goal_, fault_reset_requested_, n.last_controlword);
    // Hold the target at the actual position until the drive follows it, then slew.
    if (state != PowerState::kOperationEnabled) {
      j.commanded_position = j.position;
    } else {
      j.commanded_position += std::clamp(targets_[n.joint] - j.commanded_position, -max_step, max_step);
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
  supervise(now);
  // RPDOs first, then SYNC (the drives take the targets at the SYNC), in one batch.
  std::vector<CanFrame> frames;
  frames.reserve(nodes_.size() + 1);
  send_setpoints(frames);
  frames.push_back(co::encode_sync());
  // A fault reset request stands until no drive is in fault any more.
  fault_reset_requested_ = fault_reset_requested_ &&
      std::any_of(joints_.begin(), joints_.end(), [](const JointFeedback& j) {
        return j.power_state == PowerState::kFault || j.power_state == PowerState::kFaultReactionActive;
      });
  for (Node& n : nodes_) n.answered_sync = joints_[n.joint].phase != NodePhase::kOperational;
  last_sync_time_ = clock_.now();
  send_all(frames);
  ++counters_.syncs_sent;
}

bool Cia402Master::all_operational() const {
  return std::all_of(joints_.begin(), joints_.end(), [](const JointFeedback& j) { return j.phase == NodePhase::kOperational; });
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
