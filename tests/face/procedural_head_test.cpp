// The procedural head's invariants: every FDP, plausible FAPU, the neutral pose, symmetry, clean mesh.
#include "face/offline/procedural_head.h"

#include <gtest/gtest.h>

#include <set>

#include "face/offline/mesh_check.h"

namespace mien::face {
namespace {

using namespace offline;

const FaceModel& head() {
  static const FaceModel model = makeProceduralHead();
  return model;
}
glm::vec3 at(std::uint8_t g, std::uint8_t k) { return *head().fdpPosition({g, k}); }

TEST(ProceduralHead, HasEveryFeaturePointAndEveryPart) {
  EXPECT_EQ(head().feature_points.size(), 84u);
  for (const FdpInfo& fdp : fdpTable()) EXPECT_TRUE(head().find(fdp.id)) << fdp.id.text();
  for (PartRole role : {PartRole::kSkin, PartRole::kLeftEye, PartRole::kRightEye, PartRole::kUpperTeeth,
                        PartRole::kLowerTeeth, PartRole::kTongue}) {
    EXPECT_TRUE(head().part(role)) << roleName(role);
  }
  EXPECT_GT(head().vertexCount(), 5000u);
  EXPECT_LT(head().vertexCount(), 25000u);
}

TEST(ProceduralHead, FapuArePositiveAndAdultSized) {
  const Fapu fapu = computeFapu(head());  // millimetres
  EXPECT_NEAR(fapu.irisd * 1024, 11.8, 0.05);  // eyelids tangent to an 11.8 mm iris
  EXPECT_NEAR(fapu.es * 1024, 64, 3);
  EXPECT_NEAR(fapu.mw * 1024, 52, 4);
  EXPECT_GT(fapu.ens * 1024, 35);
  EXPECT_LT(fapu.ens * 1024, 50);
  EXPECT_GT(fapu.mns * 1024, 15);
  EXPECT_LT(fapu.mns * 1024, 30);
  EXPECT_FALSE(head().declared_fapu);
}

TEST(ProceduralHead, NeutralPose) {
  // Lips touch: 2.2 and 2.3 are two vertices at one place (the mouth slit); so are 2.6/2.8, 2.7/2.9.
  EXPECT_NE(head().find({2, 2})->vertex, head().find({2, 3})->vertex);
  EXPECT_LT(glm::distance(at(2, 2), at(2, 3)), 0.01f);
  EXPECT_LT(glm::distance(at(2, 6), at(2, 8)), 0.01f);
  // The lip line is horizontal, at the height of the corners.
  EXPECT_NEAR(at(2, 4).y, at(2, 2).y, 0.5f);
  // Eyes open, lids tangent to the iris, the pupil midway.
  EXPECT_NEAR(at(3, 1).y - at(3, 3).y, 11.8f, 0.05f);
  EXPECT_NEAR(at(3, 5).y, 0.5f * (at(3, 1).y + at(3, 3).y), 0.05f);
  EXPECT_NEAR(at(3, 5).x, at(3, 1).x, 1.0f);
  // Gaze along +z: the pupil is the eyeball's front-most point.
  const SubMesh& eye = *head().part(PartRole::kLeftEye);
  for (const glm::vec3& p : eye.positions) EXPECT_LE(p.z, at(3, 5).z + 1e-4f);
  // Teeth closed: upper meet lower.
  EXPECT_NEAR(at(9, 10).y, at(9, 11).y, 1.0f);
  // The tongue's tip behind the lower incisors, about where the teeth meet.
  EXPECT_LT(at(6, 1).z, at(9, 11).z);
  EXPECT_NEAR(at(6, 1).y, at(9, 11).y, 7.0f);
}

TEST(ProceduralHead, FeaturePointPairsMirror) {
  const std::vector<std::pair<FdpId, FdpId>> pairs = {
      {{2, 4}, {2, 5}},   {{2, 6}, {2, 7}},   {{2, 8}, {2, 9}},   {{2, 11}, {2, 12}}, {{2, 13}, {2, 14}},
      {{3, 1}, {3, 2}},   {{3, 3}, {3, 4}},   {{3, 5}, {3, 6}},   {{3, 7}, {3, 12}},  {{3, 9}, {3, 10}},
      {{3, 11}, {3, 8}},  {{3, 13}, {3, 14}}, {{4, 1}, {4, 2}},   {{4, 3}, {4, 4}},   {{4, 5}, {4, 6}},
      {{5, 1}, {5, 2}},   {{5, 3}, {5, 4}},   {{6, 3}, {6, 4}},   {{8, 3}, {8, 4}},   {{8, 5}, {8, 6}},
      {{8, 7}, {8, 8}},   {{8, 10}, {8, 9}},  {{9, 1}, {9, 2}},   {{9, 5}, {9, 4}},   {{9, 7}, {9, 6}},
      {{9, 13}, {9, 14}}, {{10, 1}, {10, 2}}, {{10, 3}, {10, 4}}, {{10, 5}, {10, 6}}, {{10, 7}, {10, 8}},
      {{10, 9}, {10, 10}}, {{11, 3}, {11, 2}}};
  for (const auto& [left, right] : pairs) {
    const glm::vec3 l = *head().fdpPosition(left), r = *head().fdpPosition(right);
    EXPECT_GT(l.x, 0) << left.text() << " is on the face's left (+x)";
    EXPECT_LT(glm::distance(l, glm::vec3(-r.x, r.y, r.z)), 0.05f) << left.text() << " / " << right.text();
  }
  for (FdpId id : {FdpId{2, 1}, {2, 2}, {2, 3}, {2, 10}, {8, 1}, {8, 2}, {9, 3}, {9, 12}, {9, 15}, {11, 1}, {11, 4}, {11, 6}}) {
    EXPECT_NEAR(head().fdpPosition(id)->x, 0, 0.05f) << id.text();
  }
}

TEST(ProceduralHead, CleanMeshesFacingOutward) {
  for (const SubMesh& mesh : head().meshes) {
    SubMesh copy = mesh;
    std::vector<std::string> warnings;
    checkMesh(copy, "procedural", warnings);
    EXPECT_TRUE(warnings.empty()) << mesh.name << ": " << (warnings.empty() ? "" : warnings[0]);
    for (const glm::uvec3& t : mesh.triangles) {
      const float area = 0.5f * glm::length(glm::cross(mesh.positions[t.y] - mesh.positions[t.x],
                                                       mesh.positions[t.z] - mesh.positions[t.x]));
      ASSERT_GT(area, 1e-6f) << mesh.name;
    }
    EXPECT_EQ(mesh.normals.size(), mesh.positions.size());
    EXPECT_EQ(mesh.colors.size(), mesh.positions.size());
  }
  // Closed parts enclose positive volume (outward winding); the mouth pouch faces inward.
  const auto volume = [](const SubMesh& mesh) {
    double v = 0;
    for (const glm::uvec3& t : mesh.triangles) {
      v += glm::dot(glm::dvec3(mesh.positions[t.x]), glm::cross(glm::dvec3(mesh.positions[t.y]), glm::dvec3(mesh.positions[t.z])));
    }
    return v / 6;
  };
  for (PartRole role : {PartRole::kLeftEye, PartRole::kRightEye, PartRole::kUpperTeeth, PartRole::kLowerTeeth, PartRole::kTongue}) {
    EXPECT_GT(volume(*head().part(role)), 0) << roleName(role);
  }
  // The open skin: normals point out at the nose, the top and the back of the head.
  const auto normal = [](std::uint8_t g, std::uint8_t k) {
    const FeaturePoint& p = *head().find({g, k});
    return head().meshes[p.mesh].normals[p.vertex];
  };
  EXPECT_GT(normal(9, 3).z, 0.5f);
  EXPECT_GT(normal(11, 4).y, 0.5f);
  EXPECT_LT(normal(11, 6).z, -0.5f);
  EXPECT_GT(normal(10, 1).x, 0.3f);
}

TEST(ProceduralHead, EyesPaintPupilIrisAndSclera) {
  const SubMesh& eye = *head().part(PartRole::kLeftEye);
  std::set<std::tuple<float, float, float>> colors;
  for (const glm::vec3& c : eye.colors) colors.insert({c.r, c.g, c.b});
  EXPECT_GE(colors.size(), 3u);
  const glm::vec3 pupil = eye.colors[head().find({3, 5})->vertex];
  for (const glm::vec3& c : eye.colors) EXPECT_GE(c.r + c.g + c.b, pupil.r + pupil.g + pupil.b);
  ASSERT_TRUE(eye.pivot);
  for (const glm::vec3& p : eye.positions) EXPECT_NEAR(glm::distance(p, *eye.pivot), 12.0f, 1e-3f);
}

TEST(ProceduralHead, Deterministic) {
  const FaceModel again = makeProceduralHead();
  ASSERT_EQ(again.meshes.size(), head().meshes.size());
  for (std::size_t m = 0; m < again.meshes.size(); ++m) {
    EXPECT_EQ(again.meshes[m].positions, head().meshes[m].positions);
    EXPECT_EQ(again.meshes[m].triangles, head().meshes[m].triangles);
  }
}

}  // namespace
}  // namespace mien::face
