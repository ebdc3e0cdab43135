#include "renderer/render/attachments.h"

namespace glint {
namespace {

AttachmentSet bit(Attachment attachment) {
  return static_cast<AttachmentSet>(1u << static_cast<int>(attachment));
}

}  // namespace

AttachmentSet pass_attachments(std::span<const PassKind> passes) {
  AttachmentSet set = color_only;
  for (const PassKind pass : passes) {
    switch (pass) {
      case PassKind::depth:
      case PassKind::distance:
      case PassKind::position:
        set |= bit(Attachment::geometry);
        break;
      case PassKind::normal:
        set |= bit(Attachment::normal);
        break;
      case PassKind::geometric_normal:
        set |= bit(Attachment::geometric_normal);
        break;
      case PassKind::uv:
        set |= bit(Attachment::uv);
        break;
      case PassKind::instance_id:
      case PassKind::material_id:
      case PassKind::mesh_id:
        set |= bit(Attachment::ids);
        break;
      case PassKind::albedo:
      case PassKind::coverage:
        set |= bit(Attachment::albedo);
        break;
    }
  }
  return set;
}

ShaderFeature pass_feature(Attachment attachment) {
  switch (attachment) {
    case Attachment::normal:
      return ShaderFeature::pass_normal;
    case Attachment::geometric_normal:
      return ShaderFeature::pass_geometric_normal;
    case Attachment::uv:
      return ShaderFeature::pass_uv;
    case Attachment::ids:
      return ShaderFeature::pass_ids;
    case Attachment::albedo:
      return ShaderFeature::pass_albedo;
    default:
      return ShaderFeature::pass_geometry;
  }
}

ShaderKey with_pass_outputs(ShaderKey key, AttachmentSet attachments) {
  for (int i = 1; i < attachment_count; ++i) {
    const auto attachment = static_cast<Attachment>(i);
    if (has_attachment(attachments, attachment)) key.set(pass_feature(attachment));
  }
  return key;
}

ShaderKey point_pass_key(ShaderKey key, AttachmentSet attachments) {
  for (const ShaderFeature lighting :
       {ShaderFeature::specular, ShaderFeature::attenuation, ShaderFeature::emissive, ShaderFeature::emissive_textured,
        ShaderFeature::emissive_uv1, ShaderFeature::vertex_lighting, ShaderFeature::metallic_roughness_textured,
        ShaderFeature::metallic_roughness_uv1, ShaderFeature::occlusion_textured, ShaderFeature::occlusion_uv1}) {
    key.set(lighting, false);
  }
  for (int i = 1; i < attachment_count; ++i) key.set(pass_feature(static_cast<Attachment>(i)), false);
  key.point_lights = key.directional_lights = key.spot_lights = 0;
  key = with_pass_outputs(key, static_cast<AttachmentSet>(attachments & point_sampled_attachments));
  return key.set(ShaderFeature::passes_only);
}

std::size_t sample_bytes(Precision precision, AttachmentSet set) {
  std::size_t bytes = 0;
  switch (precision) {
    case Precision::rgba8:
      bytes = 4;
      break;
    case Precision::rgba16f:
      bytes = 8;
      break;
    case Precision::rgba32f:
      bytes = 16;
      break;
  }
  for (int i = 1; i < attachment_count; ++i) {
    if (has_attachment(set, static_cast<Attachment>(i))) bytes += static_cast<Attachment>(i) == Attachment::uv ? 8 : 16;
  }
  return bytes;
}

}  // namespace glint
