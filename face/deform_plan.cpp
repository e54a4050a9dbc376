#include "face/deform_plan.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

#include "face/fold_guard.h"

namespace mien::face {

const FeaturePoint* DeformPlan::find(FdpId id) const {
  const auto it = std::lower_bound(feature_points_.begin(), feature_points_.end(), id,
                                   [](const FeaturePoint& point, FdpId key) { return point.id < key; });
  return it != feature_points_.end() && it->id == id ? &*it : nullptr;
}

DeformPlan::DeformPlan(const FaceModel& model, const InfluenceTable& table)
    : feature_points_(model.feature_points),
      entries_(table.entries().begin(), table.entries().end()),
      rigid_(table.rigid()) {
  build(model, table, nullptr);
}

DeformPlan::DeformPlan(const FaceModel& model, const InfluenceTable& table, const SpringNetwork& springs)
    : feature_points_(model.feature_points),
      entries_(table.entries().begin(), table.entries().end()),
      rigid_(table.rigid()) {
  build(model, table, &springs);
}

void DeformPlan::build(const FaceModel& model, const InfluenceTable& table, const SpringNetwork* springs) {
  checkTableMatches(table, model, "face::FaceDeformer");
  fapu_ = modelFapu(model);

  addRestPose(model);
  std::vector<InfluenceRegion> regions(table.regions().begin(), table.regions().end());
  const bool sprung = springs && !springs->springs.empty();
  if (sprung) addSpringRegions(model, *springs, regions);
  const SlotMap slots = addSlots(model, regions);
  if (sprung) addSpringTerms(model, *springs, slots);
  addRegions(model, regions, slots);
  addDisplaceGroups();
  addVertexRegions();
  addChunkCuts();
  addLids(model);
  const std::size_t total = rest_positions_.size();
  std::uint32_t most_regions = 0;  // of one vertex
  for (std::size_t v = 0; v < total; ++v) {
    most_regions = std::max(most_regions, vertex_region_offsets_[v + 1] - vertex_region_offsets_[v]);
  }
  faults_per_thread_ = 3 * static_cast<std::size_t>(most_regions);
  if (normal_face_offsets_.empty()) normal_face_offsets_.push_back(0);
  if (rigid_.has_jaw) {
    if (const auto chin = model.fdpPosition({2, 1})) {
      const glm::vec2 arm(chin->y - rigid_.jaw_pivot.y, chin->z - rigid_.jaw_pivot.z);
      jaw_radius_ = glm::length(arm);
    }
  }
}

// Flat buffers, one slice per sub-mesh.
void DeformPlan::addRestPose(const FaceModel& model) {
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
}

// The springs' axes that their `to` has no region along: its largest region per sub-mesh, taken
// along that axis as well.
void DeformPlan::addSpringRegions(const FaceModel& model, const SpringNetwork& springs,
                                  std::vector<InfluenceRegion>& regions) const {
  const glm::mat3 frame = faceFrame(model);
  std::map<std::tuple<FdpId, int, std::uint32_t>, const InfluenceRegion*> have;
  for (const InfluenceRegion& region : regions) have[{region.fdp, region.axis, region.mesh}] = &region;
  std::vector<InfluenceRegion> added;
  for (const FdpSpring& spring : springs.springs) {
    const glm::vec3 gain = frame * spring.gain;
    for (std::uint32_t m = 0; m < model.meshes.size(); ++m) {
      const InfluenceRegion* largest = nullptr;
      for (int axis = 0; axis < 3; ++axis) {
        const auto it = have.find({spring.to, axis, m});
        if (it != have.end() && it->second &&
            (!largest || it->second->end - it->second->begin > largest->end - largest->begin))
          largest = it->second;
      }
      if (!largest) continue;
      for (int axis = 0; axis < 3; ++axis) {
        if (!(std::abs(gain[axis]) >= kMinSpringGain) || have.count({spring.to, axis, m})) continue;
        InfluenceRegion copy = *largest;
        copy.axis = static_cast<std::uint8_t>(axis);
        added.push_back(copy);
        have[{spring.to, axis, m}] = nullptr;  // taken; `largest` is looked up among the table's only
      }
    }
  }
  regions.insert(regions.end(), added.begin(), added.end());
  std::sort(regions.begin(), regions.end(), [](const InfluenceRegion& a, const InfluenceRegion& b) {
    return std::tie(a.fdp, a.axis, a.mesh) < std::tie(b.fdp, b.axis, b.mesh);
  });
}

void DeformPlan::addSpringTerms(const FaceModel& model, const SpringNetwork& springs, const SlotMap& slots) {
  const glm::mat3 frame = faceFrame(model);
  std::vector<char> fed(slot_count_, 0);
  for (const Term& term : terms_) fed[term.slot] = 1;
  for (const FdpSpring& spring : springs.springs) {
    const auto source = slots.find({spring.from, spring.axis});
    bool used = false;
    if (source != slots.end() && fed[source->second]) {
      const glm::vec3 gain = frame * spring.gain;
      for (int axis = 0; axis < 3; ++axis) {
        const auto target = slots.find({spring.to, axis});
        if (!(std::abs(gain[axis]) >= kMinSpringGain) || target == slots.end()) continue;
        spring_terms_.push_back({target->second, source->second, gain[axis]});
        used = true;
      }
    }
    springs_unused_ += !used;
  }
}

// One amount slot per (FDP, axis) that has regions; the FAP terms that feed it.
DeformPlan::SlotMap DeformPlan::addSlots(const FaceModel& model,
                                         const std::vector<InfluenceRegion>& regions) {
  SlotMap slots;
  for (const InfluenceRegion& region : regions) {
    slots.try_emplace({region.fdp, region.axis}, static_cast<std::uint32_t>(slots.size()));
  }
  slot_count_ = static_cast<std::uint32_t>(slots.size());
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
          if (it != slots.end() || !point || site.id == fdp || site.mesh != point->mesh ||
              site.vertex != point->vertex)
            continue;
          it = slots.find({site.id, fap.axis});
          if (it != slots.end()) shared_slots_.push_back(it->second);
        }
      }
      if (it != slots.end())
        terms_.push_back({static_cast<std::uint32_t>(fap.number - 1), it->second, scale});
    };
    if (fap.motion == Motion::kTranslate && fap.fdp.valid()) {
      add(fap.fdp, fapu_.of(fap.unit) * static_cast<float>(fap.sign));
    } else if (fap.motion == Motion::kCurl) {
      // Tongue roll: an angle; the sides rise by angle * half width (along y).
      for (FdpId side : {fap.fdp, fap.fdp2}) {
        const auto it = slots.find({side, 1});
        if (it != slots.end()) {
          terms_.push_back(
              {static_cast<std::uint32_t>(fap.number - 1), it->second, Fapu::kAngle * tongue_half_width_});
        }
      }
    }
  }

  std::sort(shared_slots_.begin(), shared_slots_.end());
  shared_slots_.erase(std::unique(shared_slots_.begin(), shared_slots_.end()), shared_slots_.end());
  return slots;
}

void DeformPlan::addRegions(const FaceModel& model, const std::vector<InfluenceRegion>& regions,
                            const SlotMap& slots) {
  // Regions grouped by mesh; per deformable mesh, the vertices they touch and the normals to redo.
  std::vector<std::vector<RegionRef>> by_mesh(meshes_.size());
  for (const InfluenceRegion& region : regions) {
    by_mesh[region.mesh].push_back(
        {slots.at({region.fdp, region.axis}), region.axis, region.begin, region.end, region.fdp});
  }
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    Mesh& mesh = meshes_[m];
    mesh.region_begin = static_cast<std::uint32_t>(regions_.size());
    regions_.insert(regions_.end(), by_mesh[m].begin(), by_mesh[m].end());
    mesh.region_end = static_cast<std::uint32_t>(regions_.size());
    mesh.deformable = mesh.region_end > mesh.region_begin;
    mesh.touched_begin = mesh.touched_end = static_cast<std::uint32_t>(touched_.size());
    mesh.normal_vertex_begin = mesh.normal_vertex_end = static_cast<std::uint32_t>(normal_vertices_.size());
    mesh.moving_tri_begin = mesh.moving_tri_end = static_cast<std::uint32_t>(moving_tris_.size());
    mesh.face_begin = static_cast<std::uint32_t>(rest_faces_.size());
    mesh.probe_begin = static_cast<std::uint32_t>(motion_probes_.size());
    for (const RegionRef& ref : by_mesh[m]) {
      const FeaturePoint* point = model.find(ref.fdp);
      if (!point || point->mesh != m) continue;
      const auto vertex = static_cast<std::uint32_t>(mesh.offset + point->vertex);
      const bool seen = std::any_of(motion_probes_.begin() + mesh.probe_begin, motion_probes_.end(),
                                    [&](const MotionProbe& p) { return p.vertex == vertex; });
      if (!seen) motion_probes_.push_back({vertex, ref.fdp});  // regions ascend by FDP: the lowest id
    }
    mesh.probe_end = static_cast<std::uint32_t>(motion_probes_.size());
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
    // The triangles around the affected vertices: the moving ones first (their faces are redone
    // per frame), then the still ones (faces fixed at rest). Each affected vertex sums its faces in
    // triangle order, a triangle once per corner it has there.
    const auto& rest = model.meshes[m].positions;
    std::vector<std::uint32_t> face_of(triangles.size(), 0);
    std::vector<glm::vec4> still_faces;
    std::uint32_t moving = 0;
    for (const glm::uvec3& t : triangles) moving += touched[t.x] || touched[t.y] || touched[t.z];
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      const glm::uvec3 t = triangles[i];
      if (!(affected[t.x] || affected[t.y] || affected[t.z])) continue;
      const glm::vec3 rest_normal = glm::cross(rest[t.y] - rest[t.x], rest[t.z] - rest[t.x]);
      if (touched[t.x] || touched[t.y] || touched[t.z]) {
        face_of[i] =
            mesh.face_begin + static_cast<std::uint32_t>(moving_tris_.size()) - mesh.moving_tri_begin;
        moving_tris_.push_back(
            {t.x, t.y, t.z, rest_normal, FoldGuard::foldLimit(rest[t.x], rest[t.y], rest[t.z])});
      } else {
        face_of[i] = mesh.face_begin + moving + static_cast<std::uint32_t>(still_faces.size());
        still_faces.emplace_back(rest_normal, 0.0f);
      }
    }
    mesh.moving_tri_end = static_cast<std::uint32_t>(moving_tris_.size());
    rest_faces_.resize(rest_faces_.size() + moving, glm::vec4(0));
    rest_faces_.insert(rest_faces_.end(), still_faces.begin(), still_faces.end());
    std::vector<std::uint32_t> vertex_slot(mesh.size, 0);  // affected vertex -> its normal_vertices_ entry
    for (std::uint32_t i = mesh.normal_vertex_begin; i < mesh.normal_vertex_end; ++i)
      vertex_slot[normal_vertices_[i]] = i;
    if (normal_face_offsets_.empty()) normal_face_offsets_.push_back(0);
    const std::size_t first = normal_face_offsets_.size() - 1;  // == mesh.normal_vertex_begin
    std::vector<std::uint32_t> count(mesh.normal_vertex_end - mesh.normal_vertex_begin, 0);
    const auto corners = [&](std::size_t i, auto&& each) {
      const glm::uvec3 t = triangles[i];
      for (const std::uint32_t v : {t.x, t.y, t.z}) {
        if (affected[v]) each(vertex_slot[v] - mesh.normal_vertex_begin);
      }
    };
    for (std::size_t i = 0; i < triangles.size(); ++i) corners(i, [&](std::uint32_t slot) { ++count[slot]; });
    for (const std::uint32_t c : count) normal_face_offsets_.push_back(normal_face_offsets_.back() + c);
    normal_faces_.resize(normal_face_offsets_.back());
    std::vector<std::uint32_t> fill(normal_face_offsets_.begin() + static_cast<std::ptrdiff_t>(first),
                                    normal_face_offsets_.end() - 1);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
      corners(i, [&](std::uint32_t slot) { normal_faces_[fill[slot]++] = face_of[i]; });
    }
  }
}

// A region joins the group of an earlier region of its FDP over the same entries that has no region
// along its axis yet, unless a region along that axis lies between them (the axis would then sum
// them in another order); else it starts a group.
void DeformPlan::addDisplaceGroups() {
  share_offsets_.assign(touched_.size() + 1, 0);
  for (Mesh& mesh : meshes_) {
    mesh.group_begin = static_cast<std::uint32_t>(displace_groups_.size());
    std::vector<std::uint32_t> first_regions;  // per group of this mesh
    std::vector<char> grouped(mesh.region_end - mesh.region_begin, 0);
    for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
      if (grouped[r - mesh.region_begin]) continue;
      DisplaceGroup group{.region = {kNoRegion, kNoRegion, kNoRegion}};
      group.region[regions_[r].axis] = r;
      for (std::uint32_t c = r + 1; c < mesh.region_end && regions_[c].fdp == regions_[r].fdp; ++c) {
        const RegionRef& candidate = regions_[c];
        if (grouped[c - mesh.region_begin] || group.region[candidate.axis] != kNoRegion ||
            candidate.begin != regions_[r].begin || candidate.end != regions_[r].end)
          continue;
        bool between = false;
        for (std::uint32_t k = r + 1; k < c; ++k) between = between || regions_[k].axis == candidate.axis;
        if (between) continue;
        group.region[candidate.axis] = c;
        grouped[c - mesh.region_begin] = 1;
      }
      displace_groups_.push_back(group);
      first_regions.push_back(r);
    }
    mesh.group_end = static_cast<std::uint32_t>(displace_groups_.size());
    if (mesh.touched_end == mesh.touched_begin) continue;
    // Each touched vertex's shares, its groups ascending (CSR over touched_).
    std::vector<std::uint32_t> touched_index(mesh.size, 0);
    for (std::uint32_t i = mesh.touched_begin; i < mesh.touched_end; ++i) touched_index[touched_[i]] = i;
    for (const std::uint32_t r : first_regions) {
      for (std::uint32_t e = regions_[r].begin; e < regions_[r].end; ++e)
        ++share_offsets_[touched_index[entries_[e].vertex] + 1];
    }
    for (std::uint32_t i = mesh.touched_begin; i < mesh.touched_end; ++i)
      share_offsets_[i + 1] += share_offsets_[i];
    shares_.resize(share_offsets_[mesh.touched_end]);
    std::vector<std::uint32_t> fill(share_offsets_.begin() + mesh.touched_begin,
                                    share_offsets_.begin() + mesh.touched_end);
    for (std::uint32_t g = 0; g < first_regions.size(); ++g) {
      const RegionRef& region = regions_[first_regions[g]];
      for (std::uint32_t e = region.begin; e < region.end; ++e) {
        const std::uint32_t i = touched_index[entries_[e].vertex];
        shares_[fill[i - mesh.touched_begin]++] = {mesh.group_begin + g, entries_[e].weight};
      }
    }
  }
}

void DeformPlan::addVertexRegions() {
  const std::size_t total = rest_positions_.size();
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
          vertex_regions_[fill[meshes_[m].offset + entries_[e].vertex]++] = {
              r, entries_[e].weight, regions_[r].slot, regions_[r].axis};
        }
      }
    }
  }
}

void DeformPlan::addChunkCuts() {
  const std::size_t total = rest_positions_.size();
  // Chunks (FaceDeformer::setThreads): a big mesh's touched vertices are cut where the work (each vertex's
  // entries, plus one for its reset) reaches c / kChunks of the whole; triangles and normal
  // vertices by count. Every mesh has chunks + 1 cuts in each table, small ones 1 chunk.
  region_cuts_.assign(regions_.size() * (kChunks + 1), 0);
  for (Mesh& mesh : meshes_) {
    mesh.chunks = mesh.deformable && mesh.size >= kSplitVertices ? kChunks : 1;
    mesh.cut_begin = static_cast<std::uint32_t>(vertex_cuts_.size());
    const auto work_of = [&](std::uint32_t i) -> std::uint64_t {
      const std::size_t v = mesh.offset + touched_[i];
      return 1u + vertex_region_offsets_[v + 1] - vertex_region_offsets_[v];
    };
    std::uint64_t total_work = 0, work = 0;
    for (std::uint32_t i = mesh.touched_begin; i < mesh.touched_end; ++i) total_work += work_of(i);
    std::uint32_t next = mesh.touched_begin;
    const auto share = [&](std::uint32_t begin, std::uint32_t end, std::uint32_t c) {
      return begin + static_cast<std::uint32_t>(static_cast<std::uint64_t>(end - begin) * c / mesh.chunks);
    };
    for (std::uint32_t c = 0; c <= mesh.chunks; ++c) {
      if (c == mesh.chunks) next = mesh.touched_end;
      while (next < mesh.touched_end && work * mesh.chunks < total_work * c) work += work_of(next++);
      touched_cuts_.push_back(next);
      vertex_cuts_.push_back(c == 0                    ? 0
                             : next < mesh.touched_end ? touched_[next]
                                                       : static_cast<std::uint32_t>(mesh.size));
      tri_cuts_.push_back(share(mesh.moving_tri_begin, mesh.moving_tri_end, c));
      normal_cuts_.push_back(share(mesh.normal_vertex_begin, mesh.normal_vertex_end, c));
    }
    for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
      const auto first = entries_.begin() + regions_[r].begin, last = entries_.begin() + regions_[r].end;
      for (std::uint32_t c = 0; c <= mesh.chunks; ++c) {
        const std::uint32_t cut = vertex_cuts_[mesh.cut_begin + c];
        region_cuts_[r * (kChunks + 1) + c] = static_cast<std::uint32_t>(
            std::partition_point(first, last, [&](const InfluenceEntry& e) { return e.vertex < cut; }) -
            entries_.begin());
      }
    }
  }
  {
    const auto flat = static_cast<std::uint32_t>(total);
    const std::uint32_t chunks = total >= kSplitVertices ? kChunks : 1;
    for (std::uint32_t c = 0; c <= chunks; ++c)
      head_cuts_.push_back(static_cast<std::uint32_t>(static_cast<std::uint64_t>(flat) * c / chunks));
  }
}

void DeformPlan::addLids(const FaceModel& model) {
  const std::size_t total = rest_positions_.size();
  // The lids and the eyeballs they slide on; per mesh, its lid vertices in one run (the left eye's,
  // then the right eye's: a vertex under both lids is pushed out of both, in that order).
  float radius[2] = {0, 0};
  bool eye_present[2] = {false, false};
  for (int eye = 0; eye < 2; ++eye) {
    const SubMesh* ball = model.part(eye == 0 ? PartRole::kLeftEye : PartRole::kRightEye);
    eye_present[eye] = (eye == 0 ? rigid_.has_left_eye : rigid_.has_right_eye) && ball;
    const glm::vec3 centre = eye == 0 ? rigid_.left_eye_centre : rigid_.right_eye_centre;
    if (eye_present[eye]) {
      for (const glm::vec3& p : ball->positions)
        radius[eye] = std::max(radius[eye], glm::distance(p, centre));
    }
  }
  std::vector<char> seen(total, 0);
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    meshes_[m].lid_begin = meshes_[m].lid_end = static_cast<std::uint32_t>(lid_vertices_.size());
    // The skin, and the parts riding on it (eyelashes: skin_attachment.h), but not the tongue.
    if (!meshes_[m].deformable || static_cast<std::int32_t>(m) == rigid_.tongue_mesh) continue;
    for (int eye = 0; eye < 2; ++eye) {
      if (!eye_present[eye]) continue;
      const glm::vec3 centre = eye == 0 ? rigid_.left_eye_centre : rigid_.right_eye_centre;
      std::fill_n(seen.begin() + static_cast<std::ptrdiff_t>(meshes_[m].offset), meshes_[m].size, 0);
      for (std::uint32_t r = meshes_[m].region_begin; r < meshes_[m].region_end; ++r) {
        const FdpId fdp = regions_[r].fdp;
        if (!(fdp.group == 3 && fdp.index >= 1 && fdp.index <= 4 && (fdp.index % 2 == 1) == (eye == 0)))
          continue;
        for (std::uint32_t e = regions_[r].begin; e < regions_[r].end; ++e) {
          const std::size_t flat = meshes_[m].offset + entries_[e].vertex;
          if (seen[flat]) continue;
          seen[flat] = 1;
          const float rest = glm::distance(rest_positions_[flat], centre);
          lid_vertices_.push_back({static_cast<std::uint32_t>(flat), static_cast<std::uint8_t>(eye),
                                   std::min(rest, 1.05f * radius[eye])});
        }
      }
    }
    meshes_[m].lid_end = static_cast<std::uint32_t>(lid_vertices_.size());
  }
  // Each mesh's lid vertices grouped by chunk (stable: a vertex under both lids keeps its order).
  for (const Mesh& mesh : meshes_) {
    const std::uint32_t* cuts = vertex_cuts_.data() + mesh.cut_begin;
    const auto chunk_of = [&](const LidVertex& lid) {
      return static_cast<std::uint32_t>(
          std::upper_bound(cuts + 1, cuts + mesh.chunks,
                           lid.vertex - static_cast<std::uint32_t>(mesh.offset)) -
          (cuts + 1));
    };
    const auto first = lid_vertices_.begin() + mesh.lid_begin, last = lid_vertices_.begin() + mesh.lid_end;
    std::stable_sort(first, last,
                     [&](const LidVertex& a, const LidVertex& b) { return chunk_of(a) < chunk_of(b); });
    for (std::uint32_t c = 0; c <= mesh.chunks; ++c) {
      lid_cuts_.push_back(static_cast<std::uint32_t>(
          std::partition_point(first, last, [&](const LidVertex& lid) { return chunk_of(lid) < c; }) -
          lid_vertices_.begin()));
    }
  }
  // Each lid vertex once among the lid sums, and per region the lid vertices it moves (the guard sums
  // each axis of a lid vertex in region order, as vertex_regions_ lists them).
  {
    std::vector<std::uint32_t> sum_of(total, std::numeric_limits<std::uint32_t>::max());
    for (const Mesh& mesh : meshes_) {
      for (std::uint32_t c = 0; c < mesh.chunks; ++c) {  // a chunk's sums are its vertices'
        lid_sum_cuts_.push_back(static_cast<std::uint32_t>(lid_sum_vertex_.size()));
        for (std::uint32_t l = lid_cuts_[mesh.cut_begin + c]; l < lid_cuts_[mesh.cut_begin + c + 1]; ++l) {
          const std::uint32_t v = lid_vertices_[l].vertex;
          if (sum_of[v] == std::numeric_limits<std::uint32_t>::max()) {
            sum_of[v] = static_cast<std::uint32_t>(lid_sum_vertex_.size());
            lid_sum_vertex_.push_back(v);
          }
          lid_sum_of_.push_back(sum_of[v]);
        }
      }
      lid_sum_cuts_.push_back(static_cast<std::uint32_t>(lid_sum_vertex_.size()));
    }
    lid_entry_cuts_.assign(regions_.size() * (kChunks + 1), 0);
    for (const Mesh& mesh : meshes_) {
      for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
        std::uint32_t* cuts = lid_entry_cuts_.data() + r * (kChunks + 1);
        const std::uint32_t* entry_cuts = region_cuts_.data() + r * (kChunks + 1);
        std::uint32_t c = 0;
        for (std::uint32_t e = regions_[r].begin; e < regions_[r].end; ++e) {
          for (; c <= mesh.chunks && entry_cuts[c] <= e; ++c)
            cuts[c] = static_cast<std::uint32_t>(lid_entries_.size());
          const std::uint32_t sum = sum_of[mesh.offset + entries_[e].vertex];
          if (sum != std::numeric_limits<std::uint32_t>::max())
            lid_entries_.push_back({sum, entries_[e].weight});
        }
        for (; c <= mesh.chunks; ++c) cuts[c] = static_cast<std::uint32_t>(lid_entries_.size());
      }
    }
  }
}

}  // namespace mien::face
