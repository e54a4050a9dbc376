// The face's vertex stage, one program per material (render/shaders/README.md: the MATERIAL
// numbers). Skin (MATERIAL 0) is lit here, per vertex, and sRGB-encoded: a head of 20-30k vertices
// has about as many skin vertices as 512x512 skin pixels and its light varies far more slowly than
// the vertex spacing, so the fragment stage only writes the interpolated colour, which is what keeps
// llvmpipe at its frame budget. The key light's visibility is a vertex attribute, baked once from
// the shadow map of the rest pose (render/face_renderer.h): MATERIAL 8 is that map's depth pass,
// seen from the key light (shadowCoordinates()), and MATERIAL 9 the bake, one point per vertex at
// texel gl_VertexID of a kBakeWidth-wide target, where the fragment stage filters the map.
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_eye_local;
layout(location = 3) in vec3 a_colour;
layout(location = 4) in vec3 a_rest;  // the rest pose's position: where the shadow map saw this point
layout(location = 5) in float a_key_visibility;  // 0..1: the key light's visibility, baked (MATERIAL 9)
uniform mat4 u_view_projection;
#if MATERIAL == 0
out vec3 v_skin;  // sRGB
#elif MATERIAL != 8 && MATERIAL != 9
out vec3 v_normal;
out vec3 v_position;
out vec3 v_colour;
#endif
#if MATERIAL != 0 && MATERIAL != 4 && MATERIAL < 8
out float v_visibility;
#endif
#if MATERIAL == 9
out vec3 v_shadow_at;
const int kBakeWidth = 256;  // the bake target's width in texels (its height: as many rows as needed)
uniform float u_bake_rows;   // the bake target's height in texels
#endif
#if MATERIAL == 1 || MATERIAL == 6
out vec3 v_eye_local;
#endif
void main() {
  vec3 n = normalize(a_normal);
#if MATERIAL == 0
  vec3 base, key;
  skinLight(a_colour, n, normalize(u_camera - a_position), base, key);
  v_skin = srgb(base + key * a_key_visibility);
#elif MATERIAL != 8 && MATERIAL != 9
  v_normal = a_normal;
  v_position = a_position;
  v_colour = a_colour;
#endif
#if MATERIAL != 0 && MATERIAL != 4 && MATERIAL < 8
  v_visibility = a_key_visibility;
#endif
#if MATERIAL == 1 || MATERIAL == 6
  v_eye_local = a_eye_local;
#endif
#if MATERIAL == 8
  gl_Position = vec4(2.0 * shadowCoordinates(a_rest) - 1.0, 1.0);
#elif MATERIAL == 9
  v_shadow_at = shadowLookup(a_rest, n);
  vec2 texel = vec2(float(gl_VertexID % kBakeWidth), float(gl_VertexID / kBakeWidth)) + 0.5;
  gl_Position = vec4(2.0 * texel / vec2(float(kBakeWidth), u_bake_rows) - 1.0, 0.0, 1.0);
  gl_PointSize = 1.0;
#else
  gl_Position = u_view_projection * vec4(a_position, 1.0);
#endif
}
