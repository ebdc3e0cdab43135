#pragma once
// The Scene validator (docs/dev/architecture.md, "scene"). It runs on every Scene, whichever loader made it, before
// anything is rendered: the renderer may then assume finite numbers, indices in range, non-negative material and light
// parameters, a sane image size and a camera with a defined view direction (docs/dev/numerics.md, "Input validation";
// the sections before it say what NaN, inf or a zero vector would do on the GPU). Errors are InputError(scene.file,
// element source path + "/field", message), e.g. "/materials/crate/shininess: must be >= 0, got -1".
#include <cstddef>
#include <string>

#include "renderer/scene/scene.h"

namespace glint {

// Throws InputError at the first problem found; returns normally when the scene is usable.
void validate_scene(const Scene& scene);

// The camera checks of validate_scene on their own, for a camera the command line has changed
// (effective_camera): InputError(file, camera.source_path + "/field", message).
void validate_camera(const Camera& camera, const std::string& file);

// Sets every colour, intensity and coefficient whose magnitude is below the smallest normal float (~1.18e-38) to
// exactly 0: on the GPU it would be a float denormal, which llvmpipe flushes in shaders and softpipe does not,
// so the same scene would render differently per back-end. Positions and attenuation are left alone: they
// reach the GPU through view-space rescaling in double (camera.h), never as the raw value. Returns how many
// values were flushed.
std::size_t flush_denormals(Scene& scene);

}  // namespace glint
