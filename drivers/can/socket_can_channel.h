#pragma once
/// \file
/// SocketCanChannel: a Linux CAN_RAW socket bound to one interface (can0, vcan0, ...).
///
/// - Error frames are enabled (CAN_RAW_ERR_FILTER = every class), so bus-off, error-passive
///   and controller problems arrive as CanFrame::is_error frames (decode_bus_error).
/// - The socket is non-blocking; receive(timeout) waits with ppoll(2). Frames are read in
///   batches (recvmmsg, up to 32) and send_batch() writes with one sendmmsg, so a control
///   cycle costs few system calls (they are expensive under user-mode Linux: ~70 us each).
/// - Reception timestamps come from the kernel (SO_TIMESTAMPNS, CLOCK_REALTIME) and are
///   converted to CLOCK_MONOTONIC (SteadyClock) by the realtime-monotonic offset, re-read
///   every 256 batches, so they compare with SteadyClock::now() on the same host (an NTP
///   step of the realtime clock shows until the next re-read).
/// - Send errors are classified (socket_send_error.h): a full transmit queue (ENOBUFS) keeps
///   the unsent frames and sends them, in order, before the next batch (so a SYNC stays behind
///   its RPDOs); they count as sent. Only more than kMaxCarryOver frames waiting, or a fatal
///   error (ENETDOWN, ENXIO, ...), makes send_batch() return fewer than it was given.
/// - The receive buffer is raised to kReceiveBufferBytes (4 MB; net.core.rmem_max caps it
///   without CAP_NET_ADMIN) so that a process descheduled for a while loses no frames; frames
///   the kernel still dropped because the socket's receive queue was full are counted
///   (SO_RXQ_OVFL) in rx_dropped().
/// Every socket option the channel relies on is checked: a failure throws naming it and errno.
///
/// Example:
///   SocketCanChannel channel("vcan0");   // throws std::runtime_error naming the interface
///   channel.send(CanFrame::make(0x000, {0x01, 0x00}));   // NMT start all nodes

#include <cstdint>
#include <span>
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
  std::size_t send_batch(std::span<const CanFrame> frames) override;
  std::optional<CanFrame> receive(Nanoseconds timeout) override;
  /// Installs CAN_RAW_FILTER (error frames stay enabled independently of the filters).
  void set_filters(const std::vector<CanFilter>& filters) override;
  std::string name() const override { return interface_; }
  /// Why the last send() or receive() failed ("" if they did not).
  std::string last_error() const override { return last_error_; }

  /// File descriptor, for callers that multiplex several channels with poll(2).
  int fd() const { return fd_; }
  /// Frames the kernel dropped on reception (receive queue full) since the socket was opened.
  std::uint32_t rx_dropped() const { return rx_dropped_; }
  /// Frames waiting for room in the transmit queue (see the file comment).
  std::size_t tx_carried_over() const { return tx_pending_.size(); }
  static constexpr std::size_t kMaxCarryOver = 64;
  static constexpr int kReceiveBufferBytes = 4 << 20;

 private:
  bool read_batch();  ///< recvmmsg into rx_; false if nothing was pending
  /// sendmmsg of valid frames; returns how many left, sets *err to errno if not all did.
  std::size_t write_frames(std::span<const CanFrame> frames, int* err);
  void set_option(int level, int name, const void* value, std::size_t size, const char* what);
  void refresh_clock_offset();

  std::string interface_;
  int fd_ = -1;
  std::string last_error_;
  std::vector<CanFrame> rx_;  ///< frames read but not yet returned
  std::size_t rx_next_ = 0;
  std::int64_t realtime_minus_monotonic_ns_ = 0;
  bool clock_offset_known_ = false;
  unsigned batches_since_offset_ = 0;
  bool read_failed_ = false;          ///< the last read failed for another reason than "no frame"
  std::vector<CanFrame> tx_pending_;  ///< carried over: the transmit queue was full
  std::uint32_t rx_dropped_ = 0;
};

}  // namespace anguilla::can
