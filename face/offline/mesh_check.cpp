#include "face/offline/mesh_check.h"

#include <algorithm>
#include <cstdint>
#include <utility>

#include <glm/glm.hpp>

namespace mien::face::offline {

void checkMesh(SubMesh& mesh, std::string_view source, std::vector<std::string>& warnings) {
  const std::string where = std::string(source) + ": mesh " + mesh.name + ": ";
  const std::size_t before = mesh.triangles.size();
  std::erase_if(mesh.triangles, [](const glm::uvec3& t) { return t.x == t.y || t.y == t.z || t.x == t.z; });
  if (mesh.triangles.size() != before) {
    warnings.push_back(where + std::to_string(before - mesh.triangles.size()) +
                       " degenerate triangles (a repeated vertex) dropped");
  }
  std::size_t zero_area = 0, first_zero = 0;
  // Directed edges, sorted: a pair (a, b) twice means inconsistent winding; an undirected edge
  // three or more times is non-manifold.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> directed;
  directed.reserve(mesh.triangles.size() * 3);
  float extent = 0;
  for (const glm::vec3& p : mesh.positions) extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
  const float tiny = 1e-12f * std::max(extent * extent, 1e-30f);
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const glm::uvec3 t = mesh.triangles[i];
    const glm::vec3 n = glm::cross(mesh.positions[t.y] - mesh.positions[t.x], mesh.positions[t.z] - mesh.positions[t.x]);
    if (glm::length(n) <= tiny) {
      if (zero_area++ == 0) first_zero = i;
    }
    directed.emplace_back(t.x, t.y);
    directed.emplace_back(t.y, t.z);
    directed.emplace_back(t.z, t.x);
  }
  if (zero_area > 0) {
    warnings.push_back(where + std::to_string(zero_area) + " zero-area triangles kept (first: triangle " +
                       std::to_string(first_zero) + ")");
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> undirected;
  undirected.reserve(directed.size());
  for (auto [a, b] : directed) undirected.emplace_back(std::min(a, b), std::max(a, b));
  std::sort(directed.begin(), directed.end());
  std::sort(undirected.begin(), undirected.end());
  std::size_t flipped = 0, non_manifold = 0;
  for (std::size_t i = 1; i < directed.size(); ++i) flipped += directed[i] == directed[i - 1] ? 1 : 0;
  for (std::size_t i = 0; i < undirected.size();) {
    std::size_t j = i;
    while (j < undirected.size() && undirected[j] == undirected[i]) ++j;
    if (j - i > 2) ++non_manifold;
    i = j;
  }
  if (non_manifold > 0) {
    warnings.push_back(where + std::to_string(non_manifold) + " non-manifold edges (shared by more than two triangles)");
  }
  if (flipped > 0) {
    warnings.push_back(where + std::to_string(flipped) + " edges with inconsistent winding (two triangles use them in the same direction)");
  }
}

}  // namespace mien::face::offline
