#pragma once
// --set PATH=VALUE on a JSON scene document, before the loader reads it (docs/scenes.md).
#include <nlohmann/json.hpp>
#include <string>

namespace glint {

// Applies one `--set PATH=VALUE` to a parsed scene document. PATH is a chain of keys separated by '.' with
// [index] for array elements (`lights[0].attenuation`, `materials.crate.color`); VALUE is parsed as JSON and
// taken as a string when it is not valid JSON (`--set textures.crate.file=wood.png`). Missing object keys are
// created (the strict parse that follows rejects those the format does not know); array indices must exist.
// A malformed assignment or a path that runs into a non-container is a UsageError (the document is then left
// unchanged); `file` names the scene in its message. Returns the JSON pointer it wrote, so that an error the
// loader finds there can say the value came from --set.
std::string apply_set_override(nlohmann::json& doc, const std::string& assignment, const std::string& file);

}  // namespace glint
