#include "renderer/render/full_screen_draws.h"

#include "renderer/gl/shader_features.h"
#include "renderer/render/attachments.h"

namespace glint {

AttachmentSet cleared_by_drawing(AttachmentSet attachments, Precision precision) {
  AttachmentSet wide = attachments;
  if (precision != Precision::rgba32f) wide &= static_cast<AttachmentSet>(~color_only);
  return static_cast<AttachmentSet>(wide & ~(1u << static_cast<int>(Attachment::uv)));
}

void FullScreenDraws::draw_triangle() {
  if (!vertex_array_.id()) vertex_array_ = gl::VertexArray(api_);
  state_.bind_vertex_array(vertex_array_.id());
  api_.DrawArrays(GL_TRIANGLES, 0, 3);
}

// Every pixel the mean of its samples, drawn by glint's own program into the single-sample target
// (docs/dev/architecture.md, "MSAA resolve"). Its compile is counted in the readback phase, which the blit it replaces
// was too; Mesa's disk cache makes it a lookup after the first run.
void FullScreenDraws::resolve(const RenderTarget& target, int rows, int first_column, int columns) {
  const std::uint64_t program_key =
      static_cast<std::uint64_t>(target.samples) | static_cast<std::uint64_t>(target.attachments) << 8;
  auto found = resolve_programs_.find(program_key);
  if (found == resolve_programs_.end()) {
    const ShaderKey pass_outputs = with_pass_outputs(ShaderKey{}, target.attachments);
    gl::Program program = gl::build_program(api_, state_, resolve_shader_source(target.samples, false, pass_outputs),
                                            resolve_shader_source(target.samples, true, pass_outputs), "MSAA resolve");
    // The albedo's samples on the unit of its attachment's index (the colour's is texture_unit_resolve, 0).
    state_.use_program(program.id());
    const GLint location = api_.GetUniformLocation(program.id(), "multisampled_albedo");
    if (location >= 0) api_.Uniform1i(location, static_cast<int>(Attachment::albedo));
    found = resolve_programs_.emplace(program_key, std::move(program)).first;
  }
  state_.bind_framebuffer(GL_DRAW_FRAMEBUFFER, target.resolved.id());
  // Columns [first_column, first_column + columns) of the band, from the storage's columns [0, columns).
  state_.viewport(first_column, 0, columns, rows);
  state_.enable(GL_DEPTH_TEST, false);
  state_.use_program(found->second.id());
  api_.Uniform2i(api_.GetUniformLocation(found->second.id(), "storage_origin"), first_column, 0);
  state_.bind_texture_2d_multisample(gl::texture_unit_resolve, target.multisampled_color[0].id());
  state_.bind_sampler(gl::texture_unit_resolve, 0);
  if (has_attachment(target.attachments, Attachment::albedo)) {
    const auto unit = static_cast<GLuint>(Attachment::albedo);
    state_.bind_texture_2d_multisample(unit,
                                       target.multisampled_color[static_cast<std::size_t>(Attachment::albedo)].id());
    state_.bind_sampler(unit, 0);
  }
  draw_triangle();
}

void FullScreenDraws::clear(AttachmentSet attachments, const float (&clear_color)[4]) {
  gl::Program& program = clear_programs_[attachments];
  if (!program.id()) {
    const ShaderKey passes = with_pass_outputs(ShaderKey{}, attachments);
    program =
        gl::build_program(api_, state_, clear_shader_source(passes, false), clear_shader_source(passes, true), "clear");
  }
  // Every draw buffer this program writes no output for is masked: the GL would write undefined values there. The
  // colour output is always declared (location 0), and masked too where the colour is not this draw's to clear.
  for (int i = 0; i < attachment_count; ++i)
    state_.color_mask(static_cast<GLuint>(i), has_attachment(attachments, static_cast<Attachment>(i)));
  state_.enable(GL_DEPTH_TEST, false);
  state_.use_program(program.id());
  api_.Uniform4fv(api_.GetUniformLocation(program.id(), "clear_color"), 1, clear_color);
  draw_triangle();
  for (int i = 0; i < attachment_count; ++i) state_.color_mask(static_cast<GLuint>(i), true);
}

}  // namespace glint
