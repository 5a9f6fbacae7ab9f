#include "drivers/can/sdo_frames.h"

#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/canopen_frames.h"

namespace anguilla::can::canopen {

namespace {

CanFrame sdo_frame(std::uint32_t base, int node, std::uint8_t cs, OdAddress a, std::uint32_t data) {
  check_node_id(node);
  CanFrame f;
  f.id = base + static_cast<std::uint32_t>(node);
  f.dlc = 8;
  f.data[0] = cs;
  put_u16(&f.data[1], a.index);
  f.data[3] = a.subindex;
  put_u32(&f.data[4], data);
  return f;
}

void check_size(int size) {
  if (size != 1 && size != 2 && size != 4)
    throw std::invalid_argument(
        fmt::format("SDO expedited transfer: size {} bytes, must be 1, 2 or 4", size));
}

std::uint32_t masked(std::uint32_t value, int size) {
  return size == 4 ? value : value & ((1u << (8 * size)) - 1u);
}

/// Size of an expedited transfer from the command specifier's n and s bits.
int expedited_size(std::uint8_t cs) { return (cs & 0x01) ? 4 - ((cs >> 2) & 0x03) : 4; }

bool check_sdo_frame(const CanFrame& f, std::uint32_t id, std::string* why) {
  if (f.is_error || f.is_remote || f.is_extended || f.id != id) {
    if (why) *why = fmt::format("SDO: frame {} is not on COB-ID 0x{:03X}", f.to_string(), id);
    return false;
  }
  if (f.dlc != 8) {
    if (why) *why = fmt::format("SDO: {} data bytes on 0x{:03X}, expected 8", f.dlc, f.id);
    return false;
  }
  return true;
}

}  // namespace

std::string OdAddress::to_string() const { return fmt::format("0x{:04X}:{:02X}", index, subindex); }

std::string describe_sdo_abort(std::uint32_t code) {
  switch (code) {
    case sdo_abort::kToggleBit:
      return "toggle bit not alternated";
    case sdo_abort::kTimeout:
      return "SDO protocol timed out";
    case sdo_abort::kInvalidCommand:
      return "client/server command specifier not valid or unknown";
    case sdo_abort::kUnsupportedAccess:
      return "unsupported access to an object";
    case sdo_abort::kWriteOnly:
      return "attempt to read a write only object";
    case sdo_abort::kReadOnly:
      return "attempt to write a read only object";
    case sdo_abort::kNoObject:
      return "object does not exist in the object dictionary";
    case sdo_abort::kLengthMismatch:
      return "data type does not match, length of service parameter does not match";
    case sdo_abort::kCannotMap:
      return "object cannot be mapped to the PDO";
    case sdo_abort::kNoSubindex:
      return "sub-index does not exist";
    case sdo_abort::kValueRange:
      return "value range of parameter exceeded";
    case sdo_abort::kGeneral:
      return "general error";
    case sdo_abort::kCannotStore:
      return "data cannot be transferred or stored to the application";
    case sdo_abort::kCannotStoreDeviceState:
      return "data cannot be transferred or stored because of the present device state";
    default:
      return fmt::format("unknown abort code 0x{:08X}", code);
  }
}

CanFrame encode_sdo_download(int node, OdAddress a, std::uint32_t value, int size) {
  check_size(size);
  const auto cs = static_cast<std::uint8_t>(0x23 | ((4 - size) << 2));
  return sdo_frame(cob::kSdoRx, node, cs, a, masked(value, size));
}

CanFrame encode_sdo_upload(int node, OdAddress a) {
  return sdo_frame(cob::kSdoRx, node, 0x40, a, 0);
}

CanFrame encode_sdo_client_abort(int node, OdAddress a, std::uint32_t code) {
  return sdo_frame(cob::kSdoRx, node, 0x80, a, code);
}

CanFrame encode_sdo_download_done(int node, OdAddress a) {
  return sdo_frame(cob::kSdoTx, node, 0x60, a, 0);
}

CanFrame encode_sdo_upload_data(int node, OdAddress a, std::uint32_t value, int size) {
  check_size(size);
  const auto cs = static_cast<std::uint8_t>(0x43 | ((4 - size) << 2));
  return sdo_frame(cob::kSdoTx, node, cs, a, masked(value, size));
}

CanFrame encode_sdo_server_abort(int node, OdAddress a, std::uint32_t code) {
  return sdo_frame(cob::kSdoTx, node, 0x80, a, code);
}

std::optional<SdoResponse> decode_sdo_response(const CanFrame& f, int node, std::string* why) {
  if (!check_sdo_frame(f, cob::kSdoTx + static_cast<std::uint32_t>(node), why)) return std::nullopt;
  SdoResponse r;
  r.address = {get_u16(&f.data[1]), f.data[3]};
  const std::uint8_t cs = f.data[0];
  const std::uint32_t data = get_u32(&f.data[4]);
  if (cs == 0x60) {
    r.kind = SdoResponse::Kind::kDownloadDone;
  } else if (cs == 0x80) {
    r.kind = SdoResponse::Kind::kAbort;
    r.value = data;
  } else if ((cs & 0xF2) == 0x42) {  // upload response, expedited (e = 1)
    r.kind = SdoResponse::Kind::kUploadData;
    r.size = expedited_size(cs);
    r.value = masked(data, r.size);
  } else {
    if (why)
      *why =
          fmt::format("SDO response of node {}: unsupported command specifier 0x{:02X}", node, cs);
    return std::nullopt;
  }
  return r;
}

std::optional<SdoRequest> decode_sdo_request(const CanFrame& f, int node, std::uint32_t* abort_code,
                                             std::string* why) {
  if (abort_code) *abort_code = 0;
  if (!check_sdo_frame(f, cob::kSdoRx + static_cast<std::uint32_t>(node), why)) return std::nullopt;
  SdoRequest r;
  r.address = {get_u16(&f.data[1]), f.data[3]};
  const std::uint8_t cs = f.data[0];
  const std::uint32_t data = get_u32(&f.data[4]);
  if (cs == 0x40) {
    r.kind = SdoRequest::Kind::kUpload;
  } else if (cs == 0x80) {
    r.kind = SdoRequest::Kind::kAbort;
    r.value = data;
  } else if ((cs & 0xF2) == 0x22) {  // download, expedited
    r.kind = SdoRequest::Kind::kDownload;
    r.size = expedited_size(cs);
    r.value = masked(data, r.size);
  } else {
    if (abort_code) *abort_code = sdo_abort::kInvalidCommand;
    if (why)
      *why =
          fmt::format("SDO request to node {}: unsupported command specifier 0x{:02X}", node, cs);
    return std::nullopt;
  }
  return r;
}

}  // namespace anguilla::can::canopen
