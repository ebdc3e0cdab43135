#pragma once
// The one clock phases are timed with (--stats, --json's timings_ms, the frame loop's statistics).
#include <chrono>

namespace glint {

using Clock = std::chrono::steady_clock;

// Milliseconds from `since` to now.
inline double elapsed_ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

}  // namespace glint
