#pragma once
/// \file
/// KeyDecoder: the bytes a terminal in raw mode sends, as teleop keys.
///
///   W, up arrow      forward         S, down arrow   backward
///   A, left arrow    turn left       D, right arrow  turn right
///   Q                parallel left   E               parallel right
///   + (or =)         faster          - (or _)        slower
///   space            stop at once    Esc, Ctrl-C     stop and quit
///   P                pause / resume the mission (anguilla teleop --mission)
/// Letters in either case. Arrows come as ESC [ A..D or ESC O A..D (application cursor mode);
/// a lone ESC is Esc only once no byte has followed it for `escape_timeout_s` (flush()), so an
/// arrow split across two reads is still an arrow. Other bytes and sequences are kOther.
///
///   KeyDecoder keys;
///   for (Key k : keys.feed(bytes, now)) ...;
///   for (Key k : keys.flush(now)) ...;   // when no input came for a while

#include <string>
#include <string_view>
#include <vector>

namespace anguilla::teleop {

enum class Key {
  kForward,
  kBackward,
  kTurnLeft,
  kTurnRight,
  kParallelLeft,
  kParallelRight,
  kFaster,
  kSlower,
  kStop,
  kQuit,
  kMission,
  kRecover,  ///< R: the operator's explicit recovery after a safe stop (Executor::recover)
  kOther
};
const char* to_string(Key key);

/// The key map as shown on screen and in `anguilla teleop --help`, one line per entry.
const std::vector<std::string>& key_map_lines();

class KeyDecoder {
 public:
  explicit KeyDecoder(double escape_timeout_s = 0.05) : escape_timeout_s_(escape_timeout_s) {}
  /// Decodes `bytes` received at `now` [s, any monotonic clock].
  std::vector<Key> feed(std::string_view bytes, double now);
  /// A pending lone ESC older than the timeout becomes kQuit.
  std::vector<Key> flush(double now);

 private:
  std::string pending_;  ///< an escape sequence not complete yet
  double pending_since_ = 0.0;
  double escape_timeout_s_;
};

}  // namespace anguilla::teleop
