#include "face/offline/procedural_head.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace mien::face::offline {
namespace {

using glm::vec2;
using glm::vec3;
constexpr float kPi = std::numbers::pi_v<float>;

// ---- Proportions (mm). Chosen for an adult, then tuned by eye on rendered previews. ----
constexpr float kEyeY = 21.6f;        // pupil line; a grid row
constexpr float kMouthY = -44.0f;     // lip line (2.2, 2.3); a grid row
constexpr float kEyeRadius = 12.0f;   // eyeball
constexpr float kIrisRadius = 5.9f;   // IRISD0 = 11.8 mm
constexpr float kPupilRadius = kIrisRadius / 3.0f;  // neutral pupil: a third of the iris
constexpr float kLidGap = 1.0f;                     // skin sphere over the eyeball
constexpr float kEyeZ = 66.0f;        // eyeball centre depth
constexpr float kEyeHalfX = 32.0f;    // aimed-for pupil x (the grid column decides the exact value)
constexpr float kOcclusalY = -46.5f;  // where upper and lower teeth meet

// ---- Signed-distance helpers (after Quilez's well-known formulas; approximate, smooth enough). ----
float sdEllipsoid(vec3 p, vec3 c, vec3 r) {
  const vec3 q = p - c;
  const float k0 = glm::length(q / r);
  const float k1 = glm::length(q / (r * r));
  return k1 > 0 ? k0 * (k0 - 1.0f) / k1 : -std::min({r.x, r.y, r.z});
}
float sdCapsule(vec3 p, vec3 a, vec3 b, float radius) {
  const vec3 pa = p - a, ba = b - a;
  const float h = std::clamp(glm::dot(pa, ba) / glm::dot(ba, ba), 0.0f, 1.0f);
  return glm::length(pa - ba * h) - radius;
}
float smin(float a, float b, float k) {
  const float h = std::clamp(0.5f + 0.5f * (b - a) / k, 0.0f, 1.0f);
  return b + (a - b) * h - k * h * (1.0f - h);
}
float ssub(float d, float cut, float k) { return -smin(-d, cut, k); }  // d minus the solid `cut`
float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

vec3 eyeCentre(float side, float x) { return {side * x, kEyeY, kEyeZ}; }

// The left ear (m.x > 0; the right one mirrors): a plate standing out from the side of the head,
// with a rolled rim (helix) over its top and down its back, a ridge inside the rim (antihelix), a
// hollow in front of the canal (concha), a tragus before it and a soft lobe below.
constexpr vec3 kEar{71, 3, -13};  // the plate's centre
float earShape(vec3 m) {
  const vec3 c = kEar;
  // Far from the ear its box's distance will do (it underestimates, as marching needs, and is
  // beyond the blend with the head): the details cost half the head's build time otherwise.
  const float bound = sdEllipsoid(m, c, {14, 36, 24});
  if (bound > 8) return bound;
  float d = sdEllipsoid(m, c, {6.5f, 29, 16});
  // Helix: an elliptic tube round the plate's edge, absent at the front below the crus.
  const vec2 q{(m.z - c.z) / 14.5f, (m.y - c.y) / 26.5f};
  const float angle = std::atan2(q.y, q.x);  // 0 toward the face, pi/2 up, +-pi back
  const float present = angle > 0 ? smoothstep(0.2f, 0.9f, angle) : smoothstep(-1.5f, -2.3f, angle);
  const float rim = glm::length(vec2((glm::length(q) - 1) * 20.0f, m.x - (c.x + 4.0f)));
  d = smin(d, rim - 2.6f * present + 3.0f * (1 - present), 1.5f);
  d = ssub(d, sdEllipsoid(m, {c.x + 6.5f, c.y - 4, c.z + 3}, {5, 9.5f, 7.5f}), 1.5f);  // concha
  d = smin(d, sdCapsule(m, {c.x + 4.5f, c.y + 17, c.z - 3}, {c.x + 4.5f, c.y - 7, c.z - 9}, 1.8f),
           2);                                                                       // antihelix
  d = smin(d, sdEllipsoid(m, {c.x + 2.5f, c.y - 5, c.z + 14}, {3, 4, 3}), 2);        // tragus
  d = smin(d, sdEllipsoid(m, {c.x + 0.5f, c.y - 23, c.z - 1}, {4.5f, 7.5f, 8}), 3);  // lobe
  return d;
}

// The skin as an implicit surface: negative inside.
struct HeadShape {
  float eye_x = kEyeHalfX;

  float operator()(vec3 p) const {
    const vec3 m{std::abs(p.x), p.y, p.z};  // mirror symmetric
    float d = sdEllipsoid(p, {0, 30, -10}, {74, 90, 96});                     // cranium
    // Mid-face and jaw narrower in front than the cranium, so the face turns back toward the ears
    // instead of facing forward flat to the cheeks.
    d = smin(d, sdEllipsoid(p, {0, -6, 8}, {58, 60, 78}), 24);    // mid-face
    d = smin(d, sdEllipsoid(p, {0, -47, 8}, {55, 39, 71}), 16);   // jaw
    d = smin(d, sdEllipsoid(p, {0, -72, 60}, {23, 14, 19}), 14);  // chin
    // Neck: an elliptic column (wider than deep), leaning forward as it rises; a small blend keeps
    // the jaw line.
    d = smin(d, sdCapsule(vec3(p.x * 0.9f, p.y, p.z), {0, -260, -38}, {0, -40, -22}, 50), 12);
    d = smin(d, sdEllipsoid(p, {0, 34, 73}, {48, 9, 16}), 13);     // brow ridge
    d = smin(d, sdEllipsoid(m, {46, 6, 42}, {17, 11, 22}), 16);    // cheekbone
    d = smin(d, sdEllipsoid(m, {35, -16, 50}, {20, 19, 19}), 18);  // cheek
    // Eye socket, then the skin sphere the lids lie on.
    d = ssub(d, sdEllipsoid(m, {eye_x, kEyeY + 1.5f, 77}, {19, 12.5f, 15}), 6);
    d = smin(d, glm::length(m - vec3(eye_x, kEyeY, kEyeZ)) - (kEyeRadius + kLidGap), 4.0f);
    // Nose: bridge to tip (wider than deep, widening toward the base), tip ball, wings that
    // blend into the cheeks.
    const float widen = 1.0f - 0.12f * smoothstep(14.0f, -8.0f, p.y);
    float nose = sdCapsule(vec3(p.x * 0.85f * widen, p.y, p.z), {0, 14, 84}, {0, -8, 104}, 6.5f);
    nose = smin(nose, sdEllipsoid(p, {0, -11, 102}, {9, 8, 9}), 5);
    nose = smin(nose, sdEllipsoid(m, {11, -15, 90}, {6.5f, 6, 7.5f}), 6);
    d = smin(d, nose, 7);
    // Lips and the groove where they meet.
    d = smin(d, sdEllipsoid(p, {0, -39.5f, 79}, {25, 6.5f, 8}), 8);
    d = smin(d, sdEllipsoid(p, {0, -49.5f, 78}, {23, 7, 8}), 8);
    d = ssub(d, sdEllipsoid(p, {0, kMouthY, 89}, {26, 1.2f, 6}), 1.5f);
    d = smin(d, earShape(m), 5);
    return d;
  }
};

// The outermost crossing of the surface along origin + t * dir, t in (0, 140]: march inward from
// outside, by the distance bound (at most 4 mm, under the ear helix's 5 mm tube, so thin parts are not
// jumped; 2 mm gave the same mesh in 1.3x the time), then bisect.
vec3 castToSurface(const HeadShape& shape, vec3 origin, vec3 dir) {
  float t = 140.0f, outside = t;
  for (float d = shape(origin + t * dir); d > 0 && t > 0; d = shape(origin + t * dir)) {
    outside = t;
    t -= std::clamp(0.8f * d, 0.05f, 4.0f);
  }
  float inside = std::max(t, 0.0f);
  for (int i = 0; i < 20; ++i) {
    const float mid = 0.5f * (outside + inside);
    (shape(origin + mid * dir) > 0 ? outside : inside) = mid;
  }
  return origin + 0.5f * (outside + inside) * dir;
}

// ---- The skin grid ----
constexpr int kColumns = 136;
constexpr int kNeckRows = 10;    // y = -150 .. -105, 5 mm apart
constexpr int kFaceRows = 101;   // y = -100 .. 60, 1.6 mm apart
constexpr int kCapRows = 35;     // elevation steps over the cranium, then the pole
constexpr float kFaceStep = 1.6f;
constexpr int kRows = kNeckRows + kFaceRows + kCapRows;
constexpr int kMouthRow = kNeckRows + 35;  // -100 + 35 * 1.6 = -44
constexpr int kEyeRow = kNeckRows + 76;    // -100 + 76 * 1.6 = 21.6

// Azimuth of column j: 0 looks along +z, +pi/2 toward +x, j = 0 looks back (-pi). Columns crowd
// the front, where the features are, and the ears (about 1.75 rad), whose rims would otherwise
// fall between columns; the back of the head, smooth under the hair, gets the fewest.
float columnDensity(float azimuth) {  // relative columns per radian
  const float u = std::abs(azimuth);
  return 0.22f + 0.78f * std::exp(-u * u) + 0.45f * std::exp(-(u - 1.75f) * (u - 1.75f) / (0.24f * 0.24f));
}
float columnAzimuth(int j) {
  static const std::array<float, kColumns / 2 + 1> kHalf = [] {
    // Invert the cumulative density on [0, pi] (midpoint rule), one azimuth per column.
    constexpr int kSteps = 4096;
    std::array<float, kSteps + 1> cumulative{};
    for (int k = 0; k < kSteps; ++k) {
      cumulative[k + 1] = cumulative[k] + columnDensity(kPi * (k + 0.5f) / kSteps) * kPi / kSteps;
    }
    std::array<float, kColumns / 2 + 1> half{};
    int k = 0;
    for (int c = 0; c <= kColumns / 2; ++c) {
      const float target = cumulative[kSteps] * static_cast<float>(c) / (kColumns / 2);
      while (k < kSteps - 1 && cumulative[k + 1] < target) ++k;
      const float t = std::clamp((target - cumulative[k]) / (cumulative[k + 1] - cumulative[k]), 0.0f, 1.0f);
      half[c] = kPi * (k + t) / kSteps;
    }
    half[kColumns / 2] = kPi;
    return half;
  }();
  const int c = j - kColumns / 2;
  return c < 0 ? -kHalf[-c] : kHalf[c];
}
int nearestColumn(float azimuth) {
  int best = 0;
  for (int j = 1; j < kColumns; ++j) {
    if (std::abs(columnAzimuth(j) - azimuth) < std::abs(columnAzimuth(best) - azimuth)) best = j;
  }
  return best;
}

// A slit along row `row` from column lo to hi; the columns strictly between get a second vertex.
struct Slit {
  int row, lo, mid, hi;
  float half_up = 0, half_down = 0;  // opening above / below the row at `mid` (mm)
  float reach = 12;                  // rows within this height follow the opening

  bool interior(int j) const { return j > lo && j < hi; }
  // Almond profile: 1 at mid, 0 at the corners.
  float profile(int j, float power) const {
    if (j <= lo || j >= hi) return 0;
    const float s = j <= mid ? 0.5f * (j - lo) / float(mid - lo) : 0.5f + 0.5f * (j - mid) / float(hi - mid);
    return std::pow(std::sin(kPi * s), power);
  }
  // Vertical shift of grid point (j, y) on side +1 (above) or -1 (below).
  float shift(int j, float y, float row_y, int side) const {
    const float d = std::abs(y - row_y);
    if (d >= reach) return 0;
    const float falloff = 0.5f * (1 + std::cos(kPi * d / reach));
    return side > 0 ? half_up * profile(j, 0.7f) * falloff : -half_down * profile(j, 1.0f) * falloff;
  }
};

float rowHeight(int i) {
  if (i < kNeckRows) return -150.0f + 5.0f * i;
  if (i < kNeckRows + kFaceRows) return -100.0f + kFaceStep * (i - kNeckRows);
  return 60.0f;
}

// ---- Colors (linear RGB) ----
constexpr vec3 kSkin{0.60f, 0.34f, 0.24f};
constexpr vec3 kLip{0.50f, 0.16f, 0.14f};
constexpr vec3 kBrow{0.10f, 0.06f, 0.035f};
constexpr vec3 kLash{0.015f, 0.01f, 0.008f};
constexpr vec3 kHair{0.045f, 0.028f, 0.018f};
constexpr vec3 kSclera{0.86f, 0.84f, 0.80f};
constexpr vec3 kIris{0.16f, 0.09f, 0.04f};
constexpr vec3 kIrisRim{0.05f, 0.03f, 0.02f};
constexpr vec3 kPupil{0.01f, 0.01f, 0.01f};
constexpr vec3 kTeeth{0.80f, 0.76f, 0.66f};
constexpr vec3 kTongue{0.55f, 0.20f, 0.20f};
constexpr vec3 kCavity{0.10f, 0.02f, 0.02f};
constexpr vec3 kSocket{0.45f, 0.16f, 0.15f};

float interpolate(std::span<const vec2> table, float x) {
  if (x <= table.front().x) return table.front().y;
  for (std::size_t i = 1; i < table.size(); ++i) {
    if (x <= table[i].x) {
      const float t = smoothstep(table[i - 1].x, table[i].x, x);
      return table[i - 1].y + (table[i].y - table[i - 1].y) * t;
    }
  }
  return table.back().y;
}

// `eye_x`: the eyeball centres' distance from the midline (mm).
vec3 skinColor(vec3 p, float eye_x) {
  vec3 color = kSkin;
  const float ax = std::abs(p.x);
  if (p.z > 55) {
    // Upper lid crease: a soft shadow where the lid, lying on the eyeball, meets the socket under
    // the brow, so the lid reads as a fold of skin rather than a bare ball.
    const float from_eye = glm::length(vec3(ax, p.y, p.z) - vec3(eye_x, kEyeY, kEyeZ));
    const float crease = smoothstep(1.4f, 0.0f, std::abs(from_eye - (kEyeRadius + kLidGap + 1.2f))) *
                         smoothstep(kEyeY + 3.0f, kEyeY + 8.0f, p.y) *
                         smoothstep(eye_x + 17.0f, eye_x + 11.0f, ax);
    color *= 1.0f - 0.3f * crease;
    // Lips: between the lip line and the vermilion borders (a Cupid's bow on top).
    const float bow = 1.2f * std::exp(-ax * ax / 6.0f);
    const float top = kMouthY + (9.0f - bow) * std::pow(std::max(0.0f, 1 - (ax / 25.5f) * (ax / 25.5f)), 0.6f);
    const float bottom = kMouthY - 10.5f * std::pow(std::max(0.0f, 1 - (ax / 24.0f) * (ax / 24.0f)), 0.7f);
    // Borders over 2 grid rows (1.6 mm each): a narrower ramp aliases into jagged triangles.
    const float lip = smoothstep(1.8f, -1.8f, p.y - top) * smoothstep(-1.8f, 1.8f, p.y - bottom) *
                      smoothstep(27.5f, 24.5f, ax);
    color = glm::mix(color, kLip, lip);
    // Eyebrows: an arched band, thinning outward.
    if (ax > 9 && ax < 56) {
      const float t = (ax - 11) / 42.0f;
      const float centre = 35.5f + 4.0f * std::sin(kPi * std::clamp(t * 0.9f, 0.0f, 1.0f));
      const float half = 3.8f * (1 - 0.4f * std::clamp(t, 0.0f, 1.0f));
      // Soft edges over about two rows, and the tail fainter than the head: a hard-edged band of
      // one density read as a painted stripe.
      const float brow = smoothstep(half + 2.4f, half - 1.6f, std::abs(p.y - centre)) *
                         smoothstep(9.0f, 13.0f, ax) * smoothstep(56.0f, 49.0f, ax);
      color = glm::mix(color, kBrow, (0.92f - 0.3f * std::clamp(t, 0.0f, 1.0f)) * brow);
    }
  }
  // Hair: above a hairline that depends on the azimuth (front, temples, over the ears, nape).
  static constexpr std::array<vec2, 9> kHairline{{{0.0f, 74},
                                                  {0.55f, 66},
                                                  {0.92f, 47},
                                                  {1.08f, 24},
                                                  {1.22f, 34},
                                                  {1.55f, 38},
                                                  {1.80f, 30},
                                                  {2.05f, -30},
                                                  {kPi, -42}}};
  const float azimuth = std::abs(std::atan2(p.x, p.z + 10.0f));
  const float line = interpolate(kHairline, azimuth);
  // The ramp runs across the hairline, not up the column: where the line falls steeply (the
  // temples, behind the ears) a vertical ramp is narrower than a column and draws stairs.
  const float slope =
      (interpolate(kHairline, azimuth + 0.01f) - interpolate(kHairline, std::max(azimuth - 0.01f, 0.0f))) /
      (0.02f * std::max(glm::length(vec2(p.x, p.z + 10.0f)), 1.0f));  // mm of height per mm of arc
  const float across = (p.y - line) / std::sqrt(1 + slope * slope);
  color = glm::mix(color, kHair, smoothstep(-3.0f, 4.0f, across));
  return color;
}

// ---- Rigid parts ----
void addTriangle(SubMesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c) { mesh.triangles.push_back({a, b, c}); }

// A UV sphere around +z: ring k at polar angle polar[k] (radians from the front pole). Vertex 0 is
// the front pole, the last the back pole. Outward winding.
void addPolarSphere(SubMesh& mesh, vec3 centre, vec3 radii, std::span<const float> polar, int segments,
                    vec3 (*color)(float)) {
  const auto first = static_cast<std::uint32_t>(mesh.positions.size());
  const auto point = [&](float theta, float phi) {
    return centre + radii * vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
  };
  mesh.positions.push_back(point(0, 0));
  mesh.colors.push_back(color(0));
  for (std::size_t k = 1; k + 1 < polar.size(); ++k) {
    for (int s = 0; s < segments; ++s) {
      mesh.positions.push_back(point(polar[k], 2 * kPi * s / segments));
      mesh.colors.push_back(color(polar[k]));
    }
  }
  mesh.positions.push_back(point(kPi, 0));
  mesh.colors.push_back(color(kPi));
  const auto rings = static_cast<std::uint32_t>(polar.size() - 2);
  const auto seg = static_cast<std::uint32_t>(segments);
  const auto at = [&](std::uint32_t ring, std::uint32_t s) { return first + 1 + ring * seg + s % seg; };
  const std::uint32_t back = first + 1 + rings * seg;
  for (std::uint32_t s = 0; s < seg; ++s) {
    addTriangle(mesh, first, at(0, s), at(0, s + 1));
    for (std::uint32_t r = 0; r + 1 < rings; ++r) {
      addTriangle(mesh, at(r, s), at(r + 1, s), at(r + 1, s + 1));
      addTriangle(mesh, at(r, s), at(r + 1, s + 1), at(r, s + 1));
    }
    addTriangle(mesh, at(rings - 1, s), back, at(rings - 1, s + 1));
  }
}

vec3 eyeColor(float theta) {
  const float pupil = std::asin(kPupilRadius / kEyeRadius), iris = std::asin(kIrisRadius / kEyeRadius);
  if (theta <= pupil + 1e-4f) return kPupil;
  if (theta <= iris - 0.035f) return glm::mix(kIris, kIrisRim, 0.0f);
  if (theta <= iris + 1e-4f) return kIrisRim;
  // The white dims toward the eye corners, where the lids and the socket shade it: a uniformly
  // bright white made the eyes look as if they bulged.
  return kSclera * (1.0f - 0.3f * smoothstep(0.55f, 1.15f, theta));
}

SubMesh makeEye(std::string name, PartRole role, vec3 centre) {
  SubMesh eye{.name = std::move(name), .role = role, .base_color = kSclera};
  const float pupil = std::asin(kPupilRadius / kEyeRadius), iris = std::asin(kIrisRadius / kEyeRadius);
  std::vector<float> polar{0.0f, pupil * 0.5f, pupil - 0.01f, pupil, pupil + 0.012f, (pupil + iris) * 0.5f,
                           iris - 0.035f, iris, iris + 0.012f};
  for (float theta = iris + 0.14f; theta < kPi - 0.05f; theta += 0.16f) polar.push_back(theta);
  polar.push_back(kPi);
  addPolarSphere(eye, centre, vec3(kEyeRadius), polar, 40, eyeColor);
  eye.pivot = centre;
  return eye;
}

// A rounded box (superellipsoid, exponent e) with axes `along`, `up`, `out` and half sizes `half`.
void addRoundedBox(SubMesh& mesh, vec3 centre, vec3 along, vec3 up, vec3 out, vec3 half, float e) {
  constexpr int kLat = 6, kLon = 10;
  const auto first = static_cast<std::uint32_t>(mesh.positions.size());
  const auto signedPow = [](float v, float p) { return std::copysign(std::pow(std::abs(v), p), v); };
  // Latitude rings between the poles along `up`; longitude around it.
  for (int a = 0; a <= kLat; ++a) {
    const float theta = -kPi / 2 + kPi * a / kLat;
    for (int b = 0; b < kLon; ++b) {
      const float phi = 2 * kPi * b / kLon;
      const float cu = signedPow(std::cos(theta), e), su = signedPow(std::sin(theta), e);
      const vec3 local{half.x * cu * signedPow(std::cos(phi), e), half.y * su, half.z * cu * signedPow(std::sin(phi), e)};
      mesh.positions.push_back(centre + local.x * along + local.y * up + local.z * out);
      if (a == 0 || a == kLat) break;  // one vertex per pole
    }
  }
  const std::uint32_t bottom = first, top = first + 1 + (kLat - 1) * kLon;
  const auto at = [&](int ring, int b) { return first + 1 + (ring - 1) * kLon + (b % kLon); };
  // Orientation: along x up x out must be right-handed for these windings to face outward.
  const bool flip = glm::dot(glm::cross(along, up), out) > 0;
  const auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    flip ? addTriangle(mesh, a, c, b) : addTriangle(mesh, a, b, c);
  };
  for (int b = 0; b < kLon; ++b) {
    tri(bottom, at(1, b + 1), at(1, b));
    for (int ring = 1; ring + 1 < kLat; ++ring) {
      tri(at(ring, b), at(ring, b + 1), at(ring + 1, b + 1));
      tri(at(ring, b), at(ring + 1, b + 1), at(ring + 1, b));
    }
    tri(at(kLat - 1, b), at(kLat - 1, b + 1), top);
  }
}

// One dental arch: 7 teeth each side of the midline along an ellipse x = a sin t, z = zc + b cos t.
SubMesh makeTeeth(std::string name, PartRole role, float front_z, float edge_y, int direction) {
  SubMesh teeth{.name = std::move(name), .role = role, .base_color = kTeeth};
  constexpr float kA = 25.0f, kB = 40.0f;
  const float zc = front_z - kB;
  // Widths along the arch (central incisor to molar) and crown heights.
  constexpr std::array<float, 7> kWidth{8.6f, 6.6f, 7.6f, 7.0f, 6.8f, 10.0f, 9.5f};
  constexpr std::array<float, 7> kHeight{10.0f, 9.0f, 10.0f, 8.0f, 7.5f, 7.0f, 6.5f};
  constexpr std::array<float, 7> kDepth{6.5f, 6.0f, 7.5f, 8.0f, 8.5f, 10.0f, 10.0f};
  const auto arch = [&](float t) { return vec3(kA * std::sin(t), 0, zc + kB * std::cos(t)); };
  for (int side : {1, -1}) {
    float t = 0, walked = 0;
    for (std::size_t k = 0; k < kWidth.size(); ++k) {
      // Walk the arch by arc length to this tooth's centre, then to its far edge.
      const auto advance = [&](float length) {
        for (float done = 0; done < length;) {
          const float dt = 0.002f;
          done += glm::length(arch(t + dt) - arch(t));
          t += dt;
        }
      };
      advance(kWidth[k] * 0.5f);
      const vec3 centre_xz = arch(t);
      // The central incisors turn less than the arch at their centres, so their front faces meet
      // flush at the midline instead of in a dark V.
      const float turn_at = k == 0 ? 0.3f * t : t;
      const vec3 tangent = glm::normalize(arch(turn_at + 0.01f) - arch(turn_at - 0.01f));
      advance(kWidth[k] * 0.5f);
      walked += kWidth[k];
      const vec3 outward{tangent.z, 0, -tangent.x};  // away from the arch centre
      const float height = kHeight[k];
      vec3 centre{side * centre_xz.x, edge_y + direction * height * 0.5f, centre_xz.z};
      centre -= outward * vec3(side, 1, 1) * (kDepth[k] * 0.5f - 0.5f);
      const vec3 along = glm::normalize(vec3(side * tangent.x, 0, tangent.z));
      const vec3 out = glm::normalize(vec3(side * outward.x, 0, outward.z));
      // The incisors squarer (their biting edges show): rounder corners left dark notches between them.
      addRoundedBox(teeth, centre, along, vec3(0, 1, 0), out,
                    {kWidth[k] * 0.52f, height * 0.5f, kDepth[k] * 0.5f}, k < 2 ? 0.22f : 0.35f);
    }
    (void)walked;
  }
  return teeth;
}

}  // namespace

FaceModel makeProceduralHead() {
  FaceModel model;
  model.name = "procedural";
  HeadShape shape;

  // Slits. The eye columns are chosen first; the eyeball then sits where the mid column's ray
  // meets the front of the lid sphere, so 3.1/3.3 lie straight above/below the pupil.
  const int centre_column = kColumns / 2;
  const int eye_mid = nearestColumn(std::atan2(kEyeHalfX, kEyeZ + kEyeRadius + kLidGap));
  shape.eye_x = (kEyeZ + kEyeRadius + kLidGap) * std::tan(columnAzimuth(eye_mid));
  const Slit left_eye{kEyeRow, nearestColumn(std::atan2(21.0f, 80.0f)), eye_mid, nearestColumn(std::atan2(43.0f, 72.0f)),
                      kIrisRadius, kIrisRadius};
  const Slit right_eye{kEyeRow, kColumns - left_eye.hi, kColumns - left_eye.mid, kColumns - left_eye.lo,
                       kIrisRadius, kIrisRadius};
  const int mouth_half = centre_column - nearestColumn(-std::atan2(22.5f, 80.0f));
  const Slit mouth{kMouthRow, centre_column - mouth_half, centre_column, centre_column + mouth_half};
  const std::array<const Slit*, 3> slits{&mouth, &left_eye, &right_eye};

  SubMesh skin{.name = "skin", .role = PartRole::kSkin, .base_color = kSkin};
  const auto place = [&](int i, int j, int side) {
    const float u = columnAzimuth(j);
    if (i >= kNeckRows + kFaceRows) {
      const float elevation = 0.5f * kPi * static_cast<float>(i - (kNeckRows + kFaceRows) + 1) / (kCapRows + 1);
      const vec3 dir{std::cos(elevation) * std::sin(u), std::sin(elevation), std::cos(elevation) * std::cos(u)};
      return castToSurface(shape, {0, 60, 0}, dir);
    }
    float y = rowHeight(i);
    for (const Slit* slit : {&left_eye, &right_eye}) {
      const float row_y = rowHeight(slit->row);
      const int s = side != 0 ? side : (y >= row_y ? 1 : -1);
      y += slit->shift(j, y, row_y, s);
    }
    // At the mouth corners the rows next to the lip line stand farther off (2.7 mm instead of 1.6,
    // the rows beyond 1.3 mm apart): the corner FDPs move their own vertex fully and its ring less,
    // and over a 1.6 mm gap a raised corner folded the skin.
    const int to_corner = std::min(std::abs(j - mouth.lo), std::abs(j - mouth.hi));
    const float from_lip = y - kMouthY;
    if (to_corner < 4 && std::abs(from_lip) > 0.5f && std::abs(from_lip) < 8.0f) {  // the lip line stays
      const float along = 0.5f * (1 + std::cos(kPi * to_corner / 4.0f));
      y += along * 1.4f * (1 - std::abs(from_lip) / 8.0f) * (from_lip > 0 ? 1.0f : -1.0f);
    }
    return castToSurface(shape, {0, y, 0}, {std::sin(u), 0, std::cos(u)});
  };
  // Grid vertices; on a slit row the grid vertex is the lower copy.
  for (int i = 0; i < kRows; ++i) {
    for (int j = 0; j < kColumns; ++j) {
      int side = 0;
      for (const Slit* slit : slits) {
        if (i == slit->row && slit->interior(j)) side = -1;
      }
      skin.positions.push_back(place(i, j, side));
    }
  }
  const auto grid = [](int i, int j) { return static_cast<std::uint32_t>(i * kColumns + (j + kColumns) % kColumns); };
  const auto pole = static_cast<std::uint32_t>(skin.positions.size());
  skin.positions.push_back(castToSurface(shape, {0, 60, 0}, {0, 1, 0}));
  // Upper copies of the slit vertices.
  std::vector<std::int64_t> upper(static_cast<std::size_t>(kRows * kColumns), -1);
  for (const Slit* slit : slits) {
    for (int j = slit->lo + 1; j < slit->hi; ++j) {
      upper[grid(slit->row, j)] = static_cast<std::int64_t>(skin.positions.size());
      skin.positions.push_back(place(slit->row, j, +1));
    }
  }
  const auto above = [&](int i, int j) {  // vertex (i, j) as seen from the quad above it
    const std::uint32_t v = grid(i, j);
    return upper[v] >= 0 ? static_cast<std::uint32_t>(upper[v]) : v;
  };
  for (int i = 0; i + 1 < kRows; ++i) {
    for (int j = 0; j < kColumns; ++j) {
      const std::uint32_t a = above(i, j), b = above(i, j + 1), c = grid(i + 1, j + 1), d = grid(i + 1, j);
      addTriangle(skin, a, b, c);
      addTriangle(skin, a, c, d);
    }
  }
  for (int j = 0; j < kColumns; ++j) addTriangle(skin, grid(kRows - 1, j), grid(kRows - 1, j + 1), pole);
  for (const vec3& p : skin.positions) skin.colors.push_back(skinColor(p, shape.eye_x));
  // Mouth corners: a small shadow in each commissure, where the lips fold in; it rides with the
  // corners, so their rise in a smile shows.
  for (const int j : {mouth.lo, mouth.hi}) {
    const vec3 corner = skin.positions[grid(kMouthRow, j)];
    for (std::size_t v = 0; v < skin.positions.size(); ++v) {
      const vec3 q = skin.positions[v] - corner;
      if (q.z < -12 || std::abs(q.x) > 6 || std::abs(q.y) > 6) continue;
      const float shade = smoothstep(3.5f, 0.5f, glm::length(vec2(q.x * 0.7f, q.y)));
      skin.colors[v] *= 1.0f - 0.55f * shade;
    }
  }
  // Lash lines: the upper lid margin (the slit's upper copies) and the rows above it dark, the lower
  // margin faintly, so the eye opening has an edge instead of a bare white almond.
  for (const Slit* eye : {&left_eye, &right_eye}) {
    for (int j = eye->lo + 1; j < eye->hi; ++j) {
      const float along = eye->profile(j, 0.3f);
      skin.colors[above(eye->row, j)] = glm::mix(skin.colors[above(eye->row, j)], kLash, 0.9f * along);
      skin.colors[grid(eye->row + 1, j)] = glm::mix(skin.colors[grid(eye->row + 1, j)], kLash, 0.9f * along);
      skin.colors[grid(eye->row + 2, j)] = glm::mix(skin.colors[grid(eye->row + 2, j)], kLash, 0.6f * along);
      skin.colors[grid(eye->row + 3, j)] = glm::mix(skin.colors[grid(eye->row + 3, j)], kLash, 0.2f * along);
      skin.colors[grid(eye->row, j)] = glm::mix(skin.colors[grid(eye->row, j)], kLash, 0.3f * along);
    }
  }

  // ---- Rigid parts ----
  const vec3 left_centre = eyeCentre(+1, shape.eye_x), right_centre = eyeCentre(-1, shape.eye_x);
  SubMesh eye_l = makeEye("left_eye", PartRole::kLeftEye, left_centre);
  SubMesh eye_r = makeEye("right_eye", PartRole::kRightEye, right_centre);
  SubMesh upper_teeth = makeTeeth("upper_teeth", PartRole::kUpperTeeth, 77.0f, kOcclusalY, +1);
  SubMesh lower_teeth = makeTeeth("lower_teeth", PartRole::kLowerTeeth, 75.5f, kOcclusalY, -1);
  for (SubMesh* teeth : {&upper_teeth, &lower_teeth}) teeth->colors.assign(teeth->positions.size(), kTeeth);

  SubMesh tongue{.name = "tongue", .role = PartRole::kTongue, .base_color = kTongue};
  {
    // Flattened ellipsoid, pole toward +z: the tip rests behind the lower incisors.
    std::vector<float> polar;
    for (int k = 0; k <= 16; ++k) polar.push_back(kPi * k / 16);
    addPolarSphere(tongue, {0, kOcclusalY - 6.0f, 48}, {18, 5.0f, 25}, polar, 24, [](float) { return kTongue; });
  }

  SubMesh cavity{.name = "mouth_cavity", .role = PartRole::kOther, .base_color = kCavity};
  {
    // A pouch from a rim just inside the lips back to a point near the top of the spine. Triangles
    // face inward. Rim ring r, depth step t.
    constexpr int kRim = 32, kDepth = 12;
    const vec3 back{0, -52, -12};
    for (int t = 0; t <= kDepth; ++t) {
      const float f = static_cast<float>(t) / kDepth;
      if (t == kDepth) {
        cavity.positions.push_back(back);
        break;
      }
      for (int r = 0; r < kRim; ++r) {
        const float a = 2 * kPi * r / kRim;
        const float rim_x = 21.0f * std::cos(a), rim_y = kMouthY - 8.0f + 17.0f * std::sin(a);
        const float swell = (1 + 0.35f * std::sin(kPi * std::min(f * 1.6f, 1.0f))) * std::sqrt(1 - f * f * f * f);
        const vec3 lips = castToSurface(shape, {0, rim_y, 0}, glm::normalize(vec3(rim_x, 0, 70)));
        const float centre_y = glm::mix(kMouthY - 8.0f, back.y, f * f);
        cavity.positions.push_back({rim_x * swell, centre_y + (rim_y - (kMouthY - 8.0f)) * swell,
                                    glm::mix(lips.z - 9.0f, back.z, f)});
      }
    }
    const auto at = [&](int t, int r) { return static_cast<std::uint32_t>(t * kRim + (r + kRim) % kRim); };
    const auto last = static_cast<std::uint32_t>(cavity.positions.size() - 1);
    for (int t = 0; t + 1 < kDepth; ++t) {
      for (int r = 0; r < kRim; ++r) {
        // Inward: the reverse of the outward order.
        addTriangle(cavity, at(t, r), at(t + 1, r + 1), at(t, r + 1));
        addTriangle(cavity, at(t, r), at(t + 1, r), at(t + 1, r + 1));
      }
    }
    for (int r = 0; r < kRim; ++r) addTriangle(cavity, at(kDepth - 1, r), last, at(kDepth - 1, r + 1));
    cavity.colors.assign(cavity.positions.size(), kCavity);
  }

  // Behind each eyeball a flattened pink ellipsoid (the conjunctiva and caruncle) fills the eye
  // corners, where the almond opening is wider than the eyeball.
  SubMesh sockets{.name = "eye_sockets", .role = PartRole::kOther, .base_color = kSocket};
  {
    std::vector<float> polar;
    for (int k = 0; k <= 12; ++k) polar.push_back(kPi * k / 12);
    for (const vec3& centre : {left_centre, right_centre}) {
      addPolarSphere(sockets, centre + vec3(0, 0, -3.0f), {14.0f, 8.0f, 9.0f}, polar, 24, [](float) { return kSocket; });
    }
  }

  model.meshes = {std::move(skin), std::move(eye_l), std::move(eye_r), std::move(upper_teeth), std::move(lower_teeth),
                  std::move(tongue), std::move(cavity), std::move(sockets)};
  constexpr std::uint32_t kSkinMesh = 0, kLeftEyeMesh = 1, kRightEyeMesh = 2, kUpperTeethMesh = 3,
                          kLowerTeethMesh = 4, kTongueMesh = 5, kCavityMesh = 6;

  // ---- Feature points ----
  const SubMesh& s = model.meshes[kSkinMesh];
  const auto add = [&](std::uint8_t g, std::uint8_t k, std::uint32_t mesh, std::uint32_t vertex) {
    model.feature_points.push_back({{g, k}, mesh, vertex});
  };
  // Nearest skin vertex to (x, y) among those facing forward, or nearest in 3D.
  const auto front = [&](float x, float y) {
    std::uint32_t best = 0;
    float best_d = 1e30f;
    for (std::uint32_t v = 0; v < pole; ++v) {
      const vec3 p = s.positions[v];
      if (p.z < 20) continue;
      const float d = (p.x - x) * (p.x - x) + (p.y - y) * (p.y - y) - 1e-3f * p.z;  // ties: the outer one
      if (d < best_d) best_d = d, best = v;
    }
    return best;
  };
  const auto nearest = [](const SubMesh& mesh, vec3 target) {
    std::uint32_t best = 0;
    for (std::uint32_t v = 1; v < mesh.positions.size(); ++v) {
      if (glm::distance(mesh.positions[v], target) < glm::distance(mesh.positions[best], target)) best = v;
    }
    return best;
  };
  const auto midline = [&](vec3 target) {  // the centre column: x is exactly 0
    std::uint32_t best = grid(0, centre_column);
    for (int i = 0; i < kRows; ++i) {
      for (std::uint32_t v : {grid(i, centre_column), above(i, centre_column)}) {
        if (glm::distance(s.positions[v], target) < glm::distance(s.positions[best], target)) best = v;
      }
    }
    return best;
  };
  const auto slitVertex = [&](const Slit& slit, int j, int side) {
    return side > 0 ? above(slit.row, j) : grid(slit.row, j);
  };
  // 2: chin, inner lips, jaw.
  add(2, 1, kSkinMesh, midline({0, -92, 58}));
  add(2, 2, kSkinMesh, slitVertex(mouth, centre_column, +1));
  add(2, 3, kSkinMesh, slitVertex(mouth, centre_column, -1));
  add(2, 4, kSkinMesh, grid(kMouthRow, mouth.hi));
  add(2, 5, kSkinMesh, grid(kMouthRow, mouth.lo));
  add(2, 6, kSkinMesh, slitVertex(mouth, centre_column + mouth_half / 2, +1));
  add(2, 7, kSkinMesh, slitVertex(mouth, centre_column - mouth_half / 2, +1));
  add(2, 8, kSkinMesh, slitVertex(mouth, centre_column + mouth_half / 2, -1));
  add(2, 9, kSkinMesh, slitVertex(mouth, centre_column - mouth_half / 2, -1));
  add(2, 10, kSkinMesh, front(0, -75));
  add(2, 11, kSkinMesh, front(17, -80));
  add(2, 12, kSkinMesh, front(-17, -80));
  add(2, 13, kSkinMesh, nearest(s, {54, -64, -4}));
  add(2, 14, kSkinMesh, nearest(s, {-54, -64, -4}));
  // 3: eyes (left = +x).
  add(3, 1, kSkinMesh, slitVertex(left_eye, left_eye.mid, +1));
  add(3, 2, kSkinMesh, slitVertex(right_eye, right_eye.mid, +1));
  add(3, 3, kSkinMesh, slitVertex(left_eye, left_eye.mid, -1));
  add(3, 4, kSkinMesh, slitVertex(right_eye, right_eye.mid, -1));
  add(3, 5, kLeftEyeMesh, 0);
  add(3, 6, kRightEyeMesh, 0);
  add(3, 7, kSkinMesh, grid(kEyeRow, left_eye.hi));
  add(3, 8, kSkinMesh, grid(kEyeRow, right_eye.hi));
  // The outer lid points lie midway between the eye corners (fdp.csv), like 3.1 and 3.3 nearly do.
  const float lid_x =
      0.5f * (s.positions[grid(kEyeRow, left_eye.lo)].x + s.positions[grid(kEyeRow, left_eye.hi)].x);
  add(3, 9, kSkinMesh, front(lid_x, kEyeY - 10.5f));
  add(3, 10, kSkinMesh, front(-lid_x, kEyeY - 10.5f));
  add(3, 11, kSkinMesh, grid(kEyeRow, left_eye.lo));
  add(3, 12, kSkinMesh, grid(kEyeRow, right_eye.lo));
  add(3, 13, kSkinMesh, front(lid_x, kEyeY + 10.5f));
  add(3, 14, kSkinMesh, front(-lid_x, kEyeY + 10.5f));
  // 4: eyebrows, on the painted brow's centre line (skinColor), 4.1 at the upper edge of its head (on
  // its centre, on the brow ridge's crest, lowered brows folded the glabella); 4.3 midway in x.
  add(4, 1, kSkinMesh, front(13, 37.5f));
  add(4, 2, kSkinMesh, front(-13, 37.5f));
  add(4, 3, kSkinMesh, front(32, 39.5f));
  add(4, 4, kSkinMesh, front(-32, 39.5f));
  add(4, 5, kSkinMesh, front(51, 37.2f));
  add(4, 6, kSkinMesh, front(-51, 37.2f));
  // 5: cheeks: 5.1 at the height of the lip corners, 5.3 between the pupil and the outer eye corner
  // in x and between the nose base and the nose bone in y (fdp.csv).
  add(5, 1, kSkinMesh, front(44, kMouthY));
  add(5, 2, kSkinMesh, front(-44, kMouthY));
  add(5, 3, kSkinMesh, front(42, 0.5f));
  add(5, 4, kSkinMesh, front(-42, 0.5f));
  // 6: tongue (pole 0 is the tip; its ring vertices give the body and the borders).
  const SubMesh& tg = model.meshes[kTongueMesh];
  add(6, 1, kTongueMesh, 0);
  add(6, 2, kTongueMesh, nearest(tg, {0, kOcclusalY, 46}));
  add(6, 3, kTongueMesh, nearest(tg, {19, kOcclusalY - 6, 46}));
  add(6, 4, kTongueMesh, nearest(tg, {-19, kOcclusalY - 6, 46}));
  // 7.1: the pouch's rearmost vertex.
  add(7, 1, kCavityMesh, static_cast<std::uint32_t>(model.meshes[kCavityMesh].positions.size() - 1));
  // 8: outer lip contour.
  add(8, 1, kSkinMesh, front(0, kMouthY + 7.8f));
  add(8, 2, kSkinMesh, front(0, kMouthY - 10.5f));
  // The outer corners on the next column beyond the inner ones; two columns out (tried) made the
  // smile FAPs fold more with the nearest-fellow rig.
  const float outer_x = s.positions[grid(kMouthRow, mouth.hi + 1)].x;
  add(8, 3, kSkinMesh, grid(kMouthRow, mouth.hi + 1));
  add(8, 4, kSkinMesh, grid(kMouthRow, mouth.lo - 1));
  add(8, 5, kSkinMesh, front(0.5f * outer_x, kMouthY + 7.5f));
  add(8, 6, kSkinMesh, front(-0.5f * outer_x, kMouthY + 7.5f));
  add(8, 7, kSkinMesh, front(0.5f * outer_x, kMouthY - 9.0f));
  add(8, 8, kSkinMesh, front(-0.5f * outer_x, kMouthY - 9.0f));
  add(8, 9, kSkinMesh, front(-4.5f, kMouthY + 9.0f));
  add(8, 10, kSkinMesh, front(4.5f, kMouthY + 9.0f));
  // 9: nose and teeth.
  add(9, 1, kSkinMesh, front(12, -18));
  add(9, 2, kSkinMesh, front(-12, -18));
  add(9, 3, kSkinMesh, midline({0, -11, 120}));
  add(9, 4, kSkinMesh, front(-15, -21));
  add(9, 5, kSkinMesh, front(15, -21));
  add(9, 6, kSkinMesh, front(-8, 13));
  add(9, 7, kSkinMesh, front(8, 13));
  const SubMesh& ut = model.meshes[kUpperTeethMesh];
  const SubMesh& lt = model.meshes[kLowerTeethMesh];
  add(9, 8, kUpperTeethMesh, nearest(ut, {0, kOcclusalY + 12, 80}));
  add(9, 9, kLowerTeethMesh, nearest(lt, {0, kOcclusalY - 12, 78}));
  add(9, 10, kUpperTeethMesh, nearest(ut, {0, kOcclusalY - 2, 80}));
  add(9, 11, kLowerTeethMesh, nearest(lt, {0, kOcclusalY + 2, 78}));
  add(9, 12, kSkinMesh, front(0, 2));
  add(9, 13, kSkinMesh, front(9, 1.5f));  // y midway between 9.6 and 9.3
  add(9, 14, kSkinMesh, front(-9, 1.5f));
  add(9, 15, kSkinMesh, midline({0, -23, 100}));
  // 10: ears, relative to the ear plate's centre (earShape).
  for (int side : {1, -1}) {
    const auto sx = static_cast<float>(side);
    const std::uint8_t odd = side > 0 ? 0 : 1;
    const auto ear = [&](float x, float y, float z) {
      return nearest(s, {sx * (kEar.x + x), kEar.y + y, kEar.z + z});
    };
    const std::uint32_t top = ear(6, 26, -2), lobe = ear(1, -31, -1);
    add(10, static_cast<std::uint8_t>(1 + odd), kSkinMesh, top);
    add(10, static_cast<std::uint8_t>(5 + odd), kSkinMesh, lobe);
    // The back of the ear midway between its top and the lobe's bottom (fdp.csv).
    const float mid_y = 0.5f * (s.positions[top].y + s.positions[lobe].y) - kEar.y;
    add(10, static_cast<std::uint8_t>(3 + odd), kSkinMesh, ear(5, mid_y, -16));
    add(10, static_cast<std::uint8_t>(7 + odd), kSkinMesh, ear(-2, -22, 9));
    add(10, static_cast<std::uint8_t>(9 + odd), kSkinMesh, ear(-2, 16, 14));
  }
  // 11: hairline and skull.
  add(11, 1, kSkinMesh, front(0, 74));
  add(11, 2, kSkinMesh, nearest(s, {-58, 52, 48}));
  add(11, 3, kSkinMesh, nearest(s, {58, 52, 48}));
  add(11, 4, kSkinMesh, pole);
  add(11, 5, kSkinMesh, pole);
  std::uint32_t back = grid(0, 0);  // the back column (azimuth pi): x is 0 up to rounding
  for (int i = 0; i < kRows; ++i) {
    // At the height of the pupils (fdp.csv: 11.6.y = 3.5.y).
    if (glm::distance(s.positions[grid(i, 0)], vec3(0, kEyeY, -120)) <
        glm::distance(s.positions[back], vec3(0, kEyeY, -120)))
      back = grid(i, 0);
  }
  add(11, 6, kSkinMesh, back);

  for (SubMesh& mesh : model.meshes) mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  model.validateFeaturePoints("procedural head");
  return model;
}

}  // namespace mien::face::offline
