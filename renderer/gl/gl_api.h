#pragma once
// The GL entry points glint uses, loaded per context from the back-end's GetProcAddress. glint links no
// libGL/libOpenGL: EGL (through glvnd) and OSMesa (dlopen()ed) each hand out their own pointers, and a
// table per context keeps the two from ever being mixed up. Only renderer/gl/ includes this header.
#include <GL/glcorearb.h>

#include <functional>
#include <string_view>

namespace glint::gl {

// X(name, PFN type) for every required function; optional ones are listed separately and may be null.
#define GLINT_GL_REQUIRED_FUNCTIONS(X)                                       \
  X(GetString, PFNGLGETSTRINGPROC)                                           \
  X(GetStringi, PFNGLGETSTRINGIPROC)                                         \
  X(GetIntegerv, PFNGLGETINTEGERVPROC)                                       \
  X(GetError, PFNGLGETERRORPROC)                                             \
  X(Enable, PFNGLENABLEPROC)                                                 \
  X(Disable, PFNGLDISABLEPROC)                                               \
  X(Viewport, PFNGLVIEWPORTPROC)                                             \
  X(ClearBufferfv, PFNGLCLEARBUFFERFVPROC)                                   \
  X(ClearBufferuiv, PFNGLCLEARBUFFERUIVPROC)                                 \
  X(ColorMaski, PFNGLCOLORMASKIPROC)                                         \
  X(DepthFunc, PFNGLDEPTHFUNCPROC)                                           \
  X(DepthMask, PFNGLDEPTHMASKPROC)                                           \
  X(BlendFuncSeparate, PFNGLBLENDFUNCSEPARATEPROC)                           \
  X(FrontFace, PFNGLFRONTFACEPROC)                                           \
  X(Finish, PFNGLFINISHPROC)                                                 \
  X(PixelStorei, PFNGLPIXELSTOREIPROC)                                       \
  X(GenBuffers, PFNGLGENBUFFERSPROC)                                         \
  X(DeleteBuffers, PFNGLDELETEBUFFERSPROC)                                   \
  X(BindBuffer, PFNGLBINDBUFFERPROC)                                         \
  X(BufferData, PFNGLBUFFERDATAPROC)                                         \
  X(BindBufferRange, PFNGLBINDBUFFERRANGEPROC)                               \
  X(GenVertexArrays, PFNGLGENVERTEXARRAYSPROC)                               \
  X(DeleteVertexArrays, PFNGLDELETEVERTEXARRAYSPROC)                         \
  X(BindVertexArray, PFNGLBINDVERTEXARRAYPROC)                               \
  X(EnableVertexAttribArray, PFNGLENABLEVERTEXATTRIBARRAYPROC)               \
  X(VertexAttribPointer, PFNGLVERTEXATTRIBPOINTERPROC)                       \
  X(VertexAttribIPointer, PFNGLVERTEXATTRIBIPOINTERPROC)                     \
  X(GenTextures, PFNGLGENTEXTURESPROC)                                       \
  X(DeleteTextures, PFNGLDELETETEXTURESPROC)                                 \
  X(BindTexture, PFNGLBINDTEXTUREPROC)                                       \
  X(ActiveTexture, PFNGLACTIVETEXTUREPROC)                                   \
  X(TexImage2D, PFNGLTEXIMAGE2DPROC)                                         \
  X(TexImage2DMultisample, PFNGLTEXIMAGE2DMULTISAMPLEPROC)                   \
  X(GetTexLevelParameteriv, PFNGLGETTEXLEVELPARAMETERIVPROC)                 \
  X(TexParameteri, PFNGLTEXPARAMETERIPROC)                                   \
  X(GenSamplers, PFNGLGENSAMPLERSPROC)                                       \
  X(DeleteSamplers, PFNGLDELETESAMPLERSPROC)                                 \
  X(BindSampler, PFNGLBINDSAMPLERPROC)                                       \
  X(SamplerParameteri, PFNGLSAMPLERPARAMETERIPROC)                           \
  X(SamplerParameterf, PFNGLSAMPLERPARAMETERFPROC)                           \
  X(GenRenderbuffers, PFNGLGENRENDERBUFFERSPROC)                             \
  X(DeleteRenderbuffers, PFNGLDELETERENDERBUFFERSPROC)                       \
  X(BindRenderbuffer, PFNGLBINDRENDERBUFFERPROC)                             \
  X(RenderbufferStorage, PFNGLRENDERBUFFERSTORAGEPROC)                       \
  X(RenderbufferStorageMultisample, PFNGLRENDERBUFFERSTORAGEMULTISAMPLEPROC) \
  X(GetRenderbufferParameteriv, PFNGLGETRENDERBUFFERPARAMETERIVPROC)         \
  X(GenFramebuffers, PFNGLGENFRAMEBUFFERSPROC)                               \
  X(DeleteFramebuffers, PFNGLDELETEFRAMEBUFFERSPROC)                         \
  X(BindFramebuffer, PFNGLBINDFRAMEBUFFERPROC)                               \
  X(FramebufferRenderbuffer, PFNGLFRAMEBUFFERRENDERBUFFERPROC)               \
  X(FramebufferTexture2D, PFNGLFRAMEBUFFERTEXTURE2DPROC)                     \
  X(CheckFramebufferStatus, PFNGLCHECKFRAMEBUFFERSTATUSPROC)                 \
  X(BlitFramebuffer, PFNGLBLITFRAMEBUFFERPROC)                               \
  X(ReadBuffer, PFNGLREADBUFFERPROC)                                         \
  X(DrawBuffers, PFNGLDRAWBUFFERSPROC)                                       \
  X(ReadPixels, PFNGLREADPIXELSPROC)                                         \
  X(CreateShader, PFNGLCREATESHADERPROC)                                     \
  X(ShaderSource, PFNGLSHADERSOURCEPROC)                                     \
  X(CompileShader, PFNGLCOMPILESHADERPROC)                                   \
  X(GetShaderiv, PFNGLGETSHADERIVPROC)                                       \
  X(GetShaderInfoLog, PFNGLGETSHADERINFOLOGPROC)                             \
  X(DeleteShader, PFNGLDELETESHADERPROC)                                     \
  X(CreateProgram, PFNGLCREATEPROGRAMPROC)                                   \
  X(AttachShader, PFNGLATTACHSHADERPROC)                                     \
  X(LinkProgram, PFNGLLINKPROGRAMPROC)                                       \
  X(GetProgramiv, PFNGLGETPROGRAMIVPROC)                                     \
  X(GetProgramInfoLog, PFNGLGETPROGRAMINFOLOGPROC)                           \
  X(DeleteProgram, PFNGLDELETEPROGRAMPROC)                                   \
  X(UseProgram, PFNGLUSEPROGRAMPROC)                                         \
  X(GetUniformBlockIndex, PFNGLGETUNIFORMBLOCKINDEXPROC)                     \
  X(UniformBlockBinding, PFNGLUNIFORMBLOCKBINDINGPROC)                       \
  X(GetUniformLocation, PFNGLGETUNIFORMLOCATIONPROC)                         \
  X(Uniform1i, PFNGLUNIFORM1IPROC)                                           \
  X(Uniform2i, PFNGLUNIFORM2IPROC)                                           \
  X(Uniform4fv, PFNGLUNIFORM4FVPROC)                                         \
  X(DrawArrays, PFNGLDRAWARRAYSPROC)                                         \
  X(DrawElements, PFNGLDRAWELEMENTSPROC)                                     \
  X(DrawArraysInstanced, PFNGLDRAWARRAYSINSTANCEDPROC)                       \
  X(DrawElementsInstanced, PFNGLDRAWELEMENTSINSTANCEDPROC)                   \
  X(VertexAttribDivisor, PFNGLVERTEXATTRIBDIVISORPROC)                       \
  X(GenQueries, PFNGLGENQUERIESPROC)                                         \
  X(DeleteQueries, PFNGLDELETEQUERIESPROC)                                   \
  X(BeginQuery, PFNGLBEGINQUERYPROC)                                         \
  X(EndQuery, PFNGLENDQUERYPROC)                                             \
  X(GetQueryObjectuiv, PFNGLGETQUERYOBJECTUIVPROC)

#define GLINT_GL_OPTIONAL_FUNCTIONS(X)                 \
  X(ClipControl, PFNGLCLIPCONTROLPROC)                 \
  X(GetInternalformativ, PFNGLGETINTERNALFORMATIVPROC) \
  X(GenerateMipmap, PFNGLGENERATEMIPMAPPROC)           \
  X(GetTexImage, PFNGLGETTEXIMAGEPROC)                 \
  X(GetMultisamplefv, PFNGLGETMULTISAMPLEFVPROC)

struct Api {
#define GLINT_DECLARE(name, type) type name = nullptr;
  GLINT_GL_REQUIRED_FUNCTIONS(GLINT_DECLARE)
  GLINT_GL_OPTIONAL_FUNCTIONS(GLINT_DECLARE)
#undef GLINT_DECLARE
};

using ProcLoader = std::function<void*(const char* name)>;

// Fills every entry through `load` ("glGetString", ...); returns the name of the first required
// function that could not be found, or an empty view when all were.
std::string_view load_api(Api& api, const ProcLoader& load);

}  // namespace glint::gl
