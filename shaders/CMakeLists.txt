# Shaders are real GLSL files, embedded at build time so the binary needs no runtime paths.
glint_embed_files(glint_shaders glint::shaders phong.vert phong.frag)
