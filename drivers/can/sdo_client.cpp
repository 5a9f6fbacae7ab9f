#include "drivers/can/sdo_client.h"

#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/canopen_frames.h"

namespace anguilla::can {

SdoClient::SdoClient(int node, Nanoseconds timeout) : node_(node), timeout_(timeout) {
  canopen::check_node_id(node);
  if (timeout.count() <= 0)
    throw std::invalid_argument(
        fmt::format("SDO client: timeout {} ns must be > 0", timeout.count()));
}

void SdoClient::enqueue(const SdoTransfer& t) { queue_.push_back(t); }

std::optional<CanFrame> SdoClient::next_request(Nanoseconds now) {
  if (in_flight_ || queue_.empty()) return std::nullopt;
  in_flight_ = queue_.front();
  queue_.pop_front();
  deadline_ = now + timeout_;
  last_address_ = in_flight_->address;
  return in_flight_->is_download ? canopen::encode_sdo_download(node_, in_flight_->address,
                                                                in_flight_->value, in_flight_->size)
                                 : canopen::encode_sdo_upload(node_, in_flight_->address);
}

std::optional<SdoResult> SdoClient::on_response(const CanFrame& f, std::string* why) {
  const auto r = canopen::decode_sdo_response(f, node_, why);
  if (!r) return std::nullopt;
  if (!in_flight_) {
    if (why)
      *why = fmt::format("SDO response of node {} for {} with no transfer in flight", node_,
                         r->address.to_string());
    return std::nullopt;
  }
  const SdoTransfer t = *in_flight_;
  using K = canopen::SdoResponse::Kind;
  // An abort ends the transfer in flight whatever object it names: servers may send 0000:00.
  const bool same_object =
      r->address.index == t.address.index && r->address.subindex == t.address.subindex;
  if (r->kind != K::kAbort && !same_object) {
    if (why)
      *why = fmt::format("SDO response of node {} for {} while {} is in flight", node_,
                         r->address.to_string(), t.address.to_string());
    return std::nullopt;
  }
  SdoResult result;
  result.transfer = t;
  if (r->kind == K::kAbort) {
    result.status = SdoResult::Status::kAborted;
    result.abort_code = r->value;
  } else if ((r->kind == K::kDownloadDone) != t.is_download) {
    if (why)
      *why = fmt::format("SDO response of node {} for {}: {} response to a {} request", node_,
                         t.address.to_string(), t.is_download ? "upload" : "download",
                         t.is_download ? "download" : "upload");
    return std::nullopt;
  } else {
    result.value = r->value;
  }
  in_flight_.reset();
  return result;
}

std::optional<SdoResult> SdoClient::check_timeout(Nanoseconds now) {
  if (!in_flight_ || now < deadline_) return std::nullopt;
  SdoResult result;
  result.status = SdoResult::Status::kTimedOut;
  result.transfer = *in_flight_;
  result.abort_code = canopen::sdo_abort::kTimeout;
  in_flight_.reset();
  return result;
}

CanFrame SdoClient::timeout_abort_frame() const {
  return canopen::encode_sdo_client_abort(node_, last_address_, canopen::sdo_abort::kTimeout);
}

void SdoClient::clear() {
  in_flight_.reset();
  queue_.clear();
}

}  // namespace anguilla::can
