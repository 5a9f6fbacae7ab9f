#include "runtime/app/run_log.h"

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::app {

RunLog::RunLog(const std::string& path) : path_(path) {
  if (path.empty()) throw std::runtime_error("--log: the file name is empty");
  file_ = std::fopen(path.c_str(), "w");
  if (!file_)
    throw std::runtime_error(fmt::format("--log {}: cannot write: {}", path, std::strerror(errno)));
  thread_ = std::thread([this] { run(); });
}

RunLog::~RunLog() {
  try {
    close();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "anguilla: %s\n", e.what());
  }
}

void RunLog::write(nlohmann::json event) {
  std::string line = event.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::lock_guard lock(mutex_);
  queue_.push_back(std::move(line));
  wake_.notify_one();
}

void RunLog::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    while (!queue_.empty()) {
      std::string line = std::move(queue_.front());
      queue_.pop_front();
      lock.unlock();
      const bool ok = std::fputs(line.c_str(), file_) >= 0 && std::fputc('\n', file_) != EOF &&
                      std::fflush(file_) == 0;
      lock.lock();
      if (!ok && !failed_) {
        failed_ = true;
        error_ = std::strerror(errno);
      }
      ++lines_;
    }
    drained_.notify_all();
    if (stop_) return;
  }
}

void RunLog::close() {
  {
    std::lock_guard lock(mutex_);
    if (!file_) return;
    stop_ = true;
  }
  wake_.notify_one();
  if (thread_.joinable()) thread_.join();
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed_ || close_failed)
    throw std::runtime_error(
        fmt::format("--log {}: write failed: {}", path_, failed_ ? error_ : std::strerror(errno)));
}

std::uint64_t RunLog::lines() const {
  std::lock_guard lock(mutex_);
  return lines_;
}

}  // namespace anguilla::app
