#include "face/deformer.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <string>
#include <utility>

#include "config/error.h"
#include "face/deform_kernels.h"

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

float finite(float value) {
  return std::isfinite(value) ? value : 0.0f;
}

}  // namespace

FaceDeformer::FaceDeformer(const FaceModel& model, const InfluenceTable& table)
    : FaceDeformer(std::make_shared<const DeformPlan>(model, table)) {}

FaceDeformer::FaceDeformer(const FaceModel& model, const InfluenceTable& table, const SpringNetwork& springs)
    : FaceDeformer(std::make_shared<const DeformPlan>(model, table, springs)) {}

FaceDeformer::FaceDeformer(std::shared_ptr<const DeformPlan> plan) : plan_(std::move(plan)) {
  assert(plan_ && "face::FaceDeformer(): the plan is null");
  const DeformPlan& p = *plan_;
  const std::size_t regions = p.regions_.size();
  amounts_.assign(p.slot_count_, 0.0f);
  driven_.assign(p.slot_count_, 0.0f);
  movers_.assign(p.slot_count_, 0);
  moved_last_frame_.assign(p.meshes_.size(), 0);
  faces_ = p.rest_faces_;
  local_positions_ = p.rest_positions_;
  local_positions_.emplace_back(0.0f);  // padding: the face kernel reads 16 bytes per vertex
  local_normals_ = p.rest_normals_;
  local_normals_.emplace_back(0.0f);  // padding: the head turn reads 16 bytes per vertex
  posed_positions_ = p.rest_positions_;
  posed_normals_ = p.rest_normals_;
  group_amounts_.assign(p.displace_groups_.size(), glm::vec4(-0.0f));
  region_scale_.assign(regions, 1.0f);
  lid_sums_.assign(p.lid_sum_vertex_.size(), glm::vec3(0));
  folded_.assign(p.moving_tris_.size(), 0);
  fold_state_.assign(p.moving_tris_.size(), 0);
  vertex_dirty_.assign(p.vertexCount(), 0);
  faults_.resize(2 * p.faults_per_thread_);
  next_scale_.assign(regions, 1.0f);
  next_scale_second_.assign(regions, 1.0f);
  region_step_.assign(regions, 0.0f);
  region_stepped_.assign(regions, 0);
  chunk_found_.assign(kChunks, 0);
}

FaceDeformer::~FaceDeformer() = default;
FaceDeformer::FaceDeformer(FaceDeformer&&) noexcept = default;
FaceDeformer& FaceDeformer::operator=(FaceDeformer&&) noexcept = default;

void FaceDeformer::setThreads(int count) {
  if (count != 1 && count != 2) {
    throw InputError(
        errorText("face::FaceDeformer::setThreads", "thread count", "1 or 2", std::to_string(count)));
  }
  runner_.setThreads(count);
}

void FaceDeformer::run(Pass pass, const Mesh* mesh) {
  job_pass_ = pass;
  job_mesh_ = mesh;
  job_chunks_ = mesh ? mesh->chunks : static_cast<std::uint32_t>(plan_->head_cuts_.size() - 1);
  if (runner_.threads() == 1 || job_chunks_ == 1) {
    for (std::uint32_t chunk = 0; chunk < job_chunks_; ++chunk) runChunk(chunk, 0);
    return;
  }
  runner_.run(job_chunks_, &FaceDeformer::runChunkOf, this);
}

void FaceDeformer::runChunkOf(void* deformer, std::uint32_t chunk, int thread) {
  static_cast<FaceDeformer*>(deformer)->runChunk(chunk, thread);
}

void FaceDeformer::runChunk(std::uint32_t chunk, int thread) {
  switch (job_pass_) {
    case Pass::kDisplace:
      displaceChunk(*job_mesh_, chunk);
      break;
    case Pass::kFaces:
      if (job_test_) {
        job_incremental_ ? updateFacesOf<true, true>(*job_mesh_, chunk)
                         : updateFacesOf<true, false>(*job_mesh_, chunk);
      } else {
        job_incremental_ ? updateFacesOf<false, true>(*job_mesh_, chunk)
                         : updateFacesOf<false, false>(*job_mesh_, chunk);
      }
      break;
    case Pass::kFoldRates:
      foldRates(*job_mesh_, chunk, thread);
      break;
    case Pass::kRedisplace:
      redisplace(*job_mesh_, chunk);
      break;
    case Pass::kNormals:
      recomputeNormals(*job_mesh_, chunk);
      break;
    case Pass::kHeadTurn:
      headTurn(chunk);
      break;
  }
}

void FaceDeformer::poseRigid(const Mesh& mesh, const glm::mat3& rotation, const glm::vec3& centre,
                             const glm::vec3& shift) {
  const DeformPlan& plan = *plan_;
  if (rotation == glm::mat3(1.0f) && shift == glm::vec3(0.0f)) {  // at rest: exact, not c + (p - c)
    std::memcpy(local_positions_.data() + mesh.offset, plan.rest_positions_.data() + mesh.offset,
                mesh.size * sizeof(glm::vec3));
    std::memcpy(local_normals_.data() + mesh.offset, plan.rest_normals_.data() + mesh.offset,
                mesh.size * sizeof(glm::vec3));
    return;
  }
  for (std::size_t i = mesh.offset; i < mesh.offset + mesh.size; ++i) {
    local_positions_[i] = centre + rotation * (plan.rest_positions_[i] - centre) + shift;
    local_normals_[i] = rotation * plan.rest_normals_[i];
  }
}

std::uint32_t FaceDeformer::updateFaces(const Mesh& mesh, bool test, bool incremental) {
  const DeformPlan& plan = *plan_;
  job_test_ = test;
  job_incremental_ = incremental;
  run(Pass::kFaces, &mesh);
  // Each chunk listed its folds from its first triangle on: close the gaps, in triangle order.
  std::uint32_t found = 0;
  for (std::uint32_t c = 0; c < mesh.chunks; ++c) {
    const std::uint32_t from = plan.tri_cuts_[mesh.cut_begin + c] - mesh.moving_tri_begin;
    if (chunk_found_[c] > 0 && from != found) {
      std::memmove(folded_.data() + found, folded_.data() + from, chunk_found_[c] * sizeof(std::uint32_t));
    }
    found += chunk_found_[c];
  }
  if (incremental) std::memset(vertex_dirty_.data() + mesh.offset, 0, mesh.size);
  folded_count_ = test ? found : 0;
  return folded_count_;
}

template <bool kTest, bool kIncremental>
void FaceDeformer::updateFacesOf(const Mesh& mesh, std::uint32_t chunk) {
  const DeformPlan& plan = *plan_;
  const std::uint32_t first = mesh.moving_tri_begin;
  const std::uint32_t begin = plan.tri_cuts_[mesh.cut_begin + chunk] - first,
                      end = plan.tri_cuts_[mesh.cut_begin + chunk + 1] - first;
  // Each chunk lists its folds from its first triangle on.
  chunk_found_[chunk] = kernels::updateFaces<kTest, kIncremental>(
      local_positions_.data() + mesh.offset, vertex_dirty_.data() + mesh.offset,
      plan.moving_tris_.data() + first, begin, end, faces_.data() + mesh.face_begin,
      fold_state_.data() + first, first, folded_.data() + begin);
}

void FaceDeformer::recomputeNormals(const Mesh& mesh, std::uint32_t chunk) {
  const DeformPlan& plan = *plan_;
  kernels::sumNormals(faces_.data(), plan.normal_face_offsets_.data(), plan.normal_faces_.data(),
                      plan.normal_vertices_.data(), plan.normal_cuts_[mesh.cut_begin + chunk],
                      plan.normal_cuts_[mesh.cut_begin + chunk + 1], local_normals_.data() + mesh.offset);
}

void FaceDeformer::displace(const Mesh& mesh, bool from_rest_copy) {
  const DeformPlan& plan = *plan_;
  // Each group's 3-D displacement; -0 on the axes it leaves alone (kernels::displaceVertices).
  for (std::uint32_t g = mesh.group_begin; g < mesh.group_end; ++g) {
    glm::vec4 amount(-0.0f);
    for (int axis = 0; axis < 3; ++axis) {
      const std::uint32_t r = plan.displace_groups_[g].region[axis];
      if (r == DeformPlan::kNoRegion) continue;
      const float value = amounts_[plan.regions_[r].slot] * region_scale_[r];
      if (value != 0.0f) amount[axis] = value;
    }
    group_amounts_[g] = amount;
  }
  job_from_rest_copy_ = from_rest_copy;
  run(Pass::kDisplace, &mesh);
}

void FaceDeformer::displaceChunk(const Mesh& mesh, std::uint32_t chunk) {
  const DeformPlan& plan = *plan_;
  glm::vec3* local = local_positions_.data() + mesh.offset;
  const std::uint32_t cut = mesh.cut_begin + chunk;
  // The tongue starts from rest (the jaw turned all of it last frame); the touched vertices are
  // written whole from rest below.
  if (job_from_rest_copy_) {
    std::memcpy(local + plan.vertex_cuts_[cut],
                plan.rest_positions_.data() + mesh.offset + plan.vertex_cuts_[cut],
                (plan.vertex_cuts_[cut + 1] - plan.vertex_cuts_[cut]) * sizeof(glm::vec3));
  }
  kernels::displaceVertices(plan.rest_positions_.data() + mesh.offset, plan.touched_.data(),
                            plan.share_offsets_.data(), plan.shares_.data(), group_amounts_.data(),
                            plan.touched_cuts_[cut], plan.touched_cuts_[cut + 1], local);
  pushLidsOut(mesh, chunk, false);  // the chunk's vertices are final: it owns all their shares
}

void FaceDeformer::headTurn(std::uint32_t chunk) {
  const DeformPlan& plan = *plan_;
  kernels::turnAboutPivot(head_rotation_, plan.rigid_.neck_pivot, local_positions_.data(),
                          local_normals_.data(), plan.head_cuts_[chunk], plan.head_cuts_[chunk + 1],
                          posed_positions_.data(), posed_normals_.data());
}

void FaceDeformer::pushLidsOut(const Mesh& mesh, std::uint32_t chunk, bool only_dirty) {
  const DeformPlan& plan = *plan_;
  for (std::uint32_t l = plan.lid_cuts_[mesh.cut_begin + chunk];
       l < plan.lid_cuts_[mesh.cut_begin + chunk + 1]; ++l) {
    const LidVertex& lid = plan.lid_vertices_[l];
    if (only_dirty && !vertex_dirty_[lid.vertex]) continue;
    const glm::vec3 centre = lid.eye == 0 ? plan.rigid_.left_eye_centre : plan.rigid_.right_eye_centre;
    glm::vec3& p = local_positions_[lid.vertex];
    const float distance = glm::distance(p, centre);
    if (distance < lid.min_distance && distance > 0)
      p = centre + (p - centre) * (lid.min_distance / distance);
  }
}

bool FaceDeformer::apply(const FapValues& faps) {
  const DeformPlan& plan = *plan_;
  non_finite_faps_ = 0;
  for (std::size_t k = 2; k < faps.size(); ++k) non_finite_faps_ += !std::isfinite(faps[k]);
  const auto fap = [&](int number) { return finite(faps[static_cast<std::size_t>(number - 1)]); };
  std::fill(amounts_.begin(), amounts_.end(), 0.0f);
  for (const Term& term : plan.terms_) amounts_[term.slot] += finite(faps[term.fap_index]) * term.scale;
  // FDPs on one vertex are one point: it moves by the mean of the FAPs that move it (0 = not moving).
  if (!plan.shared_slots_.empty()) {
    for (std::uint32_t slot : plan.shared_slots_) movers_[slot] = 0;
    for (const Term& term : plan.terms_) movers_[term.slot] += finite(faps[term.fap_index]) != 0.0f;
    for (std::uint32_t slot : plan.shared_slots_)
      amounts_[slot] /= static_cast<float>(std::max<std::uint8_t>(movers_[slot], 1));
  }
  // Springs: d = u + G u, G read from the FAP-driven amounts only.
  if (!plan.spring_terms_.empty()) {
    std::copy(amounts_.begin(), amounts_.end(), driven_.begin());
    for (const DeformPlan::SpringTerm& term : plan.spring_terms_)
      amounts_[term.target] += term.gain * driven_[term.source];
  }
  guard_ = {};
  motion_kept_ = {};
  motion_delivered_ = 0;

  // Jaw: FAP 3 opens (a turn about x through the pivot), 14 thrusts (+z), 15 shifts (x, sign -1).
  glm::mat3 jaw_rotation(1.0f);
  glm::vec3 jaw_shift(0.0f);
  if (plan.rigid_.has_jaw) {
    const FapInfo& open = fapInfo(3);
    const float drop = std::max(0.0f, fap(3)) * plan.fapu_.of(open.unit);
    if (plan.jaw_radius_ > 0) jaw_rotation = rotationX(drop / plan.jaw_radius_);
    jaw_shift = glm::vec3(fap(15) * plan.fapu_.of(FapUnit::kMw) * static_cast<float>(fapInfo(15).sign), 0.0f,
                          fap(14) * plan.fapu_.of(FapUnit::kMns) * static_cast<float>(fapInfo(14).sign));
  }

  for (std::size_t m = 0; m < plan.meshes_.size(); ++m) {
    const Mesh& mesh = plan.meshes_[m];
    const bool tongue = static_cast<std::int32_t>(m) == plan.rigid_.tongue_mesh;
    if (mesh.deformable) {
      if (tongue) {
        std::memcpy(local_normals_.data() + mesh.offset, plan.rest_normals_.data() + mesh.offset,
                    mesh.size * sizeof(glm::vec3));
      }
      bool moved = false;
      for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
        region_scale_[r] = 1.0f;
        moved = moved || amounts_[plan.regions_[r].slot] != 0.0f;
      }
      displace(mesh, tongue);
      if (moved || moved_last_frame_[m] || tongue) {
        // Parts riding on the skin copy its weights: guarding them apart would tear them off it.
        const bool guarded = fold_guard_ && (mesh.role == PartRole::kSkin || tongue);
        if (moved && guarded) {
          // After round 0, only the triangles around what the last round moved are tested again.
          bool faces_current = false;
          for (int round = 0; round <= kFoldRounds; ++round) {
            faces_current = true;
            if (updateFaces(mesh, true, round > 0) == 0) break;
            if (!limitFolds(mesh, round == kFoldRounds)) break;  // only near-folds that have not turned
            faces_current = false;
            guard_.rounds = round + 1;
          }
          if (!faces_current) updateFaces(mesh, false, true);  // the last round's moves
          std::memset(vertex_dirty_.data() + mesh.offset, 0, mesh.size);
        } else {
          updateFaces(mesh, false, false);
        }
        run(Pass::kNormals, &mesh);  // once, from the final positions
        if (guard_.rounds > 0) {
          for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
            if (region_scale_[r] < 1.0f) {
              ++guard_.limited_regions;
              guard_.smallest_scale = std::min(guard_.smallest_scale, region_scale_[r]);
            }
          }
        }
      }
      moved_last_frame_[m] = moved;
      if (moved) measureMotion(mesh);
      if (tongue && plan.rigid_.has_jaw &&
          (jaw_rotation != glm::mat3(1.0f) || jaw_shift != glm::vec3(0.0f))) {
        for (std::size_t i = mesh.offset; i < mesh.offset + mesh.size; ++i) {
          local_positions_[i] = plan.rigid_.jaw_pivot +
                                jaw_rotation * (local_positions_[i] - plan.rigid_.jaw_pivot) + jaw_shift;
          local_normals_[i] = jaw_rotation * local_normals_[i];
        }
      }
      continue;
    }
    switch (mesh.role) {
      case PartRole::kLowerTeeth:
      case PartRole::kTongue:  // a tongue without regions still follows the jaw
        if (plan.rigid_.has_jaw) poseRigid(mesh, jaw_rotation, plan.rigid_.jaw_pivot, jaw_shift);
        break;
      case PartRole::kLeftEye:
      case PartRole::kRightEye: {
        const bool left = mesh.role == PartRole::kLeftEye;
        if (!(left ? plan.rigid_.has_left_eye : plan.rigid_.has_right_eye)) break;
        const float yaw = fap(left ? 23 : 24) * Fapu::kAngle, pitch = fap(left ? 25 : 26) * Fapu::kAngle;
        const float thrust = fap(left ? 27 : 28) * plan.fapu_.of(FapUnit::kEs);
        poseRigid(mesh, rotationY(yaw) * rotationX(pitch),
                  left ? plan.rigid_.left_eye_centre : plan.rigid_.right_eye_centre, glm::vec3(0, 0, thrust));
        break;
      }
      default:
        break;  // upper teeth, other, skin without regions: the head carries them
    }
  }

  // The head turns last, about the neck pivot.
  const float pitch = fap(48) * Fapu::kAngle, yaw = fap(49) * Fapu::kAngle, roll = fap(50) * Fapu::kAngle;
  head_turned_ = pitch != 0 || yaw != 0 || roll != 0;
  head_rotation_ = head_turned_ ? rotationY(yaw) * rotationX(pitch) * rotationZ(roll) : glm::mat3(1.0f);
  if (head_turned_) run(Pass::kHeadTurn, nullptr);
  return non_finite_faps_ == 0;
}

// Each FDP's request (what its own regions and the jaw's ask of its vertex, along its own axes) against
// what its vertex did, before the jaw turns the tongue and the head turns (MotionKept).
void FaceDeformer::measureMotion(const Mesh& mesh) {
  const DeformPlan& plan = *plan_;
  for (std::uint32_t i = mesh.probe_begin; i < mesh.probe_end; ++i) {
    const DeformPlan::MotionProbe& probe = plan.motion_probes_[i];
    const std::uint32_t first = plan.vertex_region_offsets_[probe.vertex],
                        last = plan.vertex_region_offsets_[probe.vertex + 1];
    unsigned own_axes = 0;  // the axes its own FAPs move it along
    for (std::uint32_t k = first; k < last; ++k) {
      const VertexRegion& region = plan.vertex_regions_[k];
      if (plan.regions_[region.region].fdp == probe.fdp) own_axes |= 1u << region.axis;
    }
    glm::vec3 requested(0.0f);
    for (std::uint32_t k = first; k < last; ++k) {
      const VertexRegion& region = plan.vertex_regions_[k];
      const FdpId owner = plan.regions_[region.region].fdp;
      if ((own_axes & (1u << region.axis)) && (owner == probe.fdp || owner == FdpId{2, 1}))
        requested[region.axis] += region.weight * amounts_[region.slot];
    }
    const float length = glm::length(requested);
    if (!(length > 0)) continue;
    const glm::vec3 moved = local_positions_[probe.vertex] - plan.rest_positions_[probe.vertex];
    const float kept = std::clamp(glm::dot(moved, requested) / length, 0.0f, length);
    motion_kept_.requested += length;
    motion_delivered_ += kept;
    ++motion_kept_.fdps;
    if (kept / length < motion_kept_.worst_fdp_share || !motion_kept_.worst_fdp.valid()) {
      motion_kept_.worst_fdp_share = kept / length;
      motion_kept_.worst_fdp = probe.fdp;
    }
  }
  motion_kept_.share =
      motion_kept_.requested > 0 ? static_cast<float>(motion_delivered_ / motion_kept_.requested) : 1.0f;
}

std::span<const glm::vec3> FaceDeformer::positions(std::size_t mesh) const {
  assert(mesh < meshCount() && "face::FaceDeformer::positions(): mesh index out of range");
  const Mesh& m = plan_->meshes_[mesh];
  return std::span(head_turned_ ? posed_positions_ : local_positions_).subspan(m.offset, m.size);
}

std::span<const glm::vec3> FaceDeformer::normals(std::size_t mesh) const {
  assert(mesh < meshCount() && "face::FaceDeformer::normals(): mesh index out of range");
  const Mesh& m = plan_->meshes_[mesh];
  return std::span(head_turned_ ? posed_normals_ : local_normals_).subspan(m.offset, m.size);
}

glm::vec3 FaceDeformer::featurePoint(FdpId id) const {
  const FeaturePoint* point = plan_->find(id);
  assert(point && "face::FaceDeformer::featurePoint(): the model lacks this feature point");
  return positions(point->mesh)[point->vertex];
}

}  // namespace mien::face
