#include "face/deform_kernels.h"

#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mien::face::kernels {

void displaceVertices(const glm::vec3* rest, const std::uint32_t* vertices, const std::uint32_t* offsets,
                      const VertexShare* shares, const glm::vec4* amounts, std::uint32_t begin,
                      std::uint32_t end, glm::vec3* positions) {
#if defined(__SSE2__)
  // glm's p + w * a lane by lane (the same bits); 8 + 4-byte loads and stores (the rest pose has no
  // padding vertex, and a 16-byte store would write the next vertex's x, maybe another chunk's). Two
  // vertices at a time: each one's sum is a chain of dependent adds, so two chains fill the wait.
  const auto load = [&](std::uint32_t v) {
    return _mm_movelh_ps(_mm_castpd_ps(_mm_load_sd(reinterpret_cast<const double*>(&rest[v].x))),
                         _mm_load_ss(&rest[v].z));
  };
  const auto share = [&](std::uint32_t j) {
    return _mm_mul_ps(_mm_set1_ps(shares[j].weight), _mm_loadu_ps(&amounts[shares[j].group].x));
  };
  const auto store = [&](std::uint32_t v, __m128 p) {
    _mm_storel_pi(reinterpret_cast<__m64*>(&positions[v].x), p);
    positions[v].z = _mm_cvtss_f32(_mm_movehl_ps(p, p));
  };
  std::uint32_t i = begin;
  for (; i + 1 < end; i += 2) {
    const std::uint32_t v0 = vertices[i], v1 = vertices[i + 1];
    __m128 p0 = load(v0), p1 = load(v1);
    std::uint32_t j0 = offsets[i], j1 = offsets[i + 1];
    const std::uint32_t end0 = j1, end1 = offsets[i + 2];
    for (; j0 < end0 && j1 < end1; ++j0, ++j1) {
      p0 = _mm_add_ps(p0, share(j0));
      p1 = _mm_add_ps(p1, share(j1));
    }
    for (; j0 < end0; ++j0) p0 = _mm_add_ps(p0, share(j0));
    for (; j1 < end1; ++j1) p1 = _mm_add_ps(p1, share(j1));
    store(v0, p0);
    store(v1, p1);
  }
  if (i < end) {
    __m128 p = load(vertices[i]);
    for (std::uint32_t j = offsets[i]; j < offsets[i + 1]; ++j) p = _mm_add_ps(p, share(j));
    store(vertices[i], p);
  }
#else
  for (std::uint32_t i = begin; i < end; ++i) {
    glm::vec3 p = rest[vertices[i]];
    for (std::uint32_t j = offsets[i]; j < offsets[i + 1]; ++j)
      p += shares[j].weight * glm::vec3(amounts[shares[j].group]);
    positions[vertices[i]] = p;
  }
#endif
}

template <bool kTest, bool kIncremental>
std::uint32_t updateFaces(const glm::vec3* p, const std::uint8_t* dirty, const MovingTri* tris,
                          std::uint32_t begin, std::uint32_t end, glm::vec4* faces, std::uint8_t* state,
                          std::uint32_t first, std::uint32_t* folded) {
  std::uint32_t found = 0;
  for (std::uint32_t i = begin; i < end; ++i) {
    const MovingTri& t = tris[i];
    bool folds;
    if (!kIncremental || (dirty[t.a] | dirty[t.b] | dirty[t.c])) {
#if defined(__SSE2__)
      // glm::cross and glm::dot lane by lane, in their order of operations (the same bits); a
      // 16-byte load takes x, y, z and the next vertex's x (the caller's padding vertex).
      const __m128 a = _mm_loadu_ps(&p[t.a].x), b = _mm_loadu_ps(&p[t.b].x), c = _mm_loadu_ps(&p[t.c].x);
      const __m128 e1 = _mm_sub_ps(b, a), e2 = _mm_sub_ps(c, a);
      const __m128 e1_yzx = _mm_shuffle_ps(e1, e1, _MM_SHUFFLE(3, 0, 2, 1)),
                   e1_zxy = _mm_shuffle_ps(e1, e1, _MM_SHUFFLE(3, 1, 0, 2));
      const __m128 e2_yzx = _mm_shuffle_ps(e2, e2, _MM_SHUFFLE(3, 0, 2, 1)),
                   e2_zxy = _mm_shuffle_ps(e2, e2, _MM_SHUFFLE(3, 1, 0, 2));
      const __m128 xyz = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1));
      const __m128 face = _mm_and_ps(_mm_sub_ps(_mm_mul_ps(e1_yzx, e2_zxy), _mm_mul_ps(e1_zxy, e2_yzx)), xyz);
      _mm_storeu_ps(&faces[i].x, face);
      folds = false;
      if constexpr (kTest) {
        const __m128 m = _mm_mul_ps(face, _mm_loadu_ps(&t.rest_normal.x));  // lane 3: 0 * limit
        const float dot =
            (_mm_cvtss_f32(m) + _mm_cvtss_f32(_mm_shuffle_ps(m, m, 1))) + _mm_cvtss_f32(_mm_movehl_ps(m, m));
        folds = dot < t.limit;
      }
#else
      const glm::vec3 face = glm::cross(p[t.b] - p[t.a], p[t.c] - p[t.a]);
      faces[i] = glm::vec4(face, 0.0f);
      folds = kTest && glm::dot(face, t.rest_normal) < t.limit;
#endif
      state[i] = folds;
    } else {
      folds = state[i];
    }
    if (kTest && folds) folded[found++] = first + i;
  }
  return found;
}

template std::uint32_t updateFaces<false, false>(const glm::vec3*, const std::uint8_t*, const MovingTri*,
                                                 std::uint32_t, std::uint32_t, glm::vec4*, std::uint8_t*,
                                                 std::uint32_t, std::uint32_t*);
template std::uint32_t updateFaces<false, true>(const glm::vec3*, const std::uint8_t*, const MovingTri*,
                                                std::uint32_t, std::uint32_t, glm::vec4*, std::uint8_t*,
                                                std::uint32_t, std::uint32_t*);
template std::uint32_t updateFaces<true, false>(const glm::vec3*, const std::uint8_t*, const MovingTri*,
                                                std::uint32_t, std::uint32_t, glm::vec4*, std::uint8_t*,
                                                std::uint32_t, std::uint32_t*);
template std::uint32_t updateFaces<true, true>(const glm::vec3*, const std::uint8_t*, const MovingTri*,
                                               std::uint32_t, std::uint32_t, glm::vec4*, std::uint8_t*,
                                               std::uint32_t, std::uint32_t*);

void sumNormals(const glm::vec4* faces, const std::uint32_t* offsets, const std::uint32_t* adjacent,
                const std::uint32_t* vertices, std::uint32_t begin, std::uint32_t end, glm::vec3* normals) {
  for (std::uint32_t i = begin; i < end; ++i) {
#if defined(__SSE2__)
    __m128 sum = _mm_setzero_ps();
    for (std::uint32_t j = offsets[i]; j < offsets[i + 1]; ++j)
      sum = _mm_add_ps(sum, _mm_loadu_ps(&faces[adjacent[j]].x));
    // glm::length, then normal / length in one division of the three lanes (the divider is the
    // bottleneck here; each lane is the same IEEE quotient).
    const __m128 square = _mm_mul_ps(sum, sum);
    const float length =
        std::sqrt((_mm_cvtss_f32(square) + _mm_cvtss_f32(_mm_shuffle_ps(square, square, 1))) +
                  _mm_cvtss_f32(_mm_movehl_ps(square, square)));
    glm::vec3& normal = normals[vertices[i]];
    if (length > 0) {
      const __m128 unit = _mm_div_ps(sum, _mm_set1_ps(length));
      _mm_storel_pi(reinterpret_cast<__m64*>(&normal.x), unit);
      normal.z = _mm_cvtss_f32(_mm_movehl_ps(unit, unit));
    } else {
      normal = glm::vec3(0, 0, 1);
    }
#else
    glm::vec3 normal(0.0f);
    for (std::uint32_t j = offsets[i]; j < offsets[i + 1]; ++j) normal += glm::vec3(faces[adjacent[j]]);
    const float length = glm::length(normal);
    normals[vertices[i]] = length > 0 ? normal / length : glm::vec3(0, 0, 1);
#endif
  }
}

void turnAboutPivot(const glm::mat3& rotation, const glm::vec3& pivot, const glm::vec3* positions,
                    const glm::vec3* normals, std::size_t begin, std::size_t end, glm::vec3* posed_positions,
                    glm::vec3* posed_normals) {
#if defined(__SSE2__)
  // glm's pivot + R (p - pivot) and R n lane by lane, in its order (the same bits): R v is
  // (col0 v.x + col1 v.y) + col2 v.z. 16-byte loads (the inputs have a padding vertex), 12-byte
  // stores (a 16-byte one would write the next vertex's x, maybe another chunk's).
  const auto column = [&](int c) {
    return _mm_setr_ps(rotation[c][0], rotation[c][1], rotation[c][2], 0.0f);
  };
  const __m128 col0 = column(0), col1 = column(1), col2 = column(2);
  const __m128 centre = _mm_setr_ps(pivot.x, pivot.y, pivot.z, 0.0f);
  const auto turn = [&](__m128 v) {
    const __m128 x = _mm_shuffle_ps(v, v, _MM_SHUFFLE(0, 0, 0, 0)),
                 y = _mm_shuffle_ps(v, v, _MM_SHUFFLE(1, 1, 1, 1)),
                 z = _mm_shuffle_ps(v, v, _MM_SHUFFLE(2, 2, 2, 2));
    return _mm_add_ps(_mm_add_ps(_mm_mul_ps(col0, x), _mm_mul_ps(col1, y)), _mm_mul_ps(col2, z));
  };
  const auto store = [](glm::vec3& out, __m128 v) {
    _mm_storel_pi(reinterpret_cast<__m64*>(&out.x), v);
    out.z = _mm_cvtss_f32(_mm_movehl_ps(v, v));
  };
  for (std::size_t i = begin; i < end; ++i) {
    store(posed_positions[i], _mm_add_ps(centre, turn(_mm_sub_ps(_mm_loadu_ps(&positions[i].x), centre))));
    store(posed_normals[i], turn(_mm_loadu_ps(&normals[i].x)));
  }
#else
  for (std::size_t i = begin; i < end; ++i) {
    posed_positions[i] = pivot + rotation * (positions[i] - pivot);
    posed_normals[i] = rotation * normals[i];
  }
#endif
}

}  // namespace mien::face::kernels
