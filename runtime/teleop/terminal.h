#pragma once
/// \file
/// RawTerminal: the controlling terminal of `anguilla teleop` in raw mode (termios: no line
/// buffering, no echo, no signals from keys, so Ctrl-C arrives as a byte), painted with ANSI
/// escapes on the alternate screen, the cursor hidden. The destructor restores everything.
/// Input is read with poll(); end of file or a hang-up is reported (a terminal that goes away
/// must stop the eel). Signals: SIGWINCH marks a resize (full redraw), SIGHUP a hang-up,
/// SIGINT / SIGTERM a quit; the handlers only set flags (signals()).
///
///   RawTerminal term;                       // throws if stdin is not a terminal
///   auto in = term.read(0.05);              // bytes, or in.closed
///   term.paint(render_screen(view, term.columns(), term.rows()));

#include <atomic>
#include <string>
#include <vector>

#include <termios.h>

namespace anguilla::teleop {

/// Flags set by the signal handlers install_signal_flags() installs.
struct SignalFlags {
  std::atomic<bool> resized{false}, hangup{false}, interrupted{false};
};
SignalFlags& signals();
/// SIGWINCH, SIGHUP, SIGINT, SIGTERM -> signals(); `hangup` false leaves SIGHUP ignored
/// (--headless: no terminal to lose). SIGPIPE is ignored (a closed terminal is reported by
/// read(), not by a signal).
void install_signal_flags(bool hangup);
void restore_default_signals();

class RawTerminal {
 public:
  RawTerminal();
  ~RawTerminal();
  RawTerminal(const RawTerminal&) = delete;
  RawTerminal& operator=(const RawTerminal&) = delete;

  struct Input {
    std::string bytes;
    bool closed = false;  ///< end of file or hang-up: the terminal is gone
  };
  /// Waits at most `timeout_s` for input.
  Input read(double timeout_s);
  /// Paints `lines` over the whole screen (a resize is repainted from blank).
  void paint(const std::vector<std::string>& lines);
  int columns() const { return cols_; }
  int rows() const { return rows_; }
  /// Re-reads the size (after SIGWINCH).
  void update_size();

 private:
  void write_all(const std::string& text);
  termios saved_{};
  bool raw_ = false;
  bool clear_next_ = true;
  int zero_reads_ = 0;
  int cols_ = 80, rows_ = 24;
};

}  // namespace anguilla::teleop
