#include "runtime/app/safety_state_file.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "runtime/model/replace_file.h"

namespace anguilla::app {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

}  // namespace

std::string safety_state_directory(const std::string& option) {
  if (!option.empty()) return option;
  const char* env = std::getenv("STATE_DIRECTORY");
  if (env == nullptr || *env == '\0') return "";
  const std::string dirs = env;
  return dirs.substr(0, dirs.find(':'));
}

SafetyStateFile::SafetyStateFile(const std::string& directory, const std::string& robot)
    : path_((fs::path(directory) / (robot + ".safety.json")).string()), robot_(robot) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec)
    throw std::runtime_error(fmt::format("the safety state folder {}: cannot create it: {}",
                                         directory, ec.message()));
  // A state that cannot be kept is no safe stop: refuse to start rather than find out at the
  // first fault (a read-only folder, /proc, a full disk).
  const std::string probe = (fs::path(directory) / ("." + robot + ".safety.probe")).string();
  if (const std::string why = model::try_replace_file(probe, "probe\n"); !why.empty())
    throw std::runtime_error(fmt::format(
        "the safety state folder {}: cannot write in it: {}; a safe stop would not survive a "
        "restart (fix the folder, or run without --state-dir and $STATE_DIRECTORY)",
        directory, why));
  fs::remove(probe, ec);
  const fs::file_status kept = fs::symlink_status(path_, ec);
  if (fs::exists(kept)) {
    std::string why, text;
    if (!fs::is_regular_file(kept)) {
      // Ours is always a regular file: a link, a FIFO or a device there is not read (it could
      // block, never end, or be another file altogether).
      why = fs::is_symlink(kept)     ? "it is a symbolic link, not the file this writes"
            : fs::is_fifo(kept)      ? "it is a FIFO, not a regular file"
            : fs::is_directory(kept) ? "it is a folder, not a regular file"
                                     : "it is not a regular file";
    } else {
      std::ifstream in(path_, std::ios::binary);
      constexpr std::size_t kMaxBytes = 64 * 1024;
      text.resize(kMaxBytes + 1);
      in.read(text.data(), static_cast<std::streamsize>(text.size()));
      text.resize(static_cast<std::size_t>(in.gcount()));
      if (text.size() > kMaxBytes) why = "it is larger than 64 KiB";
    }
    try {
      if (!why.empty()) throw std::runtime_error(why);
      const json j = json::parse(text);
      const std::string state = j.at("state").get<std::string>();
      if (state == "STOPPED") {
        std::string reasons;
        for (const auto& r : j.value("reasons", json::array()))
          if (r.is_string()) reasons += (reasons.empty() ? "" : "; ") + r.get<std::string>();
        kept_stop_ = fmt::format(
            "kept from before the restart (STOPPED at {}, {}): {}; anguilla recover (over DDS) "
            "to go on, or remove the file once the cause is cleared",
            j.value("stopped_at", std::string("an unknown time")), path_,
            reasons.empty() ? "no reason kept" : reasons);
      } else if (state != "OK" && state != "DEGRADED") {
        why = fmt::format("state '{}' is not OK, DEGRADED or STOPPED", state.substr(0, 40));
      }
    } catch (const nlohmann::json::parse_error& e) {
      why = fmt::format("not JSON at byte {}", e.byte);
    } catch (const nlohmann::json::exception&) {
      why = "no \"state\" of text";
    } catch (const std::exception& e) {
      if (why.empty()) why = e.what();
    }
    if (!why.empty())
      kept_stop_ = fmt::format(
          "the kept safety state {} cannot be read ({}): taken as STOPPED; anguilla recover "
          "(over DDS) to go on, or remove the file once the cause is cleared",
          path_, why);
  }
  writer_ = std::thread([this] { run(); });
}

SafetyStateFile::~SafetyStateFile() {
  flush();
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  writer_.join();
}

void SafetyStateFile::put(const control::SafetyStatus& status) {
  json j = {{"robot", robot_},
            {"state", control::to_string(status.state)},
            {"reasons", status.reasons},
            {"stops", status.stops},
            {"recoveries", status.recoveries}};
  if (status.state == control::SafetyState::kStopped) j["stopped_at"] = utc_now();
  {
    std::lock_guard lock(mutex_);
    pending_ = j.dump(1) + "\n";
  }
  wake_.notify_all();
}

void SafetyStateFile::flush() {
  std::unique_lock lock(mutex_);
  written_.wait(lock, [&] { return !pending_ && !writing_; });
}

void SafetyStateFile::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    wake_.wait(lock, [&] { return stop_ || pending_.has_value(); });
    if (!pending_) {
      if (stop_) return;
      continue;
    }
    const std::string text = std::move(*pending_);
    pending_.reset();
    writing_ = true;
    lock.unlock();
    // Written as a file of its own, never through a link, a FIFO (which would block the write
    // until a reader came) or a device someone put in its place: those are removed first.
    std::error_code ec;
    const fs::file_status there = fs::symlink_status(path_, ec);
    if (fs::exists(there) && !fs::is_regular_file(there) && !fs::is_directory(there))
      fs::remove(path_, ec);
    const std::string why = model::try_replace_file(path_, text);
    lock.lock();
    writing_ = false;
    if (!why.empty() && why != last_error_)  // said once per kind of failure
      spdlog::error("safety state {}: cannot write it: {}; a safe stop would not survive a "
                    "restart",
                    path_, why);
    last_error_ = why;
    written_.notify_all();
  }
}

}  // namespace anguilla::app
