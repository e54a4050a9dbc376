#include "face/offline/influence_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "config/error.h"
#include "face/offline/geodesic.h"
#include "face/offline/procedural_face.h"
#include "face/deformer.h"
#include "tests/face/face_fixtures.h"

namespace mien::face::offline {
namespace {

float weightOf(const InfluenceTable& table, FdpId fdp, int axis, std::uint32_t mesh, std::uint32_t vertex) {
  const InfluenceRegion* region = table.find(fdp, axis, mesh);
  if (!region) return 0;
  for (const InfluenceEntry& e : table.entries(region[0])) {
    if (e.vertex == vertex) return e.weight;
  }
  return 0;
}

// Two FDPs (2.4 and 2.5 unless named) at x = 0 and x = 4 on a strip from x = -1 to 5 (vertex i at
// x = i - 1).
FaceModel lineModel(FdpId first = {2, 4}, FdpId second = {2, 5}) {
  FaceModel model;
  model.name = "line";
  model.meshes.push_back(test::strip(7, -1, 50));
  model.feature_points.push_back({first, 0, 1});
  model.feature_points.push_back({second, 0, 5});
  test::addFapuPoints(model);
  return model;
}

TEST(Influence, PaperWeightsLineByHand) {
  const FaceModel model = lineModel();
  const InfluenceTable table =
      buildInfluence(model, {.weights = InfluenceOptions::Weights::kPaper, .radius_es = 10, .smoothing_es = 0});
  const float pi = std::numbers::pi_v<float>;
  // x pass (FAP 6 moves 2.4 along x, FAP 7 2.5). Vertex x = 1: both FDPs influence it; 2.4's
  // fellow 2.5 lies 4 away in P's direction: d = 4, W = sin(pi/2 * 3/4); 2.5's: W = sin(pi/2 * 1/4).
  // They sum to more than 1 and are divided by the sum.
  const float w1 = std::sin(pi / 2 * 0.75f), w2 = std::sin(pi / 2 * 0.25f);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 2), w1 / (w1 + w2));
  EXPECT_FLOAT_EQ(weightOf(table, {2, 5}, 0, 0, 2), w2 / (w1 + w2));
  // The midpoint: half each.
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 3), 0.5f);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 5}, 0, 0, 3), 0.5f);
  // Own vertices: 1 for the FDP, 0 for the other.
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 1), 1);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 5), 0);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 5}, 0, 0, 5), 1);
  // x = -1, outside: 2.5 is beyond 2.4's plane, a single candidate; d is the outward reach, the
  // search radius (10 ES0 = 20), as it exceeds 2.4's distance to 2.5 (4).
  const float outside = std::sin(pi / 2 * (1 - 1.0f / 20));
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 0), outside);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 5}, 0, 0, 0), 0);
  // x = 3 mirrors x = 1; x = 5 mirrors x = -1.
  EXPECT_FLOAT_EQ(weightOf(table, {2, 5}, 0, 0, 4), w1 / (w1 + w2));
  EXPECT_FLOAT_EQ(weightOf(table, {2, 5}, 0, 0, 6), outside);
  // The same in the y pass (FAPs 12 and 13 move 2.4 and 2.5 along y); no z pass for them.
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 1, 0, 2), w1 / (w1 + w2));
  EXPECT_EQ(table.find({2, 4}, 2, 0), nullptr);
}

// The default weights on the same line: between two FDPs the reach is the other FDP, as in the
// paper, and the shares are W² / ΣW², i.e. sin² and cos² of one angle, which sum to exactly 1.
TEST(Influence, NearestFellowWeightsLineByHand) {
  const FaceModel model = lineModel();
  const InfluenceTable table = buildInfluence(model, {.radius_es = 10, .smoothing_es = 0});
  const float pi = std::numbers::pi_v<float>;
  const float w1 = std::sin(pi / 2 * 0.75f), w2 = std::sin(pi / 2 * 0.25f);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 2), w1 * w1);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 5}, 0, 0, 2), w2 * w2);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 2) + weightOf(table, {2, 5}, 0, 0, 2), 1.0f);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 3), 0.5f);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 1), 1);
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 5), 0);
  // Outside, a single candidate keeps its own weight (its share of a total of W).
  EXPECT_FLOAT_EQ(weightOf(table, {2, 4}, 0, 0, 0), std::sin(pi / 2 * (1 - 1.0f / 20)));
  EXPECT_FLOAT_EQ(weightOf(table, {2, 5}, 0, 0, 4), w1 * w1);
}

// The inner brows on the same line (4.1 at x = 0, 4.2 at x = 4): in the x pass, where every
// influencing FDP is a brow, the shares follow the rounded ramp (influence_builder.h), by hand at
// h = 3/4 and 1/4 (both on its straight part, rounded over 0.05 at each end): (h - 0.025) / 0.95; in
// the y pass sin² and cos² as any other FDPs'. Outside, a single candidate keeps its own weight.
TEST(Influence, TheBrowsShareTheXPassAlongARamp) {
  const FaceModel model = lineModel({4, 1}, {4, 2});
  const InfluenceTable table = buildInfluence(model, {.radius_es = 10, .smoothing_es = 0});
  const float pi = std::numbers::pi_v<float>;
  const float r1 = (0.75f - 0.025f) / 0.95f, r2 = (0.25f - 0.025f) / 0.95f;
  EXPECT_FLOAT_EQ(weightOf(table, {4, 1}, 0, 0, 2), r1);
  EXPECT_FLOAT_EQ(weightOf(table, {4, 2}, 0, 0, 2), r2);
  EXPECT_FLOAT_EQ(weightOf(table, {4, 1}, 0, 0, 2) + weightOf(table, {4, 2}, 0, 0, 2), 1.0f);
  EXPECT_FLOAT_EQ(weightOf(table, {4, 2}, 0, 0, 4), r1);
  const float w1 = std::sin(pi / 2 * 0.75f);
  EXPECT_FLOAT_EQ(weightOf(table, {4, 1}, 1, 0, 2), w1 * w1);
  for (int axis = 0; axis < 2; ++axis) {
    EXPECT_FLOAT_EQ(weightOf(table, {4, 1}, axis, 0, 3), 0.5f);
    EXPECT_FLOAT_EQ(weightOf(table, {4, 1}, axis, 0, 1), 1);
    EXPECT_FLOAT_EQ(weightOf(table, {4, 1}, axis, 0, 5), 0);
    EXPECT_FLOAT_EQ(weightOf(table, {4, 1}, axis, 0, 0), std::sin(pi / 2 * (1 - 1.0f / 20)));
  }
}

// Two FDPs on one vertex (as Song's 2.4 and 8.3) are one point: one set of regions, under the
// lower id, and the point moves by the mean of the non-zero FAPs on it.
TEST(Influence, FdpsSharingAVertexAreOnePoint) {
  const auto lineWith = [](bool shared) {
    FaceModel model;
    model.name = "line";
    model.meshes.push_back(test::strip(7, -1, 50));
    model.feature_points.push_back({{2, 4}, 0, 1});
    model.feature_points.push_back({{2, 5}, 0, 5});
    model.feature_points.push_back({{8, 3}, 0, shared ? 1u : 3u});  // on 2.4's vertex, or apart
    test::addFapuPoints(model);
    return model;
  };
  const FaceModel model = lineWith(true);
  const InfluenceTable table = buildInfluence(model, {.radius_es = 10, .smoothing_es = 0});
  EXPECT_NE(table.find({2, 4}, 0, 0), nullptr);
  EXPECT_EQ(table.find({8, 3}, 0, 0), nullptr);
  EXPECT_EQ(table.find({8, 3}, 1, 0), nullptr);
  // 2.4's region is the one it has on the line without 8.3: sharing its vertex, 8.3 takes nothing.
  const InfluenceTable alone = buildInfluence(lineModel(), {.radius_es = 10, .smoothing_es = 0});
  ASSERT_NE(alone.find({2, 4}, 0, 0), nullptr);
  EXPECT_TRUE(std::ranges::equal(table.entries(*table.find({2, 4}, 0, 0)), alone.entries(*alone.find({2, 4}, 0, 0))));
  // Apart, 8.3 has regions of its own.
  EXPECT_NE(buildInfluence(lineWith(false), {.radius_es = 10, .smoothing_es = 0}).find({8, 3}, 0, 0), nullptr);

  FaceDeformer deformer(model, table);
  const float x = model.fdpPosition({2, 4})->x, mw = deformer.fapu().mw;
  deformer.apply(test::faps({{6, 100}}));  // stretch_l_cornerlip alone
  EXPECT_NEAR(deformer.featurePoint({2, 4}).x - x, 100 * mw, 1e-5f);
  deformer.apply(test::faps({{53, 100}}));  // stretch_l_cornerlip_o alone moves the same point
  EXPECT_NEAR(deformer.featurePoint({8, 3}).x - x, 100 * mw, 1e-5f);
  deformer.apply(test::faps({{6, 100}, {53, 100}}));  // both: once, not twice
  EXPECT_NEAR(deformer.featurePoint({2, 4}).x - x, 100 * mw, 1e-5f);
  deformer.apply(test::faps({{6, 100}, {53, 50}}));  // their mean
  EXPECT_NEAR(deformer.featurePoint({2, 4}).x - x, 75 * mw, 1e-5f);
}

// P = (1, 1) joined by edges to 2.4 at (0, 0), 2.5 at (4, 0) and 2.2 at (0, 3), which are
// joined to each other: path lengths are straight lines.
FaceModel fanModel() {
  FaceModel model;
  model.name = "fan";
  SubMesh mesh;
  mesh.positions = {{1, 1, 0}, {0, 0, 0}, {4, 0, 0}, {0, 3, 0}};
  mesh.triangles = {{1, 2, 0}, {2, 3, 0}, {3, 1, 0}};
  mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  model.meshes.push_back(mesh);
  model.feature_points = {{{2, 4}, 0, 1}, {{2, 5}, 0, 2}, {{2, 2}, 0, 3}};
  test::addFapuPoints(model);
  return model;
}

TEST(Influence, PaperBalancedDistanceWithThreeFdps) {
  const FaceModel model = fanModel();
  const InfluenceTable table =
      buildInfluence(model, {.weights = InfluenceOptions::Weights::kPaper, .radius_es = 10, .smoothing_es = 0});
  // y pass: all three. Closest 2.4 (sqrt 2); neither other is beyond its plane ((0,3).(-1,-1) < 0,
  // (4,0).(-1,-1) < 0); then 2.2 keeps 2.5 ((4,-3).(-1,2) < 0). Balanced distances, by hand:
  //   2.4: fellows 2.2 (3 away) and 2.5 (4), both at cos 1/sqrt 2 from P's direction: d = 3.5
  //   2.2: fellows 2.4 (3) and 2.5 (5), both at cos 2/sqrt 5: d = 4
  //   2.5: fellows 2.4 (4) and 2.2 (5), both at cos 3/sqrt 10: d = 4.5
  const float half_pi = std::numbers::pi_v<float> / 2;
  const float w24 = std::sin(half_pi * (1 - std::sqrt(2.0f) / 3.5f));
  const float w22 = std::sin(half_pi * (1 - std::sqrt(5.0f) / 4.0f));
  const float w25 = std::sin(half_pi * (1 - std::sqrt(10.0f) / 4.5f));
  const float sum = w24 + w22 + w25;
  ASSERT_GT(sum, 1.0f);
  EXPECT_NEAR(weightOf(table, {2, 4}, 1, 0, 0), w24 / sum, 1e-6f);
  EXPECT_NEAR(weightOf(table, {2, 2}, 1, 0, 0), w22 / sum, 1e-6f);
  EXPECT_NEAR(weightOf(table, {2, 5}, 1, 0, 0), w25 / sum, 1e-6f);
  EXPECT_GT(w24, w22);  // the nearest weighs most
  EXPECT_GT(w22, w25);
}

// The same fan with the default weights. Each FDP's reach towards P is where P's direction meets
// the nearest fellow's plane, d_ki / cos θ_ki, by hand:
//   2.4: 2.2 at 3, cos 1/sqrt 2 -> 3 sqrt 2 (2.5 gives 4 sqrt 2): W = sin(pi/2 * 2/3) = sin(pi/3)
//   2.2: 2.4 at 3, cos 2/sqrt 5 -> 3 sqrt 5 / 2 (2.5: 5 sqrt 5 / 2): W = sin(pi/2 * 1/3) = 1/2
//   2.5: 2.4 at 4, cos 3/sqrt 10 -> 4 sqrt 10 / 3 (2.2: 5 sqrt 10 / 3): W = sin(pi/2 * 1/4)
// They sum past 1: the total is 1, split as W² / ΣW².
TEST(Influence, NearestFellowReachWithThreeFdps) {
  const FaceModel model = fanModel();
  const InfluenceTable table = buildInfluence(model, {.radius_es = 10, .smoothing_es = 0});
  const float pi = std::numbers::pi_v<float>;
  const float w24 = std::sin(pi / 3), w22 = 0.5f, w25 = std::sin(pi / 8);
  const float squares = w24 * w24 + w22 * w22 + w25 * w25;
  EXPECT_NEAR(weightOf(table, {2, 4}, 1, 0, 0), w24 * w24 / squares, 1e-6f);
  EXPECT_NEAR(weightOf(table, {2, 2}, 1, 0, 0), w22 * w22 / squares, 1e-6f);
  EXPECT_NEAR(weightOf(table, {2, 5}, 1, 0, 0), w25 * w25 / squares, 1e-6f);
}

TEST(Influence, OwnVertexIsOneAndWeightsInRange) {
  for (int columns : {13, 41, 90}) {
    const FaceModel face = proceduralFace({.columns = columns});
    const InfluenceTable table = buildInfluence(face);
    ASSERT_FALSE(table.regions().empty());
    for (const InfluenceRegion& region : table.regions()) {
      const FeaturePoint* point = face.find(region.fdp);
      ASSERT_NE(point, nullptr);
      EXPECT_EQ(point->mesh, region.mesh);
      EXPECT_FLOAT_EQ(weightOf(table, region.fdp, region.axis, region.mesh, point->vertex), 1.0f)
          << region.fdp.text() << " " << axisName(region.axis) << " at " << columns;
      std::uint32_t last = 0;
      for (const InfluenceEntry& e : table.entries(region)) {
        EXPECT_GT(e.weight, 0.0f);
        EXPECT_LE(e.weight, 1.0f);
        if (&e != table.entries(region).data()) {
          EXPECT_GT(e.vertex, last);
        }
        last = e.vertex;
      }
    }
  }
}

// The jaw's regions carry the lower lip and chin whole, leave the upper lip and the lip corners.
TEST(Influence, TheJawRegionsCarryTheLowerLip) {
  const FaceModel face = proceduralFace({.columns = 41});
  const InfluenceTable table = buildInfluence(face);
  for (int axis = 0; axis < 3; ++axis) {
    const auto at = [&](FdpId id) { return weightOf(table, {2, 1}, axis, 0, face.find(id)->vertex); };
    EXPECT_FLOAT_EQ(at({2, 1}), 1) << axis;
    EXPECT_FLOAT_EQ(at({2, 3}), 1) << axis;
    EXPECT_FLOAT_EQ(at({8, 2}), 1) << axis;
    EXPECT_FLOAT_EQ(at({2, 10}), 1) << axis;
    EXPECT_EQ(at({2, 2}), 0) << axis;
    EXPECT_EQ(at({8, 1}), 0) << axis;
    EXPECT_EQ(at({2, 4}), 0) << axis;
    EXPECT_EQ(at({8, 3}), 0) << axis;
  }
}

// Except the jaw's regions (2.1), which carry the lower lip and chin FDPs (influence_builder.h).
TEST(Influence, OtherFdpsOfThePassGetZero) {
  const FaceModel face = proceduralFace({.columns = 41});
  const InfluenceTable table = buildInfluence(face);
  for (const InfluenceRegion& region : table.regions()) {
    if (region.fdp == FdpId{2, 1}) continue;
    for (const InfluenceRegion& other : table.regions()) {
      if (other.axis != region.axis || other.mesh != region.mesh || other.fdp == region.fdp) continue;
      const std::uint32_t v = face.find(other.fdp)->vertex;
      if (v == face.find(region.fdp)->vertex) continue;
      EXPECT_EQ(weightOf(table, region.fdp, region.axis, region.mesh, v), 0.0f)
          << region.fdp.text() << " on " << other.fdp.text() << " axis " << axisName(region.axis);
    }
  }
}

TEST(Influence, WeightsFallWithDistance) {
  const FaceModel face = proceduralFace({.columns = 61, .eyes = false, .teeth = false, .tongue = false});
  const InfluenceTable table = buildInfluence(face);
  GeodesicSolver solver(face.meshes[0].positions, face.meshes[0].triangles);
  std::vector<Reached> reached;
  for (const InfluenceRegion& region : table.regions()) {
    solver.distancesWithin(face.find(region.fdp)->vertex, 10, reached);
    std::map<std::uint32_t, float> distance;
    for (const Reached& r : reached) distance[r.vertex] = r.distance;
    float far = 0;
    for (const InfluenceEntry& e : table.entries(region)) far = std::max(far, distance.at(e.vertex));
    // Mean weight in the nearest quarter of the region's reach above that of the farthest quarter.
    std::array<double, 4> sum{}, count{};
    for (const InfluenceEntry& e : table.entries(region)) {
      const auto band = std::min<std::size_t>(3, static_cast<std::size_t>(4 * distance.at(e.vertex) / far));
      sum[band] += e.weight;
      count[band] += 1;
    }
    ASSERT_GT(count[0], 0) << region.fdp.text();
    if (count[3] > 0) {
      EXPECT_GT(sum[0] / count[0], sum[3] / count[3]) << region.fdp.text() << " " << axisName(region.axis);
    }
  }
}

TEST(Influence, MostlyContinuousAcrossTheSkin) {
  // The paper's set selection is discrete: an FDP that leaves a vertex's set takes its weight with
  // it. We bound how often that shows: the share of (region, edge) pairs whose two ends differ by
  // more than 0.5 (measured 0.46 % at 121 columns when this test was written).
  const FaceModel face = proceduralFace({.columns = 121, .eyes = false, .teeth = false, .tongue = false});
  const InfluenceTable table = buildInfluence(face);
  GeodesicSolver solver(face.meshes[0].positions, face.meshes[0].triangles);
  std::vector<float> w(face.meshes[0].positions.size());
  std::size_t edges = 0, jumps = 0;
  for (const InfluenceRegion& region : table.regions()) {
    std::fill(w.begin(), w.end(), 0.0f);
    for (const InfluenceEntry& e : table.entries(region)) w[e.vertex] = e.weight;
    for (const InfluenceEntry& e : table.entries(region)) {
      for (std::uint32_t u : solver.neighbours(e.vertex)) {
        ++edges;
        jumps += std::abs(w[e.vertex] - w[u]) > 0.5f;
      }
    }
  }
  const double share = static_cast<double>(jumps) / static_cast<double>(edges);
  std::printf("influence continuity: %zu of %zu region edges jump by more than 0.5 (%.3f %%)\n", jumps, edges,
              100 * share);
  EXPECT_LT(share, 0.01);
}

TEST(Influence, OverlapNeverPushesPastTheFdps) {
  // Move every FDP of the y pass by the same amount: no vertex moves farther (convex combination).
  // The jaw's region (2.1) is a motion of its own that the lower lip's regions ride on: left out.
  const FaceModel face = proceduralFace({.columns = 41, .eyes = false, .teeth = false, .tongue = false});
  const InfluenceTable table = buildInfluence(face);
  std::vector<float> total(face.meshes[0].positions.size(), 0.0f);
  for (const InfluenceRegion& region : table.regions()) {
    if (region.axis != 1 || region.fdp == FdpId{2, 1}) continue;
    for (const InfluenceEntry& e : table.entries(region)) total[e.vertex] += e.weight;
  }
  for (std::size_t v = 0; v < total.size(); ++v) {
    bool own = false;
    for (const FeaturePoint& p : face.feature_points) own = own || (p.mesh == 0 && p.vertex == v);
    if (!own) {
      EXPECT_LE(total[v], 1.0f + 1e-6f) << "vertex " << v;
    }
  }
}

TEST(Influence, MirrorSymmetricMeshGetsMirroredWeights) {
  const FaceModel face = proceduralFace({.columns = 41, .eyes = false, .teeth = false, .tongue = false});
  const InfluenceTable table = buildInfluence(face);
  const SubMesh& skin = face.meshes[0];
  std::map<std::tuple<int, int, int>, std::uint32_t> at;  // rest position (1e-4 grid) -> vertex
  const auto key = [](glm::vec3 p) {
    return std::tuple(static_cast<int>(std::lround(p.x * 1e4f)), static_cast<int>(std::lround(p.y * 1e4f)),
                      static_cast<int>(std::lround(p.z * 1e4f)));
  };
  for (std::uint32_t v = 0; v < skin.positions.size(); ++v) at[key(skin.positions[v])] = v;
  const std::map<std::string, std::string> pairs = {
      {"2.4", "2.5"}, {"2.6", "2.7"}, {"2.8", "2.9"}, {"8.3", "8.4"}, {"8.5", "8.6"}, {"8.7", "8.8"},
      {"3.1", "3.2"}, {"3.3", "3.4"}, {"4.1", "4.2"}, {"4.3", "4.4"}, {"4.5", "4.6"}, {"5.1", "5.2"},
      {"5.3", "5.4"}, {"9.1", "9.2"}};
  const auto mirrorId = [&](FdpId id) {
    for (const auto& [a, b] : pairs) {
      if (id.text() == a) return *parseFdpId(b);
      if (id.text() == b) return *parseFdpId(a);
    }
    return id;
  };
  int compared = 0;
  for (const InfluenceRegion& region : table.regions()) {
    const FdpId mirror = mirrorId(region.fdp);
    for (const InfluenceEntry& e : table.entries(region)) {
      glm::vec3 p = skin.positions[e.vertex];
      p.x = -p.x;
      const auto it = at.find(key(p));
      ASSERT_NE(it, at.end());
      EXPECT_NEAR(weightOf(table, mirror, region.axis, 0, it->second), e.weight, 1e-4f)
          << region.fdp.text() << " vs " << mirror.text() << " axis " << axisName(region.axis);
      ++compared;
    }
  }
  EXPECT_GT(compared, 1000);
}

TEST(Influence, RigidPartsAndWarnings) {
  const FaceModel full = proceduralFace({.columns = 21});
  const InfluenceTable table = buildInfluence(full);
  EXPECT_TRUE(table.warnings().empty());
  EXPECT_TRUE(table.rigid().has_left_eye && table.rigid().has_right_eye && table.rigid().has_jaw);
  EXPECT_EQ(table.rigid().tongue_mesh, 5);
  EXPECT_NEAR(table.rigid().left_eye_centre.x, 0.3f, 1e-5f);  // the sphere's centre
  EXPECT_FALSE(table.rigid().neck_from_fdp);
  // Tongue FDPs get regions on the tongue only; skin FDPs on the skin only.
  EXPECT_NE(table.find({6, 1}, 1, 5), nullptr);
  for (const InfluenceRegion& region : table.regions()) EXPECT_EQ(region.mesh, region.fdp.group == 6 ? 5u : 0u);

  const FaceModel bare = proceduralFace({.columns = 21, .eyes = false, .teeth = false, .tongue = false});
  const InfluenceTable bare_table = buildInfluence(bare);
  const std::vector<std::string> warnings(bare_table.warnings().begin(), bare_table.warnings().end());
  EXPECT_EQ(warnings, (std::vector<std::string>{"no left_eye mesh: FAPs 23, 25 and 27 do nothing",
                                                "no right_eye mesh: FAPs 24, 26 and 28 do nothing",
                                                "no lower_teeth mesh: FAPs 3, 14 and 15 move the skin only",
                                                "no tongue mesh: FAPs 43 to 47 do nothing"}));
}

TEST(Influence, MissingFapuPointsAreRejected) {
  FaceModel model;
  model.name = "bare";
  model.meshes.push_back(test::strip(4, 0, 1));
  try {
    buildInfluence(model);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "face::computeFapu(): feature points for FAPU of bare, expected 3.1/3.3 or 3.2/3.4, 3.5, 3.6, 9.15, "
                 "2.2, 8.3 and 8.4 but got none for 3.1 and 3.3 (or 3.2 and 3.4), 3.5, 3.6, 9.15, 2.2, 8.3, 8.4");
  }
}

}  // namespace
}  // namespace mien::face::offline
