#pragma once
/// \file
/// SocketCanChannel: a Linux CAN_RAW socket bound to one interface (can0, vcan0, ...).
///
/// - Error frames are enabled (CAN_RAW_ERR_FILTER = every class), so bus-off, error-passive
///   and controller problems arrive as CanFrame::is_error frames (decode_bus_error).
/// - The socket is non-blocking; receive(timeout) waits with poll(2).
/// - Reception timestamps come from the kernel (SO_TIMESTAMPNS, CLOCK_REALTIME) and are
///   converted to CLOCK_MONOTONIC (SteadyClock) by the realtime-monotonic offset read at
///   reception, so they compare with SteadyClock::now() on the same host.
///
/// Example:
///   SocketCanChannel channel("vcan0");   // throws std::runtime_error naming the interface
///   channel.send(CanFrame::make(0x000, {0x01, 0x00}));   // NMT start all nodes

#include <string>
#include <vector>

#include "drivers/can/can_channel.h"

namespace anguilla::can {

class SocketCanChannel final : public CanChannel {
 public:
  /// Opens and binds the socket. Throws std::runtime_error with the interface name and the
  /// system error if the interface does not exist or CAN is not available in the kernel.
  explicit SocketCanChannel(const std::string& interface_name);
  ~SocketCanChannel() override;
  SocketCanChannel(const SocketCanChannel&) = delete;
  SocketCanChannel& operator=(const SocketCanChannel&) = delete;

  bool send(const CanFrame& frame) override;
  std::optional<CanFrame> receive(Nanoseconds timeout) override;
  /// Installs CAN_RAW_FILTER (error frames stay enabled independently of the filters).
  void set_filters(const std::vector<CanFilter>& filters) override;
  std::string name() const override { return interface_; }
  std::string last_error() const override { return last_error_; }

  /// File descriptor, for callers that multiplex several channels with poll(2).
  int fd() const { return fd_; }

 private:
  std::string interface_;
  int fd_ = -1;
  std::string last_error_;
};

}  // namespace anguilla::can
