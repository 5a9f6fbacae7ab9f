#include "runtime/teleop/key_decoder.h"

namespace anguilla::teleop {

const char* to_string(Key key) {
  switch (key) {
    case Key::kForward:
      return "forward";
    case Key::kBackward:
      return "backward";
    case Key::kTurnLeft:
      return "turn_left";
    case Key::kTurnRight:
      return "turn_right";
    case Key::kParallelLeft:
      return "parallel_left";
    case Key::kParallelRight:
      return "parallel_right";
    case Key::kFaster:
      return "faster";
    case Key::kSlower:
      return "slower";
    case Key::kStop:
      return "stop";
    case Key::kQuit:
      return "quit";
    case Key::kMission:
      return "mission";
    case Key::kRecover:
      return "recover";
    case Key::kOther:
      return "other";
  }
  return "?";
}

const std::vector<std::string>& key_map_lines() {
  static const std::vector<std::string> lines = {
      "W / Up      forward          S / Down    backward",
      "A / Left    turn left        D / Right   turn right",
      "Q           parallel left    E           parallel right",
      "+ / -       speed up / down  Space       stop at once (joints held)",
      "Esc, Ctrl-C stop and quit    P           pause / resume the mission (--mission)",
      "R           recover after a safe stop (faults reset, drives re-enabled)",
  };
  return lines;
}

namespace {

Key plain(char c) {
  switch (c) {
    case 'w':
    case 'W':
      return Key::kForward;
    case 's':
    case 'S':
      return Key::kBackward;
    case 'a':
    case 'A':
      return Key::kTurnLeft;
    case 'd':
    case 'D':
      return Key::kTurnRight;
    case 'q':
    case 'Q':
      return Key::kParallelLeft;
    case 'e':
    case 'E':
      return Key::kParallelRight;
    case '+':
    case '=':
      return Key::kFaster;
    case '-':
    case '_':
      return Key::kSlower;
    case ' ':
      return Key::kStop;
    case 'p':
    case 'P':
      return Key::kMission;
    case 'r':
    case 'R':
      return Key::kRecover;
    case 0x03:  // Ctrl-C in raw mode
      return Key::kQuit;
    default:
      return Key::kOther;
  }
}

Key arrow(char c) {
  switch (c) {
    case 'A':
      return Key::kForward;
    case 'B':
      return Key::kBackward;
    case 'C':
      return Key::kTurnRight;
    case 'D':
      return Key::kTurnLeft;
    default:
      return Key::kOther;
  }
}

}  // namespace

std::vector<Key> KeyDecoder::feed(std::string_view bytes, double now) {
  std::vector<Key> out;
  for (const char c : bytes) {
    if (pending_.empty()) {
      if (c == 0x1b) {
        pending_.push_back(c);
        pending_since_ = now;
      } else {
        out.push_back(plain(c));
      }
      continue;
    }
    pending_.push_back(c);
    if (pending_.size() == 2) {
      if (c == '[' || c == 'O') continue;
      // ESC then another key: Esc, and the key on its own.
      pending_.clear();
      out.push_back(Key::kQuit);
      if (c == 0x1b) {
        pending_.push_back(c);
        pending_since_ = now;
      } else {
        out.push_back(plain(c));
      }
      continue;
    }
    // CSI / SS3: parameters (digits, ';') until a final byte in 0x40..0x7e.
    if ((c >= '0' && c <= '9') || c == ';') {
      if (pending_.size() > 16) {  // not a key sequence: drop it
        pending_.clear();
        out.push_back(Key::kOther);
      }
      continue;
    }
    out.push_back(pending_.size() == 3 ? arrow(c) : Key::kOther);
    pending_.clear();
  }
  return out;
}

std::vector<Key> KeyDecoder::flush(double now) {
  if (pending_.empty() || now - pending_since_ < escape_timeout_s_) return {};
  const bool lone_escape = pending_.size() == 1;
  pending_.clear();
  return {lone_escape ? Key::kQuit : Key::kOther};
}

}  // namespace anguilla::teleop
