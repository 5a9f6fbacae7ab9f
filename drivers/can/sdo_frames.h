#pragma once
/// \file
/// CiA 301 SDO, expedited transfers only (values of 1, 2 or 4 bytes), and abort codes.
///
/// Client -> server (drive) on 0x600 + node, server -> client on 0x580 + node, always 8
/// bytes: byte 0 command specifier, bytes 1-2 index (little-endian), byte 3 subindex,
/// bytes 4-7 data. Command specifiers used:
///   download request  0x23 / 0x2B / 0x2F (4 / 2 / 1 bytes; 0x20 | (4 - n) << 2 | 0b11)
///   download response 0x60
///   upload request    0x40
///   upload response   0x43 / 0x4B / 0x4F (0x42: size not indicated, 4 bytes assumed)
///   abort             0x80, bytes 4-7 the abort code
/// Segmented and block transfers are not implemented: a server answers them with abort
/// 0x05040001 (command specifier not valid), a client rejects such responses.

#include <cstdint>
#include <optional>
#include <string>

#include "drivers/can/can_frame.h"

namespace anguilla::can::canopen {

/// CiA 301 SDO abort codes (table 22), those the master and the simulated drives use.
namespace sdo_abort {
inline constexpr std::uint32_t kToggleBit = 0x05030000;
inline constexpr std::uint32_t kTimeout = 0x05040000;
inline constexpr std::uint32_t kInvalidCommand = 0x05040001;
inline constexpr std::uint32_t kUnsupportedAccess = 0x06010000;
inline constexpr std::uint32_t kWriteOnly = 0x06010001;
inline constexpr std::uint32_t kReadOnly = 0x06010002;
inline constexpr std::uint32_t kNoObject = 0x06020000;
inline constexpr std::uint32_t kLengthMismatch = 0x06070010;
inline constexpr std::uint32_t kCannotMap = 0x06040041;
inline constexpr std::uint32_t kNoSubindex = 0x06090011;
inline constexpr std::uint32_t kValueRange = 0x06090030;
inline constexpr std::uint32_t kGeneral = 0x08000000;
inline constexpr std::uint32_t kCannotStore = 0x08000020;
inline constexpr std::uint32_t kCannotStoreDeviceState = 0x08000022;
}  // namespace sdo_abort

/// Text of an abort code ("object does not exist in the object dictionary"), or
/// "unknown abort code 0x........".
std::string describe_sdo_abort(std::uint32_t code);

/// An object dictionary address.
struct OdAddress {
  std::uint16_t index = 0;
  std::uint8_t subindex = 0;
  std::string to_string() const;  ///< "0x6060:00"
};

struct SdoRequest {
  enum class Kind { kDownload, kUpload, kAbort } kind = Kind::kUpload;
  OdAddress address;
  int size = 0;             ///< download: 1, 2 or 4 bytes
  std::uint32_t value = 0;  ///< download: the value (zero-extended); abort: the code
};

struct SdoResponse {
  enum class Kind { kDownloadDone, kUploadData, kAbort } kind = Kind::kAbort;
  OdAddress address;
  int size = 0;             ///< upload: 1, 2 or 4 bytes
  std::uint32_t value = 0;  ///< upload: the value; abort: the abort code
};

/// Client side.
CanFrame encode_sdo_download(int node, OdAddress a, std::uint32_t value, int size);
CanFrame encode_sdo_upload(int node, OdAddress a);
CanFrame encode_sdo_client_abort(int node, OdAddress a, std::uint32_t code);
std::optional<SdoResponse> decode_sdo_response(const CanFrame& f, int node,
                                               std::string* why = nullptr);
/// Server side.
CanFrame encode_sdo_download_done(int node, OdAddress a);
CanFrame encode_sdo_upload_data(int node, OdAddress a, std::uint32_t value, int size);
CanFrame encode_sdo_server_abort(int node, OdAddress a, std::uint32_t code);
/// Decodes a request; an unsupported command specifier is reported by returning nullopt
/// with *abort_code = kInvalidCommand (the server answers with that abort).
std::optional<SdoRequest> decode_sdo_request(const CanFrame& f, int node,
                                             std::uint32_t* abort_code = nullptr,
                                             std::string* why = nullptr);

}  // namespace anguilla::can::canopen
