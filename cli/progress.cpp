#include "cli/progress.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cstdio>

namespace glint::cli {
namespace {

std::atomic<ProgressMode> chosen_mode{ProgressMode::automatic};
std::atomic<ProgressLine*> alive_line{nullptr};  // one at a time: glint render's

// Shown only once the work has taken this long (unless forced), so that a quick render prints nothing extra.
constexpr auto quiet_for = std::chrono::seconds(1);
constexpr auto redraw_every = std::chrono::milliseconds(250);

}  // namespace

void set_progress_mode(ProgressMode mode) {
  chosen_mode = mode;
}

void add_progress_flags(CLI::App& command, ProgressFlags& flags) {
  command.add_flag("--progress", flags.progress,
                   "show progress on stderr even when it is not a terminal (one line per stage)");
  command.add_flag("--quiet", flags.quiet, "show no progress, even on a terminal")->excludes("--progress");
}

void set_progress_mode_from(const ProgressFlags& flags) {
  set_progress_mode(flags.quiet      ? ProgressMode::never
                    : flags.progress ? ProgressMode::always
                                     : ProgressMode::automatic);
}

bool progress_forced() {
  return chosen_mode.load() == ProgressMode::always;
}

bool progress_wanted() {
  switch (chosen_mode.load()) {
    case ProgressMode::always:
      return true;
    case ProgressMode::never:
      return false;
    case ProgressMode::automatic:
      break;
  }
  return isatty(STDERR_FILENO) != 0;
}

std::string progress_bar(double fraction, char empty, int columns) {
  const int filled = std::clamp(static_cast<int>(fraction * columns), 0, columns);
  return "[" + std::string(static_cast<std::size_t>(filled), '#') +
         std::string(static_cast<std::size_t>(columns - filled), empty) + "]";
}

void clear_progress_line() {
  if (ProgressLine* line = alive_line.load()) line->clear();
}

ProgressLine::ProgressLine() : active_(progress_wanted()), terminal_(isatty(STDERR_FILENO) != 0) {
  if (!active_ || !terminal_) return;
  alive_line = this;  // a log (--progress without a terminal) gets a line per stage instead
  drawer_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      if (progress_forced() || std::chrono::steady_clock::now() - start_ >= quiet_for) draw_locked();
      wake_.wait_for(lock, redraw_every);
    }
  });
}

ProgressLine::~ProgressLine() {
  if (!active_) return;
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (drawer_.joinable()) drawer_.join();
  ProgressLine* self = this;
  alive_line.compare_exchange_strong(self, nullptr);
  if (drawn_) {
    std::fputs("\r\033[K", stderr);  // cleared for what follows ("wrote ...")
    std::fflush(stderr);
  }
}

void ProgressLine::stage(std::string name, std::optional<double> fraction) {
  if (!active_) return;
  const std::lock_guard lock(mutex_);
  stage_ = std::move(name);
  fraction_ = fraction;
  if (!terminal_) draw_locked();  // --progress into a log: one line per stage
}

void ProgressLine::fraction(double done) {
  if (!active_) return;
  const std::lock_guard lock(mutex_);
  fraction_ = done;
}

void ProgressLine::clear() {
  if (!active_) return;
  const std::lock_guard lock(mutex_);
  if (drawn_) {
    std::fputs("\r\033[K", stderr);
    std::fflush(stderr);
    drawn_ = false;
  }
  stage_.clear();  // not drawn again until the next stage
}

void ProgressLine::draw_locked() {
  if (stage_.empty()) return;
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  std::string bar;
  if (fraction_)
    bar = " " + progress_bar(*fraction_, ' ') + " " + std::to_string(static_cast<int>(*fraction_ * 100)) + "%";
  std::fprintf(stderr, "%sglint: %s%s, %.1f s%s", terminal_ ? "\r\033[K" : "", stage_.c_str(), bar.c_str(), seconds,
               terminal_ ? "" : "\n");
  std::fflush(stderr);
  drawn_ = terminal_;
}

}  // namespace glint::cli
