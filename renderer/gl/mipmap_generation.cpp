#include "renderer/gl/mipmap_generation.h"

#include <algorithm>

#include "renderer/base/errors.h"
#include "renderer/gl/objects.h"

namespace glint::gl {
namespace {

void upload_level(const Api& api, int level, MipLevelView view) {
  api.TexImage2D(GL_TEXTURE_2D, level, GL_SRGB8_ALPHA8, view.width, view.height, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                 view.rgba);
}

}  // namespace

std::vector<unsigned char> generate_mipmaps(Context& context, MipLevelView base) {
  const Api& api = context.api();
  if (!api.GenerateMipmap || !api.GetTexImage) throw BackendError("this GL has no glGenerateMipmap or glGetTexImage");
  const Texture texture(api);
  api.BindTexture(GL_TEXTURE_2D, texture.id());
  api.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  upload_level(api, 0, base);
  api.GenerateMipmap(GL_TEXTURE_2D);
  const int width = std::max(1, base.width / 2);
  const int height = std::max(1, base.height / 2);
  std::vector<unsigned char> level1(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  api.PixelStorei(GL_PACK_ALIGNMENT, 1);
  api.GetTexImage(GL_TEXTURE_2D, 1, GL_RGBA, GL_UNSIGNED_BYTE, level1.data());  // waits for the generation
  api.BindTexture(GL_TEXTURE_2D, 0);
  return level1;
}

void upload_mip_levels(Context& context, std::span<const MipLevelView> levels) {
  const Api& api = context.api();
  const Texture texture(api);
  api.BindTexture(GL_TEXTURE_2D, texture.id());
  api.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  for (std::size_t level = 0; level < levels.size(); ++level) upload_level(api, static_cast<int>(level), levels[level]);
  api.Finish();
  api.BindTexture(GL_TEXTURE_2D, 0);
}

}  // namespace glint::gl
