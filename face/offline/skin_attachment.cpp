#include "face/offline/skin_attachment.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <unordered_map>

namespace mien::face::offline {
namespace {

struct SkinVertex {
  std::uint32_t mesh, vertex;
};

// Skin vertices bucketed by grid cell.
class SkinGrid {
 public:
  SkinGrid(const FaceModel& model, float cell) : model_(model), cell_(cell) {
    for (std::uint32_t m = 0; m < model.meshes.size(); ++m) {
      if (model.meshes[m].role != PartRole::kSkin) continue;
      const auto& positions = model.meshes[m].positions;
      for (std::uint32_t v = 0; v < positions.size(); ++v) cells_[key(cellOf(positions[v]))].push_back({m, v});
    }
  }

  // The nearest skin vertex within `cell` of `p`, if any.
  std::optional<SkinVertex> nearest(const glm::vec3& p) const {
    const glm::ivec3 c = cellOf(p);
    std::optional<SkinVertex> best;
    float best_distance = cell_ * cell_;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          const auto found = cells_.find(key(c + glm::ivec3(dx, dy, dz)));
          if (found == cells_.end()) continue;
          for (const SkinVertex& s : found->second) {
            const glm::vec3 d = model_.meshes[s.mesh].positions[s.vertex] - p;
            const float distance = glm::dot(d, d);
            if (distance <= best_distance) {
              best_distance = distance;
              best = s;
            }
          }
        }
      }
    }
    return best;
  }

 private:
  glm::ivec3 cellOf(const glm::vec3& p) const { return glm::ivec3(glm::floor(p / cell_)); }
  static std::uint64_t key(const glm::ivec3& c) {
    const auto part = [](int v) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v) & 0x1fffffu); };
    return part(c.x) | part(c.y) << 21 | part(c.z) << 42;
  }

  const FaceModel& model_;
  float cell_;
  std::unordered_map<std::uint64_t, std::vector<SkinVertex>> cells_;
};

}  // namespace

std::size_t attachToSkin(const FaceModel& model, float max_distance, std::vector<RegionRow>& rows) {
  if (!(max_distance > 0)) return 0;
  // Which skin vertices are bound, and by whom: (other mesh, vertex) per skin vertex.
  SkinGrid grid(model, max_distance);
  std::vector<std::uint32_t> skin_offset(model.meshes.size(), 0);
  std::uint32_t skin_vertices = 0;
  for (std::uint32_t m = 0; m < model.meshes.size(); ++m) {
    skin_offset[m] = skin_vertices;
    if (model.meshes[m].role == PartRole::kSkin) skin_vertices += static_cast<std::uint32_t>(model.meshes[m].positions.size());
  }
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> riders(skin_vertices);  // skin -> (mesh, vertex)
  std::size_t bound = 0;
  for (std::uint32_t m = 0; m < model.meshes.size(); ++m) {
    const SubMesh& mesh = model.meshes[m];
    if (mesh.role != PartRole::kOther) continue;
    std::vector<std::optional<SkinVertex>> under(mesh.positions.size());
    for (std::size_t v = 0; v < under.size(); ++v) under[v] = grid.nearest(mesh.positions[v]);
    // Connected pieces (union-find over triangle edges); a piece rides only if all of it is near.
    std::vector<std::uint32_t> parent(mesh.positions.size());
    for (std::uint32_t v = 0; v < parent.size(); ++v) parent[v] = v;
    const auto root = [&](std::uint32_t v) {
      while (parent[v] != v) v = parent[v] = parent[parent[v]];
      return v;
    };
    for (const glm::uvec3& t : mesh.triangles) {
      parent[root(t.x)] = root(t.y);
      parent[root(t.y)] = root(t.z);
    }
    std::vector<std::uint8_t> piece_near(parent.size(), 1);
    for (std::uint32_t v = 0; v < parent.size(); ++v) {
      if (!under[v]) piece_near[root(v)] = 0;
    }
    for (std::uint32_t v = 0; v < parent.size(); ++v) {
      if (!piece_near[root(v)]) continue;
      riders[skin_offset[under[v]->mesh] + under[v]->vertex].emplace_back(m, v);
      ++bound;
    }
  }
  if (bound == 0) return 0;

  // Each skin region hands its weights on to the vertices riding on it: one new row per
  // (FDP, axis, other mesh), gathered over every skin mesh that has that region.
  std::map<std::tuple<FdpId, int, std::uint32_t>, std::vector<InfluenceEntry>> added;
  for (const auto& [fdp, axis, mesh, entries] : rows) {
    if (model.meshes[mesh].role != PartRole::kSkin) continue;
    for (const InfluenceEntry& entry : entries) {
      for (const auto& [other, vertex] : riders[skin_offset[mesh] + entry.vertex]) {
        added[{fdp, axis, other}].push_back({vertex, entry.weight});
      }
    }
  }
  for (auto& [key, entries] : added) {
    std::sort(entries.begin(), entries.end(),
              [](const InfluenceEntry& a, const InfluenceEntry& b) { return a.vertex < b.vertex; });
    rows.emplace_back(std::get<0>(key), std::get<1>(key), std::get<2>(key), std::move(entries));
  }
  return bound;
}

}  // namespace mien::face::offline
