#include "runtime/teleop/terminal.h"

#include <poll.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::teleop {

SignalFlags& signals() {
  static SignalFlags flags;
  return flags;
}

namespace {
extern "C" void on_winch(int) { signals().resized = true; }
extern "C" void on_hup(int) { signals().hangup = true; }
extern "C" void on_int(int) { signals().interrupted = true; }
}  // namespace

void install_signal_flags(bool hangup) {
  std::signal(SIGWINCH, on_winch);
  std::signal(SIGHUP, hangup ? on_hup : SIG_IGN);
  std::signal(SIGINT, on_int);
  std::signal(SIGTERM, on_int);
  std::signal(SIGPIPE, SIG_IGN);
}

void restore_default_signals() {
  for (int s : {SIGWINCH, SIGHUP, SIGINT, SIGTERM, SIGPIPE}) std::signal(s, SIG_DFL);
}

RawTerminal::RawTerminal() {
  if (!::isatty(STDIN_FILENO) || !::isatty(STDOUT_FILENO))
    throw std::runtime_error(
        "stdin and stdout must be a terminal (run it in a terminal, or use --headless)");
  if (::tcgetattr(STDIN_FILENO, &saved_) != 0)
    throw std::runtime_error(
        fmt::format("cannot read the terminal's mode: {}", std::strerror(errno)));
  termios raw = saved_;
  raw.c_iflag &= ~static_cast<tcflag_t>(BRKINT | ICRNL | INPCK | ISTRIP | IXON);
  raw.c_lflag &= ~static_cast<tcflag_t>(ECHO | ICANON | IEXTEN | ISIG);
  raw.c_cflag |= CS8;
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  if (::tcsetattr(STDIN_FILENO, TCSAFLUSH, &raw) != 0)
    throw std::runtime_error(
        fmt::format("cannot set the terminal to raw mode: {}", std::strerror(errno)));
  raw_ = true;
  write_all("\x1b[?1049h\x1b[?25l");  // alternate screen, cursor hidden
  update_size();
}

RawTerminal::~RawTerminal() {
  write_all("\x1b[?25h\x1b[?1049l");
  if (raw_) ::tcsetattr(STDIN_FILENO, TCSAFLUSH, &saved_);
}

void RawTerminal::update_size() {
  winsize ws{};
  if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0 && ws.ws_row > 0) {
    cols_ = ws.ws_col;
    rows_ = ws.ws_row;
  }
  clear_next_ = true;
}

RawTerminal::Input RawTerminal::read(double timeout_s) {
  Input in;
  pollfd p{STDIN_FILENO, POLLIN, 0};
  const int ms = static_cast<int>(timeout_s * 1000.0);
  const int n = ::poll(&p, 1, ms);
  if (n <= 0) return in;  // timeout, or a signal (the caller looks at the flags)
  if (p.revents & POLLIN) {
    char buf[256];
    const ssize_t got = ::read(STDIN_FILENO, buf, sizeof buf);
    if (got > 0) {
      zero_reads_ = 0;
      in.bytes.assign(buf, static_cast<std::size_t>(got));
      return in;
    }
    // Nothing from a terminal poll() called readable: end of file (a hang-up; EIO on Linux
    // once the other side of the pseudo-terminal is closed). A lone empty read is tolerated.
    if (got < 0 && (errno == EINTR || errno == EAGAIN)) return in;
    if (got < 0 || (p.revents & POLLHUP) || ++zero_reads_ >= 3) in.closed = true;
    return in;
  }
  if (p.revents & (POLLHUP | POLLERR | POLLNVAL)) in.closed = true;
  return in;
}

void RawTerminal::write_all(const std::string& text) {
  const char* p = text.data();
  std::size_t left = text.size();
  while (left > 0) {
    const ssize_t n = ::write(STDOUT_FILENO, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the terminal is gone: nothing to paint on (read() reports it)
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void RawTerminal::paint(const std::vector<std::string>& lines) {
  std::string out = clear_next_ ? "\x1b[2J\x1b[H" : "\x1b[H";
  clear_next_ = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    out += lines[i];
    out += "\x1b[K";
    if (i + 1 < lines.size()) out += "\r\n";
  }
  write_all(out);
}

}  // namespace anguilla::teleop
