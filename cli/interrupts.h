#pragma once
// SIGINT, SIGTERM and SIGHUP (docs/cli.md, "Interrupted commands"): one thread takes them, so that what an interrupt
// does may lock, allocate and print as any code does. Unless a command asked otherwise, the first one ends the command
// at once: every temporary of an output not yet in place is removed (abandon_unfinished_outputs), the outputs already
// in place are kept, one line says so, and the exit status is 128 + the signal (130, 143, 129), as shells count.
#include <functional>
#include <string>
#include <vector>

namespace glint::cli {

// Blocks the three signals in the calling thread, which every thread started later (and a program it execs)
// inherits. Called first thing in main, before any other thread exists.
void block_interrupts();
// Starts the thread that waits for them (blocking them first, if block_interrupts was not called).
void watch_interrupts();

// A command that can stop cleanly (`glint batch`: after the job in flight) gives what the first signal does instead;
// it runs on the watching thread. A second signal then ends the command at once, as above, after `on_abort` (which
// may print what was cut short). Empty functions: back to ending at once.
void on_interrupt(std::function<void(int signal)> first, std::function<void(int signal)> on_abort = {});

// Runs `argv` (argv[0] looked up on the PATH) and waits for it: its exit status, or 128 + the signal that ended it;
// -1 with errno set when it cannot start. The child gets the signals as a program expects them (unblocked, default
// actions), and an interrupt of this process ends it too before the temporaries it may be writing are removed.
int run_program(const std::vector<std::string>& argv);

}  // namespace glint::cli
