#include "runtime/mission/transcript.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace anguilla::mission {

Transcript::Transcript(const std::string& path) : path_(path) {
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error("transcript " + path + ": " + std::strerror(errno));
  }
}

Transcript::Transcript(std::function<void(const std::string&)> sink) : sink_(std::move(sink)) {}

Transcript::~Transcript() {
  if (fd_ >= 0) ::close(fd_);
}

void Transcript::write(std::string_view kind, const nlohmann::json& fields) {
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json line = nlohmann::json::object();
  line["seq"] = ++seq_;
  line["kind"] = kind;
  line["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (fields.is_object()) {
    for (auto it = fields.begin(); it != fields.end(); ++it) line[it.key()] = it.value();
  } else if (!fields.is_null()) {
    line["value"] = fields;
  }
  emit(line);
}

void Transcript::relay(const nlohmann::json& other) {
  std::lock_guard<std::mutex> lock(mutex_);
  nlohmann::json line = nlohmann::json::object();
  line["seq"] = ++seq_;
  if (other.is_object())
    for (auto it = other.begin(); it != other.end(); ++it)
      if (it.key() != "seq") line[it.key()] = it.value();
  emit(line);
}

void Transcript::emit(const nlohmann::json& line) {
  std::string text = line.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (sink_) {
    sink_(text);
    return;
  }
  text += '\n';
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (error_.empty()) error_ = path_ + ": " + std::strerror(errno);
      return;
    }
    done += static_cast<std::size_t>(n);
  }
}

std::uint64_t Transcript::lines() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return seq_;
}

std::string Transcript::error() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return error_;
}

}  // namespace anguilla::mission
