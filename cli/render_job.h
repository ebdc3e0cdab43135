#pragma once
// One render job: what `glint render` does once and `glint batch` does for each of its jobs (docs/batch.md, "Batch
// rendering"). The scene is loaded or taken from a small cache, its settings resolved, the frame rendered by the GL
// engine (one context for every job) or the reference engine, and every output encoded from the same pixels and
// renamed into place together: a failed job leaves nothing behind and never clobbers a file.
#include <cstddef>
#include <filesystem>
#include <list>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cli/progress.h"
#include "cli/report.h"
#include "renderer/base/atomic_file.h"
#include "renderer/base/render_options.h"
#include "renderer/batch/output_template.h"
#include "renderer/image/image_file.h"
#include "renderer/image/image_io.h"
#include "renderer/reference/reference_renderer.h"
#include "renderer/render/prepared_scene.h"
#include "renderer/render/renderer.h"
#include "renderer/scene/scene.h"
#include "renderer/shading/coco.h"

namespace glint::cli {

struct JobRequest {
  std::optional<std::filesystem::path> scene;  // nothing: the built-in crates scene
  RenderOptions options;                       // every layer merged: the command line's, a batch job's
  // What the user gave for this job alone (render: its command line; batch: the job's own keys): each must change
  // the image or a file, else it is an error (check_options_take_effect in render_job.cpp).
  RenderOptions must_take_effect;
  std::vector<std::string> outputs;  // file names or output templates (batch/output_template.h)
  // --camera-json: the camera record's file name or template (docs/passes.md, "Camera JSON"); none: not written.
  std::optional<std::string> camera_json;
  bool coco = false;                                          // --coco: the result carries the frame's COCO annotations
  CocoCategories coco_categories = CocoCategories::material;  // --coco-categories
  std::size_t index = 0;                                      // {index}
  std::size_t frame = 0;  // {frame}: a sequence's frame (--time START:END:STEP, --frames N)
  std::vector<std::pair<std::string, std::string>> metadata;  // more keys for the images ("glint:job")
  // What this job's warnings on stderr start with, as its errors do: a batch job's "jobs.jsonl:3 (job 2)".
  std::string location;
  // A batch's working folder: its scene and outputs are opened beneath it, no symbolic link followed out
  // (docs/robustness.md, "Bad and hostile files"), unless --allow-external. None for `glint render`, whose files are
  // the user's own.
  std::optional<std::filesystem::path> confined_to;
};

struct JobResult {
  std::shared_ptr<const Scene> scene;
  RenderSettings settings;
  FrameStats frame;
  GlInfo gl_info;
  std::vector<std::string> warnings;  // printed on stderr as they arose
  Timings timings{};                  // startup and teardown are the caller's
  std::optional<ReferenceStats> reference;
  std::optional<nlohmann::json> auto_quality;
  std::vector<std::string> written;  // the outputs, templates expanded
  std::optional<CocoImage> coco;     // JobRequest::coco: the frame's annotations
};

// The folder `request`'s files are opened beneath: its confined_to, unless --allow-external.
std::optional<std::filesystem::path> confinement_folder(const JobRequest& request);
// What one output file holds (docs/passes.md, "Files"): the colour and, in an EXR, every pass asked for; or, named
// by a {pass} template, the colour alone or one pass.
struct OutputContent {
  enum class Kind { everything, color, pass };
  Kind kind = Kind::everything;
  PassKind pass = PassKind::depth;  // Kind::pass
};
// The names {pass} takes for `passes`: "color", then each pass's.
std::vector<std::string> pass_template_names(const std::vector<PassKind>& passes);

// What the outputs of `request` are called once its scene is known, a {pass} template once per name of
// pass_template_names(passes); `contents`, where given, gets what each holds.
std::vector<std::string> expand_outputs(const JobRequest& request, const Scene& scene,
                                        const std::vector<PassKind>& passes = {},
                                        std::vector<OutputContent>* contents = nullptr);
// The values output templates take without loading the scene: {index} and {stem}.
// (A {pass} template is expanded once per pass by expand_output_templates.)
TemplateValues file_template_values(const std::optional<std::filesystem::path>& file, std::size_t index);
// Every pattern expanded with `values`.
std::vector<std::string> expand_output_templates(const std::vector<std::string>& patterns, const TemplateValues& values,
                                                 const std::vector<PassKind>& passes = {},
                                                 std::vector<OutputContent>* contents = nullptr);
// The values output templates take for `request` once its scene is known: template_values and its {frame}.
TemplateValues request_template_values(const JobRequest& request, const Scene& scene);
// The values output templates take for a job of `scene` ({stem}, {scene}, {camera}).
TemplateValues template_values(const std::optional<std::filesystem::path>& file, const Scene& scene,
                               const RenderOptions& options, std::size_t index);

nlohmann::json reference_json(const ReferenceStats& stats);

using JobOutputs = std::vector<std::pair<std::string, ImageFormat>>;

// A job rendered, its outputs reserved beside their final paths but not yet written: the batch writes it on a
// worker thread while the next job renders.
struct RenderedJob {
  JobResult result;  // written and timings.encode_ms are filled by write_outputs
  Image image;
  EncodeOptions encode;
  JobOutputs outputs;
  std::vector<OutputContent> contents;  // what each output holds
  // The camera record (--camera-json), made once the frame is drawn: its file, temporary and text.
  std::optional<std::string> camera_json;
  std::filesystem::path camera_json_temporary;
  std::string camera_json_text;
  FramePasses passes;  // the frame's ground-truth passes (docs/passes.md), where asked for
  std::vector<std::filesystem::path> temporaries;
  std::unique_ptr<AtomicOutputs> files;  // owns the temporaries: removed unless committed
  // The PNG image data made while the frame was drawn (docs/dev/architecture.md, "Encoding while drawing"); after
  // `image`, so that its threads stop before the frame's buffer goes.
  std::unique_ptr<StreamedPngData> png_made_while_drawn;
  ProgressLine* progress = nullptr;  // the renderer's, told the encoding stage
};

class JobRenderer {
 public:
  // `scenes_kept`: how many loaded scenes the cache holds (the least recently used goes first). `band_bytes`: the
  // MSAA band size (FrameSettings::multisample_band_bytes; 0, one render's: the cost model of docs/dev/architecture.md,
  // "MSAA in bands"). Many frames fault the storage in once, so a batch takes larger bands (docs/batch.md, "Batch
  // throughput").
  explicit JobRenderer(std::size_t scenes_kept = 4, std::size_t band_bytes = 0)
      : scenes_kept_(scenes_kept), band_bytes_(band_bytes) {}

  // Throws what `glint render` would exit with: UsageError, InputError, BackendError, OutputError.
  JobResult run(const JobRequest& request);
  // run in two halves: render on the thread that owns the GL context, write_outputs on any thread (it touches
  // neither the context nor the cache). write_outputs throws OutputError, and leaves nothing behind when it does.
  RenderedJob render(const JobRequest& request);
  static void write_outputs(RenderedJob& job);
  // Gives a job's frame back once its outputs are written or have failed (Renderer::recycle): the next job of the
  // same size draws into it. Waits for the encoder working on it, if any.
  void recycle(RenderedJob&& job);

  // The scene `request` renders, loaded into the cache (or found there). Throws as run does.
  const Scene& scene(const JobRequest& request);

  // The files `request` writes, its templates expanded: loads the scene (into the cache) where a template needs
  // it. Throws as run does.
  std::vector<std::string> outputs_of(const JobRequest& request);

  // Where `glint render` shows its stages (cli/progress.h); none for a batch, which shows its own.
  void show_progress_on(ProgressLine* progress) { progress_ = progress; }

  // The GL context's renderer once a GL job has created it.
  const Renderer* renderer() const { return renderer_ ? &*renderer_ : nullptr; }

 private:
  // The encoding of this job's outputs, less their metadata.
  static EncodeOptions encode_options(const RenderSettings& settings, const Scene& scene);
  Image render_encoding_png(const PreparedScene& prepared, const RenderSettings& settings, const JobOutputs& outputs,
                            RenderedJob& job);

  struct LoadedScene {
    std::optional<std::filesystem::path> file;
    RenderOptions before_load;  // the options that chose what the file yields
    std::shared_ptr<const Scene> scene;
    std::shared_ptr<PreparedScene> prepared;  // made by the first GL job of the scene
  };
  LoadedScene& scene_for(const JobRequest& request, double& load_ms);

  std::size_t scenes_kept_;
  std::size_t band_bytes_;
  ProgressLine* progress_ = nullptr;
  std::list<LoadedScene> scenes_;  // the most recently used first
  std::optional<Renderer> renderer_;
  BackendSettings backend_;  // the context's, fixed by the first GL job
};

}  // namespace glint::cli
