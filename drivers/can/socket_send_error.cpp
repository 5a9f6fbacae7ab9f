#include "drivers/can/socket_send_error.h"

#include <cerrno>

namespace anguilla::can {

SendErrorKind classify_send_errno(int err) {
  switch (err) {
    case ENOBUFS:
    case EAGAIN:
#if EWOULDBLOCK != EAGAIN
    case EWOULDBLOCK:
#endif
    case EINTR:
      return SendErrorKind::kRetry;
    default:
      return SendErrorKind::kFatal;  // ENETDOWN, ENXIO, ENODEV, EINVAL, ...
  }
}

}  // namespace anguilla::can
