#include "face/offline/geodesic.h"

#include <algorithm>
#include <cassert>

namespace mien::face::offline {

GeodesicSolver::GeodesicSolver(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles) {
  const std::size_t n = positions.size();
  // Each undirected edge once, as (low, high), then both directions in CSR.
  std::vector<std::uint64_t> edges;
  edges.reserve(triangles.size() * 3);
  for (const glm::uvec3& t : triangles) {
    for (int i = 0; i < 3; ++i) {
      std::uint32_t a = t[i], b = t[(i + 1) % 3];
      assert(a < n && b < n && "face::offline::GeodesicSolver(): triangle index out of range");
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      edges.push_back(static_cast<std::uint64_t>(a) << 32 | b);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  offsets_.assign(n + 1, 0);
  for (std::uint64_t e : edges) {
    ++offsets_[(e >> 32) + 1];
    ++offsets_[(e & 0xffffffffu) + 1];
  }
  for (std::size_t v = 0; v < n; ++v) offsets_[v + 1] += offsets_[v];
  adjacency_.resize(edges.size() * 2);
  lengths_.resize(edges.size() * 2);
  std::vector<std::uint32_t> fill(offsets_.begin(), offsets_.end() - 1);
  for (std::uint64_t e : edges) {
    const auto a = static_cast<std::uint32_t>(e >> 32), b = static_cast<std::uint32_t>(e & 0xffffffffu);
    const float length = glm::distance(positions[a], positions[b]);
    adjacency_[fill[a]] = b;
    lengths_[fill[a]++] = length;
    adjacency_[fill[b]] = a;
    lengths_[fill[b]++] = length;
  }
  distance_.assign(n, kUnreached);
}

std::span<const std::uint32_t> GeodesicSolver::neighbours(std::uint32_t vertex) const {
  return std::span(adjacency_).subspan(offsets_[vertex], offsets_[vertex + 1] - offsets_[vertex]);
}

void GeodesicSolver::distancesWithin(std::uint32_t source, float radius, std::vector<Reached>& out) {
  assert(source < vertexCount() && "face::offline::GeodesicSolver::distancesWithin(): source out of range");
  out.clear();
  heap_.clear();
  const auto later = [](const auto& a, const auto& b) { return a.first > b.first; };
  distance_[source] = 0;
  heap_.emplace_back(0.0f, source);
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const auto [d, v] = heap_.back();
    heap_.pop_back();
    if (d > distance_[v]) continue;  // a stale entry
    out.push_back({v, d});
    for (std::uint32_t e = offsets_[v]; e < offsets_[v + 1]; ++e) {
      const std::uint32_t w = adjacency_[e];
      const float candidate = d + lengths_[e];
      if (candidate <= radius && candidate < distance_[w]) {
        distance_[w] = candidate;
        heap_.emplace_back(candidate, w);
        std::push_heap(heap_.begin(), heap_.end(), later);
      }
    }
  }
  // Reset only what this query touched (every vertex with a finite distance was pushed and popped).
  for (const Reached& r : out) distance_[r.vertex] = kUnreached;
}

}  // namespace mien::face::offline
