#include "runtime/bus/fastdds_log.h"

#include <memory>
#include <mutex>

#include <spdlog/spdlog.h>
#include <fastdds/dds/log/Log.hpp>

namespace anguilla::bus {

namespace {

namespace dds = eprosima::fastdds::dds;

std::mutex g_mutex;
std::string g_last_error;  // guarded by g_mutex

class SpdlogConsumer final : public dds::LogConsumer {
 public:
  void Consume(const dds::Log::Entry& entry) override {
    const char* category = entry.context.category ? entry.context.category : "fastdds";
    spdlog::debug("fastdds [{}]: {}", category, entry.message);
    if (entry.kind == dds::Log::Kind::Error) {
      std::lock_guard lock(g_mutex);
      g_last_error = entry.message;
    }
  }
};

}  // namespace

void route_fastdds_log() {
  static std::once_flag once;
  std::call_once(once, [] {
    dds::Log::ClearConsumers();
    dds::Log::RegisterConsumer(std::make_unique<SpdlogConsumer>());
    dds::Log::SetVerbosity(dds::Log::Kind::Warning);
  });
}

std::string fastdds_error_suffix() {
  dds::Log::Flush();
  std::lock_guard lock(g_mutex);
  if (g_last_error.empty()) return {};
  std::string text = std::exchange(g_last_error, {});
  if (text.size() > 200) text = text.substr(0, 200) + "...";
  return ": " + text;
}

}  // namespace anguilla::bus
