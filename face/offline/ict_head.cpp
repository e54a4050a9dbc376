#include "face/offline/ict_head.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "config/error.h"
#include "config/paths.h"
#include "face/offline/ambient_occlusion.h"
#include "face/offline/face_loader.h"

namespace mien::face::offline {
namespace {

using glm::vec3;

constexpr const char* kMaker = "face::offline::makeIctHead";

// The kit's topology (README-upstream.md, "Face Model Topology" and "Teeth Details").
constexpr std::uint32_t kKitVertices = 26719;
constexpr std::uint32_t kFaceEnd = 9409;  // face: [0, 9409)
constexpr std::uint32_t kMouthSocketBegin = 11248, kMouthSocketEnd = 13294;
constexpr std::uint32_t kEyeSocketBegin = 13294, kEyeSocketEnd = 14062;
constexpr std::uint32_t kLowerTeethBegin = 19247;  // teeth: upper [17039, 19247), lower to 21450

constexpr float kMillimetresPerUnit = 10.0f;  // the kit is in centimetres
constexpr float kGumReach = 3.0f;             // mm: a gum vertex lies this close to its tooth row

// Albedo, linear RGB.
constexpr vec3 kSkin{0.60f, 0.34f, 0.24f};
constexpr vec3 kBlush{0.62f, 0.27f, 0.21f};
constexpr vec3 kLip{0.46f, 0.15f, 0.13f};
constexpr vec3 kBrow{0.06f, 0.035f, 0.022f};
constexpr vec3 kHair{0.045f, 0.028f, 0.018f};
constexpr vec3 kLash{0.015f, 0.01f, 0.008f};
constexpr vec3 kMouthSocket{0.32f, 0.08f, 0.08f};
constexpr vec3 kEyeSocket{0.50f, 0.20f, 0.18f};
constexpr vec3 kSclera{0.86f, 0.84f, 0.80f};
constexpr vec3 kIris{0.16f, 0.09f, 0.04f};
constexpr vec3 kIrisRim{0.05f, 0.03f, 0.02f};
constexpr vec3 kPupil{0.01f, 0.01f, 0.01f};
constexpr vec3 kTeeth{0.80f, 0.76f, 0.66f};
constexpr vec3 kGum{0.55f, 0.18f, 0.18f};
constexpr vec3 kTongue{0.55f, 0.20f, 0.20f};

constexpr int kOcclusionRays = 64;
constexpr float kOcclusionReachEs = 0.5f;

float quantize(float value) {
  return std::round(value * 1000.0f) / 1000.0f;
}

float smoothstep(float edge0, float edge1, float x) {
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

struct Part {
  std::string name;
  PartRole role;
  std::vector<glm::uvec3> triangles;  // kit vertex indices
};

// A sub-mesh of `part`, its vertices numbered in order of first use (as readObj numbers them).
SubMesh buildMesh(const Part& part, const std::vector<vec3>& kit) {
  SubMesh mesh{.name = part.name, .role = part.role};
  std::map<std::uint32_t, std::uint32_t> local;
  for (const glm::uvec3& t : part.triangles) {
    glm::uvec3 out;
    for (int k = 0; k < 3; ++k) {
      const auto [it, fresh] = local.emplace(t[k], static_cast<std::uint32_t>(mesh.positions.size()));
      if (fresh) {
        mesh.positions.push_back(kit[t[k]]);
        mesh.source_vertices.push_back(t[k]);
      }
      out[k] = it->second;
    }
    mesh.triangles.push_back(out);
  }
  mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  return mesh;
}

// Signed distance in the image plane from (x, y) to the closed polygon `ring` (positive inside).
float polygonDepth(glm::vec2 p, const std::vector<glm::vec2>& ring) {
  bool inside = false;
  float nearest = std::numeric_limits<float>::max();
  for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
    const glm::vec2 a = ring[j], b = ring[i];
    if ((b.y > p.y) != (a.y > p.y) && p.x < (a.x - b.x) * (p.y - b.y) / (a.y - b.y) + b.x) inside = !inside;
    const glm::vec2 ab = b - a;
    const float t = std::clamp(glm::dot(p - a, ab) / std::max(glm::dot(ab, ab), 1e-12f), 0.0f, 1.0f);
    nearest = std::min(nearest, glm::distance(p, a + t * ab));
  }
  return inside ? nearest : -nearest;
}

// Distance in the image plane from (x, y) to the polyline `line`, and the parameter (0 at the first
// point, 1 at the last, by arc length) of the nearest point.
std::pair<float, float> polylineDistance(glm::vec2 p, const std::vector<glm::vec2>& line) {
  float total = 0;
  for (std::size_t i = 1; i < line.size(); ++i) total += glm::distance(line[i - 1], line[i]);
  float best = std::numeric_limits<float>::max(), at = 0, run = 0;
  for (std::size_t i = 1; i < line.size(); ++i) {
    const glm::vec2 a = line[i - 1], ab = line[i] - a;
    const float length = glm::length(ab);
    const float t = std::clamp(glm::dot(p - a, ab) / std::max(length * length, 1e-12f), 0.0f, 1.0f);
    const float d = glm::distance(p, a + t * ab);
    if (d < best) best = d, at = (run + t * length) / std::max(total, 1e-12f);
    run += length;
  }
  return {best, at};
}

class Painter {
 public:
  Painter(const FaceModel& model, const Fapu& fapu)
      : model_(model), es_(fapu.es * 1024), mw_(fapu.mw * 1024) {}

  // Cropped hair: above a hairline running round the head through the hairline FDPs 11.1 (middle)
  // and 11.2/11.3 (its sides), then above the ears, then below the lobes at the nape; the ears
  // themselves are kept clear. Returns the hair's cover, 0 to 1.
  float hairline(vec3 p) const {
    const vec3 nose = *model_.fdpPosition({9, 3}), back = *model_.fdpPosition({11, 6});
    const float cx = model_.fdpPosition({7, 1})->x, cz = 0.5f * (nose.z + back.z);
    const bool left = p.x >= cx;
    const vec3 top = *model_.fdpPosition(left ? FdpId{10, 1} : FdpId{10, 2});
    const vec3 lobe = *model_.fdpPosition(left ? FdpId{10, 5} : FdpId{10, 6});
    const vec3 ear = 0.5f * (top + lobe);
    if (glm::distance(p, ear) < 0.45f * es_) return 0.0f;
    const vec3 middle = *model_.fdpPosition({11, 1}),
               temple = *model_.fdpPosition(left ? FdpId{11, 3} : FdpId{11, 2});
    const float angle = std::atan2(std::abs(p.x - cx), p.z - cz);  // 0 in front, pi behind
    const float temple_angle = std::atan2(std::abs(temple.x - cx), temple.z - cz);
    const float ear_angle = std::atan2(std::abs(ear.x - cx), ear.z - cz);
    float line = glm::mix(middle.y, temple.y, smoothstep(0.0f, temple_angle, angle));
    line = glm::mix(line, top.y + 0.05f * es_, smoothstep(temple_angle, ear_angle - 0.2f, angle));
    line = glm::mix(line, lobe.y - 0.1f * es_, smoothstep(ear_angle + 0.3f, ear_angle + 0.9f, angle));
    return smoothstep(line - 0.04f * es_, line + 0.04f * es_, p.y);
  }

  glm::vec2 at(FdpId id) const {
    const vec3 p = *model_.fdpPosition(id);
    return {p.x, p.y};
  }

  vec3 skin(vec3 p, vec3 n, std::uint32_t kit) const {
    if (kit >= kMouthSocketBegin && kit < kMouthSocketEnd) return kMouthSocket;
    if (kit >= kEyeSocketBegin && kit < kEyeSocketEnd) return kEyeSocket;
    vec3 color = kSkin;
    const float hair = hairline(p);
    if (hair > 0) color = glm::mix(color, kHair, hair);
    if (kit >= kFaceEnd) return color;
    const glm::vec2 q(p.x, p.y);
    // Blush about the cheek points.
    for (FdpId id : {FdpId{5, 1}, FdpId{5, 2}}) {
      const float d = glm::distance(q, at(id));
      if (n.z > 0) color = glm::mix(color, kBlush, 0.5f * std::exp(-d * d / (2 * 0.01f * es_ * es_)));
    }
    // Lips: inside the outer contour, not far behind the mouth corners.
    std::vector<glm::vec2> lips;
    for (FdpId id : {FdpId{8, 4}, FdpId{8, 6}, FdpId{8, 9}, FdpId{8, 1}, FdpId{8, 10}, FdpId{8, 5},
                     FdpId{8, 3}, FdpId{8, 7}, FdpId{8, 2}, FdpId{8, 8}})
      lips.push_back(at(id));
    const float corner_z = std::min(model_.fdpPosition({8, 3})->z, model_.fdpPosition({8, 4})->z);
    if (p.z > corner_z - 0.1f * es_) {
      const float lip = smoothstep(-0.015f * mw_, 0.015f * mw_, polygonDepth(q, lips));
      color = glm::mix(color, kLip, lip);
    }
    // Brows: a band below the brow line, deep at the inner end.
    for (const bool left : {true, false}) {
      const std::vector<glm::vec2> line = left ? std::vector{at({4, 1}), at({4, 3}), at({4, 5})}
                                               : std::vector{at({4, 2}), at({4, 4}), at({4, 6})};
      if (n.z <= 0.2f) continue;
      const float inner = line.front().x, outer = line.back().x;
      const float t = (q.x - inner) / (outer - inner);
      if (t < -0.05f || t > 1.05f) continue;
      // The line's height at q.x, piecewise linear between the three points.
      const std::size_t k = (q.x - line[1].x) * (outer - inner) > 0 ? 1 : 0;
      const float s = std::clamp((q.x - line[k].x) / (line[k + 1].x - line[k].x), 0.0f, 1.0f);
      const float top = glm::mix(line[k].y, line[k + 1].y, s);
      const float depth = glm::mix(0.16f, 0.07f, std::clamp(t, 0.0f, 1.0f)) * es_;
      const float soft = 0.02f * es_;
      const float band = smoothstep(top - depth - soft, top - depth + soft, q.y) *
                         (1.0f - smoothstep(top - soft, top + soft, q.y)) * smoothstep(-0.05f, 0.05f, t) *
                         (1.0f - smoothstep(0.95f, 1.05f, t));
      color = glm::mix(color, kBrow, 0.9f * band);
    }
    // Lash line along the upper lids.
    for (const bool left : {true, false}) {
      const std::vector<glm::vec2> lid = left ? std::vector{at({3, 7}), at({3, 1}), at({3, 11})}
                                              : std::vector{at({3, 12}), at({3, 2}), at({3, 8})};
      const auto [d, t] = polylineDistance(q, lid);
      const float reach = 0.012f * es_;
      if (n.z > 0 && d < reach)
        color = glm::mix(color, kLash, 0.7f * (1.0f - smoothstep(0.5f * reach, reach, d)));
    }
    return color;
  }

 private:
  const FaceModel& model_;
  float es_, mw_;  // ES0, MW0 in mm
};

// The eyeball's centre: the sphere fitted (least squares, |p|^2 = 2 c.p + d) to the vertices behind
// its bounding-box centre, where no cornea bulges. Rounded to 0.001 like the positions.
vec3 eyeCentre(const SubMesh& eye) {
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const vec3& p : eye.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  const glm::dvec3 box = 0.5 * glm::dvec3(lo + hi);
  glm::dmat4 normal(0.0);
  glm::dvec4 right(0.0);
  for (const vec3& q : eye.positions) {
    const glm::dvec3 p = glm::dvec3(q) - box;
    if (p.z >= 0) continue;
    const glm::dvec4 row(2 * p.x, 2 * p.y, 2 * p.z, 1.0);
    normal += glm::outerProduct(row, row);
    right += row * glm::dot(p, p);
  }
  const glm::dvec4 fit = glm::inverse(normal) * right;
  const glm::dvec3 c = box + glm::dvec3(fit);
  return {quantize(static_cast<float>(c.x)), quantize(static_cast<float>(c.y)),
          quantize(static_cast<float>(c.z))};
}

// Pupil, iris and sclera about the eye's gaze axis, from its pivot to its foremost vertex.
void paintEye(SubMesh& eye) {
  const vec3 centre = *eye.pivot;
  std::uint32_t apex = 0;
  for (std::uint32_t v = 0; v < eye.positions.size(); ++v) {
    if (glm::distance(eye.positions[v], centre) > glm::distance(eye.positions[apex], centre)) apex = v;
  }
  const vec3 axis = glm::normalize(eye.positions[apex] - centre);
  // The sclera's radius: the median distance of the rear half; the cornea bulges beyond it.
  std::vector<float> rear;
  for (const vec3& p : eye.positions) {
    if (glm::dot(p - centre, axis) < 0) rear.push_back(glm::distance(p, centre));
  }
  std::nth_element(rear.begin(), rear.begin() + static_cast<std::ptrdiff_t>(rear.size() / 2), rear.end());
  const float sclera = rear[rear.size() / 2];
  const float bulge = glm::distance(eye.positions[apex], centre) - sclera;
  float limbus = 0;
  for (const vec3& p : eye.positions) {
    const vec3 d = p - centre;
    const float along = glm::dot(d, axis);
    if (along > 0 && glm::length(d) > sclera + 0.5f * bulge)
      limbus = std::max(limbus, glm::length(d - along * axis));
  }
  eye.colors.resize(eye.positions.size());
  for (std::size_t v = 0; v < eye.positions.size(); ++v) {
    const vec3 d = eye.positions[v] - centre;
    const float along = glm::dot(d, axis);
    const float r = along > 0 ? glm::length(d - along * axis) / limbus : 2.0f;
    vec3 color = glm::mix(kIris, kIrisRim, smoothstep(0.7f, 0.95f, r));
    color = glm::mix(kPupil, color, smoothstep(0.31f, 0.35f, r));
    eye.colors[v] = glm::mix(color, kSclera, smoothstep(0.97f, 1.06f, r));
  }
}

// Lash cards drawn opaque: dark at the root, fading to the skin under them toward the tip (a card
// meant for a hair texture with alpha), the lower lashes fainter.
void paintLashes(SubMesh& lashes, const FaceModel& model) {
  const SubMesh& skin = *model.part(PartRole::kSkin);
  std::vector<float> gap(lashes.positions.size());
  std::vector<vec3> under(lashes.positions.size());
  float longest = 0;
  for (std::size_t v = 0; v < lashes.positions.size(); ++v) {
    float best = std::numeric_limits<float>::max();
    for (std::size_t w = 0; w < skin.positions.size(); ++w) {
      const float d = glm::distance(lashes.positions[v], skin.positions[w]);
      if (d < best) best = d, under[v] = skin.colors[w];
    }
    gap[v] = best;
    longest = std::max(longest, best);
  }
  const float eye_y = 0.5f * (model.fdpPosition({3, 5})->y + model.fdpPosition({3, 6})->y);
  // Per connected strip: upper or lower lid by its centroid.
  std::vector<std::uint32_t> parent(lashes.positions.size());
  for (std::uint32_t v = 0; v < parent.size(); ++v) parent[v] = v;
  const auto root = [&](std::uint32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (const glm::uvec3& t : lashes.triangles) parent[root(t.x)] = root(t.y), parent[root(t.y)] = root(t.z);
  std::map<std::uint32_t, std::pair<double, int>> height;
  for (std::uint32_t v = 0; v < parent.size(); ++v) {
    auto& [sum, count] = height[root(v)];
    sum += lashes.positions[v].y, ++count;
  }
  for (std::uint32_t v = 0; v < lashes.positions.size(); ++v) {
    const auto& [sum, count] = height[root(v)];
    const bool upper = sum / count >= eye_y;
    const float tip = smoothstep(0.0f, longest, gap[v]);
    lashes.colors[v] = glm::mix(kLash, under[v], upper ? 0.7f * tip : 0.5f + 0.5f * tip);
  }
}

}  // namespace

std::filesystem::path defaultHeadFile() {
  return config::shippedConfigDir() / "faces" / "ict_head.obj";
}

IctHead makeIctHead(const std::filesystem::path& kit_dir) {
  const std::filesystem::path obj = kit_dir / "generic_neutral_mesh.obj";
  const FaceModel raw = readObj(obj);
  if (raw.source_vertex_count != kKitVertices) {
    throw InputError(obj.string() + ": " +
                     errorText(kMaker, "vertex count",
                               std::to_string(kKitVertices) + " (ICT Face Model Light)",
                               std::to_string(raw.source_vertex_count)));
  }
  std::vector<vec3> kit(kKitVertices, vec3(0.0f));
  std::map<std::string, std::vector<glm::uvec3>> by_material;
  for (const SubMesh& mesh : raw.meshes) {
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const vec3 p = mesh.positions[v] * kMillimetresPerUnit;
      kit[mesh.source_vertices[v]] = vec3(quantize(p.x), quantize(p.y), quantize(p.z));
    }
    auto& triangles = by_material[mesh.name];
    for (const glm::uvec3& t : mesh.triangles) {
      triangles.push_back({mesh.source_vertices[t.x], mesh.source_vertices[t.y], mesh.source_vertices[t.z]});
    }
  }
  const auto material = [&](const std::string& name) -> const std::vector<glm::uvec3>& {
    const auto it = by_material.find(name);
    if (it == by_material.end()) {
      throw InputError(obj.string() + ": " +
                       errorText(kMaker, "material " + name,
                                 "the ICT FaceKit's materials (M_Face, M_BackHead, M_GumsTongue, M_Teeth, "
                                 "M_ScleraLeft, M_ScleraRight, M_EyeLashes)",
                                 "none"));
    }
    return it->second;
  };
  const auto centreX = [&](const std::vector<glm::uvec3>& triangles) {
    double x = 0;
    for (const glm::uvec3& t : triangles) x += kit[t.x].x + kit[t.y].x + kit[t.z].x;
    return triangles.empty() ? 0.0 : x / (3.0 * static_cast<double>(triangles.size()));
  };
  const bool left_first = centreX(material("M_ScleraLeft")) >= 0;
  Part face{"face", PartRole::kSkin, material("M_Face")};
  Part head{"head", PartRole::kSkin, material("M_BackHead")};
  Part eye_left{"eye_left", PartRole::kLeftEye, material(left_first ? "M_ScleraLeft" : "M_ScleraRight")};
  Part eye_right{"eye_right", PartRole::kRightEye, material(left_first ? "M_ScleraRight" : "M_ScleraLeft")};
  Part upper_teeth{"upper_teeth", PartRole::kUpperTeeth, {}},
      lower_teeth{"lower_teeth", PartRole::kLowerTeeth, {}};
  for (const glm::uvec3& t : material("M_Teeth"))
    (t.x < kLowerTeethBegin ? upper_teeth : lower_teeth).triangles.push_back(t);
  // Gums and tongue: a gum vertex lies near its tooth row.
  Part upper_gum{"upper_gum", PartRole::kOther, {}}, lower_gum{"lower_gum", PartRole::kOther, {}},
      tongue{"tongue", PartRole::kTongue, {}};
  {
    const auto rowVertices = [&](const Part& row) {
      std::vector<std::uint32_t> out;
      for (const glm::uvec3& t : row.triangles) out.insert(out.end(), {t.x, t.y, t.z});
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      return out;
    };
    const std::vector<std::uint32_t> rows[2] = {rowVertices(upper_teeth), rowVertices(lower_teeth)};
    std::map<std::uint32_t, int> part_of;  // 0 upper gum, 1 lower gum, 2 tongue
    const auto classify = [&](std::uint32_t v) {
      const auto [it, fresh] = part_of.emplace(v, 2);
      if (!fresh) return it->second;
      float nearest[2] = {std::numeric_limits<float>::max(), std::numeric_limits<float>::max()};
      for (int r = 0; r < 2; ++r) {
        for (std::uint32_t w : rows[r]) nearest[r] = std::min(nearest[r], glm::distance(kit[v], kit[w]));
      }
      const int row = nearest[0] <= nearest[1] ? 0 : 1;
      it->second = nearest[row] <= kGumReach ? row : 2;
      return it->second;
    };
    for (const glm::uvec3& t : material("M_GumsTongue")) {
      int votes[3] = {0, 0, 0};
      for (int k = 0; k < 3; ++k) ++votes[classify(t[k])];
      const int part = votes[0] >= 2 ? 0 : (votes[1] >= 2 ? 1 : 2);
      (part == 0 ? upper_gum : part == 1 ? lower_gum : tongue).triangles.push_back(t);
    }
  }
  Part lashes{"eyelashes", PartRole::kOther, material("M_EyeLashes")};

  // FDPs on the face and head as two meshes (see the header), then on the one skin.
  FaceModel split;
  split.name = "ict_head";
  split.source_vertex_count = kKitVertices;
  for (const Part* part : {&face, &head, &eye_left, &eye_right, &upper_teeth, &lower_teeth, &upper_gum,
                           &lower_gum, &tongue, &lashes})
    split.meshes.push_back(buildMesh(*part, kit));
  const FdpPlacement placed = placeFdps(split, readLandmarks(kit_dir / "vertex_indices.json"));

  Part skin{"skin", PartRole::kSkin, face.triangles};
  skin.triangles.insert(skin.triangles.end(), head.triangles.begin(), head.triangles.end());
  upper_gum.role = PartRole::kUpperTeeth;
  lower_gum.role = PartRole::kLowerTeeth;
  IctHead out;
  FaceModel& model = out.model;
  model.name = "ict_head";
  model.source_vertex_count = kKitVertices;
  for (const Part* part :
       {&skin, &eye_left, &eye_right, &upper_teeth, &lower_teeth, &upper_gum, &lower_gum, &tongue, &lashes})
    model.meshes.push_back(buildMesh(*part, kit));
  for (SubMesh& mesh : model.meshes) {
    if (mesh.role == PartRole::kLeftEye || mesh.role == PartRole::kRightEye) mesh.pivot = eyeCentre(mesh);
  }
  // Split mesh m -> model mesh: face and head are skin (0), the rest one on.
  const auto target = [](std::uint32_t m) { return m <= 1 ? 0u : m - 1; };
  std::vector<std::map<std::uint32_t, std::uint32_t>> local(model.meshes.size());
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    for (std::uint32_t v = 0; v < model.meshes[m].source_vertices.size(); ++v)
      local[m][model.meshes[m].source_vertices[v]] = v;
  }
  out.placement.rules = placed.rules;
  out.placement.missing = placed.missing;
  out.placement.warnings = placed.warnings;
  for (const FeaturePoint& p : placed.placed) {
    const std::uint32_t m = target(p.mesh);
    out.placement.placed.push_back({p.id, m, local[m].at(split.meshes[p.mesh].source_vertices[p.vertex])});
  }
  for (std::uint32_t m = 0; m < model.meshes.size(); ++m)
    out.placement.roles.push_back({m, model.meshes[m].role});
  model.feature_points = out.placement.placed;
  model.validateFeaturePoints(obj.string());

  // Colours, then ambient occlusion.
  const Fapu fapu = computeFapu(model);
  const Painter painter(model, fapu);
  for (SubMesh& mesh : model.meshes) {
    mesh.colors.assign(mesh.positions.size(), vec3(1.0f));
    switch (mesh.role) {
      case PartRole::kSkin:
        for (std::size_t v = 0; v < mesh.positions.size(); ++v)
          mesh.colors[v] = painter.skin(mesh.positions[v], mesh.normals[v], mesh.source_vertices[v]);
        break;
      case PartRole::kLeftEye:
      case PartRole::kRightEye:
        paintEye(mesh);
        break;
      case PartRole::kUpperTeeth:
      case PartRole::kLowerTeeth:
        std::fill(mesh.colors.begin(), mesh.colors.end(),
                  mesh.name.find("gum") != std::string::npos ? kGum : kTeeth);
        break;
      case PartRole::kTongue:
        std::fill(mesh.colors.begin(), mesh.colors.end(), kTongue);
        break;
      case PartRole::kOther:
        paintLashes(mesh, model);
        break;
    }
  }
  std::vector<vec3> all(kit.size());
  for (const SubMesh& mesh : model.meshes) {
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) all[mesh.source_vertices[v]] = mesh.positions[v];
  }
  std::vector<glm::uvec3> every, inner;
  for (const SubMesh& mesh : model.meshes) {
    for (const glm::uvec3& t : mesh.triangles) {
      const glm::uvec3 g(mesh.source_vertices[t.x], mesh.source_vertices[t.y], mesh.source_vertices[t.z]);
      every.push_back(g);
      if (!(mesh.role == PartRole::kSkin && g.x < kFaceEnd && g.y < kFaceEnd && g.z < kFaceEnd))
        inner.push_back(g);
    }
  }
  const OcclusionScene whole(all, every), open_mouth(all, inner);
  AmbientOcclusionOptions options;
  options.rays = kOcclusionRays;
  options.reach = kOcclusionReachEs * fapu.es * 1024;
  options.offset = 0.01f;
  for (SubMesh& mesh : model.meshes) {
    const bool mouth = mesh.role == PartRole::kUpperTeeth || mesh.role == PartRole::kLowerTeeth ||
                       mesh.role == PartRole::kTongue;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      const float access = (mouth ? open_mouth : whole)
                               .access(mesh.positions[v], mesh.normals[v], mesh.source_vertices[v], options);
      // The eye sockets fill the corners between lid and eyeball, where the kit's blend meshes
      // (left out) lay: half the occlusion, or the eyes would sit in dark rings.
      const std::uint32_t kit_vertex = mesh.source_vertices[v];
      const bool socket =
          mesh.role == PartRole::kSkin && kit_vertex >= kEyeSocketBegin && kit_vertex < kEyeSocketEnd;
      const vec3 c = mesh.colors[v] * (socket ? 0.5f + 0.5f * access : access);
      mesh.colors[v] = vec3(quantize(c.x), quantize(c.y), quantize(c.z));
    }
  }
  return out;
}

void writeHeadAsset(const IctHead& head, const std::filesystem::path& obj) {
  constexpr const char* kWriter = "face::offline::writeHeadAsset";
  std::ofstream out(obj, std::ios::binary);
  if (!out)
    throw RuntimeError(errorText(kWriter, "cannot write " + obj.string(), "a writable path", "an error"));
  out << "# mien's default head, made by `mien face make-default` (face/offline/ict_head.h) from the ICT\n"
         "# FaceKit's neutral mesh, (c) USC Institute for Creative Technologies, MIT licence: see\n"
         "# ICT-FaceKit-LICENSE beside this file. Millimetres, MPEG-4 axes (+y up, +z out of the face).\n"
         "# `v x y z r g b`: position and linear RGB albedo with baked ambient occlusion.\n";
  char buffer[32];
  const auto number = [&](float value) {
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value == 0.0f ? 0.0f : value,
                                      std::chars_format::fixed, 3);
    out << ' ' << std::string_view(buffer, static_cast<std::size_t>(result.ptr - buffer));
  };
  std::size_t base = 1;
  for (const SubMesh& mesh : head.model.meshes) {
    out << "o " << mesh.name << "\n";
    for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
      out << 'v';
      for (int k = 0; k < 3; ++k) number(mesh.positions[v][k]);
      for (int k = 0; k < 3; ++k) number(mesh.colors[v][k]);
      out << '\n';
    }
    for (const glm::uvec3& t : mesh.triangles)
      out << "f " << base + t.x << ' ' << base + t.y << ' ' << base + t.z << '\n';
    base += mesh.positions.size();
  }
  out.close();
  if (!out)
    throw RuntimeError(
        errorText(kWriter, "cannot write " + obj.string(), "a writable path", "a write error"));
  std::filesystem::path sidecar = obj;
  sidecar.replace_extension(".fdp.json");
  writeFdpSidecar(head.model, head.placement, sidecar);
}

}  // namespace mien::face::offline
