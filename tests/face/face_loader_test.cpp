// Loaders: tiny files checked by hand, every error text exact, and Song (Crystal TTVS) and the ICT
// FaceKit head on real data.
#include "face/offline/face_loader.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>

#include "config/error.h"
#include "face/offline/vrml.h"
#include "tests/support/shared_data.h"

namespace mien::face {
namespace {

using namespace offline;

namespace fs = std::filesystem;
using test::testData;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MIEN_BINARY_DIR) / "tests" / "face_loader_scratch";
  fs::create_directories(dir);
  return dir / name;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// The InputError text of `load()`, or "" when nothing was thrown.
template <typename F>
std::string inputError(F&& load) {
  try {
    load();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(ObjLoader, TinyModelWithSidecar) {
  std::vector<std::string> warnings;
  const FaceModel model = loadFaceModel(testData("face/tiny.obj").string(), &warnings);
  ASSERT_EQ(model.meshes.size(), 2u);
  EXPECT_EQ(model.name, "tiny");
  EXPECT_EQ(model.meshes[0].name, "skin");
  EXPECT_EQ(model.meshes[0].role, PartRole::kSkin);
  EXPECT_EQ(model.meshes[0].positions.size(), 4u);
  ASSERT_EQ(model.meshes[0].triangles.size(), 2u);  // the quad as a fan
  EXPECT_EQ(model.meshes[0].triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(model.meshes[0].triangles[1], glm::uvec3(0, 2, 3));
  EXPECT_EQ(model.meshes[1].name, "eye_left");
  EXPECT_EQ(model.meshes[1].role, PartRole::kLeftEye);
  EXPECT_EQ(model.meshes[1].positions[0], glm::vec3(2, 0, 0));  // negative indices, renumbered
  EXPECT_EQ(model.fdpPosition({2, 1}), glm::vec3(1, 0, 0));
  EXPECT_EQ(model.fdpPosition({3, 5}), glm::vec3(2, 1, 0));
  EXPECT_EQ(model.meshes[0].normals[0], glm::vec3(0, 0, 1));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0],
            testData("face/tiny.obj").string() +
                ": no right_eye, upper_teeth, lower_teeth, tongue mesh: the FAPs that move them do nothing");
}

TEST(ObjLoader, ErrorsNameFileAndLine) {
  const fs::path bad = scratch("bad.obj");
  writeText(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  EXPECT_EQ(inputError([&] { readObj(bad); }),
            bad.string() +
                ":4: face::offline::readObj(): face vertex index, expected 1..3 (vertices so far) but got 9");
  writeText(bad, "v 0 0 zero\n");
  EXPECT_EQ(
      inputError([&] { readObj(bad); }),
      bad.string() + ":1: face::offline::readObj(): vertex coordinate, expected a number but got \"zero\"");
  EXPECT_EQ(inputError([] { loadFaceModel("/nonexistent/head.obj"); }),
            "face::offline::loadFaceModel(): cannot read model /nonexistent/head.obj, expected \"default\", "
            "\"procedural\" or a readable .gltf, "
            ".glb, .obj, .fdp, .wrl or .wfm file but got no such file");
  const fs::path odd = scratch("head.stl");
  writeText(odd, "solid\n");
  EXPECT_EQ(inputError([&] { loadFaceModel(odd.string()); }),
            "face::offline::loadFaceModel(): model format of " + odd.string() +
                ", expected \"default\", \"procedural\" or one of .gltf, .glb, .obj, .fdp, .wrl, .wfm but "
                "got \".stl\"");
}

TEST(ObjLoader, MaterialsSplitAFileWithoutGroups) {
  const fs::path file = scratch("materials.obj");
  writeText(file,
            "mtllib m.mtl\n"
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nv 3 1 0\nv 2.5 1.5 0\nv 2 1 0\n"
            "usemtl M_Skin\nf 1/1/1 2/2/2 3/3/3 4/4/4\n"  // a quad
            "usemtl M_Eye\nf 5 6 7 8 9\n"                 // a pentagon
            "usemtl M_Skin\nf 1 3 4\n");                  // the first material again
  const FaceModel model = readObj(file);
  ASSERT_EQ(model.meshes.size(), 2u);
  EXPECT_EQ(model.meshes[0].name, "M_Skin");
  EXPECT_EQ(model.meshes[1].name, "M_Eye");
  ASSERT_EQ(model.meshes[0].triangles.size(), 3u);  // the quad as a fan, then the triangle
  EXPECT_EQ(model.meshes[0].triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(model.meshes[0].triangles[1], glm::uvec3(0, 2, 3));
  EXPECT_EQ(model.meshes[0].triangles[2], glm::uvec3(0, 2, 3));
  ASSERT_EQ(model.meshes[1].triangles.size(), 3u);  // the pentagon as a fan from its first corner
  EXPECT_EQ(model.meshes[1].triangles[0], glm::uvec3(0, 1, 2));
  EXPECT_EQ(model.meshes[1].triangles[1], glm::uvec3(0, 2, 3));
  EXPECT_EQ(model.meshes[1].triangles[2], glm::uvec3(0, 3, 4));
  EXPECT_EQ(model.meshes[1].positions[3], glm::vec3(2.5f, 1.5f, 0));
  EXPECT_EQ(model.meshes[1].source_vertices, (std::vector<std::uint32_t>{4, 5, 6, 7, 8}));
  EXPECT_EQ(model.source_vertex_count, 9u);
}

TEST(ObjLoader, GroupsWinOverMaterials) {
  const fs::path file = scratch("groups_and_materials.obj");
  writeText(file,
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
            "o skin\nusemtl A\nf 1 2 3\nusemtl B\nf 1 3 4\n");
  const FaceModel model = readObj(file);
  ASSERT_EQ(model.meshes.size(), 1u);
  EXPECT_EQ(model.meshes[0].name, "skin");
  EXPECT_EQ(model.meshes[0].triangles.size(), 2u);
}

TEST(ObjLoader, PositionOnlyFileIsAnotherPose) {
  const fs::path base = scratch("pose_base.obj");
  writeText(base,
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 5 5 5\n"
            "usemtl B\nf 3 4 1\nusemtl A\nf 2 3 1\n");
  const FaceModel model = readObj(base);
  ASSERT_EQ(model.meshes.size(), 2u);
  ASSERT_EQ(model.source_vertex_count, 5u);  // vertex 5 belongs to no face but counts
  const fs::path pose = scratch("pose_smile.obj");
  writeText(pose, "# moved\nv 0 0 1\nv 1 0 2\nv 1 1 3\nv 0 1 4\nv 9 9 9\n");
  const FaceModel posed = readObjPose(model, pose);
  ASSERT_EQ(posed.meshes.size(), 2u);
  // Mesh B took vertices 3, 4, 1 of the file in that order; mesh A 2, 3, 1.
  EXPECT_EQ(posed.meshes[0].positions, (std::vector<glm::vec3>{{1, 1, 3}, {0, 1, 4}, {0, 0, 1}}));
  EXPECT_EQ(posed.meshes[1].positions, (std::vector<glm::vec3>{{1, 0, 2}, {1, 1, 3}, {0, 0, 1}}));
  EXPECT_EQ(posed.meshes[1].triangles, model.meshes[1].triangles);
  EXPECT_EQ(posed.meshes[0].normals.size(), 3u);

  const fs::path short_pose = scratch("pose_short.obj");
  writeText(short_pose, "v 0 0 1\nv 1 0 2\n");
  EXPECT_EQ(inputError([&] { readObjPose(model, short_pose); }),
            "face::offline::readObjPose(): vertex count of pose " + short_pose.string() +
                ", expected 5 vertices (as model pose_base) but got 2");
  FaceModel other = model;
  other.source_vertex_count = 0;
  EXPECT_EQ(
      inputError([&] { readObjPose(other, pose); }),
      "face::offline::readObjPose(): pose " + pose.string() +
          " of model pose_base, expected a model read from an OBJ file (its vertex order) but got a model of "
          "another format");
}

TEST(ObjLoader, NonFiniteVerticesAreRejected) {
  const fs::path bad = scratch("nonfinite.obj");
  for (const char* coordinate : {"nan", "inf", "-inf", "1e39"}) {
    writeText(bad, std::string("v 0 0 0\nv 1 ") + coordinate + " 0\nv 0 1 0\nf 1 2 3\n");
    const std::string expected = std::string(coordinate) == "1e39" ? "a number" : "a finite number";
    EXPECT_EQ(inputError([&] { readObj(bad); }),
              bad.string() + ":2: face::offline::readObj(): vertex coordinate, expected " + expected +
                  " but got \"" + coordinate + "\"");
  }
}

// Names are printed as JSON (mien face info): a name that is not UTF-8 escaped as a library
// exception.
TEST(ObjLoader, NamesThatAreNotUtf8AreRejected) {
  const fs::path bad = scratch("latin1.obj");
  writeText(bad, "o caf\xe9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(
      inputError([&] { readObj(bad); }),
      bad.string() + ":1: face::offline::readObj(): o name, expected UTF-8 text but got ill-formed UTF-8");
  writeText(bad, "o caf\xc3\xa9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(readObj(bad).meshes.at(0).name, "caf\xc3\xa9");
}

TEST(ObjLoader, DegenerateAndNonManifoldGeometryIsSurvived) {
  const fs::path file = scratch("fan.obj");
  // Three triangles on one edge (1-2), one repeating a vertex, one of zero area.
  writeText(file,
            "o skin\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 2 0 0\n"
            "f 1 2 3\nf 2 1 4\nf 1 2 5\nf 1 1 3\nf 1 2 6\n");
  std::vector<std::string> warnings;
  const FaceModel model = loadFaceModel(file.string(), &warnings);
  EXPECT_EQ(model.meshes[0].triangles.size(), 4u);
  const std::string where = file.string() + ": mesh skin: ";
  ASSERT_EQ(warnings.size(), 6u);
  EXPECT_EQ(warnings[0], file.string() + ": no FDP sidecar " + scratch("fan.fdp.json").string() +
                             ": the model has no feature points");
  EXPECT_EQ(warnings[1], where + "1 degenerate triangles (a repeated vertex) dropped");
  EXPECT_EQ(warnings[2], where + "1 zero-area triangles kept (first: triangle 3)");
  EXPECT_EQ(warnings[3], where + "1 non-manifold edges (shared by more than two triangles)");
  EXPECT_EQ(warnings[4],
            where + "2 edges with inconsistent winding (two triangles use them in the same direction)");
}

TEST(Sidecar, ErrorsNameTheField) {
  FaceModel model = readObj(testData("face/tiny.obj"));
  const fs::path sidecar = scratch("sidecar.json");
  const auto error = [&](const std::string& json) {
    writeText(sidecar, json);
    FaceModel copy = model;
    return inputError([&] { applyFdpSidecar(copy, sidecar); });
  };
  const std::string where = sidecar.string() + ": face::offline::applyFdpSidecar(): field ";
  EXPECT_EQ(error(R"({"feature_points": {"12.3": 0}})"),
            where +
                "feature_points.12.3, expected an MPEG-4 feature point id such as 2.1 (one of the 84 in "
                "fdp.csv) but "
                "got \"12.3\"");
  EXPECT_EQ(error(R"({"feature_points": {"2.1": {"mesh": "skin", "vertex": 4}}})"),
            where + "feature_points.2.1, expected a vertex index below 4 (vertices of skin) but got 4");
  EXPECT_EQ(
      error(R"({"feature_points": {"2.1": 0}})"),
      where +
          "feature_points.2.1, expected {\"mesh\": name or index, \"vertex\": index} for a model of 2 meshes "
          "but got a plain vertex index");
  EXPECT_EQ(
      error(R"({"feature_points": {"2.1": {"mesh": "nose", "vertex": 0}}})"),
      where + "feature_points.2.1.mesh, expected a mesh of the model (skin, eye_left) but got \"nose\"");
  EXPECT_EQ(error(R"({"feature_points": {"2.1": {"mesh": 2, "vertex": 0}}})"),
            where + "feature_points.2.1.mesh, expected a mesh index below 2 but got 2");
  EXPECT_EQ(error(R"({"points": {}})"),
            where + "points, expected one of: feature_points, roles, pivots, springs but got \"points\"");
  EXPECT_EQ(error(R"({"roles": {"skin": "face"}})"),
            where +
                "roles.skin, expected one of: skin, left_eye, right_eye, upper_teeth, lower_teeth, tongue, "
                "other but "
                "got \"face\"");
  EXPECT_EQ(error("{"),
            sidecar.string() +
                ": face::offline::applyFdpSidecar(): the document, expected JSON but got a syntax "
                "error at byte 2");
  // The fuzzer's finding (tests/fuzz/regressions/fdp_sidecar/): a number past a double's range.
  EXPECT_EQ(
      error(R"({"pivots": 1e999})"),
      sidecar.string() +
          ": face::offline::applyFdpSidecar(): pivots, expected a number within the range of a double but "
          "got \"1e999\"");
  EXPECT_EQ(inputError([&] { applyFdpSidecar(model, "/nonexistent.json"); }),
            "face::offline::applyFdpSidecar(): cannot read FDP sidecar /nonexistent.json, expected a "
            "readable JSON file (see "
            "face/offline/face_loader.h) but got no such file");
}

TEST(Vrml, TinySceneByHand) {
  std::vector<std::string> warnings;
  const auto meshes = readVrml(testData("face/tiny.wrl"), warnings);
  ASSERT_EQ(meshes.size(), 2u);
  EXPECT_EQ(meshes[0].name, "tiny_head-FACES");
  EXPECT_EQ(meshes[0].alias, "tiny.wrl_0");
  EXPECT_EQ(meshes[0].positions[2], glm::vec3(1, 11, 0));  // translated by 0 10 0
  ASSERT_EQ(meshes[0].triangles.size(), 2u);
  EXPECT_EQ(meshes[0].triangles[1], glm::uvec3(0, 2, 3));
  EXPECT_TRUE(meshes[0].has_color);
  EXPECT_EQ(meshes[0].color, glm::vec3(1, 0.5f, 0.25f));
  EXPECT_EQ(meshes[1].name, "tiny_eye-FACES");
  EXPECT_EQ(meshes[1].line, 18);
  EXPECT_TRUE(warnings.empty());
}

TEST(Vrml, ErrorsCarryLineNumbers) {
  std::vector<std::string> warnings;
  const auto error = [&](const std::string& text) {
    return inputError([&] { parseVrml(text, "t.wrl", warnings); });
  };
  EXPECT_EQ(
      error("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet {\n coord Coordinate { point [0 0 0, 1 0 0, 0 "
            "1 0] }\n"
            " coordIndex [0 1 3 -1] } }\n"),
      "t.wrl:4: face::offline::readVrml(): coordIndex of t.wrl_0, expected indices 0..2 or -1 but got 3");
  // An index past any integer type, or not whole, is printed as written (the fuzzer's finding).
  EXPECT_EQ(
      error("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet {\n coord Coordinate { point [0 0 0, 1 0 0, 0 "
            "1 0] }\n"
            " coordIndex [0 1 20000000000000000000000 -1] } }\n"),
      "t.wrl:4: face::offline::readVrml(): coordIndex of t.wrl_0, expected indices 0..2 or -1 but got 2e+22");
  EXPECT_EQ(
      error("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet {\n coord Coordinate { point [0 0 0, 1 0 0, 0 "
            "1 0] }\n"
            " coordIndex [0 1 1.5 -1] } }\n"),
      "t.wrl:4: face::offline::readVrml(): coordIndex of t.wrl_0, expected indices 0..2 or -1 but got 1.5");
  EXPECT_EQ(error("#VRML V2.0 utf8\nShape {\n geometry IndexedFaceSet {\n"),
            "t.wrl:4: face::offline::readVrml(): field of IndexedFaceSet, expected a field name or } but got "
            "the end of the file");
  EXPECT_EQ(
      error("#VRML V1.0 ascii\n"),
      "t.wrl:1: face::offline::readVrml(): header, expected #VRML V2.0 utf8 but got \"#VRML V1.0 ascii\"");
  EXPECT_EQ(
      error("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0 1] }\n "
            "coordIndex [] } }"),
      "t.wrl:2: face::offline::readVrml(): point list of t.wrl_0, expected x y z triples but got 4 numbers");
  // Polygons of two vertices are skipped with a warning.
  parseVrml(
      "#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] }\n"
      " coordIndex [0 1 2 -1 0 1 -1] } }",
      "t.wrl", warnings);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], "t.wrl:3: mesh t.wrl_0: 1 polygons of fewer than 3 vertices skipped");
}

TEST(Vrml, HostileFilesAreRejectedWithTheirLine) {
  std::vector<std::string> warnings;
  const auto error = [&](const std::string& text) {
    return inputError([&] { parseVrml(text, "t.wrl", warnings); });
  };
  const std::string face_set =
      "Shape { geometry IndexedFaceSet { coord Coordinate { point [0 0 0, 1 0 0, 0 1 0] }"
      " coordIndex [0 1 2 -1] } }";
  std::string nested = "#VRML V2.0 utf8\n";
  for (int i = 0; i < 100000; ++i) nested += "Transform { children [\n";
  EXPECT_EQ(error(nested),
            "t.wrl:258: face::offline::readVrml(): nesting, expected nodes at most 256 deep but got a deeper "
            "node \"Transform\"");
  EXPECT_EQ(error("#VRML V2.0 utf8\nDEF caf\xe9 Transform { }\n"),
            "t.wrl:2: face::offline::readVrml(): DEF name, expected UTF-8 text but got ill-formed UTF-8");
  EXPECT_EQ(error("#VRML V2.0 utf8\nDEF A Transform { children [\n USE A ] }\n"),
            "t.wrl:3: face::offline::readVrml(): USE A, expected a node DEF'd outside the one being defined "
            "but got a USE "
            "inside its own DEF (a cycle)");
  // Each DEF uses the last one twice: 2^40 visits when walked.
  std::string doubling = "#VRML V2.0 utf8\nDEF N0 Group { }\n";
  for (int i = 1; i <= 40; ++i) {
    doubling += "DEF N" + std::to_string(i) + " Group { children [USE N" + std::to_string(i - 1) + " USE N" +
                std::to_string(i - 1) + "] }\n";
  }
  EXPECT_THAT(error(doubling),
              testing::HasSubstr("readVrml(): scene size, expected at most 1000000 nodes visited"));
  EXPECT_EQ(error("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [0 nan 0, 1 0 "
                  "0, 0 1 0] }"
                  " coordIndex [0 1 2 -1] } }"),
            "t.wrl:2: face::offline::readVrml(): number, expected a finite number but got \"nan\"");
  EXPECT_EQ(error("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [0 -inf 0] } "
                  "coordIndex [] } }"),
            "t.wrl:2: face::offline::readVrml(): number, expected a finite number but got \"-inf\"");
  EXPECT_EQ(error("#VRML V2.0 utf8\nShape { geometry IndexedFaceSet { coord Coordinate { point [1e999 0 0] } "
                  "coordIndex [] } }"),
            "t.wrl:2: face::offline::readVrml(): number, expected a finite number but got \"1e999\"");
  EXPECT_EQ(error("#VRML V2.0 utf8\nTransform { scale 1e39 1e39 1e39 children [\n" + face_set + " ] }"),
            "t.wrl:3: face::offline::readVrml(): point 0 of t.wrl_0, expected finite coordinates after the "
            "transforms but got "
            "an overflow to infinity or NaN");
  // A DEF used after it closes is fine, and so is the same name redefined inside itself.
  EXPECT_EQ(
      parseVrml("#VRML V2.0 utf8\nDEF S " + face_set + "\nTransform { children [USE S] }", "t.wrl", warnings)
          .size(),
      2u);
}

TEST(XfaceLoader, TinyPackageByHand) {
  std::vector<std::string> warnings;
  const FaceModel model = loadFaceModel(testData("face/tiny.fdp").string(), &warnings);
  ASSERT_EQ(model.meshes.size(), 2u);
  EXPECT_EQ(model.meshes[0].role, PartRole::kSkin);
  EXPECT_EQ(model.meshes[1].role, PartRole::kLeftEye);  // from <bind item="LeftEye">
  ASSERT_TRUE(model.meshes[1].pivot);
  EXPECT_EQ(*model.meshes[1].pivot, glm::vec3(5.5f, 0.5f, 0));
  EXPECT_EQ(model.fdpPosition({2, 1}), glm::vec3(1, 10, 0));  // the skin copy is kept
  EXPECT_EQ(model.fdpPosition({3, 5}), glm::vec3(5, 1, 0));
  ASSERT_TRUE(model.declared_fapu);
  EXPECT_FLOAT_EQ(model.declared_fapu->es, 0.01f);
  EXPECT_FLOAT_EQ(model.declared_fapu->irisd, 0.001f);
  EXPECT_FLOAT_EQ(modelFapu(model).mw, 0.004f);
  const std::string file = testData("face/tiny.fdp").string();
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_EQ(warnings[0],
            file +
                ": 1 morph-target entities (visemes, expressions) not loaded: mien drives the face with "
                "its own deformer");
  EXPECT_EQ(warnings[1],
            file +
                ": feature points listed on several meshes, kept once (on the skin): dropped 2.1 on "
                "tiny_eye-FACES");
  EXPECT_EQ(
      warnings[2],
      file + ": no right_eye, upper_teeth, lower_teeth, tongue mesh: the FAPs that move them do nothing");
}

TEST(XfaceLoader, ErrorsNameFileAndLine) {
  const fs::path dir = scratch("xface");
  fs::create_directories(dir);
  fs::copy_file(testData("face/tiny.wrl"), dir / "tiny.wrl", fs::copy_options::overwrite_existing);
  const std::string text = test::readText(testData("face/tiny.fdp"));
  const auto error = [&](const std::string& from, const std::string& to) {
    std::string changed = text;
    changed.replace(changed.find(from), from.size(), to);
    writeText(dir / "tiny.fdp", changed);
    return inputError([&] { loadFaceModel((dir / "tiny.fdp").string()); });
  };
  const std::string where = (dir / "tiny.fdp").string();
  EXPECT_EQ(error("name=\"3.5\"", "name=\"3.15\""),
            where +
                ":21: face::offline::readXfacePackage(): <fdp> name, expected an MPEG-4 feature point id "
                "such as 2.1 (one of "
                "the 84 in fdp.csv) but got \"3.15\"");
  EXPECT_EQ(error("index=\"2\"", "index=\"3\""),
            where +
                ":21: face::offline::readXfacePackage(): <fdp name=\"3.5\"> index, expected a vertex index "
                "below 3 (vertices "
                "of tiny_eye-FACES) but got 3");
  EXPECT_EQ(error("fap=\"2\"", "fap=\"68\""), where +
                                                  ":19: face::offline::readXfacePackage(): <influence> fap, "
                                                  "expected 0..67 (Xface counts FAPs from 0) but got 68");
  EXPECT_EQ(
      error("affects=\"tiny_eye-FACES\">\n        <indices>0 </indices>\n    </fdp>\n    <fdp",
            "affects=\"nose\">\n        <indices>0 </indices>\n    </fdp>\n    <fdp"),
      where +
          ":21: face::offline::readXfacePackage(): <fdp name=\"3.5\"> affects, expected a mesh of the model "
          "(tiny_head-FACES, tiny_eye-FACES) but got \"nose\"");
  EXPECT_EQ(error("</xfdp>", "</xfd>"), where +
                                            ":3: face::offline::readXfacePackage(): XML, expected "
                                            "well-formed XML but got XML_ERROR_MISMATCHED_ELEMENT");
  EXPECT_EQ(
      error("MNS0=\"2.048\"", "MNS0=\"two\""),
      where +
          ":6: face::offline::readXfacePackage(): <fapu> attribute MNS0, expected a number but got \"two\"");
  EXPECT_EQ(error("MNS0=\"2.048\"", "MNS0=\"inf\""),
            where +
                ":6: face::offline::readXfacePackage(): <fapu> attribute MNS0, expected a finite number but "
                "got \"inf\"");
  EXPECT_EQ(error("MNS0=\"2.048\"", "MNS0=\"1e39\""),
            where +
                ":6: face::offline::readXfacePackage(): <fapu> attribute MNS0, expected a finite number but "
                "got \"1e39\"");
  // <indices> and influence weights are not used, but a file that names vertices its mesh lacks,
  // or a weight that is no number, is broken; an index past long long's range is not cast.
  EXPECT_EQ(error("<indices>0 1 </indices>", "<indices>0 9 </indices>"),
            where +
                ":18: face::offline::readXfacePackage(): <fdp name=\"2.1\"> indices, expected vertex indices "
                "below 4 (vertices of tiny_head-FACES) but got \"9\"");
  EXPECT_EQ(error("<indices>0 1 </indices>", "<indices>0 -1 </indices>"),
            where +
                ":18: face::offline::readXfacePackage(): <fdp name=\"2.1\"> indices, expected vertex indices "
                "below 4 (vertices of tiny_head-FACES) but got \"-1\"");
  EXPECT_EQ(
      error("weight=\"0.2\"", "weight=\"nan\""),
      where +
          ":19: face::offline::readXfacePackage(): <influence> attribute weight, expected a finite number "
          "but got \"nan\"");
  EXPECT_EQ(
      error("index=\"1\"", "index=\"18446744073709551617\""),
      where +
          ":17: face::offline::readXfacePackage(): <fdp> attribute index, expected a whole number in [0, "
          "4294967295] but got 18446744073709551617");
  EXPECT_EQ(inputError([] { loadFaceModel("/nonexistent/face.fdp"); }),
            "face::offline::loadFaceModel(): cannot read model /nonexistent/face.fdp, expected \"default\", "
            "\"procedural\" or a readable .gltf, "
            ".glb, .obj, .fdp, .wrl or .wfm file but got no such file");
}

TEST(GltfLoader, NodeTransformAndPlainIndexSidecar) {
  tinygltf::Model gltf;
  gltf.asset.version = "2.0";
  const std::vector<float> xyz{0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::vector<std::uint32_t> indices{0, 1, 2};
  tinygltf::Buffer buffer;
  buffer.data.resize(xyz.size() * 4 + indices.size() * 4);
  std::memcpy(buffer.data.data(), xyz.data(), xyz.size() * 4);
  std::memcpy(buffer.data.data() + xyz.size() * 4, indices.data(), indices.size() * 4);
  gltf.buffers.push_back(buffer);
  gltf.bufferViews.push_back({});
  gltf.bufferViews[0].buffer = 0;
  gltf.bufferViews[0].byteLength = xyz.size() * 4;
  gltf.bufferViews.push_back({});
  gltf.bufferViews[1].buffer = 0;
  gltf.bufferViews[1].byteOffset = xyz.size() * 4;
  gltf.bufferViews[1].byteLength = indices.size() * 4;
  tinygltf::Accessor positions;
  positions.bufferView = 0;
  positions.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  positions.count = 3;
  positions.type = TINYGLTF_TYPE_VEC3;
  positions.minValues = {0, 0, 0};
  positions.maxValues = {1, 1, 0};
  tinygltf::Accessor index;
  index.bufferView = 1;
  index.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  index.count = 3;
  index.type = TINYGLTF_TYPE_SCALAR;
  gltf.accessors = {positions, index};
  tinygltf::Primitive primitive;
  primitive.attributes["POSITION"] = 0;
  primitive.indices = 1;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.name = "face";
  mesh.primitives.push_back(primitive);
  gltf.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  node.name = "Head";
  node.translation = {0, 2, 0};
  gltf.nodes.push_back(node);
  gltf.scenes.push_back({});
  gltf.scenes[0].nodes = {0};
  const fs::path file = scratch("tri.glb");
  tinygltf::TinyGLTF io;
  ASSERT_TRUE(io.WriteGltfSceneToFile(&gltf, file.string(), true, true, false, true));
  writeText(scratch("tri.fdp.json"), R"({"feature_points": {"9.3": 2}})");
  std::vector<std::string> warnings;
  const FaceModel model = loadFaceModel(file.string(), &warnings);
  ASSERT_EQ(model.meshes.size(), 1u);
  EXPECT_EQ(model.meshes[0].name, "Head");
  EXPECT_EQ(model.meshes[0].positions[1], glm::vec3(1, 2, 0));
  EXPECT_EQ(model.fdpPosition({9, 3}), glm::vec3(0, 3, 0));
  writeText(scratch("broken.glb"), "glTF but not really");
  const std::string broken = inputError([] { readGltf(scratch("broken.glb")); });
  EXPECT_TRUE(
      broken.starts_with(scratch("broken.glb").string() +
                         ": face::offline::readGltf(): glTF, expected a valid glTF 2.0 file but got "))
      << broken;
}

// The InputError text of reading a one-triangle glTF (h.gltf + h.bin, 36 bytes of positions) whose
// JSON text has `from` replaced by `to`, or "" when it loads.
std::string hostileGltfError(std::string_view from, std::string_view to,
                             const std::vector<float>& xyz = {0, 0, 0, 1, 0, 0, 0, 1, 0}) {
  std::ofstream(scratch("h.bin"), std::ios::binary).write(reinterpret_cast<const char*>(xyz.data()), 36);
  std::string json =
      R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
 "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}], "buffers": [{"uri": "h.bin", "byteLength": 36}],
 "bufferViews": [{"buffer": 0, "byteLength": 36}],
 "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}]})";
  const std::size_t at = json.find(from);
  if (at == std::string::npos) return "no " + std::string(from) + " in the test file";
  writeText(scratch("h.gltf"), json.replace(at, from.size(), to));
  return inputError([] { readGltf(scratch("h.gltf")); });
}

TEST(GltfLoader, HostileFilesAreRejected) {
  const std::string where = scratch("h.gltf").string() + ": face::offline::readGltf(): ";
  EXPECT_EQ(hostileGltfError("", ""), "");
  // The JSON is read by mien's reader first: its errors in mien's words, a repeated key named.
  EXPECT_EQ(hostileGltfError(R"("scene": 0)", R"("scene": 0, "scene": 0)"),
            where + "scene, expected unique keys in an object but got a second \"scene\"");
  EXPECT_EQ(hostileGltfError(R"("scene": 0)", R"("scene": 1e999)"),
            where + "scene, expected a number within the range of a double but got \"1e999\"");
  EXPECT_EQ(hostileGltfError(R"("scene": 0,)", R"("scene": 0)"),
            where + "the document, expected JSON but got a syntax error at byte 49");
  // A buffer's uri names only regular files: a folder or /dev/zero was read without end.
  for (const char* uri : {".", "/dev/zero"}) {
    EXPECT_EQ(hostileGltfError(R"("uri": "h.bin")", std::string(R"("uri": ")") + uri + "\""),
              where + "glTF, expected a valid glTF 2.0 file but got File not found : " + uri + "\n")
        << uri;
  }
  EXPECT_EQ(
      hostileGltfError(R"("count": 3)", R"("count": 6148914691236517206)"),
      where +
          "meshes[0].primitives[0].POSITION, expected count 6148914691236517206 elements from byteOffset 0 "
          "within the 36 bytes of bufferViews[0] but got an accessor past the end");
  EXPECT_EQ(
      hostileGltfError(R"("count": 3)", R"("count": 3, "byteOffset": 18446744073709551600)"),
      where +
          "meshes[0].primitives[0].POSITION, expected count 3 elements from byteOffset 18446744073709551600 "
          "within the 36 bytes of bufferViews[0] but got an accessor past the end");
  EXPECT_EQ(
      hostileGltfError(R"("count": 3)", R"("count": 4)"),
      where +
          "meshes[0].primitives[0].POSITION, expected count 4 elements from byteOffset 0 within the 36 bytes "
          "of bufferViews[0] but got an accessor past the end");
  EXPECT_EQ(hostileGltfError(R"("buffer": 0, "byteLength": 36)", R"("buffer": 0, "byteLength": 48)"),
            where +
                "bufferViews[0], expected byteOffset + byteLength within the 36 bytes of its buffer but got "
                "0 + 48");
  EXPECT_EQ(hostileGltfError(R"("scene": 0)", R"("scene": 3)"),
            where + "scene, expected a scene index below 1 but got 3");
  EXPECT_EQ(hostileGltfError(
                R"("nodes": [{"mesh": 0}])",
                R"("nodes": [{"mesh": 0, "matrix": [1e39, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}])"),
            where +
                "nodes[0].matrix, expected finite single-precision numbers but got a number beyond 3.4e38, "
                "NaN or infinity");
  EXPECT_EQ(hostileGltfError(R"("nodes": [{"mesh": 0}])",
                             R"("nodes": [{"mesh": 0, "children": [1, 1]}, {"mesh": 0}])"),
            where + "nodes, expected a node tree (each node with one parent) but got node 1 reached twice");
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  EXPECT_EQ(hostileGltfError("", "", {0, 0, 0, 1, nan, 0, 0, 1, 0}),
            where +
                "meshes[0].primitives[0].POSITION[1], expected finite coordinates (after the node "
                "transforms) but got NaN or infinity");
  EXPECT_EQ(hostileGltfError("", "", {0, 0, 0, 1, 0, 0, 0, -inf, 0}),
            where +
                "meshes[0].primitives[0].POSITION[2], expected finite coordinates (after the node "
                "transforms) but got NaN or infinity");
  std::string deep = R"("extras": )";
  for (int i = 0; i < 100000; ++i) deep += '[';
  for (int i = 0; i < 100000; ++i) deep += ']';
  EXPECT_EQ(hostileGltfError(R"("mesh": 0)", R"("mesh": 0, )" + deep), [&] {
    std::string path = where + "nodes[0].extras";
    for (int level = 3; level < 64; ++level) path += "[0]";
    return path + ", expected arrays and objects at most 64 deep but got deeper";
  }());
  // Brackets inside strings do not count.
  EXPECT_EQ(
      hostileGltfError(
          R"("mesh": 0)",
          R"("mesh": 0, "name": "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[")"),
      "");

  // GLB: version 1, and a JSON chunk whose length runs past the file.
  const auto glb = [](std::uint32_t version, std::uint32_t json_length) {
    std::string bytes = "glTF";
    for (std::uint32_t word : {version, 28u, json_length, 0x4E4F534Au}) {
      for (int k = 0; k < 4; ++k) bytes += static_cast<char>(word >> (8 * k) & 0xff);
    }
    writeText(scratch("h.glb"), bytes + "{}      ");
    return inputError([] { readGltf(scratch("h.glb")); });
  };
  const std::string glb_where = scratch("h.glb").string() + ": face::offline::readGltf(): ";
  EXPECT_EQ(glb(1, 8), glb_where + "GLB header version, expected 2 but got 1");
  EXPECT_EQ(
      glb(2, 4000000000u),
      glb_where + "GLB JSON chunk length, expected at most the 8 bytes after the header but got 4000000000");
}

TEST(RoleGuess, FromNames) {
  EXPECT_EQ(guessRole("song_eyeball_left-FACES"), PartRole::kLeftEye);
  EXPECT_EQ(guessRole("Eye.R"), PartRole::kRightEye);
  EXPECT_EQ(guessRole("song_eyeblow_upper"), PartRole::kOther);
  EXPECT_EQ(guessRole("TeethUpper"), PartRole::kUpperTeeth);
  EXPECT_EQ(guessRole("teeth_lower"), PartRole::kLowerTeeth);
  EXPECT_EQ(guessRole("Tongue"), PartRole::kTongue);
  EXPECT_EQ(guessRole("Wolf3D_Hair"), PartRole::kOther);
  EXPECT_EQ(guessRole("song_head"), std::nullopt);
}

// Song: the Crystal TTVS head (Xface package). Real data: skipped without MIEN_SHARED_DATA.
TEST(Song, LoadsWithItsCountsFrameAndFapu) {
  MIEN_REQUIRE_SHARED_DATA(fdp, "crystal-ttvs/Song/song.fdp");
  std::vector<std::string> warnings;
  const FaceModel song = loadFaceModel(fdp.string(), &warnings);
  ASSERT_EQ(song.meshes.size(), 10u);
  EXPECT_EQ(song.vertexCount(), 6379u);
  EXPECT_EQ(song.meshes[0].name, "song_head-FACES");
  EXPECT_EQ(song.meshes[0].positions.size(), 2916u);
  EXPECT_EQ(song.meshes[0].triangles.size(), 5708u);
  EXPECT_EQ(song.part(PartRole::kLeftEye)->name, "song_eyeball_left-FACES");
  EXPECT_EQ(song.part(PartRole::kTongue)->name, "song_tongue-FACES");
  EXPECT_EQ(song.part(PartRole::kLowerTeeth)->name, "song_teeth_lower-FACES");
  EXPECT_EQ(song.feature_points.size(), 46u);  // 45 distinct in the file + 9.15 placed
  // Already MPEG-4 axes: left pupil at +x, nose in front of the eyes, eyes above the mouth.
  EXPECT_GT(song.fdpPosition({3, 5})->x, 0);
  EXPECT_GT(song.fdpPosition({9, 3})->z, song.fdpPosition({3, 5})->z);
  EXPECT_GT(song.fdpPosition({3, 5})->y, song.fdpPosition({2, 2})->y);
  // 9.15 found at the subnasale.
  EXPECT_EQ(song.find({9, 15})->vertex, 2528u);
  // FAPU: the header's, and the standard measurement agrees within 10 % for all but MNS0 (Xface
  // measures MNS0 as a 3D distance to the mouth corners' midpoint: docs/mpeg4.md §10).
  const Fapu declared = modelFapu(song);
  EXPECT_NEAR(declared.es * 1024, 35.3143, 1e-3);
  EXPECT_NEAR(declared.irisd * 1024, 5.66434, 1e-4);
  EXPECT_NEAR(declared.ens * 1024, 25.5803, 1e-3);
  EXPECT_NEAR(declared.mns * 1024, 13.9485, 1e-3);
  EXPECT_NEAR(declared.mw * 1024, 24.9496, 1e-3);
  const Fapu measured = computeFapu(song);
  for (auto [ours, theirs] : {std::pair{measured.es, declared.es},
                              {measured.irisd, declared.irisd},
                              {measured.ens, declared.ens},
                              {measured.mw, declared.mw}}) {
    EXPECT_NEAR(ours / theirs, 1.0, 0.10);
  }
  EXPECT_NEAR(measured.mns * 1024, 8.86, 0.01);
  ASSERT_EQ(warnings.size(), 3u);
  EXPECT_NE(
      warnings[1].find("no feature point 9.15 (needed for FAPU): placed at vertex 2528 of song_head-FACES"),
      std::string::npos);
}

}  // namespace
}  // namespace mien::face

namespace mien::face {
namespace {

using namespace offline;

TEST(CandideLoader, LoadsTheWfmWithItsFdpTable) {
  MIEN_REQUIRE_SHARED_DATA(wfm, "candide3/candide3-3.1.6.wfm");
  std::vector<std::string> warnings;
  const FaceModel candide = loadFaceModel(wfm.string(), &warnings);
  ASSERT_EQ(candide.meshes.size(), 1u);
  EXPECT_EQ(candide.meshes[0].positions.size(), 113u);
  EXPECT_EQ(candide.meshes[0].triangles.size(), 184u);
  EXPECT_EQ(candide.feature_points.size(), 67u);
  // Faces reversed to counter-clockwise: the nose tip looks forward.
  const FeaturePoint& tip = *candide.find({9, 3});
  EXPECT_GT(candide.meshes[0].normals[tip.vertex].z, 0.5f);
  EXPECT_GT(candide.fdpPosition({3, 5})->x, 0);  // left is +x
  EXPECT_GT(computeFapu(candide).es, 0);
  // Candide-3's own face list is not consistently wound in places: reported, and survived.
  const std::string where = wfm.string() + ": mesh candide: ";
  EXPECT_NE(
      std::find(warnings.begin(), warnings.end(),
                where + "29 edges with inconsistent winding (two triangles use them in the same direction)"),
      warnings.end());
}

TEST(CandideLoader, ErrorsNameFileAndLine) {
  const fs::path wfm = scratch("tiny.wfm"), table = scratch("tiny.csv");
  writeText(wfm, "# VERTEX LIST:\n3\n0 0 0\n1 0 0\n0 1 0\n\n# FACE LIST:\n1\n0 1 3\n");
  writeText(table, "fdp,candide_vertices,note\n2.1,0,\n");
  EXPECT_EQ(inputError([&] { loadFaceModel(wfm.string(), {.fdp_sidecar = table}, nullptr); }),
            wfm.string() + ":9: face::offline::readCandide(): face vertex, expected 0..2 but got 3");
  writeText(wfm, "# VERTEX LIST:\n3\n0 0 0\n1 0 0\n0 1 0\n\n# FACE LIST:\n1\n0 1 2\n");
  writeText(table, "fdp,candide_vertices,note\n2.1,0,\n2.2,7,\n");
  EXPECT_EQ(inputError([&] { loadFaceModel(wfm.string(), {.fdp_sidecar = table}, nullptr); }),
            table.string() +
                ":3: face::offline::readCandide(): candide_vertices of 2.2, expected vertex numbers below 3 "
                "but got \"7\"");
  writeText(table, "fdp,candide_vertices,note\n2.1,0,\n");
  const FaceModel tiny = loadFaceModel(wfm.string(), {.fdp_sidecar = table}, nullptr);
  EXPECT_EQ(tiny.meshes[0].triangles[0], glm::uvec3(0, 2, 1));  // reversed to counter-clockwise
  EXPECT_EQ(tiny.fdpPosition({2, 1}), glm::vec3(0, 0, 0));
}

}  // namespace
}  // namespace mien::face

namespace mien::face {
namespace {

// The ICT FaceKit head (face model light): parts by material, quads triangulated, and its
// expression and identity shapes read as poses of it. Real data: skipped without MIEN_SHARED_DATA.
TEST(IctFaceKit, NeutralHeadSplitsByMaterialAndTakesItsPoses) {
  MIEN_REQUIRE_SHARED_DATA(neutral, "ict-facekit/generic_neutral_mesh.obj");
  const FaceModel model = offline::readObj(neutral);
  EXPECT_EQ(model.source_vertex_count, 26719u);
  // Every vertex of the file is in some part; those on a seam between two materials are in both.
  std::vector<int> uses(model.source_vertex_count, 0);
  for (const SubMesh& mesh : model.meshes) {
    for (std::uint32_t v : mesh.source_vertices) ++uses[v];
  }
  EXPECT_EQ(std::count(uses.begin(), uses.end(), 0), 0);
  EXPECT_EQ(model.vertexCount(), 27081u);
  std::vector<std::string> names;
  std::size_t triangles = 0;
  for (const SubMesh& mesh : model.meshes) names.push_back(mesh.name), triangles += mesh.triangles.size();
  EXPECT_EQ(names,
            (std::vector<std::string>{"M_Face", "M_BackHead", "M_GumsTongue", "M_Teeth", "M_ScleraLeft",
                                      "M_IrisLeft", "M_ScleraRight", "M_IrisRight", "M_LacrimalFluid",
                                      "M_EyeBlend", "M_EyeOcclusion", "M_EyeLashes"}));
  EXPECT_EQ(triangles, 25836u * 2 + 548);  // every quad in two
  // The face part holds the upstream README's face range, vertices 0-9408.
  const SubMesh& face = model.meshes[0];
  EXPECT_EQ(face.positions.size(), 9409u);
  EXPECT_EQ(*std::max_element(face.source_vertices.begin(), face.source_vertices.end()), 9408u);

  MIEN_REQUIRE_SHARED_DATA(jaw, "ict-facekit/expressions/jawOpen.obj");
  const FaceModel open = offline::readObjPose(model, jaw);
  float lowest = 0;  // the jaw drops: some face vertex moves down by centimetres
  for (std::size_t v = 0; v < face.positions.size(); ++v) {
    lowest = std::min(lowest, open.meshes[0].positions[v].y - face.positions[v].y);
  }
  EXPECT_LT(lowest, -1.0f);
  for (int i = 0; i < 10; ++i) {
    const std::string name = "ict-facekit/identities/identity00" + std::to_string(i) + ".obj";
    MIEN_REQUIRE_SHARED_DATA(identity, name);
    EXPECT_EQ(offline::readObjPose(model, identity).vertexCount(), 27081u) << name;
  }
}

}  // namespace
}  // namespace mien::face
