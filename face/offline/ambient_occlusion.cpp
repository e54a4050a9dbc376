#include "face/offline/ambient_occlusion.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace mien::face::offline {
namespace {

constexpr std::uint32_t kLeafSize = 4;

// Slab test: whether the ray (origin, 1 / direction) enters the box before t_max.
bool hitsBox(glm::vec3 lo, glm::vec3 hi, glm::vec3 origin, glm::vec3 inverse, float t_max) {
  float t0 = 0.0f, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    float a = (lo[k] - origin[k]) * inverse[k], b = (hi[k] - origin[k]) * inverse[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return false;
  }
  return true;
}

// Möller and Trumbore 1997: whether the ray meets triangle (a, b, c) at a distance in (0, t_max).
bool hitsTriangle(glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 origin, glm::vec3 direction, float t_max) {
  const glm::vec3 e1 = b - a, e2 = c - a;
  const glm::vec3 p = glm::cross(direction, e2);
  const float det = glm::dot(e1, p);
  if (std::abs(det) < 1e-12f) return false;
  const float inv = 1.0f / det;
  const glm::vec3 s = origin - a;
  const float u = glm::dot(s, p) * inv;
  if (u < 0.0f || u > 1.0f) return false;
  const glm::vec3 q = glm::cross(s, e1);
  const float v = glm::dot(direction, q) * inv;
  if (v < 0.0f || u + v > 1.0f) return false;
  const float t = glm::dot(e2, q) * inv;
  return t > 0.0f && t < t_max;
}

}  // namespace

OcclusionScene::OcclusionScene(std::span<const glm::vec3> vertices, std::span<const glm::uvec3> triangles)
    : vertices_(vertices.begin(), vertices.end()), triangles_(triangles.begin(), triangles.end()) {
  order_.resize(triangles_.size());
  std::vector<glm::vec3> centroids(triangles_.size());
  for (std::uint32_t t = 0; t < triangles_.size(); ++t) {
    order_[t] = t;
    centroids[t] =
        (vertices_[triangles_[t].x] + vertices_[triangles_[t].y] + vertices_[triangles_[t].z]) / 3.0f;
  }
  if (!triangles_.empty()) {
    nodes_.reserve(2 * triangles_.size() / kLeafSize + 1);
    build(0, static_cast<std::uint32_t>(triangles_.size()), centroids);
  }
}

std::uint32_t OcclusionScene::build(std::uint32_t first, std::uint32_t count,
                                    std::vector<glm::vec3>& centroids) {
  const auto index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.push_back({});
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  glm::vec3 clo = lo, chi = hi;
  for (std::uint32_t k = first; k < first + count; ++k) {
    const glm::uvec3 t = triangles_[order_[k]];
    for (std::uint32_t v : {t.x, t.y, t.z}) {
      lo = glm::min(lo, vertices_[v]);
      hi = glm::max(hi, vertices_[v]);
    }
    clo = glm::min(clo, centroids[order_[k]]);
    chi = glm::max(chi, centroids[order_[k]]);
  }
  nodes_[index].lo = lo;
  nodes_[index].hi = hi;
  const glm::vec3 extent = chi - clo;
  const int axis = extent.x >= extent.y && extent.x >= extent.z ? 0 : (extent.y >= extent.z ? 1 : 2);
  if (count <= kLeafSize || extent[axis] <= 0.0f) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  const std::uint32_t half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](std::uint32_t a, std::uint32_t b) {
                     return centroids[a][axis] < centroids[b][axis] ||
                            (centroids[a][axis] == centroids[b][axis] && a < b);
                   });
  build(first, half, centroids);
  const std::uint32_t right = build(first + half, count - half, centroids);
  nodes_[index].right = right;
  return index;
}

bool OcclusionScene::occluded(glm::vec3 origin, glm::vec3 direction, float t_max) const {
  if (nodes_.empty()) return false;
  const glm::vec3 inverse(1.0f / direction.x, 1.0f / direction.y, 1.0f / direction.z);
  std::uint32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!hitsBox(node.lo, node.hi, origin, inverse, t_max)) continue;
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const glm::uvec3 t = triangles_[order_[k]];
        if (hitsTriangle(vertices_[t.x], vertices_[t.y], vertices_[t.z], origin, direction, t_max))
          return true;
      }
      continue;
    }
    const auto self = static_cast<std::uint32_t>(&node - nodes_.data());
    if (top + 2 > 64) return false;  // deeper than a balanced tree of 2^60 leaves: cannot happen
    stack[top++] = node.right;
    stack[top++] = self + 1;
  }
  return false;
}

float OcclusionScene::access(glm::vec3 p, glm::vec3 n, std::uint32_t index,
                             const AmbientOcclusionOptions& options) const {
  if (options.rays <= 0) return 1.0f;
  // An orthonormal frame about n (Duff et al. 2017, "Building an orthonormal basis, revisited").
  const float sign = std::copysign(1.0f, n.z);
  const float a = -1.0f / (sign + n.z), b = n.x * n.y * a;
  const glm::vec3 u(1.0f + sign * n.x * n.x * a, sign * b, -sign * n.x);
  const glm::vec3 w(b, sign + n.y * n.y * a, -n.y);
  const float golden = std::numbers::pi_v<float> * (3.0f - std::sqrt(5.0f));
  const float turn = 2.0f * std::numbers::pi_v<float> *
                     static_cast<float>(static_cast<double>(index) * 0.6180339887498949 -
                                        std::floor(static_cast<double>(index) * 0.6180339887498949));
  const glm::vec3 origin = p + options.offset * n;
  int open = 0;
  for (int k = 0; k < options.rays; ++k) {
    const float r = std::sqrt((static_cast<float>(k) + 0.5f) / static_cast<float>(options.rays));
    const float phi = turn + golden * static_cast<float>(k);
    const float x = r * std::cos(phi), y = r * std::sin(phi), z = std::sqrt(std::max(0.0f, 1.0f - r * r));
    const glm::vec3 direction = glm::normalize(x * u + y * w + z * n);
    if (!occluded(origin, direction, options.reach)) ++open;
  }
  return static_cast<float>(open) / static_cast<float>(options.rays);
}

}  // namespace mien::face::offline
