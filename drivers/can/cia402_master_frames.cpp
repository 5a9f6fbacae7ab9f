// Cia402Master: dispatch and decoding of received frames (boot-up/heartbeat, TPDOs, EMCY,
// SDO responses, error frames). Malformed or out-of-protocol frames are counted and dropped.
#include <algorithm>

#include <fmt/format.h>

#include "drivers/can/canopen_frames.h"
#include "drivers/can/cia402_master.h"
#include "drivers/can/cia402_master_node.h"
#include "drivers/can/object_dictionary.h"

namespace anguilla::can {

namespace co = canopen;
namespace od = canopen::od;
using cia402::PowerState;
using K = MasterEvent::Kind;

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
  auto it =
      std::find_if(nodes_.begin(), nodes_.end(), [&](const Node& n) { return n.id == parts.node; });
  if (parts.node == 0 || it == nodes_.end()) {
    ++counters_.frames_unexpected;  // NMT/SYNC of another master, or a node we do not own
    return;
  }
  Node& n = *it;
  std::string why;
  switch (parts.function) {
    case co::cob::kHeartbeat:
      handle_heartbeat(n, f);
      return;
    case co::cob::kTpdo1:
      handle_tpdo1(n, f);
      return;
    case co::cob::kTpdo2:
      if (auto v = co::decode_velocity_pdo(f, n.id, &why)) {
        joints_[n.joint].velocity =
            config_.drives[n.joint].scaling.to_radians_per_second(v->velocity_actual);
      } else {
        reject(why);
      }
      return;
    case co::cob::kEmcy:
      if (auto em = co::decode_emcy(f, &why)) {
        MasterEvent e =
            event(K::kEmergency, n,
                  fmt::format("EMCY 0x{:04X} ({}), error register 0x{:02X}", em->error_code,
                              co::describe_emcy_code(em->error_code), em->error_register));
        e.emergency = *em;
        emit(std::move(e));
        if (em->error_code == co::emcy_code::kHeartbeatError &&
            n.goal == cia402::PowerGoal::kOperationEnabled) {
          // The drive lost our heartbeat and reacted (0x6007): it is leaving operation enabled.
          // Enabling it on its last statusword would undo that (T16) before we see it.
          n.goal = cia402::PowerGoal::kQuickStop;
        }
      } else {
        reject(why);
      }
      return;
    case co::cob::kSdoTx:
      handle_sdo(n, f);
      return;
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
      n.sdo.enqueue(SdoTransfer::upload({od::kModesOfOperationDisplay, 0}));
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
    emit(
        event(K::kUnexpectedNmtState, n,
              fmt::format("heartbeat reports {}, expected operational", co::to_string(hb->state))));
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
  if (!state)
    return reject(
        fmt::format("node {}: statusword 0x{:04X} is no CiA 402 state", n.id, pdo->statusword));
  j.position = config_.drives[n.joint].scaling.to_radians(pdo->position_actual);
  j.statusword = pdo->statusword;
  j.has_position = true;
  j.last_feedback_time = f.timestamp;
  if (j.power_state != state) {
    MasterEvent e =
        event(K::kPowerStateChanged, n, fmt::format("power state {}", cia402::to_string(*state)));
    e.power_state = *state;
    emit(std::move(e));
    const bool faulted = *state == PowerState::kFault || *state == PowerState::kFaultReactionActive;
    if (faulted) {
      MasterEvent fe = event(K::kDriveFault, n, fmt::format("drive {}", cia402::to_string(*state)));
      fe.power_state = *state;
      emit(std::move(fe));
    }
    if (j.power_state == PowerState::kOperationEnabled &&
        n.goal == cia402::PowerGoal::kOperationEnabled) {
      // Left operation enabled on its own: never drive it back up without a new enable().
      n.goal = faulted ? cia402::PowerGoal::kDisabled : cia402::PowerGoal::kQuickStop;
      if (!faulted) {
        MasterEvent le = event(K::kLeftOperationEnabled, n,
                               fmt::format("drive left operation enabled for {} (statusword "
                                           "0x{:04X}) without being told to; holding it stopped",
                                           cia402::to_string(*state), pdo->statusword));
        le.power_state = *state;
        emit(std::move(le));
      }
    }
    j.power_state = state;
  }
  if (!n.answered_sync) {
    n.answered_sync = true;
    n.latency = f.timestamp - last_sync_time_;
    if (j.missed_syncs > 0)
      emit(event(K::kFeedbackResumed, n,
                 fmt::format("feedback resumed after {} SYNCs", j.missed_syncs)));
    j.missed_syncs = 0;
  }
}

void Cia402Master::handle_sdo(Node& n, const CanFrame& f) {
  std::string why;
  const auto r = n.sdo.on_response(f, &why);
  if (!r) return reject(why);
  JointFeedback& j = joints_[n.joint];
  if (r->status == SdoResult::Status::kAborted) {
    MasterEvent e = event(
        K::kSdoAborted, n,
        fmt::format("SDO {} of {} aborted: 0x{:08X} ({})",
                    r->transfer.is_download ? "write" : "read", r->transfer.address.to_string(),
                    r->abort_code, co::describe_sdo_abort(r->abort_code)));
    e.address = r->transfer.address;
    e.sdo_abort_code = r->abort_code;
    emit(std::move(e));
    if (j.phase == NodePhase::kConfiguring) {
      n.sdo.clear();
      j.phase = NodePhase::kFailed;
      emit(event(K::kStartupFailed, n,
                 fmt::format("configuration of {} refused", r->transfer.address.to_string())));
    }
    return;
  }
  if (j.phase != NodePhase::kConfiguring) {
    MasterEvent e =
        event(K::kSdoCompleted, n,
              fmt::format("SDO {} of {} done{}", r->transfer.is_download ? "write" : "read",
                          r->transfer.address.to_string(),
                          r->transfer.is_download ? "" : fmt::format(": {}", r->value)));
    e.address = r->transfer.address;
    e.sdo_value = r->value;
    emit(std::move(e));
    return;
  }
  if (!r->transfer.is_download && r->transfer.address.index == od::kModesOfOperationDisplay &&
      r->value != static_cast<std::uint8_t>(od::kModeCyclicSynchronousPosition)) {
    n.sdo.clear();
    j.phase = NodePhase::kFailed;
    emit(event(K::kStartupFailed, n,
               fmt::format("mode of operation display is {}, expected 8 (CSP)", r->value)));
  }
}

}  // namespace anguilla::can
