#include "renderer/render/texture_levels.h"

#include <algorithm>
#include <map>

#include "renderer/base/threads.h"

namespace glint {

TexturesDecodedAhead::TexturesDecodedAhead(const PreparedScene& prepared, unsigned workers,
                                           std::optional<TextureFilter> filter)
    : scene_(*prepared.scene) {
  std::map<std::uint64_t, std::size_t> job_of_key;
  for (std::size_t texture = 0; texture < prepared.texture_keys.size(); ++texture) {
    const std::uint64_t key = prepared.texture_keys[texture];
    if (key == 0) continue;  // not sampled
    const bool mipmaps = effective_sampler(scene_.textures[texture].sampler, filter).mipmaps;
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

void decode_textures_ahead(PreparedScene& prepared, std::optional<TextureFilter> filter, std::optional<int> threads) {
  const bool samples_a_texture =
      std::any_of(prepared.texture_keys.begin(), prepared.texture_keys.end(), [](std::uint64_t key) { return key; });
  if (!samples_a_texture) return;
  prepared.decoded_ahead = std::make_shared<TexturesDecodedAhead>(prepared, worker_threads(threads), filter);
}

}  // namespace glint
