#include "face/offline/geodesic.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "face/offline/procedural_face.h"

namespace mien::face::offline {
namespace {

// A 3 x 3 grid, unit spacing, each square split along its (i, j)-(i+1, j+1) diagonal.
std::map<std::uint32_t, float> gridDistances(std::uint32_t source, float radius) {
  std::vector<glm::vec3> p;
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) p.push_back({i, j, 0});
  }
  std::vector<glm::uvec3> t;
  for (std::uint32_t j = 0; j < 2; ++j) {
    for (std::uint32_t i = 0; i < 2; ++i) {
      const std::uint32_t a = j * 3 + i;
      t.push_back({a, a + 1, a + 4});
      t.push_back({a, a + 4, a + 3});
    }
  }
  GeodesicSolver solver(p, t);
  std::vector<Reached> out;
  solver.distancesWithin(source, radius, out);
  std::map<std::uint32_t, float> result;
  for (const Reached& r : out) result[r.vertex] = r.distance;
  EXPECT_EQ(out.front().vertex, source);
  for (std::size_t i = 1; i < out.size(); ++i) EXPECT_LE(out[i - 1].distance, out[i].distance);
  return result;
}

TEST(Geodesic, GridByHand) {
  const auto d = gridDistances(0, 100);
  ASSERT_EQ(d.size(), 9u);
  EXPECT_FLOAT_EQ(d.at(0), 0);
  EXPECT_FLOAT_EQ(d.at(2), 2);                             // along the bottom edge
  EXPECT_FLOAT_EQ(d.at(4), std::sqrt(2.0f));               // one diagonal
  EXPECT_FLOAT_EQ(d.at(8), 2 * std::sqrt(2.0f));           // two diagonals
  EXPECT_FLOAT_EQ(d.at(7), 1 + std::sqrt(2.0f));           // diagonal then up
  EXPECT_FLOAT_EQ(d.at(5), 1 + std::sqrt(2.0f));           // (2, 1): diagonal then right
}

TEST(Geodesic, RadiusLimitIsInclusiveAndScratchIsReset) {
  const auto near = gridDistances(0, 1.0f);
  EXPECT_EQ(near.size(), 3u);  // itself, (1, 0) and (0, 1)
  const auto again = gridDistances(0, 100);
  EXPECT_EQ(again.size(), 9u);
  const auto centre = gridDistances(4, 1.0f);
  EXPECT_EQ(centre.size(), 5u);  // 4 neighbours at distance 1; the diagonals are sqrt(2)
}

TEST(Geodesic, PathsGoAroundTheMouth) {
  const FaceModel face = proceduralFace({.columns = 41, .eyes = false, .teeth = false, .tongue = false});
  const SubMesh& skin = face.meshes[0];
  GeodesicSolver solver(skin.positions, skin.triangles);
  std::vector<Reached> out;
  const std::uint32_t upper = face.find({2, 2})->vertex, lower = face.find({2, 3})->vertex;
  solver.distancesWithin(upper, 10, out);
  float across = -1;
  for (const Reached& r : out) {
    if (r.vertex == lower) across = r.distance;
  }
  const float straight = glm::distance(skin.positions[upper], skin.positions[lower]);
  EXPECT_LT(straight, 0.02f);  // the lips nearly touch
  EXPECT_GT(across, 0.55f);  // round a mouth corner at |x| = 0.3: at least 2 * 0.3 minus a cell
}

}  // namespace
}  // namespace mien::face::offline
