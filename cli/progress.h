#pragma once
// Progress on a terminal for long work (docs/cli.md, "Progress"): one line on stderr, redrawn in place, that names
// the stage ("drawing 8192x8192", "encoding out.png"), how far it is where that is known (bands drawn, the reference
// engine's rows) and the time so far. By default it appears only when stderr is a terminal and the work has taken
// a second already, so short renders and pipelines see nothing; --progress shows it from the start anywhere,
// --quiet never.
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

// Declared, not included: CLI11 costs ~4 s of compile time in every file that includes it, and the files that
// report progress (render_job.cpp, report.cpp) build no command line.
namespace CLI {
class App;
}

namespace glint::cli {

enum class ProgressMode { automatic, always, never };

// The process's choice, from --progress and --quiet (automatic: stderr is a terminal).
void set_progress_mode(ProgressMode mode);
// --progress and --quiet on `command`, read by set_progress_mode_from before the command runs.
struct ProgressFlags {
  bool progress = false;
  bool quiet = false;
};
void add_progress_flags(CLI::App& command, ProgressFlags& flags);
void set_progress_mode_from(const ProgressFlags& flags);
bool progress_wanted();
bool progress_forced();

// A bar of `columns` characters, `fraction` of them '#' and the rest `empty`, between brackets: "[####....]".
std::string progress_bar(double fraction, char empty, int columns = 30);

// Clears the line of the ProgressLine alive, if any, before other text goes to stderr or stdout (print_message
// calls it), so that "wrote ..." or a warning never lands on the end of it; the line comes back at its next stage.
void clear_progress_line();

class ProgressLine {
 public:
  // Starts the redrawing thread when progress is wanted; otherwise every call is a no-op.
  ProgressLine();
  ~ProgressLine();  // clears the line
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  void stage(std::string name, std::optional<double> fraction = std::nullopt);
  void fraction(double done);
  void clear();

 private:
  void draw_locked();

  bool active_ = false;
  bool terminal_ = false;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  bool drawn_ = false;
  std::string stage_;
  std::optional<double> fraction_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::thread drawer_;
};

}  // namespace glint::cli
