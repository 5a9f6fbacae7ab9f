#pragma once
/// \file
/// CanChannel: the one interface through which the CANopen master and the simulated drives
/// send and receive classic CAN frames. Implementations: SocketCanChannel (a CAN_RAW socket on
/// can0, vcan0, ...) and the endpoints of the in-process VirtualCanBus.
///
/// Semantics every implementation keeps:
/// - send() queues one frame for transmission; it never blocks. It returns false if the
///   frame could not be queued (transmit buffer full, interface down, bus-off); the reason
///   is kept in last_error().
/// - receive(timeout) returns the next frame that passes the receive filters, or nothing
///   once `timeout` has elapsed; timeout = 0 polls. Frames sent by this channel itself are
///   not received (as on CAN_RAW without CAN_RAW_RECV_OWN_MSGS).
/// - Error frames (CanFrame::is_error) are always delivered, whatever the filters, so that
///   bus-off, error-passive and controller problems reach the caller.
///
/// Example:
///   channel.set_filters({{0x180, 0x780}});          // every TPDO1 (0x181..0x1FF)
///   channel.send(CanFrame::make(0x080, {}));        // SYNC
///   while (auto f = channel.receive(1ms)) handle(*f);

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "drivers/can/can_frame.h"

namespace anguilla::can {

/// Accepts frames with (frame.id & mask) == (id & mask), like struct can_filter. Applies to
/// standard and extended data frames alike; an empty filter list accepts every frame.
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool matches(const CanFrame& frame) const { return (frame.id & mask) == (id & mask); }
};

class CanChannel {
 public:
  virtual ~CanChannel() = default;
  /// Queues `frame` for transmission (validated first: invalid frames are refused).
  virtual bool send(const CanFrame& frame) = 0;
  /// Queues several frames in order (one system call on SocketCAN: sendmmsg). Returns how
  /// many were queued; it stops at the first frame that cannot be, whose reason is then in
  /// last_error().
  virtual std::size_t send_batch(std::span<const CanFrame> frames) {
    std::size_t n = 0;
    while (n < frames.size() && send(frames[n])) ++n;
    return n;
  }
  /// Next accepted frame within `timeout` (0 = poll), timestamped on reception.
  virtual std::optional<CanFrame> receive(Nanoseconds timeout) = 0;
  /// Replaces the receive filters (empty = accept all).
  virtual void set_filters(const std::vector<CanFilter>& filters) = 0;
  /// Interface or endpoint name, for messages.
  virtual std::string name() const = 0;
  /// Why the last send() failed ("" if it did not).
  virtual std::string last_error() const = 0;
};

}  // namespace anguilla::can
