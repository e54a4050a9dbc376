#include "face/fold_guard.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "face/deformer.h"

namespace mien::face {

float FoldGuard::foldLimit(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
  const glm::vec3 n0 = glm::cross(b - a, c - a);
  const float area2 = glm::dot(n0, n0);
  if (!(area2 > 0)) return -std::numeric_limits<float>::infinity();
  const float longest2 = std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
  const float twice_area = std::sqrt(area2);  // = height * L
  if (twice_area < kSliverAspect * longest2) return -kSliverAspect * longest2 * twice_area;
  return kFoldLimit * area2;
}

// For a folded triangle with current dot q = n·n0 (normalized by |n0|^2), region r's share of the
// motion changes q at the rate g_r = d q / d s_r (s_r its scale): moving corner k by e_axis changes
// n = (b - a) x (c - a) by e x (c - a) at b, (b - a) x e at c and minus their sum at a. Scaling the
// regions with g_r < 0 by alpha gives q + (alpha - 1) * sum(s_r g_r) = the target (kFoldTarget; for
// a sliver, half its negative limit).
bool FaceDeformer::limitFolds(const Mesh& mesh, bool last_round) {
  const DeformPlan& plan = *plan_;
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
    next_scale_[r] = region_scale_[r];
    next_scale_second_[r] = region_scale_[r];
  }
  job_last_round_ = last_round;
  run(Pass::kFoldRates, &mesh);
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r)  // the threads' minima
    next_scale_[r] = std::min(next_scale_[r], next_scale_second_[r]);
  // Only the regions whose scale changed move again, by the difference (displacement is linear).
  bool changed = false;
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
    region_stepped_[r] = next_scale_[r] != region_scale_[r];
    if (!region_stepped_[r]) continue;
    changed = true;
    region_step_[r] = amounts_[plan.regions_[r].slot] * (next_scale_[r] - region_scale_[r]);
    region_scale_[r] = next_scale_[r];
  }
  // (Nothing changed: no vertex is dirty, the lids hold.)
  if (changed) run(Pass::kRedisplace, &mesh);
  return changed;
}

void FaceDeformer::foldRates(const Mesh& mesh, std::uint32_t chunk, int thread) {
  const DeformPlan& plan = *plan_;
  const bool last_round = job_last_round_;
  const glm::vec3* p = local_positions_.data() + mesh.offset;
  float* next_scale = thread == 0 ? next_scale_.data() : next_scale_second_.data();
  Fault* faults = faults_.data() + static_cast<std::size_t>(thread) * plan.faults_per_thread_;
  const auto share = [&](std::uint32_t c) {
    return static_cast<std::uint32_t>(static_cast<std::uint64_t>(folded_count_) * c / mesh.chunks);
  };
  for (std::uint32_t f = share(chunk); f < share(chunk + 1); ++f) {
    const std::uint32_t i = folded_[f];
    const MovingTri& t = plan.moving_tris_[i];
    const glm::vec3 e1 = p[t.b] - p[t.a], e2 = p[t.c] - p[t.a];
    const float rest_area2 = glm::dot(t.rest_normal, t.rest_normal);
    const float q = glm::dot(glm::cross(e1, e2), t.rest_normal) / rest_area2;
    // d(n)/d(corner k moving along axis), dotted with n0, per unit displacement: 9 values.
    float rate[3][3];
    for (int axis_index = 0; axis_index < 3; ++axis_index) {
      glm::vec3 axis(0.0f);
      axis[axis_index] = 1.0f;
      const glm::vec3 at_b = glm::cross(axis, e2), at_c = glm::cross(e1, axis);
      rate[0][axis_index] = glm::dot(-(at_b + at_c), t.rest_normal) / rest_area2;
      rate[1][axis_index] = glm::dot(at_b, t.rest_normal) / rest_area2;
      rate[2][axis_index] = glm::dot(at_c, t.rest_normal) / rest_area2;
    }
    // The corners' region lists (each ascending) merged: a region's rate sums its corners in
    // corner order.
    const std::uint32_t corners[3] = {t.a, t.b, t.c};
    const VertexRegion* next[3];
    const VertexRegion* end[3];
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = mesh.offset + corners[k];
      next[k] = plan.vertex_regions_.data() + plan.vertex_region_offsets_[v];
      end[k] = plan.vertex_regions_.data() + plan.vertex_region_offsets_[v + 1];
    }
    std::uint32_t fault_count = 0;
    for (;;) {
      std::uint32_t region = std::numeric_limits<std::uint32_t>::max();
      for (int k = 0; k < 3; ++k) {
        if (next[k] != end[k]) region = std::min(region, next[k]->region);
      }
      if (region == std::numeric_limits<std::uint32_t>::max()) break;
      Fault& fault = faults[fault_count++];
      fault = {region, 0.0f, 3};
      for (int k = 0; k < 3; ++k) {
        if (next[k] == end[k] || next[k]->region != region) continue;
        const VertexRegion& vr = *next[k]++;
        fault.rate += rate[k][vr.axis] * vr.weight * amounts_[vr.slot] * region_scale_[vr.region];
        fault.first_corner = std::min(fault.first_corner, k);
      }
    }
    // Sum of s_r g_r over the regions that lower q (negative), in the order the corners meet them.
    float pushing = 0;
    for (int k = 0; k < 3; ++k) {
      for (std::uint32_t j = 0; j < fault_count; ++j) {
        if (faults[j].first_corner == k) pushing += std::min(faults[j].rate, 0.0f);
      }
    }
    // Cross-axis terms and the lids' push off the eyeballs can fold a triangle that no single
    // region pushes: halve all its regions then, but only once it has turned over (q <= 0).
    // (A sliver, its limit negative, has turned over beyond its allowance; it aims at half of it.)
    const float limit = t.limit / rest_area2;
    if (!(pushing < 0) && q > std::min(0.0f, limit)) continue;
    const float target = limit > 0 ? kFoldTarget : 0.5f * limit;
    const bool linear = pushing < 0 && !last_round;
    const float alpha = linear       ? std::clamp(1.0f - (target - q) / -pushing, 0.0f, 0.9f)
                        : last_round ? 0.0f
                                     : 0.5f;
    for (std::uint32_t j = 0; j < fault_count; ++j) {
      const std::uint32_t r = faults[j].region;
      if (!linear || faults[j].rate < 0) next_scale[r] = std::min(next_scale[r], region_scale_[r] * alpha);
    }
  }
}

// Region by region (only the stepped regions move), marking each vertex it moves.
void FaceDeformer::redisplace(const Mesh& mesh, std::uint32_t chunk) {
  const DeformPlan& plan = *plan_;
  glm::vec3* local = local_positions_.data() + mesh.offset;
  std::uint8_t* dirty = vertex_dirty_.data() + mesh.offset;
  const InfluenceEntry* entries = plan.entries_.data();
  for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
    if (!region_stepped_[r]) continue;
    const RegionRef& ref = plan.regions_[r];
    const float amount = region_step_[r];
    float* base = &local->x + ref.axis;
    // (Bounds in locals: the byte stores to dirty may alias anything, so the compiler would
    // reload them from memory every entry.)
    const std::uint32_t first = plan.region_cuts_[r * (kChunks + 1) + chunk],
                        last = plan.region_cuts_[r * (kChunks + 1) + chunk + 1];
    for (std::uint32_t e = first; e < last; ++e) {
      const InfluenceEntry& entry = entries[e];
      base[3 * static_cast<std::size_t>(entry.vertex)] += entry.weight * amount;
      dirty[entry.vertex] = 1;
    }
  }
  // The lid vertices were pushed out of the eyeballs (not linear): this chunk's that a region just
  // moved are recomputed from rest. (The others hold what this would give them: displace() sums
  // the same terms in the same order at scale 1, or an earlier round recomputed them at today's
  // scales.)
  const std::uint32_t cut = mesh.cut_begin + chunk;
  if (plan.lid_sum_cuts_[cut + 1] > plan.lid_sum_cuts_[cut]) {
    for (std::uint32_t u = plan.lid_sum_cuts_[cut]; u < plan.lid_sum_cuts_[cut + 1]; ++u)
      lid_sums_[u] = plan.rest_positions_[plan.lid_sum_vertex_[u]];
    for (std::uint32_t r = mesh.region_begin; r < mesh.region_end; ++r) {
      const float amount = amounts_[plan.regions_[r].slot], scale = region_scale_[r];
      float* base = &lid_sums_.data()->x + plan.regions_[r].axis;
      const std::uint32_t* lid_cuts = plan.lid_entry_cuts_.data() + r * (kChunks + 1) + chunk;
      for (std::uint32_t j = lid_cuts[0]; j < lid_cuts[1]; ++j) {
        const LidEntry& entry = plan.lid_entries_[j];
        base[3 * static_cast<std::size_t>(entry.sum)] += entry.weight * amount * scale;
      }
    }
    const std::uint8_t* moved = vertex_dirty_.data();
    for (std::uint32_t l = plan.lid_cuts_[cut]; l < plan.lid_cuts_[cut + 1]; ++l) {
      const std::uint32_t v = plan.lid_vertices_[l].vertex;
      if (moved[v]) local_positions_[v] = lid_sums_[plan.lid_sum_of_[l]];
    }
  }
  pushLidsOut(mesh, chunk, true);
}

}  // namespace mien::face
