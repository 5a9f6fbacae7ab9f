#pragma once
/// \file
/// with_file_size_limit: runs `fn` with RLIMIT_FSIZE lowered to `bytes` (writes beyond it fail
/// with EFBIG, SIGXFSZ ignored), as a full disk would make them fail; restores both after.

#include <sys/resource.h>

#include <csignal>

#include <gtest/gtest.h>

namespace anguilla::testing {

template <typename Fn>
void with_file_size_limit(rlim_t bytes, Fn&& fn) {
  rlimit saved{};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &saved), 0);
  const auto old_handler = std::signal(SIGXFSZ, SIG_IGN);  // EFBIG instead of the signal
  rlimit small = saved;
  small.rlim_cur = bytes;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &small), 0);
  fn();
  setrlimit(RLIMIT_FSIZE, &saved);
  std::signal(SIGXFSZ, old_handler);
}

}  // namespace anguilla::testing
