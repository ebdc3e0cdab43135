#include "renderer/render/texture_levels.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "renderer/base/errors.h"
#include "renderer/image/crate_texture.h"
#include "renderer/image/image_io.h"
#include "renderer/image/mipmap.h"
#include "renderer/loaders/json_scene.h"

namespace glint {
namespace {

bool same_levels(const std::vector<Rgba8Image>& a, const std::vector<Rgba8Image>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].width != b[i].width || a[i].height != b[i].height || a[i].rgba != b[i].rgba) return false;
  }
  return true;
}

TEST(TextureLevels, BottomLeftOriginFlipsEveryLevelAfterTheChainIsBuilt) {
  Scene scene = builtin_crates_scene();
  Texture& crate = scene.textures.at(0);
  crate.uv_origin_bottom_left = true;
  const std::vector<Rgba8Image> flipped = decode_texture_levels(scene, crate, true);
  const std::vector<Rgba8Image> chain = build_mip_chain(make_crate_texture());
  ASSERT_EQ(flipped.size(), chain.size());
  for (std::size_t level = 0; level < chain.size(); ++level) {
    const Rgba8Image& top_down = chain[level];
    const std::size_t row = static_cast<std::size_t>(top_down.width) * 4;
    for (int y = 0; y < top_down.height; ++y) {
      const std::size_t from = row * static_cast<std::size_t>(y);
      const std::size_t to = row * static_cast<std::size_t>(top_down.height - 1 - y);
      ASSERT_TRUE(std::equal(top_down.rgba.begin() + static_cast<std::ptrdiff_t>(from),
                             top_down.rgba.begin() + static_cast<std::ptrdiff_t>(from + row),
                             flipped[level].rgba.begin() + static_cast<std::ptrdiff_t>(to)))
          << "level " << level << " row " << y;
    }
  }
  crate.uv_origin_bottom_left = false;
  EXPECT_TRUE(same_levels(decode_texture_levels(scene, crate, true), chain));
  EXPECT_EQ(decode_texture_levels(scene, crate, false).size(), 1u);
}

// A texture file is read once, by the loader, beneath the scene's folder (docs/robustness.md, "Bad and hostile files"):
// what is decoded is what was loaded, whatever happens to the file afterwards (it used to be opened again by its name).
TEST(TextureLevels, WhatIsDecodedIsWhatTheLoaderReadWhateverTheFileBecomes) {
  const std::filesystem::path folder =
      std::filesystem::temp_directory_path() / ("glint-texture-read-once-" + std::to_string(::getpid()));
  std::filesystem::create_directories(folder);
  Image red(2, 2);
  for (std::size_t i = 0; i < red.rgba.size(); i += 4) red.rgba[i] = red.rgba[i + 3] = 1.0f;
  write_image(red, folder / "t.png", ImageFormat::png, {});
  const std::string text = R"({"glint": 1, "camera": {"position": [0, 0, 4]}, "textures": {"t": {"file": "t.png"}},
    "materials": {"m": {"texture": "t"}}, "lights": [{"type": "point", "position": [1, 2, 3]}],
    "meshes": {"cube": {"builtin": "cube"}}, "instances": [{"mesh": "cube", "material": "m"}]})";
  const Scene scene = load_json_scene_text(text, "scene.json", folder, {}, false);
  std::filesystem::remove(folder / "t.png");
  std::filesystem::create_symlink("/etc/hostname", folder / "t.png");
  const std::vector<Rgba8Image> levels = decode_texture_levels(scene, scene.textures.at(0), false);
  std::filesystem::remove_all(folder);
  ASSERT_EQ(levels.size(), 1u);
  ASSERT_EQ(levels[0].width, 2);
  EXPECT_EQ(levels[0].rgba,
            std::vector<unsigned char>({255, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0, 255, 255, 0, 0, 255}));
}

TEST(TextureLevels, DecodedAheadEqualsDecodedOnTheSpotAndIsHandedOutOnce) {
  const Scene scene = builtin_crates_scene();
  PreparedScene prepared = prepare_scene(scene);
  decode_textures_ahead(prepared);
  ASSERT_TRUE(prepared.decoded_ahead);
  const std::uint64_t key = prepared.texture_keys.at(0);
  const std::optional<std::vector<Rgba8Image>> ahead = prepared.decoded_ahead->take(key);
  ASSERT_TRUE(ahead);
  EXPECT_TRUE(same_levels(*ahead, decode_texture_levels(scene, scene.textures[0], true)));
  EXPECT_FALSE(prepared.decoded_ahead->take(key));      // its memory went with the first
  EXPECT_FALSE(prepared.decoded_ahead->take(key + 1));  // a key it never had
}

TEST(TextureLevels, OneDecodePerContentWithAChainWhenAnySamplerNeedsOne) {
  Scene scene = builtin_crates_scene();
  Texture plain = scene.textures.at(0);
  plain.sampler.mipmaps = false;
  scene.textures.at(0).sampler.mipmaps = false;
  scene.textures.push_back(plain);
  scene.textures.back().sampler.mipmaps = true;
  scene.materials.push_back(scene.materials.at(0));
  scene.materials.back().texture = 1;
  scene.instances.push_back(scene.instances.at(0));
  scene.instances.back().material = scene.materials.size() - 1;
  PreparedScene prepared = prepare_scene(scene);
  ASSERT_EQ(prepared.texture_keys.at(0), prepared.texture_keys.at(1));  // the same pixels
  decode_textures_ahead(prepared);
  const std::optional<std::vector<Rgba8Image>> levels = prepared.decoded_ahead->take(prepared.texture_keys[0]);
  ASSERT_TRUE(levels);
  EXPECT_GT(levels->size(), 1u);
}

TEST(TextureLevels, ADecodeErrorReachesTheTakerNamingTheTexture) {
  Scene scene = builtin_crates_scene();
  scene.file = "broken.json";
  Texture& texture = scene.textures.at(0);
  texture.builtin_crate = false;
  texture.encoded = {'n', 'o', 't', ' ', 'a', ' ', 'p', 'n', 'g'};
  texture.mime_type = "image/png";
  texture.source_path = "/images/0";
  PreparedScene prepared = prepare_scene(scene);
  decode_textures_ahead(prepared);
  try {
    prepared.decoded_ahead->take(prepared.texture_keys.at(0));
    FAIL() << "an undecodable texture was handed out";
  } catch (const InputError& error) {
    EXPECT_EQ(error.file(), "broken.json");
    EXPECT_EQ(error.path(), "/images/0");
  }
}

TEST(TextureLevels, NothingStartsForAnUntexturedScene) {
  Scene scene = builtin_crates_scene();
  for (Material& material : scene.materials) material.texture.reset();
  PreparedScene prepared = prepare_scene(scene);
  decode_textures_ahead(prepared);
  EXPECT_FALSE(prepared.decoded_ahead);
}

}  // namespace
}  // namespace glint
