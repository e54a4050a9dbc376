// The face's vertex stage, one program per material (render/shaders/README.md: the MATERIAL
// numbers). Skin (MATERIAL 0) is lit here, per vertex: a head of 20-30k vertices has about as many
// skin vertices as 512x512 skin pixels and its light varies far more slowly than the vertex spacing,
// so the fragment stage only blends the lit and the shadowed colour, both sRGB-encoded here, by the
// key light's visibility (a blend in encoded values: exact outside the penumbra), which is what
// keeps llvmpipe at its frame budget. The shadow is looked up per pixel (its edge is sharper than a
// vertex spacing on coarse parts), at the rest pose's position: the map is of the rest pose
// (render/face_renderer.h). MATERIAL 8 is that map's depth pass, seen from the key light
// (shadowCoordinates()).
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_eye_local;
layout(location = 3) in vec3 a_colour;
layout(location = 4) in vec3 a_rest;  // the rest pose's position: where the shadow map saw this point
uniform mat4 u_view_projection;
#if MATERIAL == 0
out vec3 v_shadowed;  // sRGB: the colour where the key light is shadowed
out vec3 v_lit;       // sRGB: where it is not
#elif MATERIAL != 8
out vec3 v_normal;
out vec3 v_position;
out vec3 v_colour;
#endif
#if MATERIAL != 8 && MATERIAL != 4
out vec3 v_shadow_at;
#endif
#if MATERIAL == 1 || MATERIAL == 6
out vec3 v_eye_local;
#endif
void main() {
  vec3 n = normalize(a_normal);
#if MATERIAL == 0
  vec3 base, key;
  skinLight(a_colour, n, normalize(u_camera - a_position), base, key);
  v_shadowed = srgb(base);
  v_lit = srgb(base + key);
#elif MATERIAL != 8
  v_normal = a_normal;
  v_position = a_position;
  v_colour = a_colour;
#endif
#if MATERIAL != 8 && MATERIAL != 4
  v_shadow_at = shadowLookup(a_rest, n);
#endif
#if MATERIAL == 1 || MATERIAL == 6
  v_eye_local = a_eye_local;
#endif
#if MATERIAL == 8
  gl_Position = vec4(2.0 * shadowCoordinates(a_rest) - 1.0, 1.0);
#else
  gl_Position = u_view_projection * vec4(a_position, 1.0);
#endif
}
