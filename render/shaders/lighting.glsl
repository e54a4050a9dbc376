// mien's studio light, shared by the native renderer (render/face_renderer.cpp) and the browser's
// (web/mien-renderer.js). Each side prepends its version line (`#version 330 core` or `#version 300
// es` with `precision highp float;`) and `#define MATERIAL n` (render/shaders/README.md).
//
// All colours are linear RGB; srgb() encodes the result (IEC 61966-2-1). Three lights in the
// portrait photographer's layout: a warm key above the camera on the face's right (it casts the
// only shadow, from u_shadow_map), a cool fill from the other side at a third of its strength, and
// a rim from behind that lights the silhouette; a sky/ground hemisphere stands in for the room.
//
// Skin: a wrapped diffuse (Green 2004, "Real-time approximations to subsurface scattering", GPU
// Gems ch. 16: light bleeds past the terminator, reddest there) and a two-lobe normalised
// Blinn-Phong specular under Schlick's Fresnel with skin's F0 = 0.028 (index 1.4; Weyrich et al.
// 2006 measured skin's specular lobes, a tight and a broad one). Where the key light is shadowed,
// a little of it still arrives, reddened, as light scattered under the skin.
uniform vec3 u_camera;
// The shadow map sees the sphere u_shadow_sphere (centre, radius; model units) along the key light
// in orthographic projection; lookups sit u_shadow_offset model units out along the normal.
uniform vec4 u_shadow_sphere;
uniform highp sampler2DShadow u_shadow_map;
uniform float u_shadow_texel;  // the shadow map's texel size in its 0..1 coordinates
uniform float u_shadow_offset;

const vec3 kKeyDir = normalize(vec3(-0.42, 0.52, 0.74));
const vec3 kKeyColour = vec3(1.00, 0.95, 0.88) * 1.55;
const vec3 kFillDir = normalize(vec3(0.75, 0.05, 0.66));
const vec3 kFillColour = vec3(0.78, 0.86, 1.00) * 0.32;
const vec3 kRimDir = normalize(vec3(0.35, 0.45, -0.82));
const vec3 kRimColour = vec3(0.95, 0.97, 1.00) * 0.9;
const vec3 kSky = vec3(0.15, 0.16, 0.19);
const vec3 kGround = vec3(0.09, 0.08, 0.075);
const vec3 kScatter = vec3(0.24, 0.09, 0.06);  // the share of a shadowed key that skin still shows
const float kPi = 3.14159265;

vec3 srgb(vec3 linear) {
  vec3 c = clamp(linear, 0.0, 1.0);
  return mix(c * 12.92, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, step(vec3(0.0031308), c));
}

// srgb() within 0.9 of an 8-bit level, from three square roots instead of pow() (which llvmpipe
// pays much more for per pixel): Taylor's fit of c^(1/2.4) in sqrt(c), c^(1/4) and c^(1/8).
vec3 srgbFast(vec3 linear) {
  vec3 c = clamp(linear, 0.0, 1.0);
  vec3 s1 = sqrt(c), s2 = sqrt(s1), s3 = sqrt(s2);
  return mix(c * 12.92, 0.585122381 * s1 + 0.783140355 * s2 - 0.368262736 * s3, step(vec3(0.0031308), c));
}

// A point's shadow-map coordinates: 0..1 across the sphere in x and y, depth 0 nearest the light.
vec3 shadowCoordinates(vec3 position) {
  vec3 side = normalize(cross(vec3(0.0, 1.0, 0.0), kKeyDir));
  vec3 up = cross(kKeyDir, side);
  vec3 d = (position - u_shadow_sphere.xyz) / u_shadow_sphere.w;
  return 0.5 + 0.5 * vec3(dot(d, side), dot(d, up), -dot(d, kKeyDir));
}

// Where a point with unit normal `n` is looked up in the shadow map: moved out along its normal,
// further the more it turns from the light (up to 2.5 times), and towards the light by two texels,
// so that no surface shadows itself (acne) where the light grazes it.
vec3 shadowLookup(vec3 position, vec3 n) {
  float grazing = 1.0 - clamp(dot(n, kKeyDir), 0.0, 1.0);
  return shadowCoordinates(position + n * (u_shadow_offset * (1.0 + 1.5 * grazing))) -
         vec3(0.0, 0.0, 2.0 * u_shadow_texel);
}

// The key light's visibility at shadow-map point `at`: a 4x4 grid of bilinear comparisons (each a
// 2x2 percentage-closer filter) two texels apart, so the penumbra is about eight texels wide:
// wider than the skin's vertex spacing on the neck and chest, where a narrower edge, interpolated
// across the triangles, would show their staircase. Only the bake (MATERIAL 9) calls it, once per
// vertex at construction.
float keyVisibility(vec3 at) {
  float sum = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      sum += texture(u_shadow_map, at + vec3((float(i) - 1.5) * 2.0 * u_shadow_texel,
                                             (float(j) - 1.5) * 2.0 * u_shadow_texel, 0.0));
  return sum / 16.0;
}

float fresnel(float f0, float cosine) {
  float m = 1.0 - clamp(cosine, 0.0, 1.0);
  float m2 = m * m;
  return f0 + (1.0 - f0) * m2 * m2 * m;
}

// Normalised Blinn-Phong: the lobe's integral stays constant as `shininess` sharpens it.
float blinn(float ndh, float shininess) {
  return (shininess + 8.0) / (8.0 * kPi) * pow(max(ndh, 0.0), shininess);
}

// The hemisphere ambient and the fill, unshadowed; `wrap` 0 is Lambert.
vec3 softLight(vec3 albedo, vec3 n, float wrap) {
  float fill = max((dot(n, kFillDir) + wrap) / (1.0 + wrap), 0.0);
  return albedo * (mix(kGround, kSky, 0.5 + 0.5 * n.y) + kFillColour * fill);
}

// The rim light on the silhouette: strongest where the surface turns away from the camera.
vec3 rimLight(vec3 albedo, vec3 n, vec3 v) {
  float edge = 1.0 - clamp(dot(n, v), 0.0, 1.0);
  return kRimColour * (albedo + 0.04) * (edge * edge * edge) * max(dot(n, kRimDir) + 0.35, 0.0);
}

// Skin's light in two parts, linear in the key light's visibility: skin = base + key * visibility.
// Past the terminator the wrapped light is scattered light: redder. kScatter of a shadowed key
// still arrives, as light scattered under the skin.
void skinLight(vec3 albedo, vec3 n, vec3 v, out vec3 base, out vec3 key) {
  const float wrap = 0.5;
  float ndl = dot(n, kKeyDir);
  float lit = max((ndl + wrap) / (1.0 + wrap), 0.0);
  vec3 tint = mix(vec3(1.0), vec3(1.0, 0.50, 0.38), 0.6 * (1.0 - clamp(ndl * 2.0 + 0.2, 0.0, 1.0)));
  vec3 diffuse = kKeyColour * albedo * lit * tint;
  vec3 h = normalize(kKeyDir + v);
  float ndh = dot(n, h);
  float lobes = 0.6 * blinn(ndh, 14.0) + 0.4 * blinn(ndh, 60.0);
  vec3 specular = kKeyColour * (lobes * fresnel(0.028, dot(h, v)) * max(ndl, 0.0));
  base = softLight(albedo, n, wrap) + rimLight(albedo, n, v) + diffuse * kScatter;
  key = diffuse * (1.0 - kScatter) + specular;
}

// Any other surface: Lambert with a little wrap and one specular lobe of reflectance f0.
vec3 surfaceLight(vec3 albedo, vec3 n, vec3 v, float visibility, float wrap, float f0, float shininess) {
  float ndl = dot(n, kKeyDir);
  vec3 key = kKeyColour * albedo * max((ndl + wrap) / (1.0 + wrap), 0.0) * visibility;
  vec3 h = normalize(kKeyDir + v);
  vec3 specular = kKeyColour * (blinn(dot(n, h), shininess) * fresnel(f0, dot(h, v)) * max(ndl, 0.0) * visibility);
  return key + softLight(albedo, n, wrap) + rimLight(albedo, n, v) + specular;
}
