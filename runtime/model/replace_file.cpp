#include "runtime/model/replace_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::model {

namespace {
// Writes all of `bytes` to fd; 0 or the errno of the failure (ENOSPC for a short write).
int write_all(int fd, std::string_view bytes) {
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n < 0 ? errno : ENOSPC;
    done += static_cast<std::size_t>(n);
  }
  return 0;
}
}  // namespace

std::string try_replace_file(const std::string& path, std::string_view bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  // Written in place, never renamed over: anything but a regular file (/dev/null, a pipe,
  // /dev/full), and a symbolic link (/dev/stdout -> /proc/self/fd/1: a rename would replace
  // the link itself with a file, in /dev; any other link would lose its target).
  if (fs::is_symlink(fs::symlink_status(path, ec)) ||
      (fs::exists(status) && !fs::is_regular_file(status))) {
    std::ofstream out(path, std::ios::binary);
    if (out) out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (out) out.flush();
    return out ? "" : std::strerror(errno);
  }
  // The temporary beside the target, a name of this write's own (process and sequence
  // number), created 0666 so that the kernel applies the umask to a new file (reading the
  // umask would set it, for every thread of the process); a replaced file keeps its mode.
  const fs::path target(path);
  static std::atomic<std::uint64_t> sequence{0};
  std::string temporary;
  int fd = -1;
  for (int attempt = 0; fd < 0; ++attempt) {
    temporary = (target.parent_path() / fmt::format(".{}.{}.{}.tmp", target.filename().string(),
                                                    ::getpid(), sequence.fetch_add(1)))
                    .string();
    fd = ::open(temporary.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);
    if (fd < 0 && (errno != EEXIST || attempt == 100)) return std::strerror(errno);
  }
  if (fs::exists(status)) ::fchmod(fd, static_cast<mode_t>(status.permissions()));
  int error = write_all(fd, bytes);
  if (::close(fd) != 0 && error == 0) error = errno;
  if (error == 0 && std::rename(temporary.c_str(), path.c_str()) != 0) error = errno;
  if (error == 0) return "";
  ::unlink(temporary.c_str());
  return fmt::format("{}{}", std::strerror(error),
                     fs::exists(status) ? " (the file is as it was)" : "");
}

void replace_file(const std::string& path, std::string_view bytes) {
  const std::string why = try_replace_file(path, bytes);
  if (!why.empty()) throw std::runtime_error(fmt::format("{}: write failed: {}", path, why));
}

}  // namespace anguilla::model
