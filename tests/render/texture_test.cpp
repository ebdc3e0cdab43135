// Textures as glTF brings them: encoded bytes in memory, either row order, sampler objects (wrap, filters,
// mipmaps), a second UV set, KHR_texture_transform and the emissive texture. Texels are 0 or 1 in linear
// light (codes 0 and 255) unless a test says otherwise, so a nearest-sampled pixel is exactly its texel.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "renderer/base/errors.h"
#include "renderer/image/mipmap.h"
#include "renderer/loaders/json_scene.h"
#include "renderer/scene/scene_validate.h"
#include "tests/render/feature_scenes.h"

namespace glint::test {
namespace {

const glm::vec4 red{1, 0, 0, 1}, green{0, 1, 0, 1}, blue{0, 0, 1, 1}, white{1, 1, 1, 1};

// 2x2: red and green on the top row, blue and white on the bottom row.
const std::vector<glm::vec4> quad_texels{red, green, blue, white};
constexpr int quad_size = 2;

// The plane [-1,1]^2 with TEXCOORD_0 (or TEXCOORD_1) running from `low` at the corner (-1,-1) to `high` at
// (1,1) on both axes; the other set is 0 everywhere.
Mesh plane_with_uv_range(double low, double high, int uv_set = 0) {
  Mesh mesh = make_plane();
  for (Vertex& vertex : mesh.vertices) {
    const glm::vec2 uv = glm::vec2(static_cast<float>(low)) +
                         (glm::vec2(vertex.position) + 1.0f) * 0.5f * static_cast<float>(high - low);
    vertex.uv = uv_set == 0 ? uv : glm::vec2(0.0f);
    vertex.uv1 = uv_set == 1 ? uv : glm::vec2(0.0f);
  }
  mesh.has_uv1 = uv_set == 1;
  return mesh;
}

double plane_uv(int i, int size, double low, double high, bool vertical) {
  const double world = vertical ? pixel_centre_y(i, size) : pixel_centre_x(i, size);
  return low + (world + 1.0) * 0.5 * (high - low);
}

double wrapped(double t, Wrap wrap) {
  switch (wrap) {
    case Wrap::repeat:
      return t - std::floor(t);
    case Wrap::clamp_to_edge:
      return std::clamp(t, 0.0, 1.0);
    case Wrap::mirrored_repeat: {
      const double period = t - 2.0 * std::floor(t / 2.0);  // in [0, 2)
      return period <= 1.0 ? period : 2.0 - period;
    }
  }
  return t;
}

// The texel nearest sampling picks at (s, t) in [0,1]^2. Row 0 of `texels` is the image's top row; it sits at
// t = 1 when the UV origin is the bottom-left corner (JSON, the tutorial: docs/dev/shading.md, "The tutorial"), at t =
// 0 otherwise (glTF).
glm::vec4 texel_at(const std::vector<glm::vec4>& texels, int size, double s, double t, bool origin_bottom_left) {
  const int column = std::min(static_cast<int>(std::floor(s * size)), size - 1);
  const int from_t0 = std::min(static_cast<int>(std::floor(t * size)), size - 1);
  const int row = origin_bottom_left ? size - 1 - from_t0 : from_t0;
  return texels[static_cast<std::size_t>(row) * static_cast<std::size_t>(size) + static_cast<std::size_t>(column)];
}

// Whether a pixel's footprint (one pixel in UV, `step`) straddles a texel edge, where the texel depends on
// how the rasteriser rounds: such pixels are left out of exact comparisons.
bool near_texel_edge(double uv, double step, int texels) {
  const double scaled = uv * texels;
  return std::abs(scaled - std::round(scaled)) < step * texels;
}

// A plane with a base colour texture under the ambient-only light: every pixel is exactly its texel.
Scene textured_plane(int size, const Mesh& mesh, const Sampler& sampler, const std::vector<glm::vec4>& texels,
                     int texels_per_side) {
  Scene scene = square_view(size);
  scene.lights.push_back(ambient_only_light());
  Material material;
  material.texture = add_embedded_texture(scene, texel_image(texels_per_side, texels_per_side, texels), sampler);
  add_instance(scene, add_mesh(scene, mesh, "plane"), add_material(scene, material, "textured"));
  return scene;
}

// Every pixel away from texel edges shows the texel that `wrap` and nearest sampling select.
void expect_nearest_texels(const Image& image, double low, double high, Wrap wrap, bool origin_bottom_left) {
  const int size = image.width;
  const double step = (high - low) / size;
  int compared = 0;
  for (int y = 0; y < size; ++y) {
    const double t = plane_uv(y, size, low, high, true);
    if (near_texel_edge(t, step, quad_size)) continue;
    for (int x = 0; x < size; ++x) {
      const double s = plane_uv(x, size, low, high, false);
      if (near_texel_edge(s, step, quad_size)) continue;
      const glm::vec4 expected =
          texel_at(quad_texels, quad_size, wrapped(s, wrap), wrapped(t, wrap), origin_bottom_left);
      ASSERT_EQ(pixel(image, x, y), expected) << "pixel (" << x << ", " << y << ") at UV (" << s << ", " << t << ")";
      ++compared;
    }
  }
  EXPECT_GT(compared, size * size / 2);
}

TEST(Texture, EmbeddedPngShowsItsTexelsAndSharesTheUploadOfTheSameFile) {
  const int size = 32;
  const Scene embedded = textured_plane(size, plane_with_uv_range(0, 1), nearest_sampler(), quad_texels, quad_size);
  Renderer renderer(BackendKind::automatic, 0);
  FrameStats first;
  const Image image = renderer.render(embedded, exact_settings(), &first);
  EXPECT_EQ(first.textures_uploaded, 1);
  expect_nearest_texels(image, 0, 1, Wrap::clamp_to_edge, true);

  // The same bytes as a file: the cache is keyed by content, so nothing is decoded or uploaded again.
  const TempFolder folder;
  Scene from_file = embedded;
  Texture& texture = from_file.textures[0];
  texture.file = folder.path() / "same.png";
  std::ofstream(texture.file, std::ios::binary)
      .write(reinterpret_cast<const char*>(texture.encoded.data()),
             static_cast<std::streamsize>(texture.encoded.size()));
  texture.encoded.clear();
  texture.mime_type.clear();
  FrameStats second;
  EXPECT_EQ(renderer.render(from_file, exact_settings(), &second).rgba, image.rgba);
  EXPECT_EQ(second.textures_uploaded, 0);
  EXPECT_EQ(second.textures_reused, 1);
}

TEST(Texture, MemoryDecodingMatchesFileDecodingForJpegAndTellsFormatsWithoutMimeType) {
  const Image picture = texel_image(quad_size, quad_size, quad_texels);
  for (const std::string& extension : {std::string("png"), std::string("jpg")}) {
    const std::vector<unsigned char> bytes = encoded_image(picture, extension);
    const TempFolder folder;
    const std::filesystem::path file = folder.path() / ("copy." + extension);
    std::ofstream(file, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    const Rgba8Image expected = read_texture_rgba8(file);
    const std::string mime = extension == "png" ? "image/png" : "image/jpeg";
    EXPECT_EQ(read_texture_rgba8_from_memory(bytes, mime).rgba, expected.rgba) << extension;
    EXPECT_EQ(read_texture_rgba8_from_memory(bytes, "").rgba, expected.rgba) << extension << " told by its signature";
  }
}

TEST(Texture, UndecodableBytesAreAnInputErrorNamingTheTexture) {
  Scene scene = textured_plane(8, make_plane(), nearest_sampler(), quad_texels, quad_size);
  // Not a PNG; a PNG cut short after its signature; a format glint does not read; no format at all.
  for (const auto& [bytes, mime] : {std::pair<std::string, std::string>{"not a PNG at all", "image/png"},
                                    {"\x89PNG\r\n\x1a\n and nothing", "image/png"},
                                    {"GIF89a", "image/gif"},
                                    {"????", ""}}) {
    scene.textures[0].encoded.assign(bytes.begin(), bytes.end());
    scene.textures[0].mime_type = mime;
    try {
      shared_renderer().render(scene, exact_settings());
      FAIL() << "expected InputError for " << mime;
    } catch (const Error& failure) {
      EXPECT_EQ(failure.code(), ExitCode::invalid_input);
      EXPECT_EQ(failure.file(), scene.file);
      EXPECT_EQ(failure.path(), "/images/0");
      EXPECT_EQ(failure.message().rfind("cannot decode image: ", 0), 0u) << failure.message();
      EXPECT_EQ(failure.message().find('\n'), std::string::npos) << "errors are one line: " << failure.message();
    }
  }
}

TEST(Texture, TopLeftOriginUploadsTheFirstRowAtTZero) {
  const int size = 32;
  Scene scene = textured_plane(size, plane_with_uv_range(0, 1), nearest_sampler(), quad_texels, quad_size);
  scene.textures[0].uv_origin_bottom_left = false;
  expect_nearest_texels(shared_renderer().render(scene, exact_settings()), 0, 1, Wrap::clamp_to_edge, false);
}

TEST(Texture, WrapModesDecideTheTexelsOutsideTheUnitSquare) {
  const int size = 48;
  const double low = -1.0, high = 2.0;  // three periods across the plane
  std::vector<Image> images;
  for (Wrap wrap : {Wrap::repeat, Wrap::clamp_to_edge, Wrap::mirrored_repeat}) {
    const Scene scene =
        textured_plane(size, plane_with_uv_range(low, high), nearest_sampler(wrap), quad_texels, quad_size);
    images.push_back(shared_renderer().render(scene, exact_settings()));
    expect_nearest_texels(images.back(), low, high, wrap, true);
  }
  EXPECT_NE(images[0].rgba, images[1].rgba);
  EXPECT_NE(images[0].rgba, images[2].rgba);
}

// Issue 29: a JSON texture's sampler keys give the GL sampler the same Sampler set in code gives: the crates with
// their texture clamped to the edge, as the tutorial's program samples it, are that render, and not the repeating one.
TEST(Texture, JsonSamplerKeysSampleAsTheSamplerTheyName) {
  // The built-in crates clamp (as the tutorial does); the keys set every mode here, and the scene in code starts
  // from repeating ones.
  const std::vector<std::string> size = {"image.width=160", "image.height=120"};
  std::vector<std::string> clamped_keys = size, repeating_keys = size;
  clamped_keys.insert(clamped_keys.end(), {"textures.crate.wrap_s=clamp", "textures.crate.wrap_t=clamp"});
  repeating_keys.insert(repeating_keys.end(), {"textures.crate.wrap_s=repeat", "textures.crate.wrap_t=repeat"});
  Scene from_json = builtin_crates_scene(clamped_keys);
  Scene in_code = builtin_crates_scene(repeating_keys);
  in_code.textures.at(0).sampler.wrap_s = Wrap::clamp_to_edge;
  in_code.textures.at(0).sampler.wrap_t = Wrap::clamp_to_edge;
  Scene repeating = builtin_crates_scene(repeating_keys);
  for (Scene* scene : {&from_json, &in_code, &repeating}) validate_scene(*scene);
  const Image json_image = shared_renderer().render(from_json, exact_settings());
  EXPECT_EQ(json_image.rgba, shared_renderer().render(in_code, exact_settings()).rgba);
  EXPECT_NE(json_image.rgba, shared_renderer().render(repeating, exact_settings()).rgba);
}

TEST(Texture, MagnificationFilterNearestKeepsTexelsAndLinearBlendsThem) {
  const int size = 32;
  const auto is_texel = [](const glm::vec4& p) {
    return std::find(quad_texels.begin(), quad_texels.end(), p) != quad_texels.end();
  };
  Sampler sampler = nearest_sampler();
  const Image nearest = shared_renderer().render(
      textured_plane(size, plane_with_uv_range(0, 1), sampler, quad_texels, quad_size), exact_settings());
  sampler.mag = Filter::linear;
  const Image linear = shared_renderer().render(
      textured_plane(size, plane_with_uv_range(0, 1), sampler, quad_texels, quad_size), exact_settings());
  int blended = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      ASSERT_TRUE(is_texel(pixel(nearest, x, y))) << x << "," << y;
      blended += !is_texel(pixel(linear, x, y));
    }
  }
  // Bilinear filtering blends neighbouring texels between texel centres, UV 0.25 and 0.75 with 2 texels:
  // the middle half of each axis.
  EXPECT_GT(blended, size * size / 4);
  // At the centre of the plane the four texels meet: the green channel blends green and white with red and blue.
  const float centre_green = pixel(linear, size / 2, size / 2).y;
  EXPECT_GT(centre_green, 0.0f);
  EXPECT_LT(centre_green, 1.0f);
}

// A 64x64 checkerboard of single black and white texels on a plane 8x8 pixels wide: without mipmaps nearest
// minification picks single texels; with them every level from 1 on is the CPU chain's uniform grey.
Scene minified_checkerboard(const Sampler& sampler) {
  const int texels = 64, size = 64;
  std::vector<glm::vec4> board;
  for (int y = 0; y < texels; ++y) {
    for (int x = 0; x < texels; ++x) board.push_back((x + y) % 2 ? white : glm::vec4(0, 0, 0, 1));
  }
  Scene scene = textured_plane(size, make_plane(), sampler, board, texels);
  scene.instances[0].world = scaling(8.0 / size, 8.0 / size, 1.0);
  return scene;
}

TEST(Texture, MipmapsAreBuiltWhenASamplerFirstAsksForThem) {
  Sampler sampler = nearest_sampler();
  Renderer renderer(BackendKind::automatic, 0);
  FrameStats without_stats, with_stats, again_stats;
  const Scene plain = minified_checkerboard(sampler);
  const Image without = renderer.render(plain, exact_settings(), &without_stats);
  sampler.mipmaps = true;
  const Image with = renderer.render(minified_checkerboard(sampler), exact_settings(), &with_stats);
  const Image again = renderer.render(plain, exact_settings(), &again_stats);

  const Rgba8Image level0 = read_texture_rgba8_from_memory(plain.textures[0].encoded, "image/png");
  const int grey = build_mip_chain(level0)[1].rgba[0];  // every texel of level 1 and beyond
  const int size = plain.image.width;
  int covered = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      if (pixel(with, x, y) == glm::vec4(0, 0, 0, 1)) continue;  // background
      ++covered;
      const float single = pixel(without, x, y).x;
      ASSERT_TRUE(single == 0.0f || single == 1.0f) << x << "," << y << ": one texel, black or white";
      EXPECT_EQ(srgb_level(pixel(with, x, y).x), grey) << x << "," << y;
    }
  }
  EXPECT_GT(covered, 0);
  EXPECT_EQ(without_stats.textures_uploaded, 1);
  // Level of detail 3 (2.5 with the default bias): the chain is uploaded from level 1 (docs/dev/architecture.md,
  // "Texture footprint"), a texture of its own, and the sampler without mipmaps needs level 0 again.
  EXPECT_EQ(with_stats.textures_uploaded, 1);
  EXPECT_EQ(with_stats.texture_levels_skipped, 1);
  EXPECT_EQ(again_stats.textures_uploaded, 1);
  EXPECT_EQ(again.rgba, without.rgba) << "a sampler without mipmaps reads level 0 only";

  // With every level uploaded, the chain is added to the level 0 already there, and both samplers share it.
  Renderer every_level(BackendKind::automatic, 0);
  RenderSettings settings = exact_settings();
  settings.frame.skip_unsampled_texture_levels = false;
  sampler.mipmaps = false;
  every_level.render(plain, settings);
  sampler.mipmaps = true;
  FrameStats added_stats, shared_stats;
  EXPECT_EQ(every_level.render(minified_checkerboard(sampler), settings, &added_stats).rgba, with.rgba);
  EXPECT_EQ(every_level.render(plain, settings, &shared_stats).rgba, without.rgba);
  EXPECT_EQ(added_stats.textures_uploaded, 1);
  EXPECT_EQ(shared_stats.textures_uploaded, 0);
}

// docs/dev/architecture.md, "Texture footprint": a 256x256 texture of varied texels on a plane 16 pixels wide
// (level of detail 4, 3.5 with the default bias) leaves out chain levels 0 and 1, and the image is the very one
// rendered with every level; a later frame that may sample finer gets them all again.
TEST(Texture, UnsampledFineLevelsAreLeftOutAndTheImageStaysTheSame) {
  const int texels = 256, size = 64;
  std::vector<glm::vec4> varied;
  for (int y = 0; y < texels; ++y) {
    for (int x = 0; x < texels; ++x) {
      const unsigned hash = (static_cast<unsigned>(x) * 73856093u) ^ (static_cast<unsigned>(y) * 19349663u);
      const auto channel = [hash](int shift) { return static_cast<float>((hash >> shift) % 256) / 255.0f; };
      varied.emplace_back(channel(0), channel(8), channel(16), 1.0f);
    }
  }
  Sampler trilinear;  // linear, linear mipmaps, repeat
  Scene scene = textured_plane(size, make_plane(), trilinear, varied, texels);
  scene.instances[0].world = scaling(16.0 / size, 16.0 / size, 1.0);
  Renderer renderer(BackendKind::automatic, 0);
  RenderSettings settings = exact_settings();
  FrameStats skipping_stats, every_level_stats, near_stats;
  const Image skipping = renderer.render(scene, settings, &skipping_stats);
  settings.frame.skip_unsampled_texture_levels = false;
  const Image every_level = renderer.render(scene, settings, &every_level_stats);
  EXPECT_EQ(skipping_stats.texture_levels_skipped, 2);
  EXPECT_EQ(every_level_stats.texture_levels_skipped, 0);
  EXPECT_EQ(every_level_stats.textures_uploaded, 1) << "uploaded again with its fine levels";
  EXPECT_EQ(skipping.rgba, every_level.rgba);

  // The plane 64 pixels wide samples levels 1 and 2: the texture uploaded without level 0 would not do.
  settings.frame.skip_unsampled_texture_levels = true;
  Scene near = scene;
  near.instances[0].world = glm::dmat4(1.0);
  FrameStats coarse_first;
  Renderer fresh(BackendKind::automatic, 0);
  fresh.render(scene, settings, &coarse_first);
  const Image near_image = fresh.render(near, settings, &near_stats);
  EXPECT_EQ(coarse_first.texture_levels_skipped, 2);
  EXPECT_EQ(near_stats.textures_uploaded, 1);
  EXPECT_EQ(near_stats.texture_levels_skipped, 0);
  EXPECT_EQ(near_image.rgba, renderer.render(near, settings).rgba);
}

// One image behind two textures in one frame, sampled with and without mipmaps, minified 8 times: every use of the
// content agrees on one upload of every level, so neither draw loses the texture the other uploaded.
TEST(Texture, OneImageSampledWithAndWithoutMipmapsInOneFrameKeepsEveryLevel) {
  Sampler trilinear;
  Scene scene = minified_checkerboard(trilinear);
  Texture nearest_copy = scene.textures[0];
  nearest_copy.sampler = nearest_sampler();
  scene.textures.push_back(nearest_copy);
  Material plain = scene.materials[0];
  plain.texture = 1;
  add_instance(scene, scene.instances[0].mesh, add_material(scene, plain, "nearest"),
               translation(0.5, 0.0, 0.0) * scene.instances[0].world);
  Renderer renderer(BackendKind::automatic, 0);
  RenderSettings settings = exact_settings();
  FrameStats stats;
  const Image shared = renderer.render(scene, settings, &stats);
  EXPECT_EQ(stats.textures_uploaded, 1);
  EXPECT_EQ(stats.texture_levels_skipped, 0);
  settings.frame.skip_unsampled_texture_levels = false;
  Renderer every_level(BackendKind::automatic, 0);
  EXPECT_EQ(shared.rgba, every_level.render(scene, settings).rgba);
}

// The checkerboard is minified 8 times (level of detail 3), and every level from 1 on is one grey. A bias of -3
// brings the lookup back to level 0 (magnification: the nearest texel); -2.4 (level of detail 0.6) to level 1.
TEST(Texture, LodBiasShiftsTheMipLevel) {
  Sampler sampler = nearest_sampler();
  const Image level0 = shared_renderer().render(minified_checkerboard(sampler), exact_settings());
  sampler.mipmaps = true;
  sampler.mip_filter = Filter::nearest;  // one level per lookup
  const Scene mipmapped = minified_checkerboard(sampler);
  RenderSettings settings = exact_settings();
  settings.frame.texture_lod_bias = -3.0;
  EXPECT_EQ(shared_renderer().render(mipmapped, settings).rgba, level0.rgba);
  settings.frame.texture_lod_bias = -2.4;
  const Image level1 = shared_renderer().render(mipmapped, settings);
  settings.frame.texture_lod_bias = 0.0;
  EXPECT_EQ(shared_renderer().render(mipmapped, settings).rgba, level1.rgba);
  EXPECT_NE(level1.rgba, level0.rgba);
}

TEST(Texture, TextureTransformAppliesToUvBeforeWrapping) {
  const int size = 32;
  Scene scene = textured_plane(size, plane_with_uv_range(0, 1), nearest_sampler(Wrap::repeat), quad_texels, quad_size);
  // KHR_texture_transform's matrix on (u, v, 1): swaps the axes and shifts by a quarter.
  glm::dmat3 transform(glm::dvec3(0, 1, 0), glm::dvec3(1, 0, 0), glm::dvec3(0.25, 0, 1));
  scene.materials[0].texture_uv_transform = transform;
  const Image image = shared_renderer().render(scene, exact_settings());
  const double step = 1.0 / size;
  int compared = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const glm::dvec3 uv = transform * glm::dvec3(plane_uv(x, size, 0, 1, false), plane_uv(y, size, 0, 1, true), 1.0);
      if (near_texel_edge(uv.x, step, quad_size) || near_texel_edge(uv.y, step, quad_size)) continue;
      const glm::vec4 expected =
          texel_at(quad_texels, quad_size, wrapped(uv.x, Wrap::repeat), wrapped(uv.y, Wrap::repeat), true);
      ASSERT_EQ(pixel(image, x, y), expected) << x << "," << y;
      ++compared;
    }
  }
  EXPECT_GT(compared, size * size / 2);
}

TEST(Texture, BaseTextureReadsTheSecondUvSetWhenTheMaterialSaysSo) {
  const int size = 32;
  Scene scene = textured_plane(size, plane_with_uv_range(0, 1, 1), nearest_sampler(), quad_texels, quad_size);
  scene.materials[0].texture_uv_set = 1;
  expect_nearest_texels(shared_renderer().render(scene, exact_settings()), 0, 1, Wrap::clamp_to_edge, true);
}

TEST(Texture, EmissiveTextureMultipliesTheEmissiveColourAfterSrgbDecoding) {
  const int size = 32;
  // Code 128 is linear 0.216 once decoded; read as a plain fraction it would be 0.502.
  const float mid = static_cast<float>(srgb_decode(128.0 / 255.0));
  const std::vector<glm::vec4> texels{red, {mid, mid, mid, 1}, blue, white};
  Scene scene = square_view(size);  // no lights: a pixel is exactly the emissive term
  Material material;
  material.color = glm::dvec3(0.0);
  material.emissive = {1.0, 0.5, 0.25};
  const std::size_t texture = add_embedded_texture(scene, texel_image(quad_size, quad_size, texels), nearest_sampler());
  // The emissive texture reads TEXCOORD_1 through its own transform: u mirrored.
  const glm::dmat3 transform(glm::dvec3(-1, 0, 0), glm::dvec3(0, 1, 0), glm::dvec3(1, 0, 1));
  material.emissive_texture = TextureBinding{texture, 1, transform};
  add_instance(scene, add_mesh(scene, plane_with_uv_range(0, 1, 1), "plane"), add_material(scene, material, "glow"));
  const Image image = shared_renderer().render(scene, exact_settings());

  const double step = 1.0 / size;
  int compared = 0;
  for (int y = 0; y < size; ++y) {
    for (int x = 0; x < size; ++x) {
      const glm::dvec3 uv = transform * glm::dvec3(plane_uv(x, size, 0, 1, false), plane_uv(y, size, 0, 1, true), 1.0);
      if (near_texel_edge(uv.x, step, quad_size) || near_texel_edge(uv.y, step, quad_size)) continue;
      const glm::vec4 texel = texel_at(texels, quad_size, uv.x, uv.y, true);
      const glm::vec4 actual = pixel(image, x, y);
      for (int c = 0; c < 3; ++c) {
        const double emissive = material.emissive[c];
        // llvmpipe's sRGB decode is approximate in the darks, but every code decodes back to itself.
        EXPECT_EQ(srgb_level(actual[c] / emissive), srgb_level(texel[c])) << x << "," << y << " channel " << c;
      }
      ++compared;
    }
  }
  EXPECT_GT(compared, size * size / 2);
}

}  // namespace
}  // namespace glint::test
