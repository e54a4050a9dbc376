// The face's fragment stage, one program per material (render/shaders/README.md).
//
// Pupils (MATERIAL 1 and 6) follow FAPs 29/30 (dilate_l/r_pupil, IRISD): u_pupil is the pupil's
// radius now and u_pupil_rest its neutral radius, both in the eye frame's units (sine of the angle
// from the eye's axis). A procedural eye draws its pupil at u_pupil; a painted eye keeps its paint
// and only the ring between the two radii changes: dark when the pupil dilates, the iris colour
// u_iris when it constricts (nothing changes at u_pupil == u_pupil_rest). The eye is wet: the key
// light's reflection on the cornea is a tight normalised Blinn-Phong lobe (shininess 900, F0 =
// 0.025 for the tear film's index 1.376), and the room shows in it at grazing angles.
//
// The mouth (MATERIAL 2, 3 and 5 near the mouth): light reaches teeth, tongue and the mouth's
// inside past the lips only, less the deeper behind them: u_mouth is the lips' front midpoint (z:
// the outer lip midpoints' frontmost), u_mouth_depth how deep the shadow takes to reach its floor
// (0: the model has no mouth feature points, and nothing is darkened but teeth and tongue, evenly).
#if MATERIAL == 0
in vec3 v_skin;
#elif MATERIAL != 8 && MATERIAL != 9
in vec3 v_normal;
in vec3 v_position;
in vec3 v_colour;
#endif
#if MATERIAL != 0 && MATERIAL != 4 && MATERIAL < 8
in float v_visibility;
#endif
#if MATERIAL == 9
in vec3 v_shadow_at;
#endif
#if MATERIAL == 1 || MATERIAL == 6
in vec3 v_eye_local;
#endif
uniform vec3 u_iris;
uniform vec3 u_cavity;
uniform vec3 u_mouth;
uniform float u_mouth_depth;
uniform float u_pupil;
uniform float u_pupil_rest;
out vec4 o_colour;

const vec3 kPupilColour = vec3(0.008);

// 1 in front of the lips down to 0.16 at u_mouth_depth behind them.
float mouthOcclusion(vec3 p) {
  return u_mouth_depth > 0.0 ? mix(0.85, 0.16, clamp((u_mouth.z - p.z) / u_mouth_depth, 0.0, 1.0)) : 0.85;
}

void main() {
#if MATERIAL == 0
  o_colour = vec4(v_skin, 1.0);
#elif MATERIAL == 8
  o_colour = vec4(1.0);
#elif MATERIAL == 9
  o_colour = vec4(vec3(keyVisibility(v_shadow_at)), 1.0);
#else
  vec3 n = normalize(v_normal);
  vec3 v = normalize(u_camera - v_position);
  vec3 nf = gl_FrontFacing ? n : -n;
  vec3 albedo = v_colour;
  vec3 colour;
#if MATERIAL != 4
  float visibility = v_visibility;
#endif
#if MATERIAL == 4
  // The mouth bowl: nearly black, a faint red sheen so it reads as flesh in shadow.
  colour = u_cavity * (0.5 + 0.5 * abs(dot(n, v)));
#elif MATERIAL == 1 || MATERIAL == 6
  float r = length(v_eye_local.xy);
  float front = step(0.0, v_eye_local.z);
  float aa = fwidth(r) * 1.5 + 1e-4;
  float pupil = front * (1.0 - smoothstep(u_pupil - aa, u_pupil + aa, r));
#if MATERIAL == 1
  // Iris and pupil around the eye's axis (v_eye_local.z); fibres vary with the angle about it.
  float iris = front * (1.0 - smoothstep(0.48 - aa, 0.48 + aa, r));
  float angle = atan(v_eye_local.y, v_eye_local.x);
  float fibres = 0.75 + 0.25 * sin(angle * 37.0) * sin(angle * 11.0 + r * 40.0);
  float limbus = smoothstep(0.30, 0.48, r);
  vec3 iris_colour = u_iris * fibres * mix(1.25, 0.45, limbus);
  albedo = mix(albedo, iris_colour, iris);
  albedo = mix(albedo, kPupilColour, pupil);
#else
  float rest = front * (1.0 - smoothstep(u_pupil_rest - aa, u_pupil_rest + aa, r));
  albedo = mix(albedo, kPupilColour, max(pupil - rest, 0.0));
  albedo = mix(albedo, u_iris, max(rest - pupil, 0.0));
#endif
  float ndl = dot(nf, kKeyDir);
  vec3 h = normalize(kKeyDir + v);
  colour = kKeyColour * albedo * max((ndl + 0.15) / 1.15, 0.0) * visibility + softLight(albedo, nf, 0.15);
  colour += kKeyColour * (blinn(dot(nf, h), 900.0) * fresnel(0.025, dot(h, v)) * step(0.0, ndl) * visibility);
  colour += mix(kGround, 2.0 * kSky, 0.5 + 0.5 * reflect(-v, nf).y) * fresnel(0.025, dot(nf, v));
#elif MATERIAL == 2 || MATERIAL == 3
  colour = surfaceLight(albedo, nf, v, visibility, 0.2, 0.04, MATERIAL == 2 ? 40.0 : 20.0) *
           mouthOcclusion(v_position);
#elif MATERIAL == 7
  vec3 base, key;
  skinLight(albedo, n, v, base, key);
  colour = base + key * visibility;
#else
  // Other parts (lashes, a mouth socket, hair): occluded like the teeth within a mouth's width of it.
  float near_mouth =
      u_mouth_depth > 0.0 ? 1.0 - smoothstep(1.0, 1.5, length(v_position.xy - u_mouth.xy) / u_mouth_depth) : 0.0;
  colour = surfaceLight(albedo, nf, v, visibility, 0.15, 0.03, 12.0) *
           mix(1.0, mouthOcclusion(v_position), near_mouth);
#endif
#if MATERIAL == 7
  o_colour = vec4(srgb(colour), 1.0);
#else
  o_colour = vec4(srgbFast(colour), 1.0);
#endif
#endif
}
