#pragma once
// A GL frame's colour attachments: the colour at 0 and the ground-truth passes' (docs/passes.md) at fixed indices,
// the locations of the fragment outputs that write them (shaders/phong.frag, shaders/resolve.frag). Which a frame
// allocates follows from the passes asked for, nothing else: pure, unit-tested without GL
// (tests/unit/render/frame_plan_test.cpp).
#include <cstddef>
#include <cstdint>
#include <span>

#include "renderer/base/settings.h"
#include "renderer/gl/shader_features.h"

namespace glint {

enum class Attachment : int { color = 0, geometry, normal, geometric_normal, uv, ids, albedo };
inline constexpr int attachment_count = 7;
// Bit i: attachment i is allocated. The colour always is.
using AttachmentSet = std::uint8_t;
inline constexpr AttachmentSet color_only = 1;
inline constexpr bool has_attachment(AttachmentSet set, Attachment attachment) {
  return ((set >> static_cast<int>(attachment)) & 1u) != 0;
}

// The attachments that take one sample and are never blended (every pass but the colour and the albedo). Under MSAA
// they are not in the multisample storage: a second, single-sample draw at the pixel centres writes them into the
// resolved band, after the resolve has given them the background (docs/passes.md, "Edges"), so that no pass
// multiplies the cost of the multisample storage, which llvmpipe writes sample by sample.
inline constexpr AttachmentSet point_sampled_attachments = 0b0111110;
inline constexpr bool has_point_sampled(AttachmentSet set) {
  return (set & point_sampled_attachments) != 0;
}
// The attachments of `set` that a multisampled frame holds per sample: the colour and the albedo.
inline constexpr AttachmentSet multisampled_part(AttachmentSet set) {
  return static_cast<AttachmentSet>(set & ~point_sampled_attachments);
}

// The attachments `passes` need: depth, distance and position share the view-space position (geometry); albedo and
// coverage share one (colour and alpha).
AttachmentSet pass_attachments(std::span<const PassKind> passes);
// The shader feature that writes attachment `attachment` (not the colour).
ShaderFeature pass_feature(Attachment attachment);
// `key` with the features that write `attachments`.
ShaderKey with_pass_outputs(ShaderKey key, AttachmentSet attachments);
// The program of the single-sample draw of the point-sampled passes in `attachments` for a draw lit by `key`: its
// surface (alpha mask, normal map, UVs) without anything that only lights it (lights, specular, emissive, the PBR
// data textures, vertex lighting), writing those passes only.
ShaderKey point_pass_key(ShaderKey key, AttachmentSet attachments);
// Bytes of one sample over every attachment of `set`, the colour's at `precision`.
std::size_t sample_bytes(Precision precision, AttachmentSet set);

}  // namespace glint
