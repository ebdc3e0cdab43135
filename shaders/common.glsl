// Declarations shared by both stages. Each uniform block is mirrored by a C++ struct with the same std140
// layout in renderer/gl/uniform_blocks.h (static_asserts there keep the two in step).

// The largest value a fragment writes: the float maximum over 16, so that the MSAA resolve, which sums up to 16
// samples before it divides, stays finite (docs/dev/numerics.md, "Saturation"). renderer.cpp clears to no more either.
const float largest_output = 2.12676467e37;

layout(std140) uniform FrameBlock {
  mat4 projection;
};

// A material's constants, one block per material the frame draws; each instance's transforms are vertex
// attributes (phong.vert), so that all the instances of one mesh and material are one instanced draw.
layout(std140) uniform MaterialBlock {
  vec4 base_color;            // linear RGB, alpha
  vec4 specular;              // rgb: linear specular colour, a: shininess
  vec4 emissive;              // rgb: linear emissive colour
  vec4 base_uv_transform[3];  // KHR_texture_transform: the columns of a mat3 acting on (u, v, 1)
  vec4 emissive_uv_transform[3];
  vec4 material_params;  // x: alpha cutoff (mask); y: ambient coefficient replacing every light's (< 0: none)
  vec4 metallic_roughness_uv_transform[3];
  vec4 occlusion_uv_transform[3];
  vec4 pbr_params;  // x: metallic factor, y: roughness factor, z: occlusion strength, w: least alpha (roughness^2)
  vec4 normal_uv_transform[3];
  vec4 normal_params;  // x: normal scale; y: the side of +v the green channel points to (glTF: -1)
};

// A light in view space. position.xyz: point and spot; direction.xyz: the unit vector from the surface
// towards a directional light, or a spot light's unit cone axis (the way the light travels);
// direction.w: cos(cone half-angle) for spots; params.x: attenuation k, params.y: ambient coefficient,
// params.z: ambient scale (glTF lights carry a falloff factor in their intensities that ambient must not see),
// params.w: a spot's falloff scale 1 / (cos(inner) - cos(outer)), 0 for the tutorial's hard edge.
struct Light {
  vec4 position;
  vec4 direction;
  vec4 intensities;
  vec4 params;
};

layout(std140) uniform LightBlock {
#if GLINT_POINT_LIGHTS > 0
  Light point_lights[GLINT_POINT_LIGHTS];
#endif
#if GLINT_DIRECTIONAL_LIGHTS > 0
  Light directional_lights[GLINT_DIRECTIONAL_LIGHTS];
#endif
#if GLINT_SPOT_LIGHTS > 0
  Light spot_lights[GLINT_SPOT_LIGHTS];
#endif
  vec4 light_block_padding;  // keeps the block non-empty for a scene without lights
};
