// FDP placement from 68 landmarks: the landmark file's errors, and on the ICT FaceKit's neutral head
// and its 10 identities (shared data) the FDPs land where ISO/IEC 14496-2 Annex C puts them. FAPs
// fitted to FDP motion (fap_fit.h), by hand.
#include "face/offline/fdp_placement.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <tuple>

#include "config/error.h"
#include "face/offline/face_loader.h"
#include "face/offline/fap_fit.h"
#include "tests/face/face_fixtures.h"
#include "tests/support/shared_data.h"

namespace mien::face {
namespace {

using namespace offline;
namespace fs = std::filesystem;

constexpr float kTolerance = 0.2f;  // 2 mm in the ICT head's centimetres

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MIEN_BINARY_DIR) / "tests" / "fdp_placement_scratch";
  fs::create_directories(dir);
  return dir / name;
}

std::string inputError(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
  try {
    readLandmarks(file);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Landmarks, ListOrObjectAndTheirErrors) {
  std::string list = "[";
  for (int i = 0; i < 68; ++i) list += (i ? "," : "") + std::to_string(100 + i);
  list += "]";
  const fs::path plain = scratch("plain.json"), object = scratch("object.json");
  std::ofstream(plain, std::ios::binary) << list;
  std::ofstream(object, std::ios::binary) << "{\"other\": 1, \"idx_to_landmark_verts\": " << list << "}";
  EXPECT_EQ(readLandmarks(plain)[67], 167u);
  EXPECT_EQ(readLandmarks(object), readLandmarks(plain));
  const fs::path bad = scratch("bad.json");
  EXPECT_EQ(inputError(bad, "[1, 2, 3]"),
            bad.string() +
                ": face::offline::readLandmarks(): landmarks, expected a list of 68 "
                "vertex indices but got a list of 3");
  EXPECT_EQ(inputError(bad, "{\"a\": 1}"),
            bad.string() +
                ": face::offline::readLandmarks(): landmarks, expected a list of 68 "
                "vertex indices, or an object with idx_to_landmark_verts but got an "
                "object without it");
  EXPECT_EQ(inputError(bad, "[" + std::string(list.begin() + 1, list.end() - 5) + ", -1]"),
            bad.string() +
                ": face::offline::readLandmarks(): landmark 67, expected a vertex index (a whole number "
                ">= 0) but got -1");
}

const FaceModel& ictNeutral(const fs::path& file) {
  static const FaceModel model = loadFaceModel(file.string(), {}, nullptr);
  return model;
}

const SubMesh* meshNamed(const FaceModel& model, const std::string& name) {
  for (const SubMesh& mesh : model.meshes) {
    if (mesh.name == name) return &mesh;
  }
  return nullptr;
}

glm::vec3 placedAt(const FaceModel& model, const FdpPlacement& placement, FdpId id) {
  for (const FeaturePoint& p : placement.placed) {
    if (p.id == id) return model.meshes[p.mesh].positions[p.vertex];
  }
  ADD_FAILURE() << "FDP " << id.text() << " not placed";
  return glm::vec3(0.0f);
}

// The MPEG-4 checks on one head of the ICT topology.
void checkIctHead(const FaceModel& model, const Landmarks& landmarks, const std::string& what) {
  SCOPED_TRACE(what);
  const FdpPlacement placement = placeFdps(model, landmarks);
  const auto at = [&](FdpId id) { return placedAt(model, placement, id); };
  const SubMesh& face = *meshNamed(model, "M_Face");
  const auto landmark = [&](int i) {
    const std::uint32_t source = landmarks[static_cast<std::size_t>(i)];
    const auto it = std::find(face.source_vertices.begin(), face.source_vertices.end(), source);
    return face.positions[static_cast<std::size_t>(it - face.source_vertices.begin())];
  };
  const float mid = (landmark(27).x + landmark(28).x + landmark(29).x + landmark(30).x) / 4;
  std::string missing;
  for (const auto& [id, why] : placement.missing) missing += id.text() + " (" + why + ") ";
  EXPECT_GE(placement.placed.size(), 80u) << missing;

  // 2.1, the bottom of the chin: on the midline, and no midline vertex of the chin's front (facing
  // forward more than down, z within 1 cm of 2.1's) lies lower.
  const glm::vec3 chin = at({2, 1});
  EXPECT_NEAR(chin.x, mid, kTolerance);
  for (std::size_t v = 0; v < face.positions.size(); ++v) {
    const glm::vec3 p = face.positions[v];
    const glm::vec3 n = face.normals[v];
    if (std::abs(p.x - mid) > kTolerance || n.z < -n.y || p.z < chin.z - 1.0f) continue;
    EXPECT_GE(p.y, chin.y - kTolerance) << "vertex " << v;
  }
  // 3.5 / 3.6, the pupil centres: on the iris, on the axis of the gaze at rest (+z) through the
  // eyeball's centre, in front.
  for (const auto& [id, iris_name, sclera_name] : {std::tuple{FdpId{3, 5}, "M_IrisLeft", "M_ScleraLeft"},
                                                   std::tuple{FdpId{3, 6}, "M_IrisRight", "M_ScleraRight"}}) {
    const SubMesh& iris = *meshNamed(model, iris_name);
    const SubMesh& sclera = *meshNamed(model, sclera_name);
    glm::vec3 centre(0.0f);
    for (const glm::vec3& p : sclera.positions) centre += p;
    centre /= static_cast<float>(sclera.positions.size());
    float front = 0;
    for (const glm::vec3& p : iris.positions) front = std::max(front, p.z - centre.z);
    const glm::vec3 pupil = at(id);
    EXPECT_LT(std::hypot(pupil.x - centre.x, pupil.y - centre.y), kTolerance) << id.text();
    EXPECT_GT(pupil.z - centre.z, front - kTolerance) << id.text();
    EXPECT_EQ((id == FdpId{3, 5}), (pupil.x > mid)) << id.text();
    bool on_iris = false;
    for (const FeaturePoint& p : placement.placed) on_iris |= p.id == id && &model.meshes[p.mesh] == &iris;
    EXPECT_TRUE(on_iris) << id.text();
  }
  // 9.3, the nose tip: the most forward point of the nose.
  float tip_z = -1e9f;
  for (const glm::vec3& p : face.positions) {
    if (glm::distance(p, landmark(30)) < 3.0f) tip_z = std::max(tip_z, p.z);
  }
  EXPECT_NEAR(at({9, 3}).z, tip_z, kTolerance);
  EXPECT_NEAR(at({9, 3}).x, mid, kTolerance);
  // 8.1 / 8.2, the outer lip contour's middle points: on the midline, above / below the inner lip.
  EXPECT_NEAR(at({8, 1}).x, mid, kTolerance);
  EXPECT_NEAR(at({8, 2}).x, mid, kTolerance);
  EXPECT_LT(glm::distance(at({8, 1}), landmark(51)), kTolerance);
  EXPECT_LT(glm::distance(at({8, 2}), landmark(57)), kTolerance);
  EXPECT_GT(at({8, 1}).y, at({2, 2}).y);
  EXPECT_LT(at({8, 2}).y, at({2, 3}).y);
  // FAPU come out positive and the sidecar loads back onto the model.
  FaceModel placed = model;
  placed.feature_points = placement.placed;
  placed.validateFeaturePoints(what);
  const Fapu fapu = computeFapu(placed);
  EXPECT_GT(fapu.irisd, 0);
  EXPECT_GT(fapu.ens, 0);
  EXPECT_GT(fapu.mns, 0);
}

TEST(IctFaceKit, PlacesTheFdpsOnTheNeutralAndEveryIdentity) {
  MIEN_REQUIRE_SHARED_DATA(neutral, "ict-facekit/generic_neutral_mesh.obj");
  MIEN_REQUIRE_SHARED_DATA(indices, "ict-facekit/vertex_indices.json");
  const Landmarks landmarks = readLandmarks(indices);
  const FaceModel& model = ictNeutral(neutral);
  checkIctHead(model, landmarks, "neutral");
  for (int i = 0; i < 10; ++i) {
    const std::string name = "ict-facekit/identities/identity00" + std::to_string(i) + ".obj";
    MIEN_REQUIRE_SHARED_DATA(identity, name);
    checkIctHead(readObjPose(model, identity), landmarks, name);
  }
}

TEST(IctFaceKit, SidecarLoadsBack) {
  MIEN_REQUIRE_SHARED_DATA(neutral, "ict-facekit/generic_neutral_mesh.obj");
  MIEN_REQUIRE_SHARED_DATA(indices, "ict-facekit/vertex_indices.json");
  const FaceModel& model = ictNeutral(neutral);
  const FdpPlacement placement = placeFdps(model, readLandmarks(indices));
  const fs::path sidecar = scratch("ict.fdp.json");
  writeFdpSidecar(model, placement, sidecar);
  std::vector<std::string> warnings;
  const FaceModel loaded = loadFaceModel(neutral.string(), {.fdp_sidecar = sidecar}, &warnings);
  EXPECT_EQ(loaded.feature_points.size(), placement.placed.size());
  EXPECT_EQ(loaded.part(PartRole::kLeftEye)->name.find("Left") != std::string::npos, true);
  EXPECT_NE(loaded.part(PartRole::kTongue), nullptr);
}

TEST(IctFaceKit, AHeadWithoutTeethReportsTheirFdpsMissing) {
  MIEN_REQUIRE_SHARED_DATA(neutral, "ict-facekit/generic_neutral_mesh.obj");
  MIEN_REQUIRE_SHARED_DATA(indices, "ict-facekit/vertex_indices.json");
  FaceModel model = ictNeutral(neutral);
  std::erase_if(model.meshes, [](const SubMesh& mesh) { return mesh.name == "M_Teeth"; });
  const FdpPlacement placement = placeFdps(model, readLandmarks(indices));
  std::vector<std::string> missing;
  for (const auto& [id, why] : placement.missing) {
    if (id.group == 9) missing.push_back(id.text() + ": " + why);
  }
  EXPECT_EQ(missing, (std::vector<std::string>{"9.8: no teeth mesh", "9.9: no teeth mesh",
                                               "9.10: no teeth mesh", "9.11: no teeth mesh"}));
  for (const FeaturePoint& p : placement.placed)
    EXPECT_FALSE(p.id.group == 9 && p.id.index >= 8 && p.id.index <= 11);
}

}  // namespace
}  // namespace mien::face

namespace mien::face {
namespace {

// FAPs from FDP motion, by hand: FAPU points ES0 = 2, MNS0 = 0.3, MW0 = 1 (face_fixtures.h), 2.2
// down by 0.3 (= MNS0: FAP 4 lower_t_midlip = 1024), 8.3 out by 0.5 (half MW0: FAP 53
// stretch_l_cornerlip_o = 512), 8.4 down by 0.1 (FAP 60 raise_r_cornerlip_o, MNS: -341.33).
TEST(FapFit, ValuesFromFdpMotionAndBack) {
  FaceModel neutral;
  neutral.name = "points";
  test::addFapuPoints(neutral);
  FaceModel posed = neutral;
  const auto move = [&](FdpId id, glm::vec3 by) {
    const FeaturePoint* p = posed.find(id);
    posed.meshes[p->mesh].positions[p->vertex] += by;
  };
  move({2, 2}, {0, -0.3f, 0});
  move({8, 3}, {0.5f, 0, 0});
  move({8, 4}, {0, -0.1f, 0});
  const FapValues values = offline::fitFaps(neutral, posed);
  EXPECT_NEAR(values[4 - 1], 1024, 1e-2);
  EXPECT_NEAR(values[53 - 1], 512, 1e-2);
  EXPECT_NEAR(values[60 - 1], -341.33, 1e-2);
  EXPECT_EQ(values[3 - 1], 0);  // no 2.1: open_jaw stays 0
  int nonzero = 0;
  for (float v : values) nonzero += v != 0;
  EXPECT_EQ(nonzero, 3);  // 17, 54 and 59 read the same points along axes they did not move on
}

// The jaw carries the lower lip (fap_fit.h): 2.1 down by 0.3 (= MNS0: open_jaw 1024) and 2.3 down by
// 0.45 fit 2.3's FAP 5 (raise_b_midlip, +y) from the 0.15 beyond the jaw, -512; 2.2 (the upper lip,
// not carried) down by 0.3 is FAP 4 = 1024 whatever the jaw does; thrust 2.1 forward by 0.03 (FAP 14
// = 102.4) and 2.3 by as much: push_b_lip (16) 0.
TEST(FapFit, TheLowerLipIsReadRelativeToTheJaw) {
  FaceModel neutral;
  neutral.name = "points";
  neutral.feature_points = {{{2, 1}, 0, 0}, {{2, 3}, 0, 1}};
  SubMesh jaw;
  jaw.name = "jaw_points";
  jaw.positions = {{0, -0.6f, 0}, {0, 0.1f, 0}};
  neutral.meshes.push_back(jaw);
  test::addFapuPoints(neutral);
  FaceModel posed = neutral;
  const auto move = [&](FdpId id, glm::vec3 by) {
    const FeaturePoint* p = posed.find(id);
    posed.meshes[p->mesh].positions[p->vertex] += by;
  };
  move({2, 1}, {0, -0.3f, 0.03f});
  move({2, 3}, {0, -0.45f, 0.03f});
  move({2, 2}, {0, -0.3f, 0});
  const FapValues values = offline::fitFaps(neutral, posed);
  EXPECT_NEAR(values[3 - 1], 1024, 1e-2);
  EXPECT_NEAR(values[14 - 1], 102.4, 1e-2);
  EXPECT_NEAR(values[5 - 1], -512, 1e-2);
  EXPECT_NEAR(values[16 - 1], 0, 1e-2);
  EXPECT_NEAR(values[4 - 1], 1024, 1e-2);
  // The chin raised (open_jaw is unidirectional: 0): 2.3 is then read whole.
  FaceModel raised = neutral;
  raised.meshes[0].positions[0].y += 0.3f;
  raised.meshes[0].positions[1].y += 0.3f;
  const FapValues up = offline::fitFaps(neutral, raised);
  EXPECT_EQ(up[3 - 1], 0);
  EXPECT_NEAR(up[5 - 1], 1024, 1e-2);
}

// The tongue is read relative to the jaw's turn (fap_fit.h), as the deformer moves it: its own FAPs,
// then the jaw's turn about the pivot (10.9 and 10.10's midpoint, here (0, 0, -1)) by the angle whose
// arc at 2.1 is 2.1's drop. 2.1 at (0, -0.6, 0) drops by 0.3 (= MNS0: open_jaw 1024): radius
// |(-0.6, 1)| = 1.1662, angle 0.2572 rad. A tongue tip at (0, -0.4, 0.5) turned with the jaw alone has
// tongue FAPs 0 (read from its raw motion, y -0.3685: raise_tongue_tip would be -1258); raised by
// 0.03 first (raise_tongue_tip 102.4 MNS), then turned, it reads 102.4.
TEST(FapFit, TheTongueIsReadRelativeToTheJawsTurn) {
  FaceModel neutral;
  neutral.name = "points";
  SubMesh jaw;
  jaw.name = "jaw_points";
  jaw.positions = {{0, -0.6f, 0}, {1, 0, -1}, {-1, 0, -1}};
  SubMesh tongue;
  tongue.name = "tongue";
  tongue.role = PartRole::kTongue;
  tongue.positions = {{0, -0.4f, 0.5f}};
  neutral.meshes = {jaw, tongue};
  neutral.feature_points = {{{2, 1}, 0, 0}, {{10, 9}, 0, 1}, {{10, 10}, 0, 2}, {{6, 1}, 1, 0}};
  test::addFapuPoints(neutral);
  const glm::vec3 pivot(0, 0, -1);
  const float angle = 0.3f / std::sqrt(0.6f * 0.6f + 1.0f);
  const auto turned = [&](glm::vec3 p) {
    const glm::vec3 r = p - pivot;
    return pivot + glm::vec3(r.x, std::cos(angle) * r.y - std::sin(angle) * r.z,
                             std::sin(angle) * r.y + std::cos(angle) * r.z);
  };
  FaceModel posed = neutral;
  posed.meshes[0].positions[0].y -= 0.3f;
  posed.meshes[1].positions[0] = turned(neutral.meshes[1].positions[0]);
  const FapValues with_jaw = offline::fitFaps(neutral, posed);
  EXPECT_NEAR(with_jaw[3 - 1], 1024, 1e-2);
  EXPECT_NEAR(posed.meshes[1].positions[0].y - neutral.meshes[1].positions[0].y, -0.3685f, 1e-4f);
  for (const int fap : {43, 44, 45}) EXPECT_NEAR(with_jaw[fap - 1], 0, 0.1) << fap;
  posed.meshes[1].positions[0] = turned(neutral.meshes[1].positions[0] + glm::vec3(0, 0.03f, 0));
  const FapValues raised = offline::fitFaps(neutral, posed);
  EXPECT_NEAR(raised[44 - 1], 102.4, 0.1);
  EXPECT_NEAR(raised[43 - 1], 0, 0.1);
  EXPECT_NEAR(raised[45 - 1], 0, 0.1);
}

}  // namespace
}  // namespace mien::face
