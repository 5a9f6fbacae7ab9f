#include "drivers/can/sdo_frames.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace anguilla::can::canopen {
namespace {

TEST(SdoFrames, ExpeditedDownloadCommandSpecifiersBySize) {
  EXPECT_EQ(encode_sdo_download(1, {0x6060, 0}, 8, 1).to_string(), "601#2F60600008000000");
  EXPECT_EQ(encode_sdo_download(1, {0x1017, 0}, 50, 2).to_string(), "601#2B17100032000000");
  EXPECT_EQ(encode_sdo_download(1, {0x607D, 1}, 0xFFFFFF00, 4).to_string(), "601#237D600100FFFFFF");
  EXPECT_THROW(encode_sdo_download(1, {0x6060, 0}, 8, 3), std::invalid_argument);
}

TEST(SdoFrames, ServerDecodesEveryRequestKind) {
  auto r = decode_sdo_request(encode_sdo_download(7, {0x6060, 0}, 0x1FF, 1), 7);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, SdoRequest::Kind::kDownload);
  EXPECT_EQ(r->size, 1);
  EXPECT_EQ(r->value, 0xFFu);  // masked to the transfer size
  r = decode_sdo_request(encode_sdo_upload(7, {0x6041, 0}), 7);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, SdoRequest::Kind::kUpload);
  EXPECT_EQ(r->address.index, 0x6041);
  r = decode_sdo_request(encode_sdo_client_abort(7, {0x6041, 0}, sdo_abort::kTimeout), 7);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, SdoRequest::Kind::kAbort);
  EXPECT_EQ(r->value, sdo_abort::kTimeout);
}

TEST(SdoFrames, SegmentedRequestGetsInvalidCommandAbort) {
  CanFrame f = encode_sdo_upload(7, {0x1008, 0});
  f.data[0] = 0x21;  // segmented download initiate
  std::uint32_t code = 0;
  std::string why;
  EXPECT_FALSE(decode_sdo_request(f, 7, &code, &why));
  EXPECT_EQ(code, sdo_abort::kInvalidCommand);
  EXPECT_NE(why.find("0x21"), std::string::npos);
}

TEST(SdoFrames, ClientDecodesEveryResponseKind) {
  auto r = decode_sdo_response(encode_sdo_download_done(3, {0x6060, 0}), 3);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, SdoResponse::Kind::kDownloadDone);
  r = decode_sdo_response(encode_sdo_upload_data(3, {0x6041, 0}, 0x1237, 2), 3);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, SdoResponse::Kind::kUploadData);
  EXPECT_EQ(r->size, 2);
  EXPECT_EQ(r->value, 0x1237u);
  r = decode_sdo_response(encode_sdo_server_abort(3, {0x2000, 0}, sdo_abort::kNoObject), 3);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->kind, SdoResponse::Kind::kAbort);
  EXPECT_EQ(r->value, sdo_abort::kNoObject);
  EXPECT_EQ(encode_sdo_server_abort(3, {0x2000, 0}, sdo_abort::kNoObject).to_string(),
            "583#8000200000000206");
}

TEST(SdoFrames, MalformedResponsesAreRejected) {
  EXPECT_FALSE(decode_sdo_response(CanFrame::make(0x583, {0x60, 0x60, 0x60, 0}), 3));  // short
  EXPECT_FALSE(decode_sdo_response(encode_sdo_download_done(4, {0x6060, 0}), 3));      // other node
  CanFrame f = encode_sdo_download_done(3, {0x6060, 0});
  f.data[0] = 0x00;  // segment response
  std::string why;
  EXPECT_FALSE(decode_sdo_response(f, 3, &why));
  EXPECT_NE(why.find("0x00"), std::string::npos);
}

TEST(SdoFrames, AbortCodesHaveTheirCiA301Text) {
  EXPECT_EQ(describe_sdo_abort(0x06020000), "object does not exist in the object dictionary");
  EXPECT_EQ(describe_sdo_abort(0x05040000), "SDO protocol timed out");
  EXPECT_EQ(describe_sdo_abort(0x12345678), "unknown abort code 0x12345678");
  EXPECT_EQ((OdAddress{0x607D, 2}).to_string(), "0x607D:02");
}

}  // namespace
}  // namespace anguilla::can::canopen
