// Distances along mesh edges: Dijkstra over Euclidean edge lengths, limited to a radius.
//
// The influence metric of Garchery, Egges and Magnenat-Thalmann 2005 §2.2: "the length of the
// shortest path along mesh edges". Unlike straight-line distance it goes around holes (the mouth,
// the eyes), so the upper lip is far from the lower lip. Offline only: never call it per frame.
// The cost grows with the number of vertices reached, not with the mesh.
#pragma once

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace mien::face::offline {

struct Reached {
  std::uint32_t vertex = 0;
  float distance = 0;  // model units along edges
};

// The edge graph of one triangle mesh in CSR form, and Dijkstra's scratch buffers, allocated once
// and reused by every query.
class GeodesicSolver {
 public:
  static constexpr float kUnreached = std::numeric_limits<float>::infinity();

  // Precondition: every triangle index < positions.size(). Degenerate triangles and repeated
  // edges are fine (an edge counts once).
  GeodesicSolver(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles);

  std::size_t vertexCount() const { return offsets_.size() - 1; }
  // Neighbours of `vertex` and the edge lengths to them.
  std::span<const std::uint32_t> neighbours(std::uint32_t vertex) const;

  // Every vertex within `radius` (inclusive) of `source` along edges, nearest first, written to
  // `out` (cleared first). `source` comes first with distance 0. Precondition: source < vertexCount().
  void distancesWithin(std::uint32_t source, float radius, std::vector<Reached>& out);

 private:
  std::vector<std::uint32_t> offsets_;    // vertexCount() + 1
  std::vector<std::uint32_t> adjacency_;  // neighbour vertex per edge end
  std::vector<float> lengths_;            // Euclidean length per edge end
  std::vector<float> distance_;           // scratch: kUnreached outside a query
  std::vector<std::pair<float, std::uint32_t>> heap_;
};

}  // namespace mien::face::offline
