#include "face/deformer.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <map>

namespace mien::face {
namespace {

glm::mat3 rotationX(float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return glm::mat3(1, 0, 0, 0, c, s, 0, -s, c);  // columns
}
glm::mat3 rotationY(float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return glm::mat3(c, 0, -s, 0, 1, 0, s, 0, c);
}
glm::mat3 rotationZ(float angle) {
  const float c = std::cos(angle), s = std::sin(angle);
  return glm::mat3(c, s, 0, -s, c, 0, 0, 0, 1);
}

float finite(float value) { return std::isfinite(value) ? value : 0.0f; }

}  // namespace

bool DisplaceJob::validate() const {
  if (axis < 0 || axis > 2) return false;
  return entries.empty() || entries.back().vertex < positions.size();
}

bool DisplaceJob::run() const {
  if (!validate()) return false;
  float* base = &positions.data()->x + axis;
  for (const InfluenceEntry& entry : entries) base[3 * static_cast<std::size_t>(entry.vertex)] += entry.weight * amount;
  return true;
}

FaceDeformer::FaceDeformer(const FaceModel& model, const InfluenceTable& table)
    : model_(&model), entries_(table.entries().begin(), table.entries().end()), rigid_(table.rigid()) {
  checkTableMatches(table, model, "face::FaceDeformer");
  fapu_ = modelFapu(model);

  // Flat buffers, one slice per sub-mesh.
  std::size_t total = 0;
  for (const SubMesh& sub : model.meshes) {
    Mesh mesh;
    mesh.role = sub.role;
    mesh.offset = total;
    mesh.size = sub.positions.size();
    total += mesh.size;
    meshes_.push_back(mesh);
  }
  rest_positions_.reserve(total);
  rest_normals_.reserve(total);
  for (const SubMesh& sub : model.meshes) {
    rest_positions_.insert(rest_positions_.end(), sub.positions.begin(), sub.positions.end());
    if (sub.normals.size() == sub.positions.size()) {
      rest_normals_.insert(rest_normals_.end(), sub.normals.begin(), sub.normals.end());
    } else {
      const auto normals = computeNormals(sub.positions, sub.triangles);
      rest_normals_.insert(rest_normals_.end(), normals.begin(), normals.end());
    }
  }
  local_positions_ = rest_positions_;
  local_normals_ = rest_normals_;
  posed_positions_ = rest_positions_;
  posed_normals_ = rest_normals_;

  // One amount slot per (FDP, axis) that has regions; the FAP terms that feed it.
  std::map<std::pair<FdpId, int>, std::uint32_t> slots;
  for (const InfluenceRegion& region : table.regions()) {
    slots.try_emplace({region.fdp, region.axis}, static_cast<std::uint32_t>(slots.size()));
  }
  amounts_.assign(slots.size(), 0.0f);
  if (const auto a = model.fdpPosition({6, 3}), b = model.fdpPosition({6, 4}); a && b) {
    tongue_half_width_ = std::abs(a->x - b->x) * 0.5f;
  }
  for (const FapInfo& fap : fapTable()) {
    const auto add = [&](FdpId fdp, float scale) {
      auto it = slots.find({fdp, fap.axis});
      if (it == slots.end()) {
        // An FDP sharing its vertex with another (Song's 8.3 on 2.4's) moves that one's region.
        const FeaturePoint* point = model.find(fdp);
        for (const FeaturePoint& site : model.feature_points) {
          if (it != slots.end() || !point || site.id == fdp || site.mesh != point->mesh || site.vertex != point->vertex) continue;
          it = slots.find({site.id, fap.axis});
          if (it != slots.end()) shared_slots_.push_back(it->second);
        }
      }
      if (it != slots.end()) terms_.push_back({static_cast<std::uint32_t>(fap.number - 1), it->second, scale});
    };
    if (fap.motion == Motion::kTranslate && fap.fdp.valid()) {
      add(fap.fdp, fapu_.of(fap.unit) * static_cast<float>(fap.sign));
    } else if (fap.motion == Motion::kCurl) {
      // Tongue roll: an angle; the sides rise by angle * half width (along y).
      for (FdpId side : {fap.fdp, fap.fdp2}) {
        const auto it = slots.find({side, 1});
        if (it != slots.end()) {
          terms_.push_back({static_cast<std::uint32_t>(fap.number - 1), it->second, Fapu::kAngle * tongue_half_width_});
        }
      }
    }
  }

  std::sort(shared_slots_.begin(), shared_slots_.end());
  shared_slots_.erase(std::unique(shared_slots_.begin(), shared_slots_.end()), shared_slots_.end());
  movers_.assign(amounts_.size(), 0);

  // Regions grouped by mesh; per deformable mesh, the vertices they touch and the normals to redo.
  std::vector<std::vector<RegionRef>> by_mesh(meshes_.size());
  for (const InfluenceRegion& region : table.regions()) {
    by_mesh[region.mesh].push_back({slots.at({region.fdp, region.axis}), region.axis, region.begin, region.end, region.fdp});
  }
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    Mesh& mesh = meshes_[m];
    mesh.region_begin = static_cast<std::uint32_t>(regions_.size());
    regions_.insert(regions_.end(), by_mesh[m].begin(), by_mesh[m].end());
    mesh.region_end = static_cast<std::uint32_t>(regions_.size());
    mesh.deformable = mesh.region_end > mesh.region_begin;
    mesh.touched_begin = mesh.touched_end = static_cast<std::uint32_t>(touched_.size());
    mesh.normal_vertex_begin = mesh.normal_vertex_end = static_cast<std::uint32_t>(normal_vertices_.size());
    mesh.normal_tri_begin = mesh.normal_tri_end = static_cast<std::uint32_t>(normal_tris_.size());
    if (!mesh.deformable) continue;
    std::vector<char> touched(mesh.size, 0), affected(mesh.size, 0);
    for (const RegionRef& ref : by_mesh[m]) {
      for (std::uint32_t e = ref.begin; e < ref.end; ++e) touched[entries_[e].vertex] = 1;
    }
    for (std::uint32_t v = 0; v < mesh.size; ++v) {
      if (touched[v]) touched_.push_back(v);
    }
    mesh.touched_end = static_cast<std::uint32_t>(touched_.size());
    // A vertex's normal changes when one of its triangles has a moving corner.
    const auto& triangles = model.meshes[m].triangles;
    for (const glm::uvec3& t : triangles) {
      if (touched[t.x] || touched[t.y] || touched[t.z]) affected[t.x] = affected[t.y] = affected[t.z] = 1;
    }
    for (std::uint32_t v = 0; v < mesh.size; ++v) {
      if (affected[v]) normal_vertices_.push_back(v);
    }
    mesh.normal_vertex_end = static_cast<std::uint32_t>(normal_vertices_.size());
    const auto& rest = model.meshes[m].positions;
    for (const glm::uvec3& t : triangles) {
      const std::uint8_t write = static_cast<std::uint8_t>((affected[t.x] ? 1 : 0) | (affected[t.y] ? 2 : 0) |
                                                           (affected[t.z] ? 4 : 0));
      const bool moves = touched[t.x] || touched[t.y] || touched[t.z];
      if (write) {
        normal_tris_.push_back(
            {t.x, t.y, t.z, write, moves, glm::cross(rest[t.y] - rest[t.x], rest[t.z] - rest[t.x])});
      }
    }
    mesh.normal_tri_end = static_cast<std::uint32_t>(normal_tris_.size());
  }
  // The fold guard's tables: per vertex, the regions it is in (CSR over the flat vertex index).
  vertex_region_offsets_.assign(total + 1, 0);
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    for (std::uint32_t r = meshes_[m].region_begin; r < meshes_[m].region_end; ++r) {
      for (std::uint32_t e = regions_[r].begin; e < regions_[r].end; ++e) {
        ++vertex_region_offsets_[meshes_[m].offset + entries_[e].vertex + 1];
      }
    }
  }
  for (std::size_t v = 0; v < total; ++v) vertex_region_offsets_[v + 1] += vertex_region_offsets_[v];
  vertex_regions_.resize(vertex_region_offsets_.back());
  {
    std::vector<std::uint32_t> fill(vertex_region_offsets_.begin(), vertex_region_offsets_.end() - 1);
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
      for (std::uint32_t r = meshes_[m].region_begin; r < meshes_[m].region_end; ++r) {
        for (std::uint32_t e = regions_[r].begin; e < regions_[r].end; ++e) {
          vertex_regions_[fill[meshes_[m].offset + entries_[e].vertex]++] = {r, entries_[e].weight};
        }
      }
    }
  }
  // The lids and the eyeballs they slide on.
  for (int eye = 0; eye < 2; ++eye) {
    const bool has = eye == 0 ? rigid_.has_left_eye : rigid_.has_right_eye;
    const PartRole role = eye == 0 ? PartRole::kLeftEye : PartRole::kRightEye;
    const glm::vec3 centre = eye == 0 ? rigid_.left_eye_centre : rigid_.right_eye_centre;
    const SubMesh* ball = model.part(role);
    if (!has || !ball) continue;
    float radius = 0;
    for (const glm::vec3& p : ball->positions) radius = std::max(radius, glm::distance(p, centre));
    std::vector<char> seen(total, 0);
    for (std::size_t m = 0; m < meshes_.size(); ++m) {
      // The skin, and the parts riding on it (eyelashes: skin_attachment.h), but not the tongue.
      if (!meshes_[m].deformable || static_cast<std::int32_t>(m) == rigid_.tongue_mesh) continue;
      for (std::uint32_t r = meshes_[m].region_begin; r < meshes_[m].region_end; ++r) {
        const FdpId fdp = regions_[r].fdp;
        if (!(fdp.group == 3 && fdp.index >= 1 && fdp.index <= 4 && (fdp.index % 2 == 1) == (eye == 0))) continue;
        for (std::uint32_t e = regions_[r].begin; e < regions_[r].end; ++e) {
          const std::size_t flat = meshes_[m].offset + entries_[e].vertex;
          if (seen[flat]) continue;
          seen[flat] = 1;
          const float rest = glm::distance(rest_positions_[flat], centre);
          lid_vertices_.push_back({static_cast<std::uint32_t>(flat), static_cast<std::uint8_t>(eye),
                                   std::min(rest, 1.05f * radius)});
        }
      }
    }
  }
  region_scale_.assign(regions_.size(), 1.0f);
  next_scale_.assign(regions_.size(), 1.0f);
  fault_.assign(regions_.size(), 0.0f);
  fault_listed_.assign(regions_.size(), 0);
  fault_regions_.reserve(regions_.size());
  folded_.reserve(normal_tris_.size());
  if (rigid_.has_jaw) {
    if (const auto chin = model.fdpPosition({2, 1})) {
      const glm::vec2 arm(chin->y - rigid_.jaw_pivot.y, chin->z - rigid_.jaw_pivot.z);
      jaw_radius_ = glm::length(arm);
    }
  }
}

void FaceDeformer::poseRigid(const Mesh& mesh, const glm::mat3& rotation, const glm::vec3& centre,
                             const glm::vec3& shift) {
  if (rotation == glm::mat3(1.0f) && shift == glm::vec3(0.0f)) {  // at rest: exact, not c + (p - c)
    std::memcpy(local_positions_.data() + mesh.offset, rest_positions_.data() + mesh.offset, mesh.size * sizeof(glm::vec3));
    std::memcpy(local_normals_.data() + mesh.offset, rest_normals_.data() + mesh.offset, mesh.size * sizeof(glm::vec3));
    return;
  }
  for (std::size_t i = mesh.offset; i < mesh.offset + mesh.size; ++i) {
    local_positions_[i] = centre + rotation * (rest_positions_[i] - centre) + shift;
    local_normals_[i] = rotation * rest_normals_[i];
  }
}

std::uint32_t FaceDeformer::recomputeNormals(const Mesh& mesh) {
  glm::vec3* p = local_positions_.data() + mesh.offset;
  glm::vec3* n = local_normals_.data() + mesh.offset;
  folded_.clear();
  for (std::uint32_t i = mesh.normal_vertex_begin; i < mesh.normal_vertex_end; ++i) n[normal_vertices_[i]] = glm::vec3(0);
  for (std::uint32_t i = mesh.normal_tri_begin; i < mesh.normal_tri_end; ++i) {
    const NormalTri& t = normal_tris_[i];
    const glm::vec3 face = glm::cross(p[t.b] - p[t.a], p[t.c] - p[t.a]);
    const float rest_area2 = glm::dot(t.rest_normal, t.rest_normal);
    if (t.moves && rest_area2 > 0 && glm::dot(face, t.rest_normal) < kFoldLimit * rest_area2) folded_.push_back(i);
    if (t.write & 1) n[t.a] += face;
    if (t.write & 2) n[t.b] += face;
    if (t.write & 4) n[t.c] += face;
  }
  for (std::uint32_t i = mesh.normal_vertex_begin; i < mesh.normal_vertex_end; ++i) {
    glm::vec3& normal = n[normal_vertices_[i]];
    const float length = glm::length(normal);
    normal = length > 0 ? normal / length : glm::vec3(0, 0, 1);
  }
  return static_cast<std::uint32_t>(folded_.size());
}

void FaceDeformer::displace(const Mesh& mesh, bool from_rest_copy) {
  const std::span<glm::vec3> local(local_positions_.data() + mesh.offset, mesh.size);
  if (from_rest_copy) {
    std::memcpy(local.data(), rest_positions_.data() + mesh.offset, mesh.size * sizeof(glm::vec3));
  } else {
    for (std::uint32_t i = mesh.touched_begin; i < mesh.touched_end; ++i) {
      const std::uint32_t v = touched_[i];
      local[v] = rest_positions_[mesh.offset + v];
    }
  }
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
    const RegionRef& ref = regions_[r];
    const float amount = amounts_[ref.slot] * region_scale_[r];
    if (amount == 0.0f) continue;
    DisplaceJob{.entries = std::span(entries_).subspan(ref.begin, ref.end - ref.begin),
                .axis = ref.axis,
                .amount = amount,
                .positions = local}
        .run();
  }
  pushLidsOut(mesh);
}

// For a folded triangle with current dot q = n·n0 (normalized by |n0|^2), region r's share of the
// motion changes q at the rate g_r = d q / d s_r (s_r its scale): moving corner k by e_axis changes
// n = (b - a) x (c - a) by e x (c - a) at b, (b - a) x e at c and minus their sum at a. Scaling the
// regions with g_r < 0 by alpha gives q + (alpha - 1) * sum(s_r g_r) = kFoldTarget.
bool FaceDeformer::limitFolds(const Mesh& mesh, bool last_round) {
  const glm::vec3* p = local_positions_.data() + mesh.offset;
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) next_scale_[r] = region_scale_[r];
  for (std::uint32_t i : folded_) {
    const NormalTri& t = normal_tris_[i];
    const glm::vec3 e1 = p[t.b] - p[t.a], e2 = p[t.c] - p[t.a];
    const float rest_area2 = glm::dot(t.rest_normal, t.rest_normal);
    const float q = glm::dot(glm::cross(e1, e2), t.rest_normal) / rest_area2;
    fault_regions_.clear();
    const std::uint32_t corners[3] = {t.a, t.b, t.c};
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = mesh.offset + corners[k];
      for (std::uint32_t j = vertex_region_offsets_[v]; j < vertex_region_offsets_[v + 1]; ++j) {
        const VertexRegion& vr = vertex_regions_[j];
        glm::vec3 axis(0.0f);
        axis[regions_[vr.region].axis] = 1.0f;
        // d(n)/d(corner k moving along axis), dotted with n0, per unit displacement.
        const glm::vec3 at_b = glm::cross(axis, e2), at_c = glm::cross(e1, axis);
        const glm::vec3 rate = k == 0 ? -(at_b + at_c) : k == 1 ? at_b : at_c;
        const float g = glm::dot(rate, t.rest_normal) / rest_area2 * vr.weight * amounts_[regions_[vr.region].slot] *
                        region_scale_[vr.region];
        if (!fault_listed_[vr.region]) {
          fault_listed_[vr.region] = 1;
          fault_regions_.push_back(vr.region);
        }
        fault_[vr.region] += g;
      }
    }
    float pushing = 0;  // sum of s_r g_r over the regions that lower q (negative)
    for (std::uint32_t r : fault_regions_) pushing += std::min(fault_[r], 0.0f);
    // Cross-axis terms and the lids' push off the eyeballs can fold a triangle that no single
    // region pushes: halve all its regions then, but only once it has turned over (q <= 0).
    if (!(pushing < 0) && q > 0) {
      for (std::uint32_t r : fault_regions_) fault_[r] = 0.0f, fault_listed_[r] = 0;
      continue;
    }
    const bool linear = pushing < 0 && !last_round;
    const float alpha = linear ? std::clamp(1.0f - (kFoldTarget - q) / -pushing, 0.0f, 0.9f) : last_round ? 0.0f : 0.5f;
    for (std::uint32_t r : fault_regions_) {
      if (!linear || fault_[r] < 0) next_scale_[r] = std::min(next_scale_[r], region_scale_[r] * alpha);
      fault_[r] = 0.0f;
      fault_listed_[r] = 0;
    }
  }
  // Only the regions whose scale changed move again, by the difference (displacement is linear).
  const std::span<glm::vec3> local(local_positions_.data() + mesh.offset, mesh.size);
  bool changed = false;
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
    if (next_scale_[r] == region_scale_[r]) continue;
    changed = true;
    const RegionRef& ref = regions_[r];
    DisplaceJob{.entries = std::span(entries_).subspan(ref.begin, ref.end - ref.begin),
                .axis = ref.axis,
                .amount = amounts_[ref.slot] * (next_scale_[r] - region_scale_[r]),
                .positions = local}
        .run();
    region_scale_[r] = next_scale_[r];
  }
  // The lid vertices were pushed out of the eyeballs (not linear): recomputed from rest.
  for (const LidVertex& lid : lid_vertices_) {
    if (lid.vertex < mesh.offset || lid.vertex >= mesh.offset + mesh.size) continue;
    glm::vec3 lid_position = rest_positions_[lid.vertex];
    for (std::uint32_t j = vertex_region_offsets_[lid.vertex]; j < vertex_region_offsets_[lid.vertex + 1]; ++j) {
      const VertexRegion& vr = vertex_regions_[j];
      const RegionRef& ref = regions_[vr.region];
      lid_position[ref.axis] += vr.weight * amounts_[ref.slot] * region_scale_[vr.region];
    }
    local_positions_[lid.vertex] = lid_position;
  }
  pushLidsOut(mesh);
  return changed;
}

void FaceDeformer::pushLidsOut(const Mesh& mesh) {
  for (const LidVertex& lid : lid_vertices_) {
    if (lid.vertex < mesh.offset || lid.vertex >= mesh.offset + mesh.size) continue;
    const glm::vec3 centre = lid.eye == 0 ? rigid_.left_eye_centre : rigid_.right_eye_centre;
    glm::vec3& p = local_positions_[lid.vertex];
    const float distance = glm::distance(p, centre);
    if (distance < lid.min_distance && distance > 0) p = centre + (p - centre) * (lid.min_distance / distance);
  }
}

void FaceDeformer::apply(const FapValues& faps) {
  const auto fap = [&](int number) { return finite(faps[static_cast<std::size_t>(number - 1)]); };
  std::fill(amounts_.begin(), amounts_.end(), 0.0f);
  for (const Term& term : terms_) amounts_[term.slot] += finite(faps[term.fap_index]) * term.scale;
  // FDPs on one vertex are one point: it moves by the mean of the FAPs that move it (0 = not moving).
  if (!shared_slots_.empty()) {
    for (std::uint32_t slot : shared_slots_) movers_[slot] = 0;
    for (const Term& term : terms_) movers_[term.slot] += finite(faps[term.fap_index]) != 0.0f;
    for (std::uint32_t slot : shared_slots_) amounts_[slot] /= static_cast<float>(std::max<std::uint8_t>(movers_[slot], 1));
  }
  guard_ = {};

  // Jaw: FAP 3 opens (a turn about x through the pivot), 14 thrusts (+z), 15 shifts (x, sign -1).
  glm::mat3 jaw_rotation(1.0f);
  glm::vec3 jaw_shift(0.0f);
  if (rigid_.has_jaw) {
    const FapInfo& open = fapInfo(3);
    const float drop = std::max(0.0f, fap(3)) * fapu_.of(open.unit);
    if (jaw_radius_ > 0) jaw_rotation = rotationX(drop / jaw_radius_);
    jaw_shift = glm::vec3(fap(15) * fapu_.of(FapUnit::kMw) * static_cast<float>(fapInfo(15).sign), 0.0f,
                          fap(14) * fapu_.of(FapUnit::kMns) * static_cast<float>(fapInfo(14).sign));
  }

  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    Mesh& mesh = meshes_[m];
    const bool tongue = static_cast<std::int32_t>(m) == rigid_.tongue_mesh;
    if (mesh.deformable) {
      if (tongue) {
        std::memcpy(local_normals_.data() + mesh.offset, rest_normals_.data() + mesh.offset,
                    mesh.size * sizeof(glm::vec3));
      }
      bool moved = false;
      for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
        region_scale_[r] = 1.0f;
        moved = moved || amounts_[regions_[r].slot] != 0.0f;
      }
      displace(mesh, tongue);
      if (moved || mesh.moved_last_frame || tongue) {
        // Parts riding on the skin copy its weights: guarding them apart would tear them off it.
        const bool guarded = fold_guard_ && (mesh.role == PartRole::kSkin || tongue);
        for (int round = 0; moved && recomputeNormals(mesh) > 0 && guarded && round <= kFoldRounds; ++round) {
          if (!limitFolds(mesh, round == kFoldRounds)) break;  // only near-folds that have not turned
          guard_.rounds = round + 1;
        }
        if (!moved) recomputeNormals(mesh);
        if (guard_.rounds > 0) {
          for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
            if (region_scale_[r] < 1.0f) {
              ++guard_.limited_regions;
              guard_.smallest_scale = std::min(guard_.smallest_scale, region_scale_[r]);
            }
          }
        }
      }
      mesh.moved_last_frame = moved;
      if (tongue && rigid_.has_jaw && (jaw_rotation != glm::mat3(1.0f) || jaw_shift != glm::vec3(0.0f))) {
        for (std::size_t i = mesh.offset; i < mesh.offset + mesh.size; ++i) {
          local_positions_[i] = rigid_.jaw_pivot + jaw_rotation * (local_positions_[i] - rigid_.jaw_pivot) + jaw_shift;
          local_normals_[i] = jaw_rotation * local_normals_[i];
        }
      }
      continue;
    }
    switch (mesh.role) {
      case PartRole::kLowerTeeth:
      case PartRole::kTongue:  // a tongue without regions still follows the jaw
        if (rigid_.has_jaw) poseRigid(mesh, jaw_rotation, rigid_.jaw_pivot, jaw_shift);
        break;
      case PartRole::kLeftEye:
      case PartRole::kRightEye: {
        const bool left = mesh.role == PartRole::kLeftEye;
        if (!(left ? rigid_.has_left_eye : rigid_.has_right_eye)) break;
        const float yaw = fap(left ? 23 : 24) * Fapu::kAngle, pitch = fap(left ? 25 : 26) * Fapu::kAngle;
        const float thrust = fap(left ? 27 : 28) * fapu_.of(FapUnit::kEs);
        poseRigid(mesh, rotationY(yaw) * rotationX(pitch), left ? rigid_.left_eye_centre : rigid_.right_eye_centre,
                  glm::vec3(0, 0, thrust));
        break;
      }
      default: break;  // upper teeth, other, skin without regions: the head carries them
    }
  }

  // The head turns last, about the neck pivot.
  const float pitch = fap(48) * Fapu::kAngle, yaw = fap(49) * Fapu::kAngle, roll = fap(50) * Fapu::kAngle;
  head_turned_ = pitch != 0 || yaw != 0 || roll != 0;
  if (head_turned_) {
    const glm::mat3 rotation = rotationY(yaw) * rotationX(pitch) * rotationZ(roll);
    const glm::vec3 pivot = rigid_.neck_pivot;
    for (std::size_t i = 0; i < local_positions_.size(); ++i) {
      posed_positions_[i] = pivot + rotation * (local_positions_[i] - pivot);
      posed_normals_[i] = rotation * local_normals_[i];
    }
  }
}

std::span<const glm::vec3> FaceDeformer::positions(std::size_t mesh) const {
  const Mesh& m = meshes_[mesh];
  return std::span(head_turned_ ? posed_positions_ : local_positions_).subspan(m.offset, m.size);
}

std::span<const glm::vec3> FaceDeformer::normals(std::size_t mesh) const {
  const Mesh& m = meshes_[mesh];
  return std::span(head_turned_ ? posed_normals_ : local_normals_).subspan(m.offset, m.size);
}

glm::vec3 FaceDeformer::featurePoint(FdpId id) const {
  const FeaturePoint* point = model_->find(id);
  assert(point && "face::FaceDeformer::featurePoint(): the model lacks this feature point");
  return positions(point->mesh)[point->vertex];
}

}  // namespace mien::face
