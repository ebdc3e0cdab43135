#pragma once
// A texture's pixels as the GL uploads them: decoded, its mip chain built when a sampler needs one, each level's
// rows in upload order. The renderer makes them on the spot, or takes them from TexturesDecodedAhead, which
// decodes every texture a scene samples on worker threads while the GL context starts (docs/dev/architecture.md,
// "Textures decoded ahead").
#include <atomic>
#include <cstdint>
#include <future>
#include <optional>
#include <thread>
#include <vector>

#include "renderer/image/image.h"
#include "renderer/render/prepared_scene.h"
#include "renderer/shading/texture_decode.h"

namespace glint {

class TexturesDecodedAhead {
 public:
  // Starts decoding every texture `prepared` samples (once per content key, with a mip chain when any of its
  // samplers uses mipmaps) on up to `workers` threads. The scene must outlive this object.
  // `filter` is the frame's --texture-filter, which may ask for chains the scene's samplers do not.
  TexturesDecodedAhead(const PreparedScene& prepared, unsigned workers, std::optional<TextureFilter> filter = {});
  ~TexturesDecodedAhead();  // stops starting new textures and waits for the ones under way
  TexturesDecodedAhead(const TexturesDecodedAhead&) = delete;
  TexturesDecodedAhead& operator=(const TexturesDecodedAhead&) = delete;

  // The levels of the texture with this content key, waiting for them; nullopt for a key not decoded here or
  // taken before (each is handed out once, so its memory goes with the upload). Rethrows the decode's error.
  std::optional<std::vector<Rgba8Image>> take(std::uint64_t key);

 private:
  struct Job {
    std::size_t texture = 0;  // the first index into Scene::textures with this key
    std::uint64_t key = 0;
    bool mipmaps = false;
    std::promise<std::vector<Rgba8Image>> promise;
    std::future<std::vector<Rgba8Image>> levels;  // invalid once taken
  };
  void work();

  const Scene& scene_;
  std::vector<Job> jobs_;
  std::atomic<std::size_t> next_job_{0};
  std::atomic<bool> stopping_{false};
  std::vector<std::thread> workers_;
};

// Starts TexturesDecodedAhead for `prepared` on `threads` threads (unset: every CPU glint may run on,
// base/threads.h) and keeps it in prepared.decoded_ahead, where Renderer::render looks first. A no-op for a scene
// that samples no texture.
void decode_textures_ahead(PreparedScene& prepared, std::optional<TextureFilter> filter = {},
                           std::optional<int> threads = {});

}  // namespace glint
