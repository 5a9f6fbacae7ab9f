#include "drivers/can/socket_send_error.h"

#include <cerrno>

#include <gtest/gtest.h>

namespace anguilla::can {
namespace {

TEST(SocketSendError, FullTransmitQueueIsRetriedNotFatal) {
  EXPECT_EQ(classify_send_errno(ENOBUFS), SendErrorKind::kRetry);
  EXPECT_EQ(classify_send_errno(EAGAIN), SendErrorKind::kRetry);
  EXPECT_EQ(classify_send_errno(EINTR), SendErrorKind::kRetry);
}

TEST(SocketSendError, InterfaceDownOrGoneIsFatal) {
  for (int err : {ENETDOWN, ENXIO, ENODEV, EINVAL, EPERM})
    EXPECT_EQ(classify_send_errno(err), SendErrorKind::kFatal) << err;
}

}  // namespace
}  // namespace anguilla::can
