// The deformer's arithmetic kernels (face/deformer.h): the displacement of the influenced vertices,
// the posed face normals of the moving triangles with the fold test, the unit vertex normals summed
// from them, and the head turn.
//
// Each kernel runs over a range [begin, end) of one chunk and writes only what that range owns,
// so two threads can run disjoint ranges at once. With SSE2 (when the compiler offers it) each
// one computes glm's expressions lane by lane in glm's order of operations: the same bits as the
// scalar code beside it, which other targets compile. They allocate nothing and throw nothing.
#pragma once

#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

namespace mien::face {

// A triangle with a corner that some influence region moves (DeformPlan).
struct MovingTri {
  std::uint32_t a, b, c;  // mesh-local vertex indices
  glm::vec3 rest_normal;  // n0 = cross(b - a, c - a) at rest, unnormalized
  float limit;            // foldLimit() of its rest corners: folded when dot(n, n0) < limit
};                        // (rest_normal and limit adjacent: the face kernel loads them as 16 bytes)

// An influence entry seen from its vertex: the vertex moves by weight * its group's displacement
// (DeformPlan: displacement groups).
struct VertexShare {
  std::uint32_t group;
  float weight;
};

namespace kernels {

// For i in [begin, end): v = vertices[i], positions[v] = rest[v] + the sum of shares[j].weight *
// amounts[shares[j].group] over j in [offsets[i], offsets[i + 1]), added axis by axis in j order
// (amounts' w unused). An amount of -0 adds nothing (x + -0 is x for every x, -0 included): it is how
// a group leaves an axis alone. Reads 12 bytes a rest vertex, writes 12 bytes a posed one.
void displaceVertices(const glm::vec3* rest, const std::uint32_t* vertices, const std::uint32_t* offsets,
                      const VertexShare* shares, const glm::vec4* amounts, std::uint32_t begin,
                      std::uint32_t end, glm::vec3* positions);

// For tris[begin, end): faces[i] = (cross(p[b] - p[a], p[c] - p[a]), 0). With kTest the fold
// test too: state[i] = dot(face, rest_normal) < limit, and the folded ones' indices first + i
// written to folded[0 ..), in order; returns how many. With kIncremental only the triangles with
// a corner marked in dirty are redone; the others keep faces[i] and state[i].
// Precondition: p has one readable vertex past the largest corner (16-byte loads).
template <bool kTest, bool kIncremental>
std::uint32_t updateFaces(const glm::vec3* p, const std::uint8_t* dirty, const MovingTri* tris,
                          std::uint32_t begin, std::uint32_t end, glm::vec4* faces, std::uint8_t* state,
                          std::uint32_t first, std::uint32_t* folded);

// For each i in [begin, end): normals[vertices[i]] = the unit sum of faces[adjacent[j]] over j in
// [offsets[i], offsets[i + 1]) (glm::normalize's arithmetic), or (0, 0, 1) when the sum is 0.
void sumNormals(const glm::vec4* faces, const std::uint32_t* offsets, const std::uint32_t* adjacent,
                const std::uint32_t* vertices, std::uint32_t begin, std::uint32_t end, glm::vec3* normals);

// For i in [begin, end): posed_positions[i] = pivot + rotation * (positions[i] - pivot) and
// posed_normals[i] = rotation * normals[i]. Precondition: positions and normals have one readable
// vertex past end - 1 (16-byte loads); the outputs are written 12 bytes a vertex.
void turnAboutPivot(const glm::mat3& rotation, const glm::vec3& pivot, const glm::vec3* positions,
                    const glm::vec3* normals, std::size_t begin, std::size_t end, glm::vec3* posed_positions,
                    glm::vec3* posed_normals);

}  // namespace kernels
}  // namespace mien::face
