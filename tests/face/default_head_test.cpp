// The default head (face/offline/ict_head.h), as shipped in config/faces: it loads without shared
// data, its FDPs land where ISO/IEC 14496-2 Annex C puts them, its parts have their roles, its
// neutral is clean, its eyes turn about their centres and its colours paint what the header says.
// With shared data, `mien face make-default` remakes the shipped files byte for byte. Also the
// pieces it needs: OBJ vertex colours, sidecar pivots, baked ambient occlusion.
#include "face/offline/ict_head.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "config/error.h"
#include "face/deformer.h"
#include "face/offline/ambient_occlusion.h"
#include "face/offline/face_loader.h"
#include "face/offline/influence_builder.h"
#include "tests/support/run_mien.h"
#include "tests/support/shared_data.h"

namespace mien::face {
namespace {

using namespace offline;
namespace fs = std::filesystem;

constexpr float kTolerance = 2.0f;  // mm, as fdp_placement_test asks of the kit's head

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MIEN_BINARY_DIR) / "tests" / "default_head_scratch";
  fs::create_directories(dir);
  return dir / name;
}

const FaceModel& head() {
  static const FaceModel model = loadFaceModel("default");
  return model;
}
glm::vec3 at(std::uint8_t g, std::uint8_t k) {
  return *head().fdpPosition({g, k});
}
const SubMesh& mesh(const std::string& name) {
  for (const SubMesh& m : head().meshes) {
    if (m.name == name) return m;
  }
  throw std::runtime_error("no mesh " + name);
}
float luminance(glm::vec3 c) {
  return 0.2126f * c.r + 0.7152f * c.g + 0.0722f * c.b;
}
glm::vec3 colorAt(FdpId id) {
  const FeaturePoint& p = *head().find(id);
  return head().meshes[p.mesh].colors[p.vertex];
}

// The centre of the sphere through `points` (least squares, |p|^2 = 2 c.p + d).
glm::dvec3 sphereCentre(const std::vector<glm::vec3>& points) {
  glm::dmat4 normal(0.0);
  glm::dvec4 right(0.0);
  for (const glm::vec3& q : points) {
    const glm::dvec3 p(q);
    const glm::dvec4 row(2 * p.x, 2 * p.y, 2 * p.z, 1.0);
    normal += glm::outerProduct(row, row);
    right += row * glm::dot(p, p);
  }
  return glm::dvec3(glm::inverse(normal) * right);
}

TEST(DefaultHead, LoadsWithItsPartsAndRoles) {
  std::vector<std::string> warnings;
  const FaceModel model = loadFaceModel("default", &warnings);
  EXPECT_EQ(model.name, "default");
  const std::vector<std::pair<std::string, PartRole>> parts = {{"skin", PartRole::kSkin},
                                                               {"eye_left", PartRole::kLeftEye},
                                                               {"eye_right", PartRole::kRightEye},
                                                               {"upper_teeth", PartRole::kUpperTeeth},
                                                               {"lower_teeth", PartRole::kLowerTeeth},
                                                               {"upper_gum", PartRole::kUpperTeeth},
                                                               {"lower_gum", PartRole::kLowerTeeth},
                                                               {"tongue", PartRole::kTongue},
                                                               {"eyelashes", PartRole::kOther}};
  ASSERT_EQ(model.meshes.size(), parts.size());
  for (std::size_t m = 0; m < parts.size(); ++m) {
    EXPECT_EQ(model.meshes[m].name, parts[m].first);
    EXPECT_EQ(model.meshes[m].role, parts[m].second) << parts[m].first;
    EXPECT_EQ(model.meshes[m].colors.size(), model.meshes[m].positions.size()) << parts[m].first;
  }
  EXPECT_EQ(model.vertexCount(), 24865u);
  // All 84 FDPs but the top of the hair (no hair mesh).
  EXPECT_EQ(model.feature_points.size(), 83u);
  EXPECT_FALSE(model.find({11, 5}));
  EXPECT_TRUE(model.meshes[1].pivot && model.meshes[2].pivot);
  // The left eye is on the face's left (+x), the pupils on their own eye.
  EXPECT_GT(model.meshes[1].pivot->x, 0);
  EXPECT_EQ(model.find({3, 5})->mesh, 1u);
  EXPECT_EQ(model.find({3, 6})->mesh, 2u);
  EXPECT_EQ(model.find({6, 1})->mesh, 7u);
  for (FdpId id : {FdpId{9, 8}, FdpId{9, 10}}) EXPECT_EQ(model.find(id)->mesh, 3u) << id.text();
  for (FdpId id : {FdpId{9, 9}, FdpId{9, 11}}) EXPECT_EQ(model.find(id)->mesh, 4u) << id.text();
}

TEST(DefaultHead, LoadsWithoutSharedData) {
  const auto run = test::runCommand("env -u MIEN_SHARED_DATA " + std::string(MIEN_BINARY_DIR) +
                                    "/mien face info default 2>&1");
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_EQ(run.out.rfind("{\"name\":\"default\",\"vertices\":24865,", 0), 0u) << run.out;
}

TEST(DefaultHead, FapuAreAnAdultsInMillimetres) {
  const Fapu fapu = computeFapu(head());
  EXPECT_NEAR(fapu.es * 1024, 63.85, 0.01);
  EXPECT_NEAR(fapu.mw * 1024, 50.70, 0.01);
  EXPECT_GT(fapu.irisd * 1024, 8);
  EXPECT_LT(fapu.irisd * 1024, 13);
  EXPECT_GT(fapu.ens * 1024, 35);
  EXPECT_LT(fapu.ens * 1024, 55);
  EXPECT_GT(fapu.mns * 1024, 15);
  EXPECT_LT(fapu.mns * 1024, 30);
}

TEST(DefaultHead, FeaturePointsLandWhereMpeg4Says) {
  const SubMesh& skin = mesh("skin");
  const float mid = at(9, 3).x;
  // 2.1, the bottom of the chin: no midline vertex of the chin's front (facing forward more than
  // down, within 1 cm behind 2.1) lies lower.
  const glm::vec3 chin = at(2, 1);
  EXPECT_NEAR(chin.x, mid, kTolerance);
  for (std::size_t v = 0; v < skin.positions.size(); ++v) {
    const glm::vec3 p = skin.positions[v], n = skin.normals[v];
    if (std::abs(p.x - mid) > kTolerance || n.z < -n.y || p.z < chin.z - 10.0f) continue;
    EXPECT_GE(p.y, chin.y - kTolerance) << "vertex " << v;
  }
  // 9.3, the nose tip: the most forward skin point.
  float front = -1e9f;
  for (const glm::vec3& p : skin.positions) front = std::max(front, p.z);
  EXPECT_NEAR(at(9, 3).z, front, kTolerance);
  // 3.5 / 3.6, the pupils: in front of their eyeball's centre, on the gaze at rest (+z).
  for (const auto& [id, m] : {std::pair{FdpId{3, 5}, 1}, std::pair{FdpId{3, 6}, 2}}) {
    const glm::vec3 centre = *head().meshes[static_cast<std::size_t>(m)].pivot,
                    pupil = *head().fdpPosition(id);
    EXPECT_LT(std::hypot(pupil.x - centre.x, pupil.y - centre.y), kTolerance) << id.text();
    EXPECT_GT(pupil.z - centre.z, 12.0f) << id.text();
  }
  // Lips: 8.1 / 8.2 on the midline, outside the inner contour; the corners 2.4 / 8.3 outermost.
  for (FdpId id :
       {FdpId{8, 1}, FdpId{8, 2}, FdpId{2, 2}, FdpId{2, 3}, FdpId{2, 10}, FdpId{9, 15}, FdpId{11, 1}})
    EXPECT_NEAR(head().fdpPosition(id)->x, mid, kTolerance) << id.text();
  EXPECT_GT(at(8, 1).y, at(2, 2).y);
  EXPECT_LT(at(8, 2).y, at(2, 3).y);
  EXPECT_GT(at(8, 3).x, at(2, 6).x);
  EXPECT_LT(at(8, 4).x, at(2, 7).x);
  // Top to bottom on the midline: top of the skull, hairline, nose tip, its base, lips, chin.
  EXPECT_GT(at(11, 4).y, at(11, 1).y);
  EXPECT_GT(at(11, 1).y, at(9, 3).y);
  EXPECT_GT(at(9, 3).y, at(9, 15).y);
  EXPECT_GT(at(9, 15).y, at(8, 1).y);
  EXPECT_GT(at(8, 2).y, at(2, 1).y);
  // Teeth: the upper row above the lower, the tongue tip behind the lower incisors.
  EXPECT_GT(at(9, 8).y, at(9, 10).y);
  EXPECT_GT(at(9, 10).y, at(9, 9).y - kTolerance);
  EXPECT_GT(at(9, 11).y, at(9, 9).y);
  EXPECT_LT(at(6, 1).z, at(9, 11).z);
}

TEST(DefaultHead, FeaturePointPairsMirror) {
  // The kit's head is symmetric about x = 0 (to the 0.001 mm the file stores).
  const std::vector<std::pair<FdpId, FdpId>> pairs = {
      {{2, 4}, {2, 5}},   {{2, 6}, {2, 7}},   {{2, 8}, {2, 9}},   {{3, 1}, {3, 2}}, {{3, 3}, {3, 4}},
      {{3, 5}, {3, 6}},   {{3, 7}, {3, 12}},  {{3, 11}, {3, 8}},  {{4, 1}, {4, 2}}, {{4, 3}, {4, 4}},
      {{4, 5}, {4, 6}},   {{5, 1}, {5, 2}},   {{8, 3}, {8, 4}},   {{8, 5}, {8, 6}}, {{9, 1}, {9, 2}},
      {{10, 1}, {10, 2}}, {{10, 5}, {10, 6}}, {{10, 9}, {10, 10}}};
  for (const auto& [left, right] : pairs) {
    const glm::vec3 l = *head().fdpPosition(left), r = *head().fdpPosition(right);
    EXPECT_GT(l.x, 0) << left.text() << " is on the face's left (+x)";
    EXPECT_LT(glm::distance(l, glm::vec3(-r.x, r.y, r.z)), kTolerance)
        << left.text() << " / " << right.text();
  }
}

TEST(DefaultHead, NeutralIsCleanAndFacesOutward) {
  // Consistent winding (no triangle flipped against its neighbours): each directed edge once.
  for (const SubMesh& m : head().meshes) {
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
    std::size_t repeated = 0;
    for (const glm::uvec3& t : m.triangles) {
      for (int k = 0; k < 3; ++k) repeated += !edges.insert({t[k], t[(k + 1) % 3]}).second;
    }
    EXPECT_EQ(repeated, 0u) << m.name;
  }
  const auto normal = [](FdpId id) {
    const FeaturePoint& p = *head().find(id);
    return head().meshes[p.mesh].normals[p.vertex];
  };
  EXPECT_GT(normal({9, 3}).z, 0.5f);
  EXPECT_GT(normal({11, 4}).y, 0.5f);
  EXPECT_LT(normal({11, 6}).z, -0.5f);
  EXPECT_GT(normal({3, 5}).z, 0.5f);
  // The closed parts enclose positive volume (outward winding).
  const auto volume = [](const SubMesh& m) {
    double v = 0;
    for (const glm::uvec3& t : m.triangles)
      v += glm::dot(glm::dvec3(m.positions[t.x]),
                    glm::cross(glm::dvec3(m.positions[t.y]), glm::dvec3(m.positions[t.z])));
    return v / 6;
  };
  for (const char* name : {"eye_left", "eye_right", "upper_teeth", "lower_teeth"})
    EXPECT_GT(volume(mesh(name)), 0) << name;
}

TEST(DefaultHead, LipsSlightlyPartedAsScanned) {
  // The scan's neutral: lips apart by a millimetre or two at the middle; the teeth closed with an
  // overbite (the upper incisors reach below the lower ones' edge, in front of them).
  const float gap = at(2, 2).y - at(2, 3).y;
  EXPECT_GT(gap, 0.5f);
  EXPECT_LT(gap, 3.0f);
  EXPECT_LT(at(9, 10).y, at(9, 11).y);
  EXPECT_GT(at(9, 10).z, at(9, 11).z);
}

TEST(DefaultHead, EyesTurnAboutTheirCentres) {
  const InfluenceTable table = buildInfluence(head());
  FaceDeformer deformer(head(), table);
  for (const auto& [m, yaw_fap, pitch_fap] : {std::tuple{1, 23, 25}, std::tuple{2, 24, 26}}) {
    const SubMesh& eye = head().meshes[static_cast<std::size_t>(m)];
    // The eyeball's sphere: its rear half, where no cornea bulges.
    const auto rear = [&](std::span<const glm::vec3> positions, glm::vec3 axis) {
      std::vector<glm::vec3> out;
      for (const glm::vec3& p : positions) {
        if (glm::dot(p - *eye.pivot, axis) < 0) out.push_back(p);
      }
      return out;
    };
    const glm::dvec3 rest = sphereCentre(rear(eye.positions, {0, 0, 1}));
    EXPECT_LT(glm::distance(rest, glm::dvec3(*eye.pivot)), 0.05) << eye.name;
    FapValues faps{};
    faps[static_cast<std::size_t>(yaw_fap - 1)] = 30000;     // AU: 0.3 rad
    faps[static_cast<std::size_t>(pitch_fap - 1)] = -20000;  // 0.2 rad
    deformer.apply(faps);
    const auto posed = deformer.positions(static_cast<std::size_t>(m));
    const glm::vec3 gaze =
        glm::normalize(posed[head().find(m == 1 ? FdpId{3, 5} : FdpId{3, 6})->vertex] - *eye.pivot);
    EXPECT_LT(gaze.z, std::cos(0.25f)) << eye.name << ": the eye turned";
    EXPECT_LT(glm::distance(sphereCentre(rear(posed, gaze)), rest), 0.05) << eye.name;
  }
}

TEST(DefaultHead, ColoursPaintLipsBrowsPupilsAndADarkMouth) {
  const SubMesh& skin = mesh("skin");
  const auto nearest = [&](glm::vec3 q) {
    std::size_t best = 0;
    for (std::size_t v = 0; v < skin.positions.size(); ++v) {
      if (skin.normals[v].z > 0.3f &&
          glm::distance(skin.positions[v], q) < glm::distance(skin.positions[best], q))
        best = v;
    }
    return skin.colors[best];
  };
  // The lips' bodies, midway between the outer and inner contours, against the cheek.
  const glm::vec3 cheek = colorAt({5, 1});
  for (const glm::vec3 lip : {nearest(0.5f * (at(8, 1) + at(2, 2))), nearest(0.5f * (at(8, 2) + at(2, 3)))}) {
    EXPECT_LT(luminance(lip), luminance(cheek));
    EXPECT_GT(lip.r / lip.g, 1.3f * cheek.r / cheek.g) << "lips redder than the cheek";
  }
  const float below_brow = 0.05f * 63.85f;
  const glm::vec3 brow = nearest(at(4, 3) - glm::vec3(0, below_brow, 0));
  const glm::vec3 forehead = nearest(0.5f * (at(4, 3) + glm::vec3(at(4, 3).x, at(11, 1).y, at(4, 3).z)));
  EXPECT_LT(luminance(brow), 0.5f * luminance(forehead));
  // The pupil is black, the iris around it dark, the sclera bright.
  for (const auto& [m, id] : {std::pair{1, FdpId{3, 5}}, std::pair{2, FdpId{3, 6}}}) {
    const SubMesh& eye = head().meshes[static_cast<std::size_t>(m)];
    const glm::vec3 pupil_at = *head().fdpPosition(id);
    const float pupil = luminance(eye.colors[head().find(id)->vertex]);
    float brightest = 0, iris = 0;
    int iris_count = 0;
    for (std::size_t v = 0; v < eye.positions.size(); ++v) {
      brightest = std::max(brightest, luminance(eye.colors[v]));
      const float r = std::hypot(eye.positions[v].x - pupil_at.x, eye.positions[v].y - pupil_at.y);
      if (eye.positions[v].z > pupil_at.z - 3.0f && r > 3.0f && r < 5.0f)
        iris += luminance(eye.colors[v]), ++iris_count;
    }
    ASSERT_GT(iris_count, 10);
    EXPECT_LT(pupil, 0.02f * brightest);
    EXPECT_GT(iris / static_cast<float>(iris_count), 2 * pupil);
    EXPECT_LT(iris / static_cast<float>(iris_count), 0.5f * brightest);
  }
  // Inside the mouth (skin behind the upper incisors, between the rows): dark, baked occlusion.
  float inside = 0;
  int count = 0;
  for (std::size_t v = 0; v < skin.positions.size(); ++v) {
    const glm::vec3 p = skin.positions[v];
    if (p.z < at(9, 10).z - 15.0f && p.z > at(9, 10).z - 40.0f && std::abs(p.x) < 15.0f &&
        p.y < at(9, 8).y + 5.0f && p.y > at(9, 9).y - 5.0f)
      inside += luminance(skin.colors[v]), ++count;
  }
  ASSERT_GT(count, 50);
  EXPECT_LT(inside / static_cast<float>(count), 0.1f * luminance(cheek));
}

TEST(DefaultHead, MadeAgainFromTheKitByteForByte) {
  MIEN_REQUIRE_SHARED_DATA(kit, "ict-facekit");
  const fs::path obj = scratch("ict_head.obj");
  const auto run = test::runMien("face make-default --ict " + kit.string() + " -o " + obj.string());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_EQ(test::readText(obj), test::readText(defaultHeadFile()))
      << "regenerate: mien face make-default --ict "
         "$MIEN_SHARED_DATA/ict-facekit -o config/faces/ict_head.obj";
  fs::path sidecar = defaultHeadFile();
  sidecar.replace_extension(".fdp.json");
  EXPECT_EQ(test::readText(scratch("ict_head.fdp.json")), test::readText(sidecar));
}

TEST(DefaultHead, LipsAndPupilsAreTheKitsLandmarksInMillimetres) {
  MIEN_REQUIRE_SHARED_DATA(kit, "ict-facekit");
  const FaceModel raw = readObj(kit / "generic_neutral_mesh.obj");
  std::map<std::uint32_t, glm::vec3> kit_vertex;
  for (const SubMesh& m : raw.meshes) {
    for (std::size_t v = 0; v < m.positions.size(); ++v) kit_vertex[m.source_vertices[v]] = m.positions[v];
  }
  const auto landmarks = readLandmarks(kit / "vertex_indices.json");
  for (const auto& [id, landmark] :
       {std::pair{FdpId{2, 2}, 62}, std::pair{FdpId{2, 3}, 66}, std::pair{FdpId{8, 1}, 51},
        std::pair{FdpId{8, 2}, 57}, std::pair{FdpId{8, 3}, 54}, std::pair{FdpId{3, 12}, 36}}) {
    const glm::vec3 scanned = 10.0f * kit_vertex.at(landmarks[static_cast<std::size_t>(landmark)]);
    EXPECT_LT(glm::distance(*head().fdpPosition(id), scanned), 0.001f) << id.text();
  }
}

TEST(DefaultHead, MakingItFromSomethingElseIsRefused) {
  const fs::path dir = scratch("not_a_kit");
  fs::create_directories(dir);
  std::ofstream(dir / "generic_neutral_mesh.obj", std::ios::binary) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  try {
    makeIctHead(dir);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              (dir / "generic_neutral_mesh.obj").string() +
                  ": face::offline::makeIctHead(): vertex count, expected 26719 (ICT "
                  "Face Model Light) but got 3");
  }
  const auto run = test::runMien("face make-default --ict " + (dir / "missing").string() + " -o " +
                                 scratch("never.obj").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out, "mien: face::offline::readObj(): cannot read file " +
                         (dir / "missing" / "generic_neutral_mesh.obj").string() +
                         ", expected a readable .obj file but got no such file\n");
}

TEST(ObjColours, PerVertexWhenEveryVertexHasOne) {
  const fs::path file = scratch("coloured.obj");
  std::ofstream(file, std::ios::binary)
      << "o painted\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 0.5\nf 1 2 3\n"
         "o plain\nv 0 0 1 0.2 0.2 0.2\nv 1 0 1\nv 0 1 1\nf 4 5 6\n";
  const FaceModel model = readObj(file);
  ASSERT_EQ(model.meshes.size(), 2u);
  EXPECT_EQ(model.meshes[0].colors, (std::vector<glm::vec3>{{1, 0, 0}, {0, 1, 0}, {0, 0, 0.5f}}));
  EXPECT_TRUE(model.meshes[1].colors.empty());  // one vertex coloured, two not
}

TEST(ObjColours, OutOfRangeIsRejectedWithItsLine) {
  const fs::path file = scratch("bad_colour.obj");
  std::ofstream(file, std::ios::binary) << "v 0 0 0\nv 1 0 0 1.5 0 0\nv 0 1 0\nf 1 2 3\n";
  try {
    readObj(file);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              file.string() +
                  ":2: face::offline::readObj(): vertex colour, expected a number from 0 to "
                  "1 (linear RGB) but got \"1.5\"");
  }
}

TEST(SidecarPivots, SetTheEyesCentreAndAreChecked) {
  const fs::path obj = scratch("eye.obj"), good = scratch("eye_good.fdp.json"),
                 bad = scratch("eye_bad.fdp.json");
  std::ofstream(obj, std::ios::binary)
      << "o eye_left\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  std::ofstream(good, std::ios::binary) << R"({"pivots": {"eye_left": [0.25, 0.5, -1]}})";
  std::ofstream(bad, std::ios::binary) << R"({"pivots": {"eye_left": [0.25, "x", -1]}})";
  const FaceModel model = loadFaceModel(obj.string(), {.fdp_sidecar = good}, nullptr);
  ASSERT_TRUE(model.meshes[0].pivot);
  EXPECT_EQ(*model.meshes[0].pivot, glm::vec3(0.25f, 0.5f, -1.0f));
  try {
    loadFaceModel(obj.string(), {.fdp_sidecar = bad}, nullptr);
    FAIL() << "accepted";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              bad.string() +
                  ": face::offline::applyFdpSidecar(): field pivots.eye_left, expected [x, "
                  "y, z], three finite numbers (model units) but got [0.25,\"x\",-1]");
  }
}

TEST(AmbientOcclusion, OpenSkyHalfCoverAndAClosedBox) {
  // A point on the floor with nothing above sees the whole sky.
  const std::vector<glm::vec3> roof = {{0, -50, 1}, {50, -50, 1}, {50, 50, 1}, {0, 50, 1}};
  const std::vector<glm::uvec3> roof_triangles = {{0, 1, 2}, {0, 2, 3}};
  AmbientOcclusionOptions options;
  options.reach = 100;
  const OcclusionScene empty({}, {});
  EXPECT_EQ(empty.access({0, 0, 0}, {0, 0, 1}, 0, options), 1.0f);
  // A roof over the half x > 0, reaching far: by symmetry half the cosine-weighted sky.
  const OcclusionScene half(roof, roof_triangles);
  EXPECT_NEAR(half.access({0, 0, 0}, {0, 0, 1}, 7, options), 0.5f, 0.05f);
  // Beyond the reach it hides nothing.
  options.reach = 0.5f;
  EXPECT_EQ(half.access({0, 0, 0}, {0, 0, 1}, 7, options), 1.0f);
  // Inside a closed cube nothing is seen.
  const std::vector<glm::vec3> cube = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                       {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  const std::vector<glm::uvec3> faces = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                                         {2, 3, 7}, {2, 7, 6}, {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};
  options.reach = 10;
  const OcclusionScene box(cube, faces);
  EXPECT_EQ(box.access({0, 0, -0.9f}, {0, 0, 1}, 3, options), 0.0f);
  EXPECT_TRUE(box.occluded({0, 0, 0}, {1, 0, 0}, 2.0f));
  EXPECT_FALSE(box.occluded({0, 0, 0}, {1, 0, 0}, 0.5f));
}

}  // namespace
}  // namespace mien::face
