#include "drivers/can/can_frame.h"

#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::can {

CanFrame CanFrame::make(std::uint32_t id, std::initializer_list<std::uint8_t> bytes) {
  if (bytes.size() > 8)
    throw std::invalid_argument(
        fmt::format("CAN frame 0x{:X}: {} data bytes, at most 8", id, bytes.size()));
  CanFrame f;
  f.id = id;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  std::size_t i = 0;
  for (std::uint8_t b : bytes) f.data[i++] = b;
  f.validate();
  return f;
}

void CanFrame::validate() const {
  if (dlc > 8) throw std::invalid_argument(fmt::format("CAN frame: dlc = {} > 8", dlc));
  const std::uint32_t max_id = is_extended || is_error ? kMaxExtendedId : kMaxStandardId;
  if (id > max_id)
    throw std::invalid_argument(fmt::format("CAN frame: id = 0x{:X} exceeds 0x{:X}", id, max_id));
}

std::string CanFrame::to_string() const {
  std::string s = is_error ? "ERR " : "";
  s += is_extended ? fmt::format("{:08X}#", id) : fmt::format("{:03X}#", id);
  if (is_remote) return s + "R";
  for (int i = 0; i < dlc && i < 8; ++i) s += fmt::format("{:02X}", data[i]);
  return s;
}

bool operator==(const CanFrame& a, const CanFrame& b) {
  if (a.id != b.id || a.dlc != b.dlc || a.is_extended != b.is_extended ||
      a.is_remote != b.is_remote || a.is_error != b.is_error)
    return false;
  for (int i = 0; i < a.dlc && i < 8; ++i)
    if (a.data[i] != b.data[i]) return false;
  return true;
}

}  // namespace anguilla::can
