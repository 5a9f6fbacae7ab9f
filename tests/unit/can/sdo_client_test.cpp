#include "drivers/can/sdo_client.h"

#include <chrono>

#include <gtest/gtest.h>

#include "drivers/can/canopen_frames.h"

namespace anguilla::can {
namespace {

using namespace std::chrono_literals;
namespace co = canopen;

TEST(SdoClient, OneTransferInFlightAtATime) {
  SdoClient sdo(2, 100ms);
  sdo.enqueue(SdoTransfer::download({0x6060, 0}, 8, 1));
  sdo.enqueue(SdoTransfer::upload({0x6061, 0}));
  const auto first = sdo.next_request(0ms);
  ASSERT_TRUE(first);
  EXPECT_EQ(first->to_string(), "602#2F60600008000000");
  EXPECT_FALSE(sdo.next_request(1ms));  // waits for the response
  const auto r = sdo.on_response(co::encode_sdo_download_done(2, {0x6060, 0}));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, SdoResult::Status::kDone);
  const auto second = sdo.next_request(2ms);
  ASSERT_TRUE(second);
  const auto up = sdo.on_response(co::encode_sdo_upload_data(2, {0x6061, 0}, 8, 1));
  ASSERT_TRUE(up);
  EXPECT_EQ(up->value, 8u);
  EXPECT_TRUE(sdo.idle());
}

TEST(SdoClient, AbortIsReportedWithItsCode) {
  SdoClient sdo(2, 100ms);
  sdo.enqueue(SdoTransfer::download({0x607D, 1}, 0, 4));
  ASSERT_TRUE(sdo.next_request(0ms));
  const auto r =
      sdo.on_response(co::encode_sdo_server_abort(2, {0x607D, 1}, co::sdo_abort::kValueRange));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, SdoResult::Status::kAborted);
  EXPECT_EQ(r->abort_code, co::sdo_abort::kValueRange);
  EXPECT_FALSE(sdo.busy());
}

TEST(SdoClient, TimeoutIsReportedAndAbortedTowardsTheServer) {
  SdoClient sdo(2, 100ms);
  sdo.enqueue(SdoTransfer::upload({0x6064, 0}));
  ASSERT_TRUE(sdo.next_request(10ms));
  EXPECT_FALSE(sdo.check_timeout(109ms));
  const auto r = sdo.check_timeout(110ms);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, SdoResult::Status::kTimedOut);
  EXPECT_EQ(r->abort_code, co::sdo_abort::kTimeout);
  EXPECT_EQ(sdo.timeout_abort_frame().to_string(), "602#8064600000000405");
  // A late response is out of protocol now.
  std::string why;
  EXPECT_FALSE(sdo.on_response(co::encode_sdo_upload_data(2, {0x6064, 0}, 1, 4), &why));
  EXPECT_NE(why.find("no transfer in flight"), std::string::npos);
}

TEST(SdoClient, OutOfOrderAndMismatchedResponsesAreRejected) {
  SdoClient sdo(2, 100ms);
  std::string why;
  EXPECT_FALSE(sdo.on_response(co::encode_sdo_download_done(2, {0x6060, 0}), &why));
  sdo.enqueue(SdoTransfer::download({0x6060, 0}, 8, 1));
  ASSERT_TRUE(sdo.next_request(0ms));
  EXPECT_FALSE(sdo.on_response(co::encode_sdo_download_done(2, {0x1017, 0}), &why));
  EXPECT_NE(why.find("0x1017:00 while 0x6060:00"), std::string::npos);
  EXPECT_FALSE(sdo.on_response(co::encode_sdo_upload_data(2, {0x6060, 0}, 8, 1), &why));
  EXPECT_NE(why.find("upload response to a download"), std::string::npos);
  EXPECT_TRUE(sdo.busy());  // still waiting for the right answer
  EXPECT_TRUE(sdo.on_response(co::encode_sdo_download_done(2, {0x6060, 0})));
}

TEST(SdoClient, AbortNamingAnotherObjectEndsTheTransferInFlight) {
  // Some servers abort with 0000:00 (or the object they failed on): not a timeout.
  for (const co::OdAddress named : {co::OdAddress{0x0000, 0}, co::OdAddress{0x1017, 0}}) {
    SdoClient sdo(2, 100ms);
    sdo.enqueue(SdoTransfer::download({0x6060, 0}, 8, 1));
    ASSERT_TRUE(sdo.next_request(0ms));
    std::string why;
    const auto r =
        sdo.on_response(co::encode_sdo_server_abort(2, named, co::sdo_abort::kNoObject), &why);
    ASSERT_TRUE(r) << named.to_string() << ": " << why;
    EXPECT_EQ(r->status, SdoResult::Status::kAborted);
    EXPECT_EQ(r->abort_code, co::sdo_abort::kNoObject);
    EXPECT_EQ(r->transfer.address.index, 0x6060);  // reported for the transfer in flight
    EXPECT_FALSE(sdo.busy());
    EXPECT_FALSE(sdo.check_timeout(200ms));
  }
}

}  // namespace
}  // namespace anguilla::can
