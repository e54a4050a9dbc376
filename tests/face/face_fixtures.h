// Tiny face models built in code for the influence and deformer tests.
#pragma once

#include <algorithm>
#include <initializer_list>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "face/deformer.h"
#include "face/face_model.h"

namespace mien::face::test {

// Adds a rigid "other" mesh carrying every FAPU feature point the model lacks, placed so that
// ES0 = 2, MNS0 = 0.3, MW0 = 1, ENS0 = 0.5, IRISD0 = 0.1 (when none of them is on the skin).
inline void addFapuPoints(FaceModel& model) {
  model.validateFeaturePoints(model.name);  // sorts them, for find()
  SubMesh holder;
  holder.name = "fapu_points";
  holder.role = PartRole::kOther;
  const std::vector<std::pair<FdpId, glm::vec3>> points = {
      {{3, 1}, {0, 1.1f, 0}}, {{3, 3}, {0, 1, 0}},     {{3, 5}, {1, 1, 0}},      {{3, 6}, {-1, 1, 0}},
      {{9, 15}, {0, 0.5f, 0}}, {{2, 2}, {0, 0.2f, 0}}, {{8, 3}, {0.5f, 0, 0}}, {{8, 4}, {-0.5f, 0, 0}}};
  const auto mesh_index = static_cast<std::uint32_t>(model.meshes.size());
  for (const auto& [id, position] : points) {
    const bool present = std::any_of(model.feature_points.begin(), model.feature_points.end(),
                                     [&](const FeaturePoint& point) { return point.id == id; });  // unsorted now
    if (present) continue;
    model.feature_points.push_back({id, mesh_index, static_cast<std::uint32_t>(holder.positions.size())});
    holder.positions.push_back(position);
  }
  holder.normals.assign(holder.positions.size(), glm::vec3(0, 0, 1));
  model.meshes.push_back(holder);
  model.validateFeaturePoints(model.name);
}

// A strip of two rows of vertices: bottom row at y = 0, x = x0 .. x0 + count - 1 (vertex i at
// x0 + i), top row at y = `height`. Triangles counter-clockwise seen from +z.
inline SubMesh strip(int count, float x0, float height) {
  SubMesh mesh;
  mesh.name = "strip";
  for (int i = 0; i < count; ++i) mesh.positions.push_back({x0 + static_cast<float>(i), 0, 0});
  for (int i = 0; i < count; ++i) mesh.positions.push_back({x0 + static_cast<float>(i), height, 0});
  const auto n = static_cast<std::uint32_t>(count);
  for (std::uint32_t i = 0; i + 1 < n; ++i) {
    mesh.triangles.push_back({i, i + 1, n + i + 1});
    mesh.triangles.push_back({i, n + i + 1, n + i});
  }
  mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  return mesh;
}

// Flipped triangles of the posed skin. A skin triangle of non-zero rest area is flipped when its
// posed normal points against its rest normal turned by the frame's head rotation:
// dot(n_posed, R n_rest) <= 0 (a sliver: <= FaceDeformer::foldLimit, its allowance),
// R = Ry(FAP 49) Rx(FAP 48) Rz(FAP 50) as the deformer turns the head. (The turn is rigid and flips nothing; against the unturned rest normal, a triangle
// that the expression stood on edge would count as flipped once the head tilts.)
inline int flippedTriangles(const FaceModel& model, const FaceDeformer& deformer, const FapValues& faps) {
  const auto angle = [&](int fap) {
    const float v = faps[static_cast<std::size_t>(fap - 1)];
    return std::isfinite(v) ? v * Fapu::kAngle : 0.0f;
  };
  const glm::mat3 turn(glm::rotate(glm::mat4(1), angle(49), glm::vec3(0, 1, 0)) *
                       glm::rotate(glm::mat4(1), angle(48), glm::vec3(1, 0, 0)) *
                       glm::rotate(glm::mat4(1), angle(50), glm::vec3(0, 0, 1)));
  int flipped = 0;
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    if (model.meshes[m].role != PartRole::kSkin) continue;
    const auto& rest = model.meshes[m].positions;
    const auto posed = deformer.positions(m);
    for (const glm::uvec3& t : model.meshes[m].triangles) {
      const glm::vec3 n0 = glm::cross(rest[t.y] - rest[t.x], rest[t.z] - rest[t.x]);
      if (!(glm::dot(n0, n0) > 0)) continue;
      const glm::vec3 n1 = glm::cross(posed[t.y] - posed[t.x], posed[t.z] - posed[t.x]);
      // (turned over as FaceDeformer::foldLimit judges it: a sliver within its allowance is not)
      flipped += glm::dot(n1, turn * n0) <= std::min(0.0f, FaceDeformer::foldLimit(rest[t.x], rest[t.y], rest[t.z]));
    }
  }
  return flipped;
}

// A frame with the given FAPs (number, value in FAPU) set and every other FAP 0.
inline FapValues faps(std::initializer_list<std::pair<int, float>> values) {
  FapValues out{};
  for (auto [k, v] : values) out[static_cast<std::size_t>(k - 1)] = v;
  return out;
}

}  // namespace mien::face::test
