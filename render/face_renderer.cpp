#include "render/face_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include <meshoptimizer.h>
#include <glm/gtc/type_ptr.hpp>

#include "config/error.h"
#include "render/face_shaders.h"

namespace mien::render {
namespace {

// kEye draws a procedural iris; kPaintedEye is an eye that brings its own vertex colours.
// kSkinPerPixel is skin with every light per pixel (Look::per_pixel_skin).
enum Material : int {
  kSkin = 0,
  kEye = 1,
  kTeeth = 2,
  kTongue = 3,
  kCavity = 4,
  kOther = 5,
  kPaintedEye = 6,
  kSkinPerPixel = 7
};

int materialOf(face::PartRole role) {
  switch (role) {
    case face::PartRole::kSkin:
      return kSkin;
    case face::PartRole::kLeftEye:
    case face::PartRole::kRightEye:
      return kEye;
    case face::PartRole::kUpperTeeth:
    case face::PartRole::kLowerTeeth:
      return kTeeth;
    case face::PartRole::kTongue:
      return kTongue;
    case face::PartRole::kOther:
      return kOther;
  }
  return kOther;
}

// The shaders are render/shaders/ (face_shaders.h holds their text): lighting.glsl, then face.vert
// or face.frag, behind the version line and MATERIAL. One program per material: llvmpipe runs both
// sides of a branch under a mask, so a single shader with a material switch would cost every pixel
// the eye's iris maths. kShadowPass is the key light's depth pass, kShadowBake the pass that
// filters it once per vertex into the key-visibility attribute.
constexpr int kShadowPass = 8;
constexpr int kShadowBake = 9;
constexpr int kMaterialCount = 10;
constexpr const char* kMaterialNames[kMaterialCount] = {
    "skin",  "eye",         "teeth",          "tongue", "cavity",
    "other", "painted eye", "per-pixel skin", "shadow", "shadow bake"};

// The key light's shadow map: square, its texels over the model's bounding sphere (see the header).
constexpr int kShadowMapSize = 512;
// The bake's target: one RGBA8 texel per vertex, row by row, kBakeWidth wide (face.vert's
// kBakeWidth), as many rows as the largest sub-mesh needs.
constexpr int kBakeWidth = 256;
// The mouth's rim (mouthRim()): the skin within this share of the mouth width of the inner lip
// contour, which holds the lips' inner edges wherever the contour's points lie between vertices.
constexpr float kMouthRimReach = 0.1f;
// Where the key-visibility attribute is (face.vert's a_key_visibility).
constexpr GLuint kKeyVisibilityLocation = 5;

void validateMesh(const face::FaceModel& model, std::size_t index) {
  const face::SubMesh& mesh = model.meshes[index];
  const std::string what = "sub-mesh " + quote(mesh.name) + " of model " + quote(model.name);
  if (mesh.normals.size() != mesh.positions.size())
    throw InputError(errorText("render::FaceRenderer", "normals of " + what,
                               std::to_string(mesh.positions.size()), std::to_string(mesh.normals.size())));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const glm::uvec3 tri = mesh.triangles[t];
    const std::uint32_t largest = std::max({tri.x, tri.y, tri.z});
    if (largest >= mesh.positions.size())
      throw InputError(
          errorText("render::FaceRenderer", "vertex index in triangle " + std::to_string(t) + " of " + what,
                    "less than " + std::to_string(mesh.positions.size()), std::to_string(largest)));
  }
}

// Each eye vertex as a unit direction in the eye's frame, whose +z is the axis from the eyeball's
// centre through the pupil.
std::vector<glm::vec3> eyeFrame(const face::FaceModel& model, std::size_t index, float& radius) {
  const face::SubMesh& mesh = model.meshes[index];
  glm::vec3 low(1e30f), high(-1e30f);
  for (const glm::vec3& p : mesh.positions) {
    low = glm::min(low, p);
    high = glm::max(high, p);
  }
  const glm::vec3 centre = 0.5f * (low + high);
  radius = 0.5f * std::max({high.x - low.x, high.y - low.y, high.z - low.z});
  glm::vec3 axis(0.0f, 0.0f, 1.0f);
  const face::FdpId pupil_id = mesh.role == face::PartRole::kLeftEye ? face::FdpId{3, 5} : face::FdpId{3, 6};
  if (const auto pupil = model.fdpPosition(pupil_id)) {
    const glm::vec3 towards = *pupil - centre;
    // Only trust the FDP when it lies in front of this eyeball, not on the other eye.
    if (glm::length(towards) > 1e-6f && glm::length(towards) < 1.5f * glm::length(high - low) &&
        glm::normalize(towards).z > 0.5f)
      axis = glm::normalize(towards);
  }
  const glm::vec3 side = glm::normalize(glm::cross(glm::vec3(0.0f, 1.0f, 0.0f), axis));
  const glm::vec3 up = glm::cross(axis, side);
  std::vector<glm::vec3> local(mesh.positions.size());
  for (std::size_t i = 0; i < local.size(); ++i) {
    const glm::vec3 d = mesh.positions[i] - centre;
    const float length = glm::length(d);
    const glm::vec3 u = length > 0.0f ? d / length : glm::vec3(0.0f);
    local[i] = {glm::dot(u, side), glm::dot(u, up), glm::dot(u, axis)};
  }
  return local;
}

// An open-fronted half-ellipsoid (the back half), seen from inside, centred at `centre`.
void makeBowl(glm::vec3 centre, glm::vec3 radii, std::vector<glm::vec3>& positions,
              std::vector<glm::vec3>& normals, std::vector<glm::uvec3>& triangles) {
  constexpr int kRings = 12, kSegments = 24;
  const float pi = std::numbers::pi_v<float>;
  for (int ring = 0; ring <= kRings; ++ring) {
    const float polar = 0.5f * pi * static_cast<float>(ring) / kRings;  // 0 at the rim, pi/2 at the back
    for (int segment = 0; segment <= kSegments; ++segment) {
      const float azimuth = 2.0f * pi * static_cast<float>(segment) / kSegments;
      const glm::vec3 unit(std::cos(polar) * std::cos(azimuth), std::cos(polar) * std::sin(azimuth),
                           -std::sin(polar));
      positions.push_back(centre + unit * radii);
      normals.push_back(-glm::normalize(unit / radii));  // facing inwards
    }
  }
  for (int ring = 0; ring < kRings; ++ring)
    for (int segment = 0; segment < kSegments; ++segment) {
      const auto at = [](int r, int s) { return static_cast<std::uint32_t>(r * (kSegments + 1) + s); };
      triangles.push_back({at(ring, segment), at(ring + 1, segment), at(ring + 1, segment + 1)});
      triangles.push_back({at(ring, segment), at(ring + 1, segment + 1), at(ring, segment + 1)});
    }
}

// The lip tint: how much each skin vertex belongs to the lips, from the outer lip contour (8.1-8.4) of the
// neutral face: an ellipse through the corners and the upper and lower midpoints, softened at its
// border, on the front of the face only. Empty when the model lacks those points.
std::vector<float> lipWeights(const face::FaceModel& model, const face::SubMesh& mesh) {
  const auto upper = model.fdpPosition({8, 1}), lower = model.fdpPosition({8, 2});
  const auto left = model.fdpPosition({8, 3}), right = model.fdpPosition({8, 4});
  if (!upper || !lower || !left || !right) return {};
  const float half_width = 0.5f * std::abs(left->x - right->x);
  const float half_height = std::max(0.5f * std::abs(upper->y - lower->y), 0.05f * half_width);
  if (half_width <= 0.0f) return {};
  const glm::vec2 centre(0.5f * (left->x + right->x), 0.5f * (upper->y + lower->y));
  const float front_z = std::min(upper->z, lower->z) - 0.5f * half_width;
  std::vector<float> weights(mesh.positions.size(), 0.0f);
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const glm::vec3 p = mesh.positions[i];
    if (p.z < front_z) continue;
    const glm::vec2 d = (glm::vec2(p) - centre) / glm::vec2(half_width * 1.02f, half_height * 1.1f);
    const float r = glm::length(d);
    weights[i] = 1.0f - glm::smoothstep(0.75f, 1.05f, r);
  }
  return weights;
}

// The procedural eye in the eye frame's units: iris radius 0.48, neutral pupil 0.2 (see the header).
constexpr float kProceduralIris = 0.48f;
constexpr float kProceduralPupil = 0.20f;
// A pupil never shrinks below or grows past these fractions of the iris radius.
constexpr float kPupilMin = 0.1f, kPupilMax = 0.95f;

// The mean paint of the iris ring (between the pupil and the iris radius, front half): the colour
// a constricting pupil leaves behind. `fallback` when no vertex lies in the ring.
glm::vec3 paintedIris(std::span<const glm::vec3> local, std::span<const glm::vec3> colours, float pupil,
                      float iris, glm::vec3 fallback) {
  glm::vec3 sum(0.0f);
  int count = 0;
  for (std::size_t v = 0; v < local.size(); ++v) {
    const float r = glm::length(glm::vec2(local[v]));
    if (local[v].z > 0.0f && r > pupil * 1.05f && r < iris * 0.95f) {
      sum += colours[v];
      ++count;
    }
  }
  return count > 0 ? sum / static_cast<float>(count) : fallback;
}

// True when the triangles close a volume with outward (counter-clockwise) winding: every edge is
// used once in each direction and the signed volume is positive. Seen from outside, the back faces
// of such a part lie behind its front faces, so culling them changes no pixel.
bool closedOutward(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles) {
  if (triangles.empty()) return false;
  std::vector<std::uint64_t> edges, reversed;
  edges.reserve(triangles.size() * 3);
  reversed.reserve(triangles.size() * 3);
  double volume = 0.0;  // six times the signed volume
  for (const glm::uvec3& tri : triangles) {
    const std::uint64_t corner[3] = {tri.x, tri.y, tri.z};
    for (int i = 0; i < 3; ++i) {
      edges.push_back(corner[i] << 32 | corner[(i + 1) % 3]);
      reversed.push_back(corner[(i + 1) % 3] << 32 | corner[i]);
    }
    const glm::dvec3 a(positions[tri.x]), b(positions[tri.y]), c(positions[tri.z]);
    volume += glm::dot(a, glm::cross(b, c));
  }
  std::sort(edges.begin(), edges.end());
  std::sort(reversed.begin(), reversed.end());
  return std::adjacent_find(edges.begin(), edges.end()) == edges.end() && edges == reversed && volume > 0.0;
}

// The triangles of a part inside the mouth (teeth, gums, tongue), simplified by meshoptimizer's
// edge collapse (Garland and Heckbert's quadric error) to within `error` model units of the
// original surface, over the same vertices (so upload() is unchanged) and keeping open borders.
// Behind closed lips they are all hidden and open ones show them small, yet on the default head
// they hold 30 % of the triangles, each a fixed cost to llvmpipe's setup and rasteriser.
std::vector<glm::uvec3> simplifiedInterior(std::span<const glm::vec3> positions,
                                           std::span<const glm::uvec3> triangles, float error) {
  std::vector<glm::uvec3> kept(triangles.size());
  if (triangles.empty()) return kept;
  const float scale = meshopt_simplifyScale(&positions[0].x, positions.size(), sizeof(glm::vec3));
  if (!(scale > 0.0f)) return {triangles.begin(), triangles.end()};
  const std::size_t indices =
      meshopt_simplify(&kept[0].x, &triangles[0].x, triangles.size() * 3, &positions[0].x, positions.size(),
                       sizeof(glm::vec3), 0, error / scale, meshopt_SimplifyLockBorder, nullptr);
  kept.resize(indices / 3);
  return kept;
}

// The order llvmpipe shades a part's vertices in: its draw module runs the vertex shader once per
// vertex of each segment of the index buffer, remembered in a small direct-mapped cache keyed by
// the vertex index, so a vertex that comes back after others took its slot is shaded again (on the
// default head, 1.5 times per vertex). meshoptimizer orders the triangles for a vertex cache
// (Forsyth's algorithm, meshopt_optimizeVertexCache) and numbers the vertices in the order of
// their first use (meshopt_optimizeVertexFetchRemap), so that a triangle's vertices sit close to
// their neighbours' and no two of a segment collide in the cache. `triangles` comes back
// renumbered; the result lists, for each new vertex, the part's vertex it is (vertices no triangle
// uses are left out).
std::vector<std::uint32_t> shadingOrder(std::vector<glm::uvec3>& triangles, std::size_t vertices) {
  if (triangles.empty()) return {};
  const std::size_t indices = triangles.size() * 3;
  unsigned int* index = &triangles[0].x;
  meshopt_optimizeVertexCache(index, index, indices, vertices);
  std::vector<unsigned int> remap(vertices);
  const std::size_t used = meshopt_optimizeVertexFetchRemap(remap.data(), index, indices, vertices);
  meshopt_remapIndexBuffer(index, index, indices, remap.data());
  std::vector<std::uint32_t> gather(used);
  for (std::size_t v = 0; v < vertices; ++v)
    if (remap[v] != ~0u) gather[remap[v]] = static_cast<std::uint32_t>(v);
  return gather;
}

template <typename T>
std::vector<T> gathered(std::span<const T> values, std::span<const std::uint32_t> gather) {
  std::vector<T> out;
  if (values.empty()) return out;
  out.reserve(gather.size());
  for (const std::uint32_t v : gather) out.push_back(values[v]);
  return out;
}

// The skin vertices around the mouth's opening: those within `reach` model units of the inner
// lip contour of the neutral face, the loop 2.4, 2.6, 2.2, 2.7, 2.5, 2.9, 2.3, 2.8 (MPEG-4 FDPs:
// the inner corners and the inner contour's midpoints and quarter points). Empty when the model
// lacks one of those points.
std::vector<std::uint32_t> mouthRim(const face::FaceModel& model, const face::SubMesh& mesh, float reach) {
  constexpr std::uint8_t kLoop[8] = {4, 6, 2, 7, 5, 9, 3, 8};
  glm::vec3 loop[8];
  for (int k = 0; k < 8; ++k) {
    const auto at = model.fdpPosition({2, kLoop[k]});
    if (!at) return {};
    loop[k] = *at;
  }
  std::vector<std::uint32_t> rim;
  for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
    const glm::vec3 p = mesh.positions[v];
    for (int k = 0; k < 8; ++k) {
      const glm::vec3 a = loop[k], ab = loop[(k + 1) % 8] - a;
      const float along =
          glm::dot(ab, ab) > 0.0f ? std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0f, 1.0f) : 0.0f;
      if (glm::distance(p, a + along * ab) <= reach) {
        rim.push_back(static_cast<std::uint32_t>(v));
        break;
      }
    }
  }
  return rim;
}

}  // namespace

FaceRenderer::FaceRenderer(const face::FaceModel& model, const Look& look) : look_(look) {
  for (std::size_t i = 0; i < model.meshes.size(); ++i) validateMesh(model, i);
  for (int material = 0; material < kMaterialCount; ++material) {
    const std::string prelude = "#version 330 core\n#define MATERIAL " + std::to_string(material) + "\n";
    Program program(std::string("face ") + kMaterialNames[material],
                    prelude + shaders::lighting_glsl + shaders::face_vert,
                    prelude + shaders::lighting_glsl + shaders::face_frag);
    // Each variant keeps only the uniforms it uses; GL ignores location -1.
    const GLuint id = program.id();
    const auto at = [id](const char* name) { return glGetUniformLocation(id, name); };
    const Uniforms uniforms{at("u_view_projection"), at("u_camera"),       at("u_iris"),
                            at("u_cavity"),          at("u_mouth"),        at("u_mouth_depth"),
                            at("u_pupil"),           at("u_pupil_rest"),   at("u_shadow_sphere"),
                            at("u_shadow_map"),      at("u_shadow_texel"), at("u_shadow_offset"),
                            at("u_bake_rows")};
    programs_.push_back({std::move(program), uniforms});
  }
  default_camera_ = frameFace(model, 1.0f);
  face::Fapu eye_fapu;
  try {
    eye_fapu = face::modelFapu(model);
  } catch (const InputError&) {
    // A model without the eye FDPs: painted pupils keep their size.
  }

  // The mouth's inside is simplified to a twentieth of a percent of the model's size: a quarter of
  // a pixel at 512 x 512 when the face fills the frame.
  glm::vec3 model_low(std::numeric_limits<float>::max()), model_high(std::numeric_limits<float>::lowest());
  for (const face::SubMesh& mesh : model.meshes)
    for (const glm::vec3& p : mesh.positions) {
      model_low = glm::min(model_low, p);
      model_high = glm::max(model_high, p);
    }
  const float interior_error =
      model_low.x <= model_high.x ? 5e-4f * glm::length(model_high - model_low) : 0.0f;

  meshes_.reserve(model.meshes.size());
  for (std::size_t i = 0; i < model.meshes.size(); ++i) {
    const face::SubMesh& mesh = model.meshes[i];
    int material = materialOf(mesh.role);
    // Vertex colours, when the model paints its parts (the default head does), replace the drawn
    // iris and the lip tint.
    const bool painted = mesh.colors.size() == mesh.positions.size();
    std::vector<glm::vec3> local, colours;
    float eye_radius = 0.0f;
    if (material == kEye) local = eyeFrame(model, i, eye_radius);
    float pupil_rest = kProceduralPupil, pupil_scale = kProceduralIris / 1024.0f;
    glm::vec3 iris = look_.iris;
    if (painted) {
      colours = mesh.colors;
      if (material == kEye) {
        material = kPaintedEye;
        // The paint's own pupil is the neutral one: a third of the iris diameter IRISD0
        // (docs/mpeg4.md §1); without FAPU the pupils cannot dilate (scale 0).
        const float irisd0 = eye_fapu.irisd * 1024.0f;
        pupil_scale = 0.0f;
        if (irisd0 > 0.0f && eye_radius > 0.0f) {
          pupil_rest = irisd0 / 6.0f / eye_radius;
          pupil_scale = eye_fapu.irisd / 2.0f / eye_radius;
          iris = paintedIris(local, colours, pupil_rest, irisd0 / 2.0f / eye_radius, look_.iris);
        }
      }
    } else {
      colours.assign(mesh.positions.size(), mesh.base_color);
      if (material == kSkin) {
        const std::vector<float> lips = lipWeights(model, mesh);
        for (std::size_t v = 0; v < lips.size(); ++v)
          colours[v] = glm::mix(colours[v], colours[v] * glm::vec3(0.86f, 0.52f, 0.52f), lips[v]);
      }
    }
    const bool interior = material == kTeeth || material == kTongue;
    std::vector<glm::uvec3> triangles =
        interior && interior_error > 0.0f ? simplifiedInterior(mesh.positions, mesh.triangles, interior_error)
                                          : std::vector<glm::uvec3>{};
    if (triangles.empty()) triangles = mesh.triangles;
    std::vector<std::uint32_t> gather = shadingOrder(triangles, mesh.positions.size());
    meshes_.push_back(makeMesh(gathered<glm::vec3>(mesh.positions, gather),
                               gathered<glm::vec3>(mesh.normals, gather), triangles,
                               gathered<glm::vec3>(local, gather), gathered<glm::vec3>(colours, gather),
                               material, mesh.base_color, true));
    meshes_.back().model_vertices = mesh.positions.size();
    meshes_.back().gather = std::move(gather);
    if (material == kEye || material == kPaintedEye) {
      GpuMesh& gpu = meshes_.back();
      gpu.pupil = gpu.pupil_rest = pupil_rest;
      gpu.pupil_scale = pupil_scale;
      gpu.iris = iris;
      gpu.left_eye = mesh.role == face::PartRole::kLeftEye;
    }
    // Skin and eyeballs are closed or face the camera, and hold most of the triangles: culling
    // their back faces halves llvmpipe's work. Other parts are culled when they are closed and
    // wound outward (the default head's teeth, tongue and eye sockets: 5 % off its frame, see
    // render_bench), else drawn two-sided, so that a model with inconsistent winding there, or an
    // open pouch, still shows them.
    if (material == kSkin && look_.per_pixel_skin) meshes_.back().material = kSkinPerPixel;
    meshes_.back().cull = material == kSkin || material == kEye || material == kPaintedEye ||
                          closedOutward(mesh.positions, mesh.triangles);
  }

  // The mouth: lips at the outer lip midpoints, a bowl behind them sized from the mouth width.
  const auto corner_left = model.fdpPosition({8, 3}), corner_right = model.fdpPosition({8, 4});
  if (corner_left && corner_right) {
    const float mouth_width = std::abs(corner_left->x - corner_right->x);
    glm::vec3 mouth = 0.5f * (*corner_left + *corner_right);
    const auto upper = model.fdpPosition({8, 1}), lower = model.fdpPosition({8, 2});
    if (upper && lower) mouth.z = std::max(upper->z, lower->z);
    mouth_ = mouth;
    mouth_depth_ = std::max(0.6f * mouth_width, 1e-4f);
    if (look_.scissor_mouth_interior)
      for (std::size_t i = 0; i < meshes_.size(); ++i)
        if (model.meshes[i].role == face::PartRole::kSkin) {
          meshes_[i].mouth_rim = mouthRim(model, model.meshes[i], kMouthRimReach * mouth_width);
          meshes_[i].mouth_rim_positions.resize(meshes_[i].mouth_rim.size());
          for (std::size_t r = 0; r < meshes_[i].mouth_rim.size(); ++r)
            meshes_[i].mouth_rim_positions[r] = model.meshes[i].positions[meshes_[i].mouth_rim[r]];
        }
    const glm::vec3 centre(mouth.x, mouth.y - 0.1f * mouth_width, mouth.z - 0.5f * mouth_width);
    std::vector<glm::vec3> positions, normals;
    std::vector<glm::uvec3> triangles;
    makeBowl(centre, glm::vec3(0.4f, 0.4f, 0.5f) * mouth_width, positions, normals, triangles);
    extra_meshes_.push_back(makeMesh(positions, normals, triangles, {}, {}, kCavity, look_.cavity, true));
    bowl_rest_positions_ = bowl_positions_ = positions;
    bowl_rest_normals_ = bowl_normals_ = normals;
  }
  glBindVertexArray(0);

  // The shadow map covers the bounding sphere of every part at rest, with a margin of 2 %.
  glm::vec3 low(std::numeric_limits<float>::max()), high(std::numeric_limits<float>::lowest());
  for (const face::SubMesh& mesh : model.meshes)
    for (const glm::vec3& p : mesh.positions) {
      low = glm::min(low, p);
      high = glm::max(high, p);
    }
  glm::vec4 shadow_sphere(0.0f, 0.0f, 0.0f, 1.0f);
  if (low.x <= high.x) {
    const float radius = std::max(0.5f * glm::length(high - low) * 1.02f, 1e-6f);
    shadow_sphere = glm::vec4(0.5f * (low + high), radius);
  }
  // Three texels out along the normal: no surface shadows itself at grazing light.
  const float shadow_offset = 3.0f * 2.0f * shadow_sphere.w / kShadowMapSize;
  Texture shadow_depth;
  Framebuffer shadow_fbo;
  glBindTexture(GL_TEXTURE_2D, shadow_depth.id());
  glTexImage2D(GL_TEXTURE_2D, 0, GL_DEPTH_COMPONENT24, kShadowMapSize, kShadowMapSize, 0, GL_DEPTH_COMPONENT,
               GL_UNSIGNED_INT, nullptr);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
  glBindTexture(GL_TEXTURE_2D, 0);
  GLint previous = 0;
  glGetIntegerv(GL_DRAW_FRAMEBUFFER_BINDING, &previous);
  glBindFramebuffer(GL_FRAMEBUFFER, shadow_fbo.id());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, shadow_depth.id(), 0);
  glDrawBuffer(GL_NONE);
  glReadBuffer(GL_NONE);
  const GLenum status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous));
    throw RuntimeError(errorText("render::FaceRenderer", "shadow map framebuffer", "GL_FRAMEBUFFER_COMPLETE",
                                 std::to_string(status)));
  }
  // The key light's depth pass, once, of the rest pose: every part but the mouth bowl (which only
  // darkens what is behind the lips), two-sided, offset back by its slope so that lit surfaces do
  // not shadow themselves.
  GLint previous_viewport[4] = {0, 0, 0, 0};
  glGetIntegerv(GL_VIEWPORT, previous_viewport);
  glViewport(0, 0, kShadowMapSize, kShadowMapSize);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1.5f, 2.0f);
  const MaterialProgram& shadow = programs_[kShadowPass];
  glUseProgram(shadow.program.id());
  glUniform4fv(shadow.uniforms.shadow_sphere, 1, glm::value_ptr(shadow_sphere));
  for (const GpuMesh& mesh : meshes_) {
    glBindVertexArray(mesh.vao.id());
    glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
  }
  glDisable(GL_POLYGON_OFFSET_FILL);

  // The bake: each vertex's key visibility, filtered from the map (keyVisibility()), one point per
  // vertex into an RGBA8 target, read back and kept as the vertex attribute a_key_visibility.
  std::size_t most_vertices = 1;
  for (const GpuMesh& mesh : meshes_) most_vertices = std::max(most_vertices, mesh.vertices);
  const int bake_rows = static_cast<int>((most_vertices + kBakeWidth - 1) / kBakeWidth);
  Texture bake_colour;
  Framebuffer bake_fbo;
  glBindTexture(GL_TEXTURE_2D, bake_colour.id());
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kBakeWidth, bake_rows, 0, GL_RGBA, GL_UNSIGNED_BYTE, nullptr);
  glBindFramebuffer(GL_FRAMEBUFFER, bake_fbo.id());
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, bake_colour.id(), 0);
  const GLenum bake_status = glCheckFramebufferStatus(GL_FRAMEBUFFER);
  if (bake_status != GL_FRAMEBUFFER_COMPLETE) {
    glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous));
    throw RuntimeError(errorText("render::FaceRenderer", "shadow bake framebuffer", "GL_FRAMEBUFFER_COMPLETE",
                                 std::to_string(bake_status)));
  }
  glViewport(0, 0, kBakeWidth, bake_rows);
  glDisable(GL_DEPTH_TEST);
  glDisable(GL_BLEND);
  glBindTexture(GL_TEXTURE_2D, shadow_depth.id());
  const MaterialProgram& bake = programs_[kShadowBake];
  glUseProgram(bake.program.id());
  glUniform4fv(bake.uniforms.shadow_sphere, 1, glm::value_ptr(shadow_sphere));
  glUniform1i(bake.uniforms.shadow_map, 0);
  glUniform1f(bake.uniforms.shadow_texel, 1.0f / kShadowMapSize);
  glUniform1f(bake.uniforms.shadow_offset, shadow_offset);
  glUniform1f(bake.uniforms.bake_rows, static_cast<float>(bake_rows));
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  std::vector<std::uint8_t> baked;
  for (GpuMesh& mesh : meshes_) {
    const int rows = static_cast<int>((mesh.vertices + kBakeWidth - 1) / kBakeWidth);
    glBindVertexArray(mesh.vao.id());
    glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(mesh.vertices));
    baked.resize(static_cast<std::size_t>(rows) * kBakeWidth * 4);
    glReadPixels(0, 0, kBakeWidth, rows, GL_RGBA, GL_UNSIGNED_BYTE, baked.data());
    glBindBuffer(GL_ARRAY_BUFFER, mesh.key_visibility.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices * 4), baked.data(), GL_STATIC_DRAW);
    glEnableVertexAttribArray(kKeyVisibilityLocation);
    glVertexAttribPointer(kKeyVisibilityLocation, 1, GL_UNSIGNED_BYTE, GL_TRUE, 4, nullptr);
  }
  glBindTexture(GL_TEXTURE_2D, 0);
  glEnable(GL_DEPTH_TEST);
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, static_cast<GLuint>(previous));
  glViewport(previous_viewport[0], previous_viewport[1], previous_viewport[2], previous_viewport[3]);
  checkGl("FaceRenderer");
}

FaceRenderer::~FaceRenderer() = default;
FaceRenderer::FaceRenderer(FaceRenderer&&) noexcept = default;
FaceRenderer& FaceRenderer::operator=(FaceRenderer&&) noexcept = default;

FaceRenderer::GpuMesh FaceRenderer::makeMesh(std::span<const glm::vec3> positions,
                                             std::span<const glm::vec3> normals,
                                             std::span<const glm::uvec3> triangles,
                                             std::span<const glm::vec3> eye_local,
                                             std::span<const glm::vec3> colours, int material,
                                             glm::vec3 colour, bool dynamic) {
  GpuMesh mesh;
  mesh.vertices = mesh.model_vertices = positions.size();
  mesh.index_count = static_cast<GLsizei>(triangles.size() * 3);
  mesh.material = material;
  mesh.colour = colour;
  const GLenum usage = dynamic ? GL_DYNAMIC_DRAW : GL_STATIC_DRAW;
  glBindVertexArray(mesh.vao.id());
  const auto attribute = [&](const Buffer& buffer, GLuint location, std::span<const glm::vec3> data) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(data.size_bytes()), data.data(), usage);
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
  };
  attribute(mesh.positions, 0, positions);
  attribute(mesh.normals, 1, normals);
  glBindBuffer(GL_ARRAY_BUFFER, mesh.rest.id());
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(positions.size_bytes()), positions.data(),
               GL_STATIC_DRAW);
  glEnableVertexAttribArray(4);
  glVertexAttribPointer(4, 3, GL_FLOAT, GL_FALSE, sizeof(glm::vec3), nullptr);
  if (!eye_local.empty()) {
    attribute(mesh.eye_local, 2, eye_local);
  } else {
    glDisableVertexAttribArray(2);
  }
  if (!colours.empty()) {
    attribute(mesh.colours, 3, colours);
  } else {
    const std::vector<glm::vec3> flat(positions.size(), colour);
    attribute(mesh.colours, 3, flat);
  }
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, mesh.indices.id());
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(triangles.size_bytes()), triangles.data(),
               GL_STATIC_DRAW);
  return mesh;
}

std::size_t FaceRenderer::triangleCount() const {
  std::size_t count = 0;
  for (const GpuMesh& mesh : meshes_) count += static_cast<std::size_t>(mesh.index_count) / 3;
  return count;
}

bool FaceRenderer::upload(std::size_t mesh, std::span<const glm::vec3> positions,
                          std::span<const glm::vec3> normals) {
  if (mesh >= meshes_.size()) return false;
  GpuMesh& gpu = meshes_[mesh];
  if (positions.size() != gpu.model_vertices || normals.size() != gpu.model_vertices) return false;
  const auto write = [&](const Buffer& buffer, std::span<const glm::vec3> values) {
    glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
    const auto bytes = static_cast<GLsizeiptr>(gpu.vertices * sizeof(glm::vec3));
    if (gpu.gather.empty()) {
      glBufferSubData(GL_ARRAY_BUFFER, 0, bytes, values.data());
      return;
    }
    // In the shading order (shadingOrder()), written straight into the buffer.
    auto* out = static_cast<glm::vec3*>(
        glMapBufferRange(GL_ARRAY_BUFFER, 0, bytes, GL_MAP_WRITE_BIT | GL_MAP_INVALIDATE_BUFFER_BIT));
    if (!out) return;
    for (std::size_t v = 0; v < gpu.gather.size(); ++v) out[v] = values[gpu.gather[v]];
    glUnmapBuffer(GL_ARRAY_BUFFER);
  };
  write(gpu.positions, positions);
  write(gpu.normals, normals);
  for (std::size_t r = 0; r < gpu.mouth_rim.size(); ++r)
    gpu.mouth_rim_positions[r] = positions[gpu.mouth_rim[r]];
  return true;
}

void FaceRenderer::uploadNeutral(const face::FaceModel& model) {
  for (std::size_t i = 0; i < model.meshes.size() && i < meshes_.size(); ++i)
    upload(i, model.meshes[i].positions, model.meshes[i].normals);
  setHeadPose(glm::mat3(1.0f), glm::vec3(0.0f));  // the bowl too
}

void FaceRenderer::setPupilDilation(float left, float right) {
  for (GpuMesh& mesh : meshes_) {
    if (mesh.material != kEye && mesh.material != kPaintedEye) continue;
    const float value = mesh.left_eye ? left : right;
    const float iris = mesh.material == kEye ? kProceduralIris : mesh.pupil_rest * 3.0f;
    const float pupil = mesh.pupil_rest + (std::isfinite(value) ? value : 0.0f) * mesh.pupil_scale;
    mesh.pupil = std::clamp(pupil, kPupilMin * iris, kPupilMax * iris);
  }
}

void FaceRenderer::setHeadPose(const glm::mat3& rotation, glm::vec3 pivot) {
  if (extra_meshes_.empty() || rotation == bowl_rotation_) return;
  bowl_rotation_ = rotation;
  for (std::size_t i = 0; i < bowl_rest_positions_.size(); ++i) {
    bowl_positions_[i] = pivot + rotation * (bowl_rest_positions_[i] - pivot);
    bowl_normals_[i] = rotation * bowl_rest_normals_[i];
  }
  const GpuMesh& bowl = extra_meshes_.front();
  glBindBuffer(GL_ARRAY_BUFFER, bowl.positions.id());
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bowl_positions_.size() * sizeof(glm::vec3)),
                  bowl_positions_.data());
  glBindBuffer(GL_ARRAY_BUFFER, bowl.normals.id());
  glBufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bowl_normals_.size() * sizeof(glm::vec3)),
                  bowl_normals_.data());
}

float FaceRenderer::pupilRadius(std::size_t mesh) const {
  return mesh < meshes_.size() ? meshes_[mesh].pupil : 0.0f;
}

void FaceRenderer::draw(const Camera& camera, glm::ivec2 viewport) const {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glCullFace(GL_BACK);
  glFrontFace(GL_CCW);

  const glm::vec3 background = srgbEncode(look_.background);
  glClearColor(background.r, background.g, background.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

  const float aspect =
      viewport.y > 0 ? static_cast<float>(viewport.x) / static_cast<float>(viewport.y) : 1.0f;
  const glm::mat4 view_projection = camera.projection(aspect) * camera.view();
  int bound = -1;
  const auto drawMesh = [&](const GpuMesh& mesh) {
    const MaterialProgram& material = programs_[static_cast<std::size_t>(mesh.material)];
    if (mesh.material != bound) {
      bound = mesh.material;
      glUseProgram(material.program.id());
      const Uniforms& u = material.uniforms;
      glUniformMatrix4fv(u.view_projection, 1, GL_FALSE, glm::value_ptr(view_projection));
      glUniform3fv(u.camera, 1, glm::value_ptr(camera.eye));
      glUniform3fv(u.iris, 1, glm::value_ptr(look_.iris));
      glUniform3fv(u.cavity, 1, glm::value_ptr(look_.cavity));
      glUniform3fv(u.mouth, 1, glm::value_ptr(mouth_));
      glUniform1f(u.mouth_depth, mouth_depth_);
    }
    if (mesh.material == kEye || mesh.material == kPaintedEye) {
      const Uniforms& u = material.uniforms;
      glUniform1f(u.pupil, mesh.pupil);
      glUniform1f(u.pupil_rest, mesh.pupil_rest);
      glUniform3fv(u.iris, 1, glm::value_ptr(mesh.iris));
    }
    if (mesh.cull) {
      glEnable(GL_CULL_FACE);
    } else {
      glDisable(GL_CULL_FACE);
    }
    glBindVertexArray(mesh.vao.id());
    glDrawElements(GL_TRIANGLES, mesh.index_count, GL_UNSIGNED_INT, nullptr);
  };
  // The skin first: the parts behind it (the mouth's inside, the eyes' hidden halves) then fail
  // the depth test before shading. glFlush hands the skin, most of the triangles, to llvmpipe's
  // rasteriser threads, which draw it while this thread processes the other parts' vertices.
  const auto skin = [](const GpuMesh& mesh) {
    return mesh.material == kSkin || mesh.material == kSkinPerPixel;
  };
  const auto interior = [](const GpuMesh& mesh) {
    return mesh.material == kTeeth || mesh.material == kTongue;
  };
  for (const GpuMesh& mesh : meshes_)
    if (skin(mesh)) drawMesh(mesh);
  glFlush();
  for (const GpuMesh& mesh : meshes_)
    if (!skin(mesh) && !interior(mesh)) drawMesh(mesh);
  // The mouth's inside shows through the mouth's opening only, which lies within the rim's
  // projection: a ray that reaches the inside without meeting the skin passes through the opening's
  // spanning surface, and that surface lies in the rim's convex hull. So the inside is drawn under
  // a scissor box around the projected rim (a pixel of margin for the samples), and llvmpipe's
  // setup drops the triangles outside it before binning them. That holds for a camera in front of
  // the face (MPEG-4's +z, turned with the head) at the mouth: from behind, through a mask-like
  // mesh open at the back or a head's culled inside, the inside shows elsewhere, and is not clipped.
  std::size_t rim = 0, in_front = 0;
  glm::vec3 rim_sum(0.0f);
  glm::vec2 low(std::numeric_limits<float>::max()), high(std::numeric_limits<float>::lowest());
  for (const GpuMesh& mesh : meshes_)
    for (const glm::vec3& p : mesh.mouth_rim_positions) {
      ++rim;
      rim_sum += p;
      const glm::vec4 clip = view_projection * glm::vec4(p, 1.0f);
      if (!(clip.w > 0.0f)) continue;  // behind the camera: no box
      ++in_front;
      const glm::vec2 at = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(viewport);
      low = glm::min(low, at);
      high = glm::max(high, at);
    }
  const bool facing =
      rim > 0 && glm::dot(camera.eye - rim_sum / static_cast<float>(rim), bowl_rotation_[2]) > 0.0f;
  if (facing && in_front == rim) {
    const glm::vec2 size(viewport);
    const glm::ivec2 from(glm::clamp(glm::floor(low) - 1.0f, glm::vec2(0.0f), size));
    const glm::ivec2 to(glm::clamp(glm::ceil(high) + 1.0f, glm::vec2(0.0f), size));
    glEnable(GL_SCISSOR_TEST);
    glScissor(from.x, from.y, to.x - from.x, to.y - from.y);
  }
  for (const GpuMesh& mesh : meshes_)
    if (interior(mesh)) drawMesh(mesh);
  for (const GpuMesh& mesh : extra_meshes_) drawMesh(mesh);
  glDisable(GL_SCISSOR_TEST);
  glBindVertexArray(0);
}

glm::vec3 srgbEncode(glm::vec3 linear) {
  glm::vec3 out;
  for (int c = 0; c < 3; ++c) {
    const float v = std::clamp(linear[c], 0.0f, 1.0f);
    out[c] = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
  }
  return out;
}

}  // namespace mien::render
