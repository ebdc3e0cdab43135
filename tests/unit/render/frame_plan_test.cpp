// render/frame_plan.h: the frame a render asks for is planned without a GL context, from the scene, the settings
// and what the GL offers (its limits arrive as a GlInfo).
#include "renderer/render/frame_plan.h"

#include <gtest/gtest.h>

#include <vector>

#include "renderer/base/errors.h"
#include "renderer/gl/shader_features.h"
#include "renderer/loaders/json_scene.h"
#include "renderer/render/attachments.h"

namespace glint {
namespace {

GlInfo gl_offering(int max_size, int max_samples, bool clip_control) {
  GlInfo info;
  info.max_renderbuffer_size = info.max_viewport_width = info.max_viewport_height = max_size;
  info.max_samples = max_samples;
  info.clip_control = clip_control;
  return info;
}

// The resolve reads multisample colour textures: a frame's samples are the least GL_MAX_SAMPLES and their limit allow,
// so that the target, the bands and the resolve plan the same count; a limit of 1 means no MSAA at all. The passes
// change nothing: only the albedo is multisampled, in the colour's format (attachments.h).
TEST(FramePlan, SamplesAreWhatTheMultisampleColourTexturesAllow) {
  GlInfo info = gl_offering(16384, 8, true);
  info.max_color_texture_samples = 8;
  EXPECT_EQ(most_samples(info), 8);
  info.max_color_texture_samples = 2;
  EXPECT_EQ(most_samples(info), 2) << "the colour textures' limit";
  EXPECT_EQ(most_samples(GlInfo{}), 1) << "nothing known: no MSAA";
  const Scene crates = builtin_crates_scene();
  RenderSettings settings;
  settings.frame.msaa = 8;
  settings.frame.passes = {PassKind::instance_id, PassKind::depth, PassKind::albedo};
  EXPECT_EQ(frame_view(crates, settings, info).samples, 2);
  info.max_color_texture_samples = 8;
  EXPECT_EQ(frame_view(crates, settings, info).samples, 8) << "the passes lower nothing";
  info.max_color_texture_samples = 1;
  EXPECT_EQ(frame_view(crates, settings, info).samples, 1) << "no multisample textures: a single-sample frame";
}

TEST(FramePlan, SizeIsTheScenesOrTheSettingsTimesTheSupersampling) {
  const Scene crates = builtin_crates_scene();
  RenderSettings settings;
  FrameView view = frame_view(crates, settings, gl_offering(16384, 4, true));
  EXPECT_EQ(view.width, 800);
  EXPECT_EQ(view.height, 600);
  settings.frame.width = 320;
  settings.frame.height = 200;
  settings.frame.ssaa = 3;
  view = frame_view(crates, settings, gl_offering(16384, 4, true));
  EXPECT_EQ(view.width, 960);
  EXPECT_EQ(view.height, 600);
  EXPECT_EQ(view.ssaa, 3);
}

TEST(FramePlan, AnImageLargerThanTheGlDrawsIsABackendErrorSayingWhatToLower) {
  const Scene crates = builtin_crates_scene();
  RenderSettings settings;
  settings.frame.width = 5000;
  settings.frame.height = 100;
  EXPECT_NO_THROW(frame_view(crates, settings, gl_offering(8192, 4, true)));
  settings.frame.ssaa = 2;
  try {
    frame_view(crates, settings, gl_offering(8192, 4, true));
    FAIL() << "10000 pixels wide was planned on a GL that draws 8192";
  } catch (const BackendError& error) {
    EXPECT_NE(std::string(error.what()).find("at --ssaa 2"), std::string::npos) << error.what();
    EXPECT_EQ(error.hint(), "lower --ssaa, or render smaller");
  }
}

TEST(FramePlan, SamplesAreTheSettingsWithinTheGlsMaximum) {
  const Scene crates = builtin_crates_scene();
  RenderSettings settings;
  settings.frame.msaa = 16;
  EXPECT_EQ(frame_view(crates, settings, gl_offering(16384, 4, true)).samples, 4);
  EXPECT_EQ(frame_view(crates, settings, gl_offering(16384, 32, true)).samples, 16);
  EXPECT_EQ(frame_view(crates, settings, gl_offering(16384, 0, true)).samples, 1) << "a GL without MSAA";
  settings.frame.msaa = 1;
  EXPECT_EQ(frame_view(crates, settings, gl_offering(16384, 4, true)).samples, 1);
}

TEST(FramePlan, DepthIsReversedWhereTheGlHasClipControl) {
  const Scene crates = builtin_crates_scene();
  EXPECT_EQ(frame_view(crates, RenderSettings{}, gl_offering(16384, 4, true)).depth,
            DepthConvention::reversed_zero_to_one);
  EXPECT_EQ(frame_view(crates, RenderSettings{}, gl_offering(16384, 4, false)).depth, DepthConvention::standard);
}

TEST(FramePlan, MoreLightsOfOneTypeThanAProgramHoldsIsTheScenesError) {
  Scene crates = builtin_crates_scene();
  const Light light = crates.lights.front();
  crates.lights.assign(max_lights_per_type, light);
  EXPECT_NO_THROW(frame_view(crates, RenderSettings{}, gl_offering(16384, 4, true)));
  crates.lights.push_back(light);
  try {
    frame_view(crates, RenderSettings{}, gl_offering(16384, 4, true));
    FAIL() << "65 point lights were planned";
  } catch (const InputError& error) {
    EXPECT_EQ(error.path(), "/lights");
  }
}

TEST(FramePlan, BandsAreEqualAndHoldAtMostTheBytesAsked) {
  // 4 samples of RGBA32F colour and 32-bit depth: 80 bytes a pixel, 64,000 a row of 800.
  const int rows = band_rows_for(800, 600, 4, Precision::rgba32f, 12, 1 << 20);
  EXPECT_LE(static_cast<std::size_t>(rows) * 800 * 4 * (color_bytes(Precision::rgba32f) + 4), std::size_t{1} << 20);
  EXPECT_GT(rows, 1);
  // 400 rows' bytes fit, but two bands of 400 and 200 would leave half the storage idle in the second: two of 300.
  EXPECT_EQ(band_rows_for(800, 600, 4, Precision::rgba32f, 12, std::size_t{400} * 800 * 4 * 20), 300)
      << "the bands are as equal as whole rows allow";
  EXPECT_EQ(band_rows_for(800, 600, 1, Precision::rgba32f, 12, 1 << 20), 600) << "no MSAA: one band";
  EXPECT_EQ(band_rows_for(800, 600, 4, Precision::rgba32f, banding_triangle_limit + 1, 1 << 20), 600)
      << "too many triangles to draw again per band";
}

TEST(FramePlan, MultisampleBandsCoverWhatTheDrawsReachOnly) {
  const Scene crates = builtin_crates_scene();
  FrameSettings frame;
  frame.multisample_band_bytes = 1 << 20;
  RenderSettings settings;
  settings.frame = frame;
  const FrameView view = frame_view(crates, settings, gl_offering(16384, 4, true));
  const PixelRect reached{100, 50, 300, 450};
  BandLayout layout = band_layout(reached, view, frame, 12);
  EXPECT_EQ(layout.area.x0, 100);
  EXPECT_EQ(layout.area.y1, 450);
  EXPECT_GE(layout.bands * layout.band_rows, reached.height());
  EXPECT_LT((layout.bands - 1) * layout.band_rows, reached.height());
  // Sized by the reached area's 200 columns, not the frame's 800: 1 MiB holds 65 rows of 200 x 4 x 20 bytes, so 7
  // bands of 58 rows over its 400.
  EXPECT_EQ(layout.band_rows, 58);
  EXPECT_EQ(band_layout(PixelRect{}, view, frame, 12).bands, 0) << "nothing reached: nothing drawn";
  frame.multisample_only_where_drawn = false;
  layout = band_layout(reached, view, frame, 12);
  EXPECT_EQ(layout.area.width(), 800);
  EXPECT_EQ(layout.area.height(), 600);
  settings.frame.msaa = 1;
  layout = band_layout(reached, frame_view(crates, settings, gl_offering(16384, 4, true)), frame, 12);
  EXPECT_EQ(layout.bands, 1) << "without MSAA the frame is one band";
  EXPECT_EQ(layout.band_rows, 600);
}

}  // namespace
}  // namespace glint

namespace glint {
namespace {

TEST(FramePlan, PassesAllocateOnlyTheAttachmentsTheyNeed) {
  EXPECT_EQ(pass_attachments({}), color_only);
  const std::vector<PassKind> depth_like{PassKind::depth, PassKind::distance, PassKind::position};
  const AttachmentSet geometry = pass_attachments(depth_like);
  EXPECT_TRUE(has_attachment(geometry, Attachment::color));
  EXPECT_TRUE(has_attachment(geometry, Attachment::geometry));
  EXPECT_EQ(geometry, pass_attachments(std::vector<PassKind>{PassKind::depth})) << "one attachment for the three";
  const AttachmentSet ids = pass_attachments(std::vector<PassKind>{PassKind::mesh_id, PassKind::coverage});
  EXPECT_TRUE(has_attachment(ids, Attachment::ids));
  EXPECT_TRUE(has_attachment(ids, Attachment::albedo));
  EXPECT_FALSE(has_attachment(ids, Attachment::geometry));
  EXPECT_FALSE(has_attachment(ids, Attachment::normal));

  const ShaderKey key = with_pass_outputs(ShaderKey{}, ids);
  EXPECT_TRUE(key.has(ShaderFeature::pass_ids));
  EXPECT_TRUE(key.has(ShaderFeature::pass_albedo));
  EXPECT_FALSE(key.has(ShaderFeature::pass_geometry));
  EXPECT_EQ(with_pass_outputs(ShaderKey{}, color_only), ShaderKey{}) << "no pass: the colour-only variants";

  // RGBA32F colour 16 bytes, the view-space position 16, the IDs 16, the albedo 16; the UV 8.
  EXPECT_EQ(sample_bytes(Precision::rgba32f, color_only), 16u);
  EXPECT_EQ(sample_bytes(Precision::rgba8, ids), 4u + 16u + 16u);
  EXPECT_EQ(sample_bytes(Precision::rgba32f, pass_attachments(std::vector<PassKind>{PassKind::uv})), 24u);
}

// Only the albedo is multisampled beside the colour; the point-sampled passes are drawn single-sample into the
// resolved band (attachments.h), so they take no multisample storage and leave the bands as the colour has them.
TEST(FramePlan, OnlyTheFilteredPassesMakeTheBandsSmaller) {
  const AttachmentSet all = pass_attachments(
      std::vector<PassKind>{PassKind::depth, PassKind::normal, PassKind::uv, PassKind::instance_id, PassKind::albedo});
  EXPECT_EQ(multisampled_part(all), pass_attachments(std::vector<PassKind>{PassKind::albedo}));
  EXPECT_EQ(multisampled_part(color_only), color_only);
  const int colour_rows = band_rows_for(800, 600, 4, Precision::rgba32f, 12, 1 << 20);
  const int pass_rows = band_rows_for(800, 600, 4, Precision::rgba32f, 12, 1 << 20, multisampled_part(all));
  EXPECT_LT(pass_rows, colour_rows);
  EXPECT_LE(
      static_cast<std::size_t>(pass_rows) * 800 * 4 * (sample_bytes(Precision::rgba32f, multisampled_part(all)) + 4),
      std::size_t{1} << 20);
  RenderSettings settings;
  settings.frame.multisample_band_bytes = 1 << 20;
  const FrameView colour_view = frame_view(builtin_crates_scene(), settings, gl_offering(16384, 4, true));
  const PixelRect whole{0, 0, 800, 600};
  const int colour_band = band_layout(whole, colour_view, settings.frame, 12).band_rows;
  settings.frame.passes = {PassKind::depth, PassKind::normal, PassKind::instance_id};
  const FrameView view = frame_view(builtin_crates_scene(), settings, gl_offering(16384, 4, true));
  EXPECT_EQ(view.attachments, pass_attachments(settings.frame.passes));
  EXPECT_EQ(band_layout(whole, view, settings.frame, 12).band_rows, colour_band) << "single-sample passes";
  settings.frame.passes.push_back(PassKind::albedo);
  EXPECT_LT(band_layout(whole, view, settings.frame, 12).band_rows, colour_band) << "the albedo is multisampled";
}

// The point-sampled passes' program keeps what decides the surface and its passes, and nothing that only lights it.
TEST(FramePlan, ThePointPassProgramDrawsTheSurfaceUnlit) {
  ShaderKey lit;
  lit.set(ShaderFeature::textured).set(ShaderFeature::alpha_mask).set(ShaderFeature::normal_textured);
  lit.set(ShaderFeature::specular).set(ShaderFeature::emissive).set(ShaderFeature::vertex_lighting);
  lit.set(ShaderFeature::occlusion_textured);
  lit.point_lights = 2;
  lit.spot_lights = 1;
  const AttachmentSet asked = pass_attachments(std::vector<PassKind>{PassKind::depth, PassKind::albedo});
  const ShaderKey points = point_pass_key(with_pass_outputs(lit, multisampled_part(asked)), asked);
  for (const ShaderFeature kept : {ShaderFeature::textured, ShaderFeature::alpha_mask, ShaderFeature::normal_textured,
                                   ShaderFeature::pass_geometry, ShaderFeature::passes_only})
    EXPECT_TRUE(points.has(kept)) << static_cast<int>(kept);
  for (const ShaderFeature dropped : {ShaderFeature::specular, ShaderFeature::emissive, ShaderFeature::vertex_lighting,
                                      ShaderFeature::occlusion_textured, ShaderFeature::pass_albedo})
    EXPECT_FALSE(points.has(dropped)) << static_cast<int>(dropped);
  EXPECT_EQ(points.point_lights + points.directional_lights + points.spot_lights, 0) << "no lights";
}

}  // namespace
}  // namespace glint
