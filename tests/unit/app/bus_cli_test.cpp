#include "runtime/app/bus_cli.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace anguilla::app {
namespace {

using namespace std::chrono_literals;

// Ctrl-C is process-wide and stays: each case that raises SIGINT runs in a child process
// (EXPECT_EXIT), which prints the message of the Interrupted it caught and exits 0, or
// exits 1 if the wait ended otherwise.
template <typename Wait>
[[noreturn]] void report(Wait wait) {
  try {
    wait();
  } catch (const Interrupted& e) {
    std::fprintf(stderr, "caught: %s\n", e.what());
    std::_Exit(0);
  }
  std::fprintf(stderr, "the wait ended without Interrupted\n");
  std::_Exit(1);
}

TEST(WaitFor, CtrlCThrowsTheCallersMessageInsteadOfReturning) {
  // No timeout: before the fix, the interrupted wait returned false like a timeout would.
  EXPECT_EXIT(report([] {
                (void)wait_for(
                    [] {
                      ::kill(::getpid(), SIGINT);  // process-wide, as a Ctrl-C
                      return false;
                    },
                    0s, "interrupted while waiting for readers of rt/eel/pose");
              }),
              testing::ExitedWithCode(0),
              "caught: interrupted while waiting for readers of rt/eel/pose");
  // A blocking done(), as Fast DDS's wait for acknowledgments asked in slices, with a timeout.
  EXPECT_EXIT(report([] {
                (void)wait_for(
                    [] {
                      ::kill(::getpid(), SIGTERM);
                      return false;
                    },
                    1000s, "stop");
              }),
              testing::ExitedWithCode(0), "caught: stop");
}

TEST(WaitFor, DoneWinsOverACtrlCThatCameWithIt) {
  // done() true at once: no interruption to report even after SIGINT arrived before the wait.
  EXPECT_EXIT(report([] {
                (void)wait_for([] { return false; }, 1ms, "");  // installs the handler
                ::kill(::getpid(), SIGINT);  // process-wide, as a Ctrl-C
                std::_Exit(wait_for([] { return true; }, 0s, "x") ? 4 : 5);
              }),
              testing::ExitedWithCode(4), "");
}

TEST(WaitOut, CtrlCEndsLingerAndSleep) {
  EXPECT_EXIT(report([] {
                (void)wait_for([] { return false; }, 1ms, "");
                ::kill(::getpid(), SIGINT);  // process-wide, as a Ctrl-C
                wait_out(1000s, "interrupted during --linger 1000");
              }),
              testing::ExitedWithCode(0), "caught: interrupted during --linger 1000");
  EXPECT_EXIT(report([] {
                (void)wait_for([] { return false; }, 1ms, "");
                ::kill(::getpid(), SIGINT);  // process-wide, as a Ctrl-C
                sleep_until(std::chrono::steady_clock::now() + 1000s, "between samples");
              }),
              testing::ExitedWithCode(0), "caught: between samples");
}

// Without Ctrl-C (this process never raises it): a timeout is false, not an exception.
TEST(WaitFor, TimeoutReturnsFalseAndDoneTrue) {
  EXPECT_FALSE(wait_for([] { return false; }, 20ms, "x"));
  EXPECT_TRUE(wait_for([] { return true; }, 0s, "x"));
  int calls = 0;
  EXPECT_TRUE(wait_for([&] { return ++calls == 3; }, 0s, "x"));
  EXPECT_EQ(calls, 3);
  EXPECT_NO_THROW(wait_out(0s, "x"));
  EXPECT_NO_THROW(sleep_until(std::chrono::steady_clock::now(), "x"));
}

}  // namespace
}  // namespace anguilla::app
