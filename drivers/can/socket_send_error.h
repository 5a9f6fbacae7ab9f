#pragma once
/// \file
/// How SocketCanChannel treats a failed write(2)/sendmmsg(2) on a CAN_RAW socket, by errno.
///
/// - kRetry: the interface's transmit queue is full (ENOBUFS; EAGAIN / EWOULDBLOCK on a
///   non-blocking socket) or the call was interrupted (EINTR). Nothing is wrong with the bus
///   yet: the frames are kept and sent, in order, before the next ones (carry-over). Only a
///   carry-over that keeps growing (no frame leaves the controller, e.g. no node ACKs) is
///   reported as a send failure.
/// - kFatal: the interface is gone or down (ENETDOWN, ENXIO, ENODEV), or any other error:
///   the frames are not sent and the failure is reported at once (a safe-stop event for the
///   CiA 402 master).
///
/// Example:
///   if (classify_send_errno(errno) == SendErrorKind::kRetry) keep_for_later(frames);

namespace anguilla::can {

enum class SendErrorKind { kRetry, kFatal };

SendErrorKind classify_send_errno(int err);

}  // namespace anguilla::can
