#include "drivers/sim/simulated_drive.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "drivers/can/object_dictionary.h"
#include "drivers/can/sdo_frames.h"

namespace anguilla::sim {

namespace co = can::canopen;
namespace od = can::canopen::od;
using can::CanFrame;
using can::Nanoseconds;
using can::cia402::PowerState;

namespace {
constexpr Nanoseconds kFollowingErrorTimeout{20'000'000};  // 0x6066 equivalent, fixed
constexpr double kDefaultFollowingErrorWindow = 0.35;      // [rad]
}  // namespace

SimulatedDrive::SimulatedDrive(int node, const ServoParameters& servo,
                               const can::JointScaling& scaling, const EncoderModel& encoder,
                               std::uint64_t seed, double initial_position)
    : node_(node),
      servo_params_(servo),
      servo_(servo, initial_position),
      scaling_(scaling),
      encoder_(encoder),
      rng_(seed),
      od_(node),
      target_(initial_position) {
  co::check_node_id(node);
  scaling_.validate();
  pending_target_ = initial_position;
  od_.set(od::kFollowingErrorWindow, 0,
          static_cast<std::uint32_t>(
              std::abs(scaling_.to_counts_per_second(kDefaultFollowingErrorWindow))));
  update_objects();
}

void SimulatedDrive::transmit(CanFrame f, std::vector<CanFrame>& out) {
  if (bus_off_) return;
  if (corrupt_frames_ > 0) {
    --corrupt_frames_;
    f.dlc = f.dlc > 0 ? static_cast<std::uint8_t>(f.dlc - 1) : 1;
  }
  out.push_back(f);
}

void SimulatedDrive::power_on(Nanoseconds now, std::vector<CanFrame>& out) {
  powered_ = true;
  nmt_ = co::NmtState::kPreOperational;
  power_ = PowerState::kSwitchOnDisabled;
  od_.reset_communication();
  heartbeat_consumer_active_ = false;
  next_heartbeat_ = now;
  transmit(co::encode_heartbeat(node_, co::NmtState::kBootUp), out);
}

void SimulatedDrive::on_frame(const CanFrame& f, Nanoseconds now, std::vector<CanFrame>& out) {
  if (!powered_ || bus_off_ || f.is_error) return;
  ++counters_.frames_received;
  if (f.is_extended || f.is_remote) return;
  const std::uint32_t own = static_cast<std::uint32_t>(node_);
  if (f.id == co::cob::kNmt) return handle_nmt(f, now, out);
  if (f.id == co::cob::kSync) {
    if (!co::is_sync(f)) {
      ++counters_.frames_rejected;
      return;
    }
    if (nmt_ == co::NmtState::kOperational) handle_sync(now, out);
    return;
  }
  if (f.id == co::cob::kSdoRx + own) {
    if (nmt_ != co::NmtState::kStopped) handle_sdo(f, out);
    return;
  }
  const std::uint32_t consumer = od_.get(od::kHeartbeatConsumer, od::kFirstConsumer);
  const auto producer = static_cast<std::uint32_t>((consumer >> 16) & 0x7F);
  if ((consumer & 0xFFFF) != 0 && producer != 0 && f.id == co::cob::kHeartbeat + producer) {
    if (f.dlc == 1) {  // a heartbeat of the producer we watch (its state does not matter)
      heartbeat_consumer_active_ = true;
      last_consumed_heartbeat_ = now;
    } else {
      ++counters_.frames_rejected;
    }
    return;
  }
  if (f.id == co::cob::kRpdo1 + own) {
    if (nmt_ == co::NmtState::kOperational && od_.pdo_enabled(od::kRpdo1Communication)) {
      handle_rpdo(f);
    } else {
      ++counters_.frames_rejected;
    }
  }
  // Everything else (other nodes' objects) is not for this drive.
}

void SimulatedDrive::handle_nmt(const CanFrame& f, Nanoseconds now, std::vector<CanFrame>& out) {
  const auto req = co::decode_nmt(f);
  if (!req) {
    ++counters_.frames_rejected;
    return;
  }
  if (req->node != 0 && req->node != node_) return;
  switch (req->command) {
    case co::NmtCommand::kStart:
      nmt_ = co::NmtState::kOperational;
      break;
    case co::NmtCommand::kStop:
      nmt_ = co::NmtState::kStopped;
      break;
    case co::NmtCommand::kEnterPreOperational:
      nmt_ = co::NmtState::kPreOperational;
      break;
    case co::NmtCommand::kResetNode:
      power_ = PowerState::kSwitchOnDisabled;
      target_ = pending_target_ = segment_start_ = servo_.position();
      target_velocity_ = 0.0;
      [[fallthrough]];
    case co::NmtCommand::kResetCommunication:
      power_on(now, out);
      break;
  }
  if (nmt_ != co::NmtState::kOperational && power_ == PowerState::kOperationEnabled) {
    // Leaving operational with the power stage on: stop where we are (communication loss).
    apply(can::cia402::Command::kQuickStop);
  }
}

void SimulatedDrive::handle_sdo(const CanFrame& f, std::vector<CanFrame>& out) {
  ++counters_.sdo_requests;
  std::uint32_t abort_code = 0;
  const auto req = co::decode_sdo_request(f, node_, &abort_code);
  const co::OdAddress a{co::get_u16(&f.data[1]), f.data[3]};
  if (!req) {
    ++counters_.frames_rejected;
    if (abort_code != 0 && f.dlc == 8)
      transmit(co::encode_sdo_server_abort(node_, a, abort_code), out);
    return;
  }
  if (req->kind == co::SdoRequest::Kind::kAbort) return;  // client gave up; nothing in flight
  if (silent_sdo_) return;
  if (refuse_sdo_) {
    transmit(co::encode_sdo_server_abort(node_, a, co::sdo_abort::kCannotStoreDeviceState), out);
    return;
  }
  if (req->kind == co::SdoRequest::Kind::kUpload) {
    update_objects();
    std::uint32_t value = 0;
    int size = 0;
    const std::uint32_t code = od_.read(a, &value, &size);
    transmit(code ? co::encode_sdo_server_abort(node_, a, code)
                  : co::encode_sdo_upload_data(node_, a, value, size),
             out);
    return;
  }
  std::uint32_t code = od_.pdo_write_abort_code(a, req->value);
  if (code == 0) code = od_.write(a, req->value, req->size);
  if (code == 0 && a.index == od::kControlword)
    apply_controlword(static_cast<std::uint16_t>(req->value));
  if (code == 0 && a.index == od::kModesOfOperation)
    od_.set(od::kModesOfOperationDisplay, 0, req->value);
  if (code == 0 && a.index == od::kHeartbeatProducer) next_heartbeat_ = Nanoseconds{0};
  if (code == 0 && a.index == od::kHeartbeatConsumer)
    heartbeat_consumer_active_ = false;  // wait for the first
  transmit(
      code ? co::encode_sdo_server_abort(node_, a, code) : co::encode_sdo_download_done(node_, a),
      out);
}

void SimulatedDrive::handle_rpdo(const CanFrame& f) {
  const auto pdo = co::decode_control_pdo(f, node_);
  if (!pdo) {
    ++counters_.frames_rejected;  // wrong length: neither controlword nor target is used
    return;
  }
  apply_controlword(pdo->controlword);
  if (power_ == PowerState::kOperationEnabled) {
    const auto lo =
        static_cast<std::int32_t>(od_.get(od::kSoftwarePositionLimit, od::kPositionLimitMin));
    const auto hi =
        static_cast<std::int32_t>(od_.get(od::kSoftwarePositionLimit, od::kPositionLimitMax));
    const std::int32_t counts =
        std::clamp(pdo->target_position, std::min(lo, hi), std::max(lo, hi));
    pending_target_ = scaling_.to_radians(counts);
    od_.set(od::kTargetPosition, 0, static_cast<std::uint32_t>(counts));
  }
}

void SimulatedDrive::apply_controlword(std::uint16_t cw) {
  const auto cmd = can::cia402::decode_controlword(cw, last_controlword_);
  last_controlword_ = cw;
  od_.set(od::kControlword, 0, cw);
  if (cmd) apply(*cmd);
}

void SimulatedDrive::apply(can::cia402::Command command) {
  const PowerState before = power_;
  power_ = can::cia402::apply_command(power_, command);
  if (power_ == PowerState::kOperationEnabled && before != PowerState::kOperationEnabled) {
    target_ = pending_target_ = segment_start_ = servo_.position();  // enable without a jump
    target_velocity_ = 0.0;
  }
  if (before == PowerState::kOperationEnabled && power_ != PowerState::kOperationEnabled) {
    target_ = pending_target_ = segment_start_ =
        servo_.position();  // quick stop / disable: hold here
    target_velocity_ = 0.0;
  }
  if (before == PowerState::kFault && power_ != PowerState::kFault) {
    od_.set(od::kErrorRegister, 0, 0);
    od_.set(od::kErrorCode, 0, 0);
  }
}

void SimulatedDrive::handle_sync(Nanoseconds now, std::vector<CanFrame>& out) {
  ++counters_.syncs;
  if (power_ == PowerState::kOperationEnabled) {
    // Linear interpolation from the previous target to the new one over one period.
    segment_start_ = target_;
    segment_start_time_ = now;
    target_velocity_ = (pending_target_ - target_) / interpolation_period();
    target_ = pending_target_;
  }
  update_objects();
  co::StatusPdo status{static_cast<std::uint16_t>(od_.get(od::kStatusword)),
                       reported_position_counts()};
  if (od_.pdo_enabled(od::kTpdo1Communication)) transmit(co::encode_status_pdo(node_, status), out);
  if (od_.pdo_enabled(od::kTpdo2Communication))
    transmit(co::encode_velocity_pdo(node_, {scaling_.to_counts_per_second(servo_.velocity())}),
             out);
}

std::int32_t SimulatedDrive::reported_position_counts() {
  double q = servo_.position();
  if (encoder_.noise_std > 0.0)
    q += std::normal_distribution<double>(0.0, encoder_.noise_std)(rng_);
  if (encoder_.resolution > 0.0) q = std::round(q / encoder_.resolution) * encoder_.resolution;
  return scaling_.to_counts(q);
}

double SimulatedDrive::interpolation_period() const {
  const double mantissa =
      static_cast<std::uint8_t>(od_.get(od::kInterpolationTimePeriod, od::kInterpolationMantissa));
  const double exponent =
      static_cast<std::int8_t>(od_.get(od::kInterpolationTimePeriod, od::kInterpolationExponent));
  // mantissa x 10^exponent without pow() (it ran every servo period): powers of ten up to
  // 10^22 are exact doubles, so this is the correctly rounded value.
  double ten_power = 1.0;
  for (int k = 0; k < std::abs(static_cast<int>(exponent)); ++k) ten_power *= 10.0;
  return exponent >= 0 ? mantissa * ten_power : mantissa / ten_power;
}

void SimulatedDrive::update_objects() {
  std::uint16_t sw = can::cia402::encode_statusword(power_) | can::cia402::statusword::kRemote;
  if (power_ == PowerState::kOperationEnabled) sw |= can::cia402::statusword::kFollowsCommand;
  if (std::abs(target_ - servo_.position()) < 1e-3) sw |= can::cia402::statusword::kTargetReached;
  if (following_error_since_.count() >= 0) sw |= can::cia402::statusword::kFollowingError;
  od_.set(od::kStatusword, 0, sw);
  od_.set(od::kPositionActual, 0,
          static_cast<std::uint32_t>(scaling_.to_counts(servo_.position())));
  od_.set(od::kVelocityActual, 0,
          static_cast<std::uint32_t>(scaling_.to_counts_per_second(servo_.velocity())));
}

void SimulatedDrive::enter_fault(std::uint16_t code, std::vector<CanFrame>& out) {
  power_ = PowerState::kFault;
  target_ = pending_target_ = segment_start_ = servo_.position();
  target_velocity_ = 0.0;
  od_.set(od::kErrorCode, 0, code);
  od_.set(od::kErrorRegister, 0, od::kGenericErrorBit);
  co::Emergency e;
  e.node = node_;
  e.error_code = code;
  e.error_register = 0x01;
  transmit(co::encode_emcy(e), out);
}

void SimulatedDrive::inject_emergency(std::uint16_t code, bool fault, std::vector<CanFrame>& out) {
  if (fault) return enter_fault(code, out);
  co::Emergency e;
  e.node = node_;
  e.error_code = code;
  e.error_register = static_cast<std::uint8_t>(od_.get(od::kErrorRegister));
  transmit(co::encode_emcy(e), out);
}

void SimulatedDrive::on_master_heartbeat_lost(std::vector<CanFrame>& out) {
  heartbeat_consumer_active_ = false;  // one reaction per loss
  constexpr std::uint8_t kCommunicationError = 0x10;
  const auto option = static_cast<std::int16_t>(od_.get(od::kAbortConnectionOption));
  if (option == co::kAbortConnectionFault) return enter_fault(co::emcy_code::kHeartbeatError, out);
  if (option == co::kAbortConnectionDisableVoltage) apply(can::cia402::Command::kDisableVoltage);
  if (option == co::kAbortConnectionQuickStop) apply(can::cia402::Command::kQuickStop);
  od_.set(od::kErrorRegister, 0,
          od_.get(od::kErrorRegister) | od::kGenericErrorBit | kCommunicationError);
  co::Emergency e;
  e.node = node_;
  e.error_code = co::emcy_code::kHeartbeatError;
  e.error_register = static_cast<std::uint8_t>(od_.get(od::kErrorRegister));
  transmit(co::encode_emcy(e), out);
}

void SimulatedDrive::step(Nanoseconds now, double dt, std::vector<CanFrame>& out) {
  if (!powered_) return;
  const std::uint32_t consumer_ms = od_.get(od::kHeartbeatConsumer, od::kFirstConsumer) & 0xFFFF;
  if (heartbeat_consumer_active_ && consumer_ms > 0 &&
      now - last_consumed_heartbeat_ > Nanoseconds{std::int64_t{consumer_ms} * 1'000'000})
    on_master_heartbeat_lost(out);
  const bool following = power_ == PowerState::kOperationEnabled;
  const double since_sync = std::chrono::duration<double>(now - segment_start_time_).count() + dt;
  const double period = interpolation_period();
  if (following && since_sync < period) {
    const double reference = segment_start_ + (target_ - segment_start_) * since_sync / period;
    servo_.step(dt, reference, target_velocity_);
  } else {
    servo_.step(dt, target_, 0.0);
  }
  // Following error monitoring (0x6065 window, fixed 20 ms timeout).
  const double window = std::abs(scaling_.to_radians_per_second(
      static_cast<std::int32_t>(od_.get(od::kFollowingErrorWindow))));
  if (following && std::abs(target_ - servo_.position()) > window) {
    if (following_error_since_.count() < 0) following_error_since_ = now;
    if (now - following_error_since_ >= kFollowingErrorTimeout) {
      following_error_since_ = Nanoseconds{-1};
      enter_fault(co::emcy_code::kFollowingError, out);
    }
  } else {
    following_error_since_ = Nanoseconds{-1};
  }
  const auto hb_ms = od_.get(od::kHeartbeatProducer);
  if (hb_ms > 0 && now >= next_heartbeat_) {
    next_heartbeat_ = now + Nanoseconds{std::int64_t{hb_ms} * 1'000'000};
    if (!drop_heartbeat_) transmit(co::encode_heartbeat(node_, nmt_), out);
  }
}

}  // namespace anguilla::sim
