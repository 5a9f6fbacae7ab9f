#include "runtime/teleop/key_decoder.h"

#include <gtest/gtest.h>

namespace anguilla::teleop {
namespace {

using K = Key;

TEST(KeyDecoder, LettersInEitherCase) {
  KeyDecoder d;
  EXPECT_EQ(d.feed("wWsSaAdDqQeE+=-_ ", 0.0),
            (std::vector<Key>{K::kForward, K::kForward, K::kBackward, K::kBackward, K::kTurnLeft,
                              K::kTurnLeft, K::kTurnRight, K::kTurnRight, K::kParallelLeft,
                              K::kParallelLeft, K::kParallelRight, K::kParallelRight, K::kFaster,
                              K::kFaster, K::kSlower, K::kSlower, K::kStop}));
  EXPECT_EQ(d.feed("x", 0.0), std::vector<Key>{K::kOther});
  EXPECT_EQ(d.feed("pP", 0.0), (std::vector<Key>{K::kMission, K::kMission}));
  EXPECT_EQ(d.feed("\x03", 0.0), std::vector<Key>{K::kQuit});
}

TEST(KeyDecoder, ArrowsInBothCursorModes) {
  KeyDecoder d;
  EXPECT_EQ(d.feed("\x1b[A\x1b[B\x1b[C\x1b[D", 0.0),
            (std::vector<Key>{K::kForward, K::kBackward, K::kTurnRight, K::kTurnLeft}));
  EXPECT_EQ(d.feed("\x1bOA\x1bOD", 0.0), (std::vector<Key>{K::kForward, K::kTurnLeft}));
}

TEST(KeyDecoder, ArrowSplitAcrossReadsIsStillAnArrow) {
  KeyDecoder d(0.05);
  EXPECT_TRUE(d.feed("\x1b", 0.0).empty());
  EXPECT_TRUE(d.flush(0.01).empty());  // not yet a lone Esc
  EXPECT_TRUE(d.feed("[", 0.02).empty());
  EXPECT_EQ(d.feed("A", 0.03), std::vector<Key>{K::kForward});
}

TEST(KeyDecoder, LoneEscapeAfterTheTimeoutQuits) {
  KeyDecoder d(0.05);
  EXPECT_TRUE(d.feed("\x1b", 1.0).empty());
  EXPECT_TRUE(d.flush(1.04).empty());
  EXPECT_EQ(d.flush(1.06), std::vector<Key>{K::kQuit});
  EXPECT_TRUE(d.flush(2.0).empty());
}

TEST(KeyDecoder, EscapeFollowedByALetterIsEscThenTheLetter) {
  KeyDecoder d;
  EXPECT_EQ(d.feed("\x1bw", 0.0), (std::vector<Key>{K::kQuit, K::kForward}));
}

TEST(KeyDecoder, OtherSequencesAreIgnoredAndDoNotSwallowKeys) {
  KeyDecoder d;
  // Ctrl-Up (ESC [ 1 ; 5 A), F5 (ESC [ 1 5 ~), then w.
  EXPECT_EQ(d.feed("\x1b[1;5A\x1b[15~w", 0.0),
            (std::vector<Key>{K::kOther, K::kOther, K::kForward}));
}

TEST(KeyDecoder, KeyMapNamesEveryKey) {
  std::string all;
  for (const std::string& l : key_map_lines()) all += l + "\n";
  for (const char* k : {"W", "Up", "S", "Down", "A", "Left", "D", "Right", "Q", "E", "+", "-",
                        "Space", "Esc", "Ctrl-C", "P"})
    EXPECT_NE(all.find(k), std::string::npos) << k;
}

}  // namespace
}  // namespace anguilla::teleop
