// Baked ambient occlusion: how much of the sky a surface point sees, for vertex colours made offline.
//
// The ambient access of a point p with unit normal n is the cosine-weighted share of the hemisphere
// about n from which no triangle of the scene lies within `reach` (Zhukov, Iones and Kronin 1998,
// "An ambient light illumination model", with the obscurance cut to 0/1 at `reach`). It is 1 on an
// open convex surface and falls in creases and cavities (a closed mouth's interior is near 0).
//
// Estimated with `rays` rays from p + offset·n: a Fibonacci spiral on the unit disk lifted to the
// hemisphere (cosine-weighted by construction: Malley's method), turned about n by an angle that
// depends only on the query's index, so the result is deterministic and neighbouring vertices do not
// share one pattern's bias. Rays test triangles through a bounding-volume hierarchy (median splits
// on the longest axis of the centroids, at most 4 triangles a leaf), so a query costs about
// rays·log(T) box tests for T triangles.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace mien::face::offline {

struct AmbientOcclusionOptions {
  int rays = 64;       // per point
  float reach = 1.0f;  // model units: farther triangles do not occlude
  float offset =
      1e-3f;  // model units: rays start this far out along the normal (skips the point's own triangles)
};

class OcclusionScene {
 public:
  // The occluders: `triangles` index `vertices`. Both are copied.
  OcclusionScene(std::span<const glm::vec3> vertices, std::span<const glm::uvec3> triangles);

  // Ambient access in [0, 1] of the point `p` with unit normal `n`; `index` picks the pattern's turn.
  float access(glm::vec3 p, glm::vec3 n, std::uint32_t index, const AmbientOcclusionOptions& options) const;

  // Whether the segment from `origin` along unit `direction` meets a triangle at a distance in (0, t_max).
  bool occluded(glm::vec3 origin, glm::vec3 direction, float t_max) const;

 private:
  struct Node {
    glm::vec3 lo, hi;
    std::uint32_t first = 0, count = 0;  // a leaf: triangles [first, first + count) of order_
    std::uint32_t right = 0;             // an inner node: its left child follows it, its right child here
  };
  std::uint32_t build(std::uint32_t first, std::uint32_t count, std::vector<glm::vec3>& centroids);

  std::vector<glm::vec3> vertices_;
  std::vector<glm::uvec3> triangles_;
  std::vector<std::uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace mien::face::offline
