// `glint batch MANIFEST`: many jobs in one process and one GL context (docs/batch.md, "Batch rendering"). Each job is
// rendered as `glint render` would render it (cli/render_job.h); a job that fails is reported and the batch goes
// on. The manifest is read and checked whole before the first job renders: a line that is not a job, or two jobs
// that would write the same file, stop the batch before any work is done.
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <future>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "cli/coco_output.h"
#include "cli/commands.h"
#include "cli/interrupts.h"
#include "cli/option_parsing.h"
#include "cli/progress.h"
#include "cli/render_job.h"
#include "cli/report.h"
#include "renderer/base/atomic_file.h"
#include "renderer/base/errors.h"
#include "renderer/base/file_confinement.h"
#include "renderer/base/stopwatch.h"
#include "renderer/base/strict_json.h"
#include "renderer/batch/manifest.h"
#include "renderer/batch/output_template.h"
#include "renderer/batch/shard.h"

namespace glint::cli {
namespace {

struct BatchArguments {
  std::string manifest;
  std::unique_ptr<RenderOptionBindings> options;
  std::string shard;
  std::optional<int> shard_count;
  bool skip_existing = false;
  ProgressFlags progress;
  std::optional<double> job_timeout;         // seconds
  std::optional<std::string> coco;           // --coco FILE (docs/passes.md, "COCO")
  std::string coco_categories = "material";  // --coco-categories
  // Set by the batch itself when it restarts past a job that timed out (see Watchdog): the first job to run, and
  // "done,failed,skipped,rendered,elapsed_ms" so far.
  std::optional<std::size_t> resume_at;
  std::string resume_state;
};

// --job-timeout S (docs/batch.md, "Batch rendering"): a GL or reference render cannot be interrupted from another
// thread, so a job that runs past S seconds is reported as failed by this watchdog, its temporary files are removed,
// and the process execs itself to go on with the next job: the kernel ends the stuck threads, and the new process
// carries the counts so far.
class Watchdog {
 public:
  struct Job {
    std::size_t index = 0;
    nlohmann::json line;  // the job's JSON line as far as it is known
    std::string location;
    std::vector<std::string> outputs;
  };
  using Restart = std::function<void(const Job& job)>;  // reports the job and execs; never returns

  Watchdog(double seconds, Restart restart)
      : limit_(std::chrono::duration<double>(seconds)), restart_(std::move(restart)), thread_([this] { watch(); }) {
    thread_.detach();  // it ends with the process
  }
  Watchdog(const Watchdog&) = delete;
  Watchdog& operator=(const Watchdog&) = delete;

  void started(Job job) {
    const std::lock_guard lock(mutex_);
    job_ = std::move(job);
    deadline_ =
        std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(limit_);
    changed_.notify_all();
  }
  // False when the watchdog has already cut the job short: the process is about to restart, and the caller must
  // not report the job (or anything else) itself.
  bool finished() {
    const std::lock_guard lock(mutex_);
    if (fired_) return false;
    job_.reset();
    changed_.notify_all();
    return true;
  }

 private:
  void watch() {
    std::unique_lock lock(mutex_);
    for (;;) {
      if (!job_) {
        changed_.wait(lock);
      } else if (changed_.wait_until(lock, deadline_) == std::cv_status::timeout && job_ &&
                 std::chrono::steady_clock::now() >= deadline_) {
        fired_ = true;
        restart_(*job_);  // under the lock: finished() cannot return, so the batch's counts stay as they are
      }
    }
  }

  std::chrono::duration<double> limit_;
  Restart restart_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<Job> job_;
  bool fired_ = false;
  std::chrono::steady_clock::time_point deadline_;
  std::thread thread_;  // declared last: it starts once the rest is built
};

// This process's own command line, as it was started.
std::vector<std::string> own_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  std::vector<std::string> words;
  for (std::string word; std::getline(in, word, '\0');) words.push_back(word);
  return words;
}

// The temporary files AtomicOutputs::reserve made for `output` (".NAME.glint-XXXXXX.EXT" beside it).
void remove_temporaries_of(const std::string& output) {
  const std::filesystem::path final_path = std::filesystem::absolute(output).lexically_normal();
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(final_path.parent_path(), error)) {
    const std::filesystem::path& file = entry.path();
    if (file != final_path && final_path_for(file) == final_path) std::filesystem::remove(file, error);
  }
}

// SIGINT, SIGTERM and SIGHUP (cli/interrupts.h): the first lets the jobs in flight finish (their outputs are renamed
// into place whole, or not at all) and then stops the batch; a second ends it at once, its unfinished outputs removed.
std::atomic<int> stop_signal{0};

std::vector<ManifestLine> read_manifest(const std::string& manifest, std::string& name) {
  if (manifest == "-") {
    name = "stdin";
    return read_manifest_lines(std::cin, name);
  }
  name = manifest;
  std::ifstream in(manifest);
  if (!in) throw InputError(manifest, "", "cannot read the manifest: no such file or not readable");
  return read_manifest_lines(in, name);
}

// A file's identity within one batch: the hash of its absolute, normal path. A batch of a million jobs keeps
// 8 bytes a file, not the paths.
// Lexical, against the working folder read once: the check of two jobs writing one file runs over every line of the
// manifest, whatever the shard, so it makes no system call per line.
std::size_t file_key(const std::string& file) {
  static const std::filesystem::path working_folder = std::filesystem::current_path();
  return std::hash<std::string>{}((working_folder / file).lexically_normal().string());
}

// Whether `path` leaves the working folder as written (".." or an absolute path elsewhere), without asking the
// filesystem: checked on every shard for every line, where resolving links is left to the shard that runs the job.
bool lexically_outside(const std::filesystem::path& path) {
  // The usual case first, with no path arithmetic: a relative name with no ".." anywhere stays inside.
  const std::string& text = path.native();
  if (!text.empty() && text.front() != '/' && text.find("..") == std::string::npos) return false;
  static const std::filesystem::path working_folder = std::filesystem::current_path();
  const std::filesystem::path relative = (working_folder / path).lexically_normal().lexically_relative(working_folder);
  return relative.empty() || *relative.begin() == "..";
}

// The files a manifest names, scenes and outputs alike, stay inside the working folder (where its relative paths
// start) unless the command line says --allow-external; a job cannot say it for itself (docs/robustness.md, "Bad and
// hostile files").
FileConfinement manifest_confinement(bool allow_external) {
  return {{},
          "the working folder",
          allow_external,
          "run glint batch from a folder that holds the files, or pass --allow-external to glint batch"};
}

// What the manifest may not say, found before anything renders: a bad output template, a job choosing the GL
// back-end (the batch's one context is the command line's) or widening its own file access, a file outside the
// working folder, two jobs writing one file. Files named through {scene} or {camera} are known only once their scene
// is loaded; run_batch checks those (where they lie, and who else writes them) as it goes. Every line is parsed and
// checked for what it says (a syntax error, a key it may not set, a NUL or a path that leaves the working folder as
// written, two jobs writing one file stay errors of the whole manifest, on every shard); where its files lie through
// symbolic links is resolved only for the jobs of `shard`, since resolving asks the filesystem and a million-line
// manifest split a million ways must not pay that a million times on each machine.
void check_manifest(const std::vector<ManifestLine>& lines, const std::string& name, bool allow_external,
                    const Shard& shard) {
  const FileConfinement confinement = manifest_confinement(allow_external);
  std::unordered_map<std::size_t, std::size_t> writers;  // file_key -> the manifest line that writes it
  writers.reserve(lines.size());
  for (const ManifestLine& line : lines) {
    const BatchJob job = parse_job(line, name);
    const bool resolved_here = shard.takes(line.index);
    const std::string location = manifest_location(name, job.line);
    if (job.options.backend || job.options.device)
      throw InputError(location, job.options.backend ? "/backend" : "/device",
                       "the batch renders every job with one GL context",
                       "give --backend and --device on the glint batch command line");
    if (job.options.allow_external.value_or(false))
      throw InputError(location, "/allow_external", "a manifest cannot widen what its own files may reach",
                       "give --allow-external on the glint batch command line");
    const auto confine = [&](const std::filesystem::path& path, const std::string& pointer) {
      if (resolved_here || lexically_outside(path)) {
        confine_path(path, confinement, location, pointer, quoted_for_message(path.string()));
      } else {
        refuse_nul(path.native(), location, pointer);
      }
    };
    if (job.scene) confine(*job.scene, "/scene");
    const TemplateValues values = file_template_values(job.scene, job.index);
    std::vector<std::pair<std::string, std::string>> files;  // each pattern and its pointer in the job
    for (std::size_t i = 0; i < job.outputs.size(); ++i)
      files.emplace_back(job.outputs[i], fmt::format("/outputs/{}", i));
    if (job.camera_json) files.emplace_back(*job.camera_json, "/camera_json");
    for (const auto& [pattern, pointer] : files) {
      TemplateFields fields;
      try {
        fields = template_fields(pattern);
      } catch (const UsageError& error) {
        throw InputError(location, pointer, error.message(), error.hint());
      }
      // {scene} and {camera} are known only once the scene is loaded; a stand-in checks the rest of the path here,
      // and run_batch checks the real names (a folder of that name may be a symbolic link pointing out).
      TemplateValues stand_in = values;
      stand_in.scene = stand_in.camera = stand_in.pass = std::string(1, '_');
      const std::string written = expand_output_template(pattern, stand_in);
      confine(written, pointer);
      if (fields.scene || fields.camera) continue;
      const std::string file = expand_output_template(pattern, values);
      const auto [at, first] = writers.emplace(file_key(file), job.line);
      if (!first && at->second != job.line)
        throw InputError(location, pointer,
                         fmt::format("writes {}, which line {} writes too",
                                     std::filesystem::absolute(file).lexically_normal().string(), at->second),
                         "give each job its own files ({index} in a name makes it the job's)");
    }
  }
}

bool all_exist(const std::vector<std::string>& files) {
  return std::all_of(files.begin(), files.end(), [](const std::string& file) {
    std::error_code ignored;
    return std::filesystem::is_regular_file(file, ignored);
  });
}

// The batch's progress (docs/cli.md, "Progress"): done/total, rate, ETA, failures. On a terminal, a bar redrawn in
// place after each job; into a log (--progress without a terminal), the same words as a line of their own every
// few seconds and at the end, with no carriage returns or escape codes for the log to keep.
class BatchProgress {
 public:
  explicit BatchProgress(bool wanted) : wanted_(wanted), terminal_(isatty(STDERR_FILENO) != 0) {}

  // Before other text goes to stderr: the bar's line is cleared so that the text starts a line of its own.
  void clear() const {
    if (wanted_ && terminal_) std::fputs("\r\033[K", stderr);
  }

  void draw(std::size_t done, std::size_t total, std::size_t failed, double seconds) {
    if (!wanted_) return;
    if (!terminal_) {
      if (done < total && last_logged_ && seconds - *last_logged_ < log_every_seconds) return;
      last_logged_ = seconds;
      last_logged_done_ = done;
    }
    const double fraction = total ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
    const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0.0;
    const std::string eta =
        rate > 0 && done < total ? fmt::format(", ETA {:.0f} s", static_cast<double>(total - done) / rate) : "";
    const std::string failures = failed ? fmt::format(", {} failed", failed) : "";
    if (terminal_) {
      std::fprintf(stderr, "\rglint: batch %s %zu/%zu jobs, %.1f images/s%s%s\033[K",
                   progress_bar(fraction, '.').c_str(), done, total, rate, eta.c_str(), failures.c_str());
    } else {
      std::fprintf(stderr, "glint: batch %zu/%zu jobs, %.1f images/s%s%s, %.1f s\n", done, total, rate, eta.c_str(),
                   failures.c_str(), seconds);
    }
    std::fflush(stderr);
  }

  // The end of the batch: the bar's line ended; a log has its last count.
  void finish(std::size_t done, std::size_t total, std::size_t failed, double seconds) {
    if (!wanted_) return;
    if (terminal_) {
      std::fputs("\n", stderr);
    } else if (last_logged_done_ != done) {
      last_logged_.reset();
      draw(done, total, failed, seconds);
    }
  }

 private:
  static constexpr double log_every_seconds = 5.0;
  bool wanted_;
  bool terminal_;
  std::optional<double> last_logged_;  // a log's last line, in seconds since the batch began
  std::optional<std::size_t> last_logged_done_;
};

nlohmann::json timings_json(const Timings& t, double total_ms) {
  return {{"load", t.load_ms}, {"context", t.context_ms},   {"compile", t.compile_ms}, {"upload", t.upload_ms},
          {"draw", t.draw_ms}, {"readback", t.readback_ms}, {"encode", t.encode_ms},   {"total", total_ms}};
}

int run_batch(const BatchArguments& arguments) {
  const auto batch_start = Clock::now();
  std::string name;
  const std::vector<ManifestLine> jobs = read_manifest(arguments.manifest, name);
  const RenderOptions defaults = arguments.options->layer();
  const Shard shard =
      arguments.shard.empty() ? Shard{} : parse_shard(arguments.shard, arguments.shard_count, process_environment);
  if (arguments.shard.empty() && arguments.shard_count)
    throw UsageError("--shard-count goes with --shard auto (a Kubernetes Indexed Job)");
  check_manifest(jobs, name, defaults.allow_external.value_or(false), shard);
  // Reserved before any job renders; each shard writes its own file, which glint coco merge joins.
  std::optional<CocoOutput> coco;
  if (arguments.coco) {
    if (arguments.job_timeout)
      throw UsageError("--coco collects the annotations in one process, and --job-timeout restarts it",
                       "leave out --job-timeout, or shard the batch and merge the shards' files");
    coco.emplace(shard_coco_path(*arguments.coco, shard.index, shard.count));
  }
  if (arguments.job_timeout && arguments.manifest == "-")
    throw UsageError(
        "--job-timeout needs a manifest file: after a job that timed out the batch restarts itself "
        "and reads the manifest again");
  std::vector<const ManifestLine*> mine;
  std::size_t shard_jobs = 0;  // this shard's, including those done before a restart
  for (const ManifestLine& line : jobs) {
    if (!shard.takes(line.index)) continue;
    ++shard_jobs;
    if (!arguments.resume_at || line.index >= *arguments.resume_at) mine.push_back(&line);
  }

  set_progress_mode_from(arguments.progress);
  BatchProgress progress(progress_wanted());
  const bool json_lines = isatty(STDOUT_FILENO) == 0;
  // The jobs begun and not yet reported, by index: a second signal reports them "interrupted". Each line is printed
  // under the lock, so that a job is reported once, one way or the other.
  std::mutex unreported_mutex;
  std::map<std::size_t, nlohmann::json> unreported;
  std::atomic<std::size_t> rendering{0};  // the job being rendered, for the first signal's message
  on_interrupt(
      [&](int signal) {
        stop_signal.store(signal);
        progress.clear();
        print_message("note", fmt::format("stopping after job {} (the jobs in flight finish); send the signal again "
                                          "(press Ctrl-C again) to abort",
                                          rendering.load()));
        std::fflush(stderr);
      },
      [&](int /*signal*/) {
        unreported_mutex.lock();  // NOLINT(bugprone-unused-return-value): held until the process ends
        for (auto& [index, line] : unreported) {
          line["status"] = "interrupted";
          if (json_lines) std::printf("%s\n", json_text(line).c_str());
        }
        std::fflush(stdout);
      });
  // The handlers above reach this function's locals: gone with them, however it ends.
  struct ForgetHandlers {
    ForgetHandlers() = default;
    ForgetHandlers(const ForgetHandlers&) = delete;
    ForgetHandlers& operator=(const ForgetHandlers&) = delete;
    ~ForgetHandlers() { on_interrupt({}, {}); }
  } forget_handlers;
  // 8 MiB MSAA bands: measured on the built-in scene at 800x600, 100 jobs, 38.9 images/s against 34-35 with one
  // render's 1.4 MiB bands and 36.3 with the whole frame at once (docs/batch.md, "Batch throughput").
  constexpr std::size_t batch_band_bytes = std::size_t{8} << 20;
  JobRenderer renderer(4, batch_band_bytes);
  std::unordered_set<std::size_t> written;  // file_key of every file this batch writes
  std::size_t done = 0, failed = 0, skipped = 0, rendered = 0;
  double earlier_ms = 0.0;  // the batch's time before a restart
  if (!arguments.resume_state.empty()) {
    std::istringstream state(arguments.resume_state);
    char comma = 0;
    state >> done >> comma >> failed >> comma >> skipped >> comma >> rendered >> comma >> earlier_ms;
  }
  const auto batch_ms = [&] { return earlier_ms + elapsed_ms(batch_start); };
  std::string gl_renderer;

  // A finished job's line: on stdout when it is not a terminal, the failure on stderr, the progress bar redrawn.
  const auto report = [&](nlohmann::json& line, const std::string& location, const Error* error) {
    if (error) {
      ++failed;
      line["status"] = "failed";
      line["error"] = error->what();
      line["exit_code"] = static_cast<int>(error->code());
      progress.clear();
      print_message("error", fmt::format("{} (job {}): {}", location, line["job"].get<std::size_t>(), error->what()));
    }
    ++done;
    const std::lock_guard lock(unreported_mutex);
    unreported.erase(line["job"].get<std::size_t>());
    if (json_lines) {
      std::printf("%s\n", json_text(line).c_str());
      std::fflush(stdout);
    }
    progress.draw(done, shard_jobs, failed, batch_ms() / 1000.0);
  };

  std::optional<Watchdog> watchdog;
  if (arguments.job_timeout) {
    watchdog.emplace(*arguments.job_timeout, [&, limit = *arguments.job_timeout](const Watchdog::Job& job) {
      nlohmann::json line = job.line;
      line["status"] = "failed";
      line["error"] = fmt::format("timed out after {} s", limit);
      line["exit_code"] = static_cast<int>(ExitCode::no_backend);
      progress.clear();
      print_message("error", fmt::format("{} (job {}): timed out after {} s; the batch restarts itself to go on",
                                         job.location, job.index, limit));
      if (json_lines) std::printf("%s\n", json_text(line).c_str());
      std::fflush(nullptr);
      for (const std::string& output : job.outputs) remove_temporaries_of(output);
      std::vector<std::string> words;
      for (std::string& word : own_command_line()) {
        if (!words.empty() && (words.back() == "--resume-at" || words.back() == "--resume-state")) {
          words.pop_back();
          continue;
        }
        words.push_back(std::move(word));
      }
      words.insert(words.end(), {"--resume-at", std::to_string(job.index + 1), "--resume-state",
                                 fmt::format("{},{},{},{},{}", done + 1, failed + 1, skipped, rendered, batch_ms())});
      std::vector<char*> argv;
      argv.reserve(words.size() + 1);
      for (std::string& word : words) argv.push_back(word.data());
      argv.push_back(nullptr);
      std::error_code ignored;
      const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ignored);
      execv(self.c_str(), argv.data());
      std::fprintf(stderr, "glint: error: cannot restart the batch: %s\n", std::strerror(errno));
      std::_Exit(static_cast<int>(ExitCode::differ));
    });
  }

  // The job whose outputs a worker thread encodes and writes while this thread renders the next (the Frame loop of
  // docs/dev/architecture.md): at most one, so that two frames at most are in memory.
  struct InFlight {
    RenderedJob job;
    nlohmann::json line;
    std::string location;
    Clock::time_point start;
    std::future<void> written;
  };
  std::optional<InFlight> flight;
  const auto land = [&] {
    if (!flight) return;
    try {
      flight->written.get();
      const JobResult& result = flight->job.result;
      // The schema of a `glint render --json` view (docs/batch.md, "Batch rendering"), less what is the same for
      // every job of the batch.
      flight->line["status"] = "ok";
      flight->line["warnings"] = result.warnings;
      flight->line["width"] = result.frame.width;
      flight->line["height"] = result.frame.height;
      flight->line["settings"] = settings_json(result.settings);
      flight->line["gl"] = gl_info_json(result.gl_info);
      flight->line["timings_ms"] = timings_json(result.timings, elapsed_ms(flight->start));
      if (coco && result.coco) coco->add(*result.coco);
      ++rendered;
      report(flight->line, flight->location, nullptr);
    } catch (const Error& error) {
      // Its files were not written: later jobs may write them.
      for (const auto& output : flight->job.outputs) written.erase(file_key(output.first));
      report(flight->line, flight->location, &error);
    }
    renderer.recycle(std::move(flight->job));  // the next job draws into its frame
    flight.reset();
  };

  for (const ManifestLine* manifest_line : mine) {
    if (stop_signal.load() != 0) break;
    const auto job_start = Clock::now();
    const BatchJob job = parse_job(*manifest_line, name);  // checked whole by check_manifest
    JobRequest request;
    request.scene = job.scene;
    request.options = defaults;
    request.options.merge(job.options);
    request.must_take_effect = job.options;
    request.outputs = job.outputs;
    request.camera_json = job.camera_json;
    request.coco = coco.has_value();
    request.coco_categories = coco_categories_named(arguments.coco_categories);
    request.index = job.index;
    const std::string location = manifest_location(name, job.line);
    request.metadata = {{"glint:job", fmt::format("{} (job {})", location, job.index)}};
    request.location = fmt::format("{} (job {})", location, job.index);
    request.confined_to = std::filesystem::path();  // the working folder

    nlohmann::json line = {{"job", job.index},
                           {"line", job.line},
                           {"scene", job.scene ? nlohmann::json(job.scene->string()) : nlohmann::json(nullptr)},
                           {"warnings", nlohmann::json::array()}};  // every line has them, skipped and failed too
    rendering.store(job.index);
    {
      const std::lock_guard lock(unreported_mutex);
      unreported[job.index] = line;
    }
    std::optional<RenderedJob> finished;
    std::optional<Error> failure;
    bool skip = false;
    try {
      const std::vector<std::string> outputs = renderer.outputs_of(request);
      line["outputs"] = outputs;
      for (std::size_t i = 0; i < outputs.size(); ++i) {
        // The files in the order outputs_of gives them: the outputs ({pass} ones once per pass), the camera record
        // last.
        const bool camera_record = request.camera_json && i + 1 == outputs.size();
        const std::string pointer = camera_record            ? std::string("/camera_json")
                                    : i < job.outputs.size() ? fmt::format("/outputs/{}", i)
                                                             : std::string("/outputs");
        confine_path(outputs[i], manifest_confinement(defaults.allow_external.value_or(false)), location, pointer,
                     quoted_for_message(outputs[i]));
      }
      if (coco) {
        for (const std::string& output : outputs) {
          if (file_key(output) == file_key(coco->path()))
            throw UsageError(fmt::format("{} is the --coco file", output), "give the job's files names of their own");
        }
      }
      skip = arguments.skip_existing && all_exist(outputs);
      if (!skip) {
        for (const std::string& output : outputs) {
          if (written.count(file_key(output)))
            throw UsageError(fmt::format("{} is written by an earlier job of this batch", output),
                             "give each job its own files ({index} in a name makes it the job's)");
        }
        if (watchdog) watchdog->started({job.index, line, location, outputs});
        finished = renderer.render(request);
        for (const std::string& output : outputs) written.insert(file_key(output));
        gl_renderer = finished->result.gl_info.renderer;
      }
    } catch (const Error& error) {
      failure = error;
    }
    // The watchdog restarting the batch: this thread waits for the exec.
    const auto hold_if_cut_short = [&] {
      if (watchdog && !watchdog->finished())
        for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
    };
    if (failure) hold_if_cut_short();
    land();  // the previous job, written while this one rendered
    if (failure) {
      report(line, location, &*failure);
    } else if (skip) {
      line["status"] = "skipped";
      ++skipped;
      report(line, location, nullptr);
    } else {
      flight.emplace(InFlight{std::move(*finished), std::move(line), location, job_start, {}});
      flight->written = std::async(std::launch::async, [job = &flight->job] { JobRenderer::write_outputs(*job); });
      if (watchdog) {
        // With a timeout the job's files are written before the next starts (and inside its time), so that the
        // watchdog's restart can only ever cut one job short.
        flight->written.wait();
        hold_if_cut_short();
        land();
      }
    }
  }
  land();
  if (coco) coco->write();
  progress.finish(done, shard_jobs, failed, batch_ms() / 1000.0);

  const double seconds = batch_ms() / 1000.0;
  const std::string shard_text =
      shard.count > 1 ? fmt::format(" (shard {}/{} of {})", shard.index, shard.count, jobs.size()) : "";
  std::fprintf(stderr, "glint: batch: %zu jobs%s: %zu rendered, %zu failed, %zu skipped in %.2f s, %.1f images/s%s\n",
               shard_jobs, shard_text.c_str(), rendered, failed, skipped, seconds,
               seconds > 0 ? static_cast<double>(rendered) / seconds : 0.0,
               gl_renderer.empty() ? "" : fmt::format(" ({})", gl_renderer).c_str());
  int code = failed ? static_cast<int>(ExitCode::differ) : static_cast<int>(ExitCode::success);
  if (const int signal = stop_signal.load(); signal != 0 && done < shard_jobs) {
    std::fprintf(stderr,
                 "glint: batch stopped by %s after %zu of %zu jobs; every file written is whole. To go on, run the "
                 "same command with --skip-existing\n",
                 signal == SIGINT ? "SIGINT" : (signal == SIGTERM ? "SIGTERM" : "SIGHUP"), done, shard_jobs);
    code = 128 + signal;
  }
  // As `glint render` does: the outputs are in place, the context is left to the kernel (docs/dev/architecture.md,
  // "Memory").
  std::fflush(nullptr);
  std::_Exit(code);
}

}  // namespace

void add_batch_command(CLI::App& app, Action& run) {
  auto arguments = std::make_shared<BatchArguments>();
  CLI::App* command = app.add_subcommand("batch",
                                         "render every job of a JSON-lines manifest in one process and one GL context "
                                         "(docs/batch.md, \"Batch rendering\")");
  command->add_option("manifest", arguments->manifest, "the manifest: one JSON job a line; - reads standard input")
      ->required();
  command->add_option("--shard", arguments->shard,
                      "take every N-th job from I: I/N (from 0), or auto (Slurm array task, Kubernetes Indexed Job)");
  command
      ->add_option("--shard-count", arguments->shard_count,
                   "with --shard auto in a Kubernetes Indexed Job: the Job's completions, 1 or more")
      ->type_name("N")
      ->check(whole_number_from(1, std::numeric_limits<int>::max()));
  command
      ->add_option("--job-timeout", arguments->job_timeout,
                   "fail a job that runs longer than S seconds (more than 0) and go on with the next (the batch "
                   "restarts itself)")
      ->type_name("S")
      ->check(positive_seconds());
  CLI::Option* coco = command
                          ->add_option("--coco", arguments->coco,
                                       "also write the COCO instance annotations of every job rendered to FILE; with "
                                       "--shard I/N, FILE.I-of-N.json, for glint coco merge")
                          ->type_name("FILE");
  add_coco_categories_option(*command, arguments->coco_categories, coco);
  command->add_option("--resume-at", arguments->resume_at)->group("");  // the batch's own restart (Watchdog)
  command->add_option("--resume-state", arguments->resume_state)->group("");
  command->add_flag("--skip-existing", arguments->skip_existing,
                    "skip a job whose every output exists (resume an interrupted batch)");
  add_progress_flags(*command, arguments->progress);
  arguments->options = std::make_unique<RenderOptionBindings>(*command, RenderOptionBindings::Rows::all);
  command->callback([arguments, &run] { run = [arguments] { return run_batch(*arguments); }; });
}

}  // namespace glint::cli
