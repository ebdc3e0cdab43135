#include "renderer/base/stopwatch.h"

#include <gtest/gtest.h>

#include <chrono>

namespace glint {
namespace {

// Milliseconds, not seconds or microseconds: a time point 250 ms ago is 250 ms (and not far more) ago.
TEST(Stopwatch, ElapsedIsInMilliseconds) {
  const Clock::time_point since = Clock::now() - std::chrono::milliseconds(250);
  const double elapsed = elapsed_ms(since);
  EXPECT_GE(elapsed, 250.0);
  EXPECT_LT(elapsed, 250.0 + 60000.0);
}

}  // namespace
}  // namespace glint
