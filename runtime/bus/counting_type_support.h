#pragma once
/// \file
/// CountingPubSubType<Base>: a fastddsgen TypeSupport (Base = e.g. Twist_PubSubType) that
/// counts payloads failing to deserialize (truncated, a sequence longer than the payload,
/// ...). Fast DDS drops such a sample before any reader sees it; this is where it is counted
/// as "malformed" and logged (spdlog warn, the first 10 then every 100th) so that `anguilla`
/// can report it. Same type name and wire format as Base.

#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <string>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <spdlog/spdlog.h>

namespace anguilla::bus {

template <typename Base>
class CountingPubSubType : public Base {
 public:
  explicit CountingPubSubType(std::shared_ptr<std::atomic<std::uint64_t>> failures)
      : failures_(std::move(failures)) {}

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    std::string error = "payload too short for the type";
    bool ok = false;
    try {
      ok = Base::deserialize(payload, data);
    } catch (const std::exception& e) {
      error = e.what();  // e.g. fastcdr BadParamException on an invalid value
    }
    if (!ok) {
      const std::uint64_t n = failures_->fetch_add(1) + 1;
      if (n <= 10 || n % 100 == 0) {
        spdlog::warn("bus: {} sample rejected (malformed, {} so far): {} bytes: {}",
                     this->getName(), n, payload->length, error);
      }
    }
    return ok;
  }

 private:
  std::shared_ptr<std::atomic<std::uint64_t>> failures_;
};

}  // namespace anguilla::bus
