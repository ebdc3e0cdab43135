# Shaders are real GLSL files, embedded at build time so the binary needs no runtime paths. A program is
# "#version" + the variant's #defines + common.glsl + lighting.glsl + the stage's file (see renderer/gl/shader_features.cpp).
glint_embed_files(glint_shaders glint::shaders common.glsl lighting.glsl phong.vert phong.frag resolve.vert resolve.frag clear.frag)
