#pragma once
// glint's error policy: input and I/O failures throw one of the types below, each carrying the file, the
// JSON pointer or glTF path, and the exit code (docs/dev/coding-style.md, "Errors and exit codes"). Only cli/main.cpp
// catches them, and `glint batch` (cli/batch_command.cpp), which reports a failed job and goes on to the next.
// Programming errors (broken invariants) use GLINT_CHECK, which aborts: they are bugs, not user errors.
#include <stdexcept>
#include <string>
#include <string_view>

namespace glint {

enum class ExitCode : int {
  success = 0,
  differ = 1,         // comparison failed, or a batch finished with failed jobs
  usage = 2,          // bad command line
  invalid_input = 3,  // scene, image or manifest that cannot be used
  no_backend = 4,     // no usable GL back-end, or a GL limit exceeded
  output_failed = 5,  // an output could not be written
};

class Error : public std::runtime_error {
 public:
  Error(ExitCode code, std::string file, std::string path, std::string message, std::string hint = {});
  ExitCode code() const noexcept { return code_; }
  const std::string& file() const noexcept { return file_; }
  const std::string& path() const noexcept { return path_; }
  const std::string& message() const noexcept { return message_; }
  const std::string& hint() const noexcept { return hint_; }

 private:
  struct Shortened {};  // the parts are already shortened (errors.cpp, shortened_part)
  Error(Shortened, ExitCode code, std::string file, std::string path, std::string message, std::string hint);

  ExitCode code_;
  std::string file_, path_, message_, hint_;
};

// what() is "FILE: PATH: message", leaving out empty parts; main prefixes "glint: error: ". Each part longer than
// 4096 bytes is shortened (shortened_for_message), whatever put it there: no error line repeats a whole file.
struct UsageError : Error {
  explicit UsageError(std::string message, std::string hint = {})
      : Error(ExitCode::usage, {}, {}, std::move(message), std::move(hint)) {}
};
struct InputError : Error {
  InputError(std::string file, std::string path, std::string message, std::string hint = {})
      : Error(ExitCode::invalid_input, std::move(file), std::move(path), std::move(message), std::move(hint)) {}
};
struct BackendError : Error {
  explicit BackendError(std::string message, std::string hint = {})
      : Error(ExitCode::no_backend, {}, {}, std::move(message), std::move(hint)) {}
};
// The GL context was lost (a GPU reset: GL_CONTEXT_LOST): the frame is gone and so is every GL object, so `glint
// batch` goes on with a new context.
struct ContextLostError : BackendError {
  using BackendError::BackendError;
};
struct OutputError : Error {
  OutputError(std::string file, std::string message)
      : Error(ExitCode::output_failed, std::move(file), {}, std::move(message)) {}
};

// `text` as a message shows it (docs/robustness.md, "Bad and hostile files"): whole when it has at most `max_bytes`
// bytes, else its first and last bytes around "…[N bytes]…", cut between UTF-8 characters. A value quoted from a file
// can be 200 MB long; the line that names it stays readable, and so does the memory that holds it.
std::string shortened_for_message(std::string_view text, std::size_t max_bytes = 160);

// `value` in single quotes, shortened as above: how a message quotes a name or a value taken from a file.
std::string quoted_for_message(std::string_view value);

// `text` with every byte that is not part of valid UTF-8 written as U+FFFD, for stderr: a file name is bytes, and
// a terminal or a log reader expects text (batch JSON lines do the same, strict_json.h json_text).
std::string valid_utf8_for_message(std::string_view text);

// "FILE: message" (the message alone when the error names no file): for an error about one file that is reported
// at another's path, as a texture's decoding failure is at the scene's /textures/NAME/file.
std::string message_with_file(const Error& error);

[[noreturn]] void check_failed(const char* expression, const char* file, int line);

}  // namespace glint

#define GLINT_CHECK(condition) \
  ((condition) ? static_cast<void>(0) : ::glint::check_failed(#condition, __FILE__, __LINE__))
