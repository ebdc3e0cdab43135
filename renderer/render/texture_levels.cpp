#include "renderer/render/texture_levels.h"

#include <algorithm>
#include <map>

#include "renderer/base/errors.h"
#include "renderer/image/crate_texture.h"
#include "renderer/image/image_io.h"
#include "renderer/image/mipmap.h"

namespace glint {
namespace {

Rgba8Image decode_texture(const Scene& scene, const Texture& texture) {
  if (texture.builtin_crate) return make_crate_texture();
  if (!texture.encoded.empty()) {
    try {
      return read_texture_rgba8_from_memory(texture.encoded, texture.mime_type);
    } catch (const InputError& failure) {
      throw InputError(scene.file, texture.source_path, failure.message());
    }
  }
  try {
    return read_texture_rgba8(texture.file);
  } catch (const InputError& failure) {
    throw InputError(scene.file, texture.source_path + "/file", failure.message());
  }
}

// Image rows are top first, and GL's t = 0 is the first row uploaded. JSON scenes follow the tutorial
// (docs/shading.md, "The tutorial"), UV (0,0) at the picture's bottom-left corner, so their rows go up bottom first;
// glTF's (0,0) is the top-left. In place, after the chain is built: the chain's odd-size rule folds the last row into
// its neighbours, so flipping before building would fold the other end.
void flip_rows(Rgba8Image& image) {
  const std::size_t row = static_cast<std::size_t>(image.width) * 4;
  for (int top = 0, bottom = image.height - 1; top < bottom; ++top, --bottom) {
    std::swap_ranges(image.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(top)),
                     image.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(top + 1)),
                     image.rgba.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(bottom)));
  }
}

}  // namespace

std::vector<Rgba8Image> decode_texture_levels(const Scene& scene, const Texture& texture, bool mipmaps) {
  Rgba8Image base = decode_texture(scene, texture);
  std::vector<Rgba8Image> levels;
  if (mipmaps) {
    levels = build_mip_chain(std::move(base));
  } else {
    levels.push_back(std::move(base));
  }
  if (texture.uv_origin_bottom_left) {
    for (Rgba8Image& level : levels) flip_rows(level);
  }
  return levels;
}

TexturesDecodedAhead::TexturesDecodedAhead(const PreparedScene& prepared, unsigned workers) : scene_(*prepared.scene) {
  std::map<std::uint64_t, std::size_t> job_of_key;
  for (std::size_t texture = 0; texture < prepared.texture_keys.size(); ++texture) {
    const std::uint64_t key = prepared.texture_keys[texture];
    if (key == 0) continue;  // not sampled
    const bool mipmaps = scene_.textures[texture].sampler.mipmaps;
    const auto [found, added] = job_of_key.emplace(key, jobs_.size());
    if (added) {
      Job& job = jobs_.emplace_back();
      job.texture = texture;
      job.key = key;
      job.levels = job.promise.get_future();
    }
    jobs_[found->second].mipmaps = jobs_[found->second].mipmaps || mipmaps;
  }
  const std::size_t threads = std::min<std::size_t>(std::max(1u, workers), jobs_.size());
  workers_.reserve(threads);
  for (std::size_t i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
}

TexturesDecodedAhead::~TexturesDecodedAhead() {
  stopping_ = true;
  for (std::thread& worker : workers_) worker.join();
}

void TexturesDecodedAhead::work() {
  for (std::size_t next = next_job_++; next < jobs_.size() && !stopping_; next = next_job_++) {
    Job& job = jobs_[next];
    try {
      job.promise.set_value(decode_texture_levels(scene_, scene_.textures[job.texture], job.mipmaps));
    } catch (...) {
      job.promise.set_exception(std::current_exception());
    }
  }
}

std::optional<std::vector<Rgba8Image>> TexturesDecodedAhead::take(std::uint64_t key) {
  const auto job = std::find_if(jobs_.begin(), jobs_.end(), [key](const Job& each) { return each.key == key; });
  if (job == jobs_.end() || !job->levels.valid()) return std::nullopt;  // get() leaves the future invalid
  return job->levels.get();
}

void decode_textures_ahead(PreparedScene& prepared) {
  const bool samples_a_texture =
      std::any_of(prepared.texture_keys.begin(), prepared.texture_keys.end(), [](std::uint64_t key) { return key; });
  if (!samples_a_texture) return;
  prepared.decoded_ahead = std::make_shared<TexturesDecodedAhead>(prepared, std::thread::hardware_concurrency());
}

}  // namespace glint
