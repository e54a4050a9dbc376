#include "face/offline/procedural_face.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mien::face::offline {
namespace {

constexpr float kMouthY = -0.5f, kMouthHalfWidth = 0.3f;

float height(float x, float y) { return 0.4f * (1.0f - 0.35f * x * x - 0.2f * y * y); }

struct Grid {
  int columns, rows;
  int slit_row, slit_begin, slit_end;  // duplicated vertices (slit_begin, slit_end) exclusive
};

// Odd column counts keep a column on x = 0 and make the grid exactly mirror-symmetric.
Grid gridOf(int requested) {
  const int columns = std::max(requested, 9) | 1;
  Grid g{columns, static_cast<int>(std::lround(1.2 * columns)), 0, 0, 0};
  const float dy = 2.4f / static_cast<float>(g.rows - 1);
  g.slit_row = static_cast<int>(std::lround((kMouthY + 1.2f) / dy));
  const float dx = 2.0f / static_cast<float>(columns - 1);
  g.slit_begin = static_cast<int>(std::lround((-kMouthHalfWidth + 1.0f) / dx));
  g.slit_end = columns - 1 - g.slit_begin;
  return g;
}

SubMesh sphere(const std::string& name, PartRole role, glm::vec3 centre, float radius, std::uint32_t* front) {
  SubMesh mesh;
  mesh.name = name;
  mesh.role = role;
  const int rings = 8, segments = 12;
  for (int r = 0; r <= rings; ++r) {
    const float theta = static_cast<float>(r) / rings * 3.14159265f;  // from +z pole to -z pole
    for (int s = 0; s < segments; ++s) {
      const float phi = static_cast<float>(s) / segments * 6.28318531f;
      mesh.positions.push_back(centre + radius * glm::vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                                           std::cos(theta)));
    }
  }
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < segments; ++s) {
      const auto at = [&](int rr, int ss) { return static_cast<std::uint32_t>(rr * segments + (ss % segments)); };
      mesh.triangles.push_back({at(r, s), at(r + 1, s), at(r + 1, s + 1)});
      mesh.triangles.push_back({at(r, s), at(r + 1, s + 1), at(r, s + 1)});
    }
  }
  *front = 0;  // ring 0 is the +z pole
  mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  return mesh;
}

// A small flat grid: x in [x0, x1], z in [z0, z1] at height y (teeth rows and the tongue).
SubMesh strip(const std::string& name, PartRole role, float x0, float x1, float y, float z0, float z1, int nx, int nz) {
  SubMesh mesh;
  mesh.name = name;
  mesh.role = role;
  for (int j = 0; j < nz; ++j) {
    for (int i = 0; i < nx; ++i) {
      const float x = x0 + (x1 - x0) * static_cast<float>(i) / static_cast<float>(nx - 1);
      const float z = z0 + (z1 - z0) * static_cast<float>(j) / static_cast<float>(nz - 1);
      mesh.positions.push_back({x, y - 0.3f * x * x, z});
    }
  }
  for (int j = 0; j + 1 < nz; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      const auto at = [&](int ii, int jj) { return static_cast<std::uint32_t>(jj * nx + ii); };
      mesh.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      mesh.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  }
  mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  return mesh;
}

}  // namespace

std::size_t proceduralSkinVertices(int columns) {
  const Grid g = gridOf(columns);
  return static_cast<std::size_t>(g.columns * g.rows + (g.slit_end - g.slit_begin - 1));
}

FaceModel proceduralFace(const ProceduralFaceOptions& options) {
  const Grid g = gridOf(options.columns);
  const int half = (g.columns - 1) / 2;
  FaceModel model;
  model.name = "procedural:" + std::to_string(g.columns);
  SubMesh skin;
  skin.name = "skin";
  skin.role = PartRole::kSkin;
  const float dx = 2.0f / static_cast<float>(g.columns - 1), dy = 2.4f / static_cast<float>(g.rows - 1);
  const float gap = 0.15f * dy;  // the lips nearly touch
  const auto in_slit = [&](int i, int j) { return j == g.slit_row && i > g.slit_begin && i < g.slit_end; };
  std::vector<std::uint32_t> upper(static_cast<std::size_t>(g.columns * g.rows)), lower(upper.size());
  std::uint32_t jitter_state = 12345;
  const auto jitter = [&] {
    jitter_state = jitter_state * 1664525u + 1013904223u;
    return (static_cast<float>(jitter_state >> 8) / 16777216.0f - 0.5f) * options.mirror_noise;
  };
  for (int j = 0; j < g.rows; ++j) {
    for (int i = 0; i < g.columns; ++i) {
      const float x = dx * static_cast<float>(i - half), y = -1.2f + dy * static_cast<float>(j);
      const std::size_t cell = static_cast<std::size_t>(j * g.columns + i);
      const float z = height(x, y) + jitter();
      if (in_slit(i, j)) {
        upper[cell] = static_cast<std::uint32_t>(skin.positions.size());
        skin.positions.push_back({x, y + gap, z});
        lower[cell] = static_cast<std::uint32_t>(skin.positions.size());
        skin.positions.push_back({x, y - gap, z});
      } else {
        upper[cell] = lower[cell] = static_cast<std::uint32_t>(skin.positions.size());
        skin.positions.push_back({x, y, z});
      }
    }
  }
  for (int j = 0; j + 1 < g.rows; ++j) {
    for (int i = 0; i + 1 < g.columns; ++i) {
      // Row j is below the quad (use its upper copy), row j + 1 above (its lower copy).
      const auto b = [&](int ii) { return upper[static_cast<std::size_t>(j * g.columns + ii)]; };
      const auto t = [&](int ii) { return lower[static_cast<std::size_t>((j + 1) * g.columns + ii)]; };
      // Diagonals mirror about x = 0, so the mesh (not only its vertices) is symmetric.
      if (i >= half) {
        skin.triangles.push_back({b(i), b(i + 1), t(i + 1)});
        skin.triangles.push_back({b(i), t(i + 1), t(i)});
      } else {
        skin.triangles.push_back({b(i), b(i + 1), t(i)});
        skin.triangles.push_back({b(i + 1), t(i + 1), t(i)});
      }
    }
  }
  skin.normals = computeNormals(skin.positions, skin.triangles);

  const float mouth_y = -1.2f + dy * static_cast<float>(g.slit_row);
  const float corner_x = dx * static_cast<float>(g.slit_end - half);
  // The vertex at the grid cell nearest (x, y), rounding x symmetrically about 0; `side` picks
  // the upper (1) or lower (2) lip copy in the slit.
  const auto place = [&](FdpId id, float x, float y, int side = 0) {
    const int i = std::clamp(half + static_cast<int>(std::lround(x / dx)), 0, g.columns - 1);
    const int j = std::clamp(static_cast<int>(std::lround((y + 1.2f) / dy)), 0, g.rows - 1);
    const std::size_t cell = static_cast<std::size_t>(j * g.columns + i);
    model.feature_points.push_back({id, 0, side == 2 ? lower[cell] : upper[cell]});
  };
  const float q = corner_x * 0.5f;
  place({2, 2}, 0, mouth_y, 1);
  place({2, 3}, 0, mouth_y, 2);
  place({2, 6}, q, mouth_y, 1);
  place({2, 7}, -q, mouth_y, 1);
  place({2, 8}, q, mouth_y, 2);
  place({2, 9}, -q, mouth_y, 2);
  place({2, 4}, corner_x, mouth_y);
  place({2, 5}, -corner_x, mouth_y);
  const float outer = std::max(0.12f, 1.01f * dy);
  place({8, 1}, 0, mouth_y + outer);
  place({8, 2}, 0, mouth_y - outer);
  place({8, 3}, corner_x + std::max(0.06f, 1.01f * dx), mouth_y);
  place({8, 4}, -corner_x - std::max(0.06f, 1.01f * dx), mouth_y);
  place({8, 5}, q, mouth_y + outer);
  place({8, 6}, -q, mouth_y + outer);
  place({8, 7}, q, mouth_y - outer);
  place({8, 8}, -q, mouth_y - outer);
  place({2, 1}, 0, -1.05f);
  place({2, 10}, 0, -0.85f);
  place({9, 15}, 0, -0.3f);
  place({9, 1}, 0.1f, -0.24f);
  place({9, 2}, -0.1f, -0.24f);
  place({9, 3}, 0, 0.0f);
  place({3, 1}, 0.3f, 0.45f);
  place({3, 3}, 0.3f, 0.25f);
  place({3, 2}, -0.3f, 0.45f);
  place({3, 4}, -0.3f, 0.25f);
  place({4, 1}, 0.12f, 0.62f);
  place({4, 2}, -0.12f, 0.62f);
  place({4, 3}, 0.3f, 0.68f);
  place({4, 4}, -0.3f, 0.68f);
  place({4, 5}, 0.48f, 0.62f);
  place({4, 6}, -0.48f, 0.62f);
  place({5, 1}, 0.55f, -0.3f);
  place({5, 2}, -0.55f, -0.3f);
  place({5, 3}, 0.45f, 0.0f);
  place({5, 4}, -0.45f, 0.0f);
  if (!options.eyes) {
    place({3, 5}, 0.3f, 0.35f);
    place({3, 6}, -0.3f, 0.35f);
  }
  model.meshes.push_back(std::move(skin));

  if (options.eyes) {
    for (const bool left : {true, false}) {
      const float x = left ? 0.3f : -0.3f;
      std::uint32_t front = 0;
      model.meshes.push_back(sphere(left ? "left_eye" : "right_eye", left ? PartRole::kLeftEye : PartRole::kRightEye,
                                    {x, 0.35f, height(x, 0.35f) - 0.13f}, 0.12f, &front));
      model.feature_points.push_back({{3, static_cast<std::uint8_t>(left ? 5 : 6)},
                                      static_cast<std::uint32_t>(model.meshes.size() - 1), front});
    }
  }
  if (options.teeth) {
    const float z = height(0, mouth_y) - 0.06f;
    model.meshes.push_back(strip("upper_teeth", PartRole::kUpperTeeth, -0.25f, 0.25f, mouth_y + 0.03f, z - 0.1f, z, 9, 3));
    model.meshes.push_back(strip("lower_teeth", PartRole::kLowerTeeth, -0.25f, 0.25f, mouth_y - 0.03f, z - 0.1f, z, 9, 3));
  }
  if (options.tongue) {
    const float z = height(0, mouth_y) - 0.1f;
    model.meshes.push_back(strip("tongue", PartRole::kTongue, -0.16f, 0.16f, mouth_y - 0.06f, z - 0.3f, z, 7, 6));
    const auto m = static_cast<std::uint32_t>(model.meshes.size() - 1);
    const int nx = 7;
    model.feature_points.push_back({{6, 1}, m, static_cast<std::uint32_t>(5 * nx + 3)});  // tip: front centre
    model.feature_points.push_back({{6, 2}, m, static_cast<std::uint32_t>(2 * nx + 3)});  // body centre
    model.feature_points.push_back({{6, 3}, m, static_cast<std::uint32_t>(3 * nx + 6)});  // left border (+x)
    model.feature_points.push_back({{6, 4}, m, static_cast<std::uint32_t>(3 * nx + 0)});  // right border
  }
  model.validateFeaturePoints(model.name);
  return model;
}

}  // namespace mien::face::offline
