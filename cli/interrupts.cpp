#include "cli/interrupts.h"

#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <thread>

#include "cli/report.h"
#include "renderer/base/atomic_file.h"

extern char** environ;  // NOLINT(readability-redundant-declaration): posix_spawn's environment

namespace glint::cli {
namespace {

constexpr int watched[] = {SIGINT, SIGTERM, SIGHUP};

sigset_t watched_set() {
  sigset_t set;
  sigemptyset(&set);
  for (const int signal : watched) sigaddset(&set, signal);
  return set;
}

const char* signal_name(int signal) {
  switch (signal) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    case SIGHUP:
      return "SIGHUP";
    default:
      return "a signal";
  }
}

struct Handlers {
  std::mutex mutex;
  std::function<void(int)> first, on_abort;
  bool stopping = false;  // the first signal went to `first`
};

Handlers& handlers() {
  static Handlers instance;
  return instance;
}

std::atomic<int> child_process{0};

// Ends the command: the child program first (it may be writing one of the temporaries), then every unfinished
// output's temporary, then one line, and 128 + the signal.
[[noreturn]] void abort_command(int signal) {
  if (const int child = child_process.load(); child > 0) {
    ::kill(child, SIGKILL);
    ::waitpid(child, nullptr, 0);
  }
  const std::vector<std::filesystem::path> removed = abandon_unfinished_outputs();
  std::string what = "no output was unfinished";
  if (!removed.empty()) {
    std::vector<std::string> names;
    names.reserve(removed.size());
    for (const auto& path : removed) names.push_back(path.string());
    what = fmt::format("removed the unfinished output{} {}", removed.size() == 1 ? "" : "s", fmt::join(names, ", "));
  }
  std::fflush(stdout);
  print_message("error", fmt::format("interrupted by {}: {}; every output reported written is whole and kept",
                                     signal_name(signal), what));
  std::fflush(stderr);
  std::_Exit(128 + signal);
}

void wait_for_signals() {
  const sigset_t set = watched_set();
  for (;;) {
    int signal = 0;
    if (sigwait(&set, &signal) != 0) continue;
    std::function<void(int)> first, on_abort;
    {
      Handlers& state = handlers();
      const std::lock_guard lock(state.mutex);
      if (state.first && !state.stopping) {
        state.stopping = true;
        first = state.first;
      } else {
        on_abort = state.on_abort;
      }
    }
    if (first) {
      first(signal);
      continue;
    }
    if (on_abort) on_abort(signal);
    abort_command(signal);
  }
}

}  // namespace

void block_interrupts() {
  const sigset_t set = watched_set();
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
}

void watch_interrupts() {
  block_interrupts();
  std::thread(wait_for_signals).detach();
}

void on_interrupt(std::function<void(int signal)> first, std::function<void(int signal)> on_abort) {
  Handlers& state = handlers();
  const std::lock_guard lock(state.mutex);
  state.first = std::move(first);
  state.on_abort = std::move(on_abort);
  state.stopping = false;
}

int run_program(const std::vector<std::string>& argv) {
  std::vector<char*> arguments;
  arguments.reserve(argv.size() + 1);
  for (const std::string& argument : argv) arguments.push_back(const_cast<char*>(argument.c_str()));
  arguments.push_back(nullptr);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t none, defaults = watched_set();
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attributes, &none);
  posix_spawnattr_setsigdefault(&attributes, &defaults);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  pid_t pid = 0;
  const int error = posix_spawnp(&pid, arguments[0], nullptr, &attributes, arguments.data(), environ);
  posix_spawnattr_destroy(&attributes);
  if (error != 0) {
    errno = error;
    return -1;
  }
  child_process.store(pid);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  child_process.store(0);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? 128 + WTERMSIG(status) : status;
}

}  // namespace glint::cli
