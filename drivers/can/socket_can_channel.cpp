#include "drivers/can/socket_can_channel.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/can_bus_error.h"
#include "drivers/can/socket_send_error.h"
#include "runtime/clock/clock.h"

namespace anguilla::can {

static_assert(can_error_class::kBusOff == CAN_ERR_BUSOFF, "error class encoding is SocketCAN's");
static_assert(can_error_class::kController == CAN_ERR_CRTL, "error class encoding is SocketCAN's");
static_assert(can_error_controller::kRxPassive == CAN_ERR_CRTL_RX_PASSIVE, "SocketCAN encoding");

namespace {

std::int64_t to_ns(const timespec& ts) {
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

SocketCanChannel::SocketCanChannel(const std::string& interface_name) : interface_(interface_name) {
  if (interface_name.empty() || interface_name.size() >= IFNAMSIZ)
    throw std::runtime_error(fmt::format("SocketCAN: invalid interface name '{}'", interface_name));
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0)
    throw std::runtime_error(fmt::format(
        "SocketCAN: socket(PF_CAN, CAN_RAW) for '{}' failed: {} (is CAN supported by this "
        "kernel?)",
        interface_name, std::strerror(errno)));
  const unsigned index = if_nametoindex(interface_name.c_str());
  if (index == 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error(
        fmt::format("SocketCAN: no interface '{}': {}", interface_name, std::strerror(err)));
  }
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  set_option(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask), "CAN_RAW_ERR_FILTER");
  const int on = 1;
  set_option(SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on), "SO_TIMESTAMPNS");
  set_option(SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on), "SO_RXQ_OVFL");
  // A process the scheduler leaves waiting (a loaded host, user-mode Linux: a quarter of a
  // second, say) must not lose frames: the default receive buffer (net.core.rmem_default,
  // ~212 KB) holds some 280 CAN frames, a fraction of a second of a 200 Hz conversation with
  // four drives. 4 MB holds seconds of it: SO_RCVBUFFORCE where permitted (CAP_NET_ADMIN),
  // else SO_RCVBUF, which the kernel caps at net.core.rmem_max.
  const int receive_buffer = kReceiveBufferBytes;
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &receive_buffer, sizeof(receive_buffer)) != 0)
    set_option(SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof(receive_buffer), "SO_RCVBUF");
  refresh_clock_offset();
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(index);
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error(
        fmt::format("SocketCAN: bind to '{}' failed: {}", interface_name, std::strerror(err)));
  }
}

void SocketCanChannel::set_option(int level, int name, const void* value, std::size_t size,
                                  const char* what) {
  if (::setsockopt(fd_, level, name, value, static_cast<socklen_t>(size)) == 0) return;
  const int err = errno;
  ::close(fd_);
  fd_ = -1;
  throw std::runtime_error(fmt::format("SocketCAN: {}: setsockopt({}) failed: {}", interface_, what,
                                       std::strerror(err)));
}

SocketCanChannel::~SocketCanChannel() {
  if (fd_ >= 0) ::close(fd_);
}

namespace {

bool to_raw(const CanFrame& frame, can_frame& raw, std::string& error) {
  try {
    frame.validate();
  } catch (const std::invalid_argument& e) {
    error = e.what();
    return false;
  }
  raw = can_frame{};
  raw.can_id = frame.id;
  if (frame.is_extended) raw.can_id |= CAN_EFF_FLAG;
  if (frame.is_remote) raw.can_id |= CAN_RTR_FLAG;
  if (frame.is_error) raw.can_id |= CAN_ERR_FLAG;
  raw.len = frame.dlc;
  std::memcpy(raw.data, frame.data.data(), 8);
  return true;
}

constexpr unsigned kBatch = 32;

}  // namespace

bool SocketCanChannel::send(const CanFrame& frame) { return send_batch(std::span(&frame, 1)) == 1; }

std::size_t SocketCanChannel::write_frames(std::span<const CanFrame> frames, int* err) {
  std::size_t done = 0;
  *err = 0;
  while (done < frames.size()) {
    can_frame raw[kBatch];
    iovec iov[kBatch];
    mmsghdr msgs[kBatch];
    unsigned n = 0;
    for (; n < kBatch && done + n < frames.size(); ++n) {
      to_raw(frames[done + n], raw[n], last_error_);  // validated by send_batch()
      iov[n] = {&raw[n], sizeof(can_frame)};
      msgs[n] = mmsghdr{};
      msgs[n].msg_hdr.msg_iov = &iov[n];
      msgs[n].msg_hdr.msg_iovlen = 1;
    }
    const int sent = ::sendmmsg(fd_, msgs, n, 0);
    if (sent < 0) {
      *err = errno;
      return done;
    }
    done += static_cast<std::size_t>(sent);
    if (static_cast<unsigned>(sent) < n) {
      *err = ENOBUFS;  // the queue filled part-way
      return done;
    }
  }
  return done;
}

std::size_t SocketCanChannel::send_batch(std::span<const CanFrame> frames) {
  // Invalid frames end the batch before anything of it is sent or carried over.
  std::size_t valid = 0;
  for (; valid < frames.size(); ++valid) {
    can_frame raw{};
    if (!to_raw(frames[valid], raw, last_error_)) break;
  }
  const bool invalid = valid < frames.size();
  const std::string invalid_error = invalid ? last_error_ : "";
  // Carried-over frames first, so the order on the bus is the order given.
  tx_pending_.insert(tx_pending_.end(), frames.begin(), frames.begin() + valid);
  int err = 0;
  const std::size_t written = write_frames(tx_pending_, &err);
  tx_pending_.erase(tx_pending_.begin(), tx_pending_.begin() + written);
  if (err != 0 && classify_send_errno(err) == SendErrorKind::kFatal) {
    // Nothing waiting survives an interface that is down or gone.
    const std::size_t lost = std::min(tx_pending_.size(), valid);
    last_error_ = fmt::format("{}: write failed: {} ({} frames not sent)", interface_,
                              std::strerror(err), tx_pending_.size());
    tx_pending_.clear();
    return valid - lost;
  }
  if (tx_pending_.size() > kMaxCarryOver) {
    const std::size_t excess = tx_pending_.size() - kMaxCarryOver;
    const std::size_t refused = std::min(excess, valid);
    last_error_ = fmt::format(
        "{}: transmit queue full: {} frames waiting (limit {}), no frame leaves the controller",
        interface_, tx_pending_.size(), kMaxCarryOver);
    tx_pending_.resize(tx_pending_.size() - refused);  // drop the newest: they were not accepted
    return valid - refused;
  }
  if (invalid) {
    last_error_ = invalid_error;
    return valid;
  }
  last_error_.clear();
  return valid;
}

void SocketCanChannel::refresh_clock_offset() {
  // The kernel stamps frames on CLOCK_REALTIME; CanFrame::timestamp is CLOCK_MONOTONIC. The
  // offset comes from a realtime read bracketed by two monotonic reads: a process descheduled
  // between the reads (a starved user-mode Linux: a second, say) would otherwise shift every
  // stamp by that long, and 1 s old-looking heartbeats trip the drives' watch. The tightest of
  // a few brackets is kept; one already known is kept unless a tighter one is found.
  std::int64_t best_bracket = -1;
  std::int64_t best_offset = 0;
  for (int attempt = 0; attempt < 4; ++attempt) {
    timespec before{}, real{}, after{};
    clock_gettime(CLOCK_MONOTONIC, &before);
    clock_gettime(CLOCK_REALTIME, &real);
    clock_gettime(CLOCK_MONOTONIC, &after);
    const std::int64_t bracket = to_ns(after) - to_ns(before);
    if (best_bracket < 0 || bracket < best_bracket) {
      best_bracket = bracket;
      best_offset = to_ns(real) - (to_ns(before) + bracket / 2);
    }
    if (bracket < 1'000'000) break;  // within 1 ms: good enough, stop reading clocks
  }
  // A bracket over 10 ms says this process was descheduled in every attempt: keep the last
  // good offset (if any) rather than one that may be off by the gap.
  if (best_bracket < 10'000'000 || !clock_offset_known_) {
    realtime_minus_monotonic_ns_ = best_offset;
    clock_offset_known_ = true;
  }
  batches_since_offset_ = 0;
}

bool SocketCanChannel::read_batch() {
  can_frame raw[kBatch];
  iovec iov[kBatch];
  alignas(cmsghdr) char control[kBatch]
                               [CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  mmsghdr msgs[kBatch];
  for (unsigned i = 0; i < kBatch; ++i) {
    iov[i] = {&raw[i], sizeof(can_frame)};
    msgs[i] = mmsghdr{};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
    msgs[i].msg_hdr.msg_control = control[i];
    msgs[i].msg_hdr.msg_controllen = sizeof(control[i]);
  }
  const int n = ::recvmmsg(fd_, msgs, kBatch, MSG_DONTWAIT, nullptr);
  if (n <= 0) {
    read_failed_ = n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR;
    if (read_failed_)
      last_error_ = fmt::format("{}: read failed: {}", interface_, std::strerror(errno));
    return false;
  }
  read_failed_ = false;
  if (batches_since_offset_++ % 256 == 0) refresh_clock_offset();
  rx_.clear();
  rx_next_ = 0;
  const std::int64_t received = SteadyClock().now().count();  // one clock read per batch
  for (int i = 0; i < n; ++i) {
    if (msgs[i].msg_len != sizeof(can_frame)) continue;  // not a classic frame (FD is off)
    const can_frame& r = raw[i];
    CanFrame f;
    f.is_error = r.can_id & CAN_ERR_FLAG;
    f.is_extended = r.can_id & CAN_EFF_FLAG;
    f.is_remote = r.can_id & CAN_RTR_FLAG;
    f.id = r.can_id & (f.is_error ? CAN_ERR_MASK : f.is_extended ? CAN_EFF_MASK : CAN_SFF_MASK);
    f.dlc = r.len > 8 ? 8 : r.len;
    std::memcpy(f.data.data(), r.data, 8);
    std::int64_t stamp = -1;
    msghdr& h = msgs[i].msg_hdr;
    for (cmsghdr* c = CMSG_FIRSTHDR(&h); c != nullptr; c = CMSG_NXTHDR(&h, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
        std::uint32_t dropped = 0;  // cumulative count of the socket
        std::memcpy(&dropped, CMSG_DATA(c), sizeof(dropped));
        rx_dropped_ = dropped;
      }
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
        timespec kernel{};
        std::memcpy(&kernel, CMSG_DATA(c), sizeof(kernel));
        stamp = to_ns(kernel) - realtime_minus_monotonic_ns_;
      }
    }
    // No kernel stamp, or one past the present (a stale offset): the reception time.
    if (stamp < 0 || stamp > received) stamp = received;
    f.timestamp = Nanoseconds{stamp};
    rx_.push_back(f);
  }
  return !rx_.empty();
}

std::optional<CanFrame> SocketCanChannel::receive(Nanoseconds timeout) {
  std::int64_t deadline = -1;
  while (true) {
    if (rx_next_ < rx_.size()) return rx_[rx_next_++];
    if (read_batch()) continue;
    if (read_failed_ || timeout.count() <= 0) return std::nullopt;  // e.g. interface down
    const std::int64_t now = SteadyClock().now().count();
    if (deadline < 0) deadline = now + timeout.count();
    const std::int64_t left = deadline - now;
    if (left <= 0) return std::nullopt;
    pollfd p{fd_, POLLIN, 0};
    timespec wait{static_cast<time_t>(left / 1'000'000'000),
                  static_cast<long>(left % 1'000'000'000)};
    if (::ppoll(&p, 1, &wait, nullptr) == 0) return std::nullopt;  // timed out
  }
}

void SocketCanChannel::set_filters(const std::vector<CanFilter>& filters) {
  std::vector<can_filter> raw;
  for (const CanFilter& f : filters) raw.push_back({f.id, f.mask});
  if (raw.empty()) raw.push_back({0, 0});  // an empty list would drop everything: accept all
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, raw.data(),
                   static_cast<socklen_t>(raw.size() * sizeof(can_filter))) < 0)
    throw std::runtime_error(fmt::format("{}: setsockopt(CAN_RAW_FILTER, {} filters) failed: {}",
                                         interface_, raw.size(), std::strerror(errno)));
}

}  // namespace anguilla::can
