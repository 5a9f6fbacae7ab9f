#pragma once
/// \file
/// SdoClient: expedited SDO transfers to one node, one at a time, with a timeout per
/// transfer (CiA 301 client). Transport-free: the owner sends the frames it returns and
/// feeds it the frames received on 0x580 + node.
///
/// Example:
///   SdoClient sdo(node, 100ms);
///   sdo.enqueue(SdoTransfer::download({0x6060, 0}, 8, 1));
///   if (auto f = sdo.next_request(now)) channel.send(*f);
///   ... on a frame from 0x580 + node: if (auto r = sdo.on_response(frame, &why)) use(*r);
///   ... every cycle: if (auto r = sdo.check_timeout(now)) { channel.send(abort); use(*r); }

#include <deque>
#include <optional>
#include <string>

#include "drivers/can/can_frame.h"
#include "drivers/can/sdo_frames.h"

namespace anguilla::can {

struct SdoTransfer {
  bool is_download = true;
  canopen::OdAddress address;
  std::uint32_t value = 0;  ///< download only
  int size = 4;             ///< download only: 1, 2 or 4 bytes

  static SdoTransfer download(canopen::OdAddress a, std::uint32_t value, int size) {
    return {true, a, value, size};
  }
  static SdoTransfer upload(canopen::OdAddress a) { return {false, a, 0, 4}; }
};

struct SdoResult {
  enum class Status { kDone, kAborted, kTimedOut } status = Status::kDone;
  SdoTransfer transfer;
  std::uint32_t value = 0;       ///< upload: the value read
  std::uint32_t abort_code = 0;  ///< aborted: the server's code; timed out: 0x05040000
};

class SdoClient {
 public:
  /// Throws std::invalid_argument for an invalid node id or a non-positive timeout.
  SdoClient(int node, Nanoseconds timeout);

  void enqueue(const SdoTransfer& t);
  /// The request frame to send now if no transfer is in flight and one is queued.
  std::optional<CanFrame> next_request(Nanoseconds now);
  /// Feeds a frame received on 0x580 + node. Returns the finished transfer's result, or
  /// nullopt if the frame is rejected (malformed, no transfer in flight, a data response for
  /// another object, a response of the wrong kind); *why then says which. An abort ends the
  /// transfer in flight whatever object it names (some servers send 0000:00).
  std::optional<SdoResult> on_response(const CanFrame& f, std::string* why = nullptr);
  /// If the transfer in flight has timed out at `now`: its result (kTimedOut); the caller
  /// should send abort_frame() to the server.
  std::optional<SdoResult> check_timeout(Nanoseconds now);
  /// The abort the client sends after a timeout (CiA 301: abort code 0x05040000).
  CanFrame timeout_abort_frame() const;

  bool busy() const { return in_flight_.has_value(); }
  bool idle() const { return !in_flight_ && queue_.empty(); }
  /// Drops the transfer in flight and the queue (e.g. after the node rebooted).
  void clear();

 private:
  int node_;
  Nanoseconds timeout_;
  std::deque<SdoTransfer> queue_;
  std::optional<SdoTransfer> in_flight_;
  canopen::OdAddress last_address_;
  Nanoseconds deadline_{0};
};

}  // namespace anguilla::can
