#pragma once
// Output templates (docs/cli.md, "Output templates"): a file name in which {index}, {index:04} (zero-padded to 4
// digits), {stem}, {scene}, {camera}, {pass} and {frame} ({frame:04}) are replaced per job or per view, and {{ and }}
// stand for { and }.
#include <cstddef>
#include <string>
#include <string_view>

namespace glint {

struct TemplateValues {
  std::size_t index = 0;  // the job's index in the manifest, or the view's among a render's views
  std::string stem;       // the scene file's name without its folder and extension; "crates" for the built-in
  std::string scene;      // the scene's name (a glTF scene's "name"), else the stem
  std::string camera;     // the camera's name, else its index, else "auto"
  std::string pass;       // one file per pass (docs/passes.md, "Files"): "color", "depth", ...
  std::size_t frame = 0;  // a sequence's frame (--time START:END:STEP, --frames N), from 0
};

// The fields a template uses.
struct TemplateFields {
  bool index = false, stem = false, scene = false, camera = false, pass = false, frame = false;
  bool any() const { return index || stem || scene || camera || pass || frame; }
};

// The fields of `pattern`; a UsageError for an unknown field, a bad width or an unmatched brace, naming the
// pattern.
TemplateFields template_fields(std::string_view pattern);

// `pattern` with its fields replaced. Characters of a name that would make a path of more than one component
// ('/', and a leading '.') are written '_', so that a scene's name cannot move an output out of its folder.
std::string expand_output_template(std::string_view pattern, const TemplateValues& values);

}  // namespace glint
