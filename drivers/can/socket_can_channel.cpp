#include "drivers/can/socket_can_channel.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/can_bus_error.h"
#include "drivers/can/clock.h"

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
    throw std::runtime_error(
        fmt::format("SocketCAN: invalid interface name '{}'", interface_name));
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0)
    throw std::runtime_error(fmt::format(
        "SocketCAN: socket(PF_CAN, CAN_RAW) failed: {} (is CAN supported by this kernel?)",
        std::strerror(errno)));
  const unsigned index = if_nametoindex(interface_name.c_str());
  if (index == 0) {
    const int err = errno;
    ::close(fd_);
    throw std::runtime_error(
        fmt::format("SocketCAN: no interface '{}': {}", interface_name, std::strerror(err)));
  }
  can_err_mask_t err_mask = CAN_ERR_MASK;
  ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask));
  const int on = 1;
  ::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on));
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

SocketCanChannel::~SocketCanChannel() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCanChannel::send(const CanFrame& frame) {
  try {
    frame.validate();
  } catch (const std::invalid_argument& e) {
    last_error_ = e.what();
    return false;
  }
  can_frame raw{};
  raw.can_id = frame.id;
  if (frame.is_extended) raw.can_id |= CAN_EFF_FLAG;
  if (frame.is_remote) raw.can_id |= CAN_RTR_FLAG;
  if (frame.is_error) raw.can_id |= CAN_ERR_FLAG;
  raw.len = frame.dlc;
  std::memcpy(raw.data, frame.data.data(), 8);
  const ssize_t n = ::write(fd_, &raw, sizeof(raw));
  if (n != static_cast<ssize_t>(sizeof(raw))) {
    last_error_ = fmt::format("{}: write failed: {}", interface_,
                              n < 0 ? std::strerror(errno) : "short write");
    return false;
  }
  last_error_.clear();
  return true;
}

std::optional<CanFrame> SocketCanChannel::receive(Nanoseconds timeout) {
  const std::int64_t deadline = SteadyClock().now().count() + timeout.count();
  while (true) {
    can_frame raw{};
    iovec iov{&raw, sizeof(raw)};
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    const ssize_t n = ::recvmsg(fd_, &msg, 0);
    if (n == static_cast<ssize_t>(sizeof(raw))) {
      CanFrame f;
      f.is_error = raw.can_id & CAN_ERR_FLAG;
      f.is_extended = raw.can_id & CAN_EFF_FLAG;
      f.is_remote = raw.can_id & CAN_RTR_FLAG;
      f.id = raw.can_id & (f.is_error ? CAN_ERR_MASK : f.is_extended ? CAN_EFF_MASK : CAN_SFF_MASK);
      f.dlc = raw.len > 8 ? 8 : raw.len;
      std::memcpy(f.data.data(), raw.data, 8);
      timespec mono{}, real{};
      clock_gettime(CLOCK_MONOTONIC, &mono);
      clock_gettime(CLOCK_REALTIME, &real);
      std::int64_t stamp = to_ns(mono);
      for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
          timespec kernel{};
          std::memcpy(&kernel, CMSG_DATA(c), sizeof(kernel));
          stamp = to_ns(kernel) - (to_ns(real) - to_ns(mono));
        }
      }
      f.timestamp = Nanoseconds{stamp};
      return f;
    }
    if (n >= 0) continue;  // not a classic frame (CAN FD is not enabled): skip
    if (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) {
      last_error_ = fmt::format("{}: read failed: {}", interface_, std::strerror(errno));
      return std::nullopt;
    }
    const std::int64_t left = deadline - SteadyClock().now().count();
    if (left <= 0) return std::nullopt;
    pollfd p{fd_, POLLIN, 0};
    timespec wait{static_cast<time_t>(left / 1'000'000'000), static_cast<long>(left % 1'000'000'000)};
    ::ppoll(&p, 1, &wait, nullptr);
  }
}

void SocketCanChannel::set_filters(const std::vector<CanFilter>& filters) {
  std::vector<can_filter> raw;
  for (const CanFilter& f : filters) raw.push_back({f.id, f.mask});
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, raw.empty() ? nullptr : raw.data(),
                   static_cast<socklen_t>(raw.size() * sizeof(can_filter))) < 0)
    throw std::runtime_error(
        fmt::format("{}: CAN_RAW_FILTER failed: {}", interface_, std::strerror(errno)));
  if (raw.empty()) {  // an empty list would drop everything; accept all instead
    can_filter all{0, 0};
    ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, &all, sizeof(all));
  }
}

}  // namespace anguilla::can
