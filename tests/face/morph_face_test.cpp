// Morph-target faces: the job and the poser checked by hand, a small glTF head with a few morph
// targets built here with tinygltf (it loads, plays, and reports what it lacks), hostile files
// rejected with their field, and the exporter's GLB checked for structure and read back.
#include "face/morph_face.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cstring>
#include <fstream>

#include "config/error.h"
#include "face/deformer.h"
#include "face/offline/arkit_fit.h"
#include "face/offline/face_loader.h"
#include "face/offline/influence_builder.h"
#include "face/offline/morph_loader.h"
#include "tests/support/allocation_counter.h"

namespace mien::face {
namespace {

using namespace offline;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MIEN_BINARY_DIR) / "tests" / "morph_face_scratch";
  fs::create_directories(dir);
  return dir / name;
}

template <typename F>
std::string inputError(F&& load) {
  try {
    load();
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// A one-sub-mesh model: a unit right triangle in the z = 0 plane, facing +z.
FaceModel triangleModel() {
  FaceModel model;
  model.name = "tri";
  SubMesh mesh{.name = "skin"};
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  model.meshes.push_back(mesh);
  return model;
}

TEST(MorphJob, PositionsAreRestPlusWeightedDeltas) {
  const std::vector<glm::vec3> rest{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<MeshMorphTarget> targets{{.target = 0, .deltas = {{1, {0, 2, 0}}}},
                                             {.target = 2, .deltas = {{0, {1, 0, 0}}, {1, {0, 0, 4}}}}};
  const std::vector<float> weights{0.5f, 7.0f, 0.25f};  // target 1 moves nothing here
  std::vector<glm::vec3> out(3);
  ASSERT_TRUE((MorphJob{.rest = rest, .targets = targets, .weights = weights, .positions = out}.run()));
  // By hand: vertex 0 = (0,0,0) + 0.25 (1,0,0); vertex 1 = (1,0,0) + 0.5 (0,2,0) + 0.25 (0,0,4).
  EXPECT_EQ(out[0], glm::vec3(0.25f, 0, 0));
  EXPECT_EQ(out[1], glm::vec3(1, 1, 1));
  EXPECT_EQ(out[2], glm::vec3(0, 1, 0));

  std::vector<glm::vec3> short_out(2, glm::vec3(9));
  EXPECT_FALSE(
      (MorphJob{.rest = rest, .targets = targets, .weights = weights, .positions = short_out}.run()));
  EXPECT_EQ(short_out[0], glm::vec3(9));  // nothing written
  const std::vector<float> two{1, 1};     // target 2 has no weight
  EXPECT_FALSE((MorphJob{.rest = rest, .targets = targets, .weights = two, .positions = out}.validate()));
  const std::vector<MeshMorphTarget> past{{.target = 0, .deltas = {{3, {1, 0, 0}}}}};
  EXPECT_FALSE((MorphJob{.rest = rest, .targets = past, .weights = weights, .positions = out}.validate()));
}

TEST(MorphFace, RejectsBadTargetsWithTheirField) {
  const auto make = [](std::vector<std::string> names, std::vector<MeshMorphTarget> targets) {
    return inputError([&] { MorphFace(triangleModel(), names, {targets}, "tri.glb"); });
  };
  EXPECT_EQ(make({"jawOpen", "jawOpen"}, {}),
            "tri.glb: face::MorphFace(): morph target 1 name, expected a name of its own but got \"jawOpen\" "
            "again");
  EXPECT_EQ(make({""}, {}), "tri.glb: face::MorphFace(): morph target 0 name, expected a name but got \"\"");
  EXPECT_EQ(make({"jawOpen"}, {{.target = 1, .deltas = {}}}),
            "tri.glb: face::MorphFace(): mesh skin morph target, expected an index below 1 but got 1");
  EXPECT_EQ(
      make({"jawOpen"}, {{.target = 0, .deltas = {{3, {1, 0, 0}}}}}),
      "tri.glb: face::MorphFace(): mesh skin morph target jawOpen, expected vertices below 3 but got 3");
  EXPECT_EQ(
      make({"jawOpen"}, {{.target = 0, .deltas = {{1, {1, 0, 0}}, {1, {0, 1, 0}}}}}),
      "tri.glb: face::MorphFace(): mesh skin morph target jawOpen, expected one delta per vertex but got "
      "vertex 1 twice");
  EXPECT_EQ(
      make({"jawOpen"}, {{.target = 0, .deltas = {{2, {NAN, 0, 0}}}}}),
      "tri.glb: face::MorphFace(): mesh skin morph target jawOpen vertex 2, expected a finite offset but got "
      "NaN or infinity");
  EXPECT_EQ(inputError([] { MorphFace(triangleModel(), {}, {}, "tri.glb"); }),
            "tri.glb: face::MorphFace(): morph target meshes, expected 1 (one per sub-mesh) but got 0");
}

TEST(MorphPoser, PosesByWeightsWithoutAllocatingAndRejectsNonFinite) {
  auto face = std::make_shared<const MorphFace>(
      triangleModel(), std::vector<std::string>{"jawOpen", "mouthClose"},
      std::vector<std::vector<MeshMorphTarget>>{{{.target = 0, .deltas = {{2, {0, 1, 0}}, {0, {0, 0, 0}}}},
                                                 {.target = 1, .deltas = {{1, {0, 0, 1}}}}}},
      "tri");
  ASSERT_EQ(face->meshTargets(0)[0].deltas.size(), 1u);  // the zero delta dropped
  MorphPoser poser(face);
  const std::vector<float> weights{0.5f, 1.0f};
  const std::size_t before = test::allocationCount();
  EXPECT_TRUE(poser.apply(weights));
  EXPECT_EQ(test::allocationCount(), before);
  EXPECT_EQ(poser.positions(0)[2], glm::vec3(0, 1.5f, 0));
  EXPECT_EQ(poser.positions(0)[1], glm::vec3(1, 0, 1));
  // The normal follows the tilted triangle: cross((1,0,1), (0,1.5,0)) normalised.
  const glm::vec3 expected = glm::normalize(glm::cross(glm::vec3(1, 0, 1), glm::vec3(0, 1.5f, 0)));
  EXPECT_NEAR(glm::distance(poser.normals(0)[0], expected), 0.0f, 1e-6f);

  const std::vector<float> bad{NAN, 1.0f};
  EXPECT_FALSE(poser.apply(bad));
  EXPECT_EQ(poser.lastNonFiniteWeights(), 1u);
  EXPECT_EQ(poser.positions(0)[2], glm::vec3(0, 1, 0));  // NaN counted as 0
  const std::vector<float> three{0, 0, 0};
  EXPECT_FALSE(poser.apply(three));
  EXPECT_EQ(poser.positions(0)[1], glm::vec3(1, 0, 1));  // left as it was
  EXPECT_TRUE(poser.apply(std::vector<float>{0, 0}));
  EXPECT_EQ(poser.positions(0)[1], glm::vec3(1, 0, 0));
  EXPECT_EQ(poser.normals(0)[0], glm::vec3(0, 0, 1));
}

TEST(MorphBinding, ScattersCanonicalWeightsByName) {
  const MorphFace face(triangleModel(), {"mouthClose", "jawOpen"}, {{}}, "tri");
  const std::vector<std::string> canonical{"jawOpen", "eyeBlinkLeft", "mouthClose"};
  const MorphBinding binding(face, canonical);
  EXPECT_EQ(binding.bound(), 2u);
  EXPECT_EQ(binding.missing(), std::vector<std::string>{"eyeBlinkLeft"});
  std::vector<float> face_weights{-1, -1};
  binding.scatter(std::vector<float>{0.3f, 0.9f, 0.6f}, face_weights);
  EXPECT_EQ(face_weights, (std::vector<float>{0.6f, 0.3f}));
}

// A small glTF head built here: mesh "Head" with two primitives (a skin quad and a second
// triangle named for an eye), three named morph targets and one unnamed, under a node that moves
// by (0, 10, 0) and scales by 2. The second target is sparse (one vertex). `edit` changes the
// model before it is written.
struct TinyHead {
  tinygltf::Model gltf;
  std::vector<unsigned char>& data() { return gltf.buffers[0].data; }

  int view(const void* bytes, std::size_t size) {
    const std::size_t at = data().size();
    data().resize(at + size);
    std::memcpy(data().data() + at, bytes, size);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = at;
    view.byteLength = size;
    gltf.bufferViews.push_back(view);
    return static_cast<int>(gltf.bufferViews.size() - 1);
  }

  int accessor(const std::vector<float>& values, int type, bool bounds = false) {
    tinygltf::Accessor a;
    a.bufferView = view(values.data(), values.size() * 4);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = type;
    a.count = values.size() / static_cast<std::size_t>(tinygltf::GetNumComponentsInType(type));
    if (bounds) {
      a.minValues = {-10, -10, -10};
      a.maxValues = {10, 10, 10};
    }
    gltf.accessors.push_back(a);
    return static_cast<int>(gltf.accessors.size() - 1);
  }

  TinyHead() {
    gltf.asset.version = "2.0";
    gltf.buffers.emplace_back();
    tinygltf::Primitive skin;
    skin.attributes["POSITION"] = accessor({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, TINYGLTF_TYPE_VEC3, true);
    const std::vector<std::uint32_t> quad{0, 1, 2, 0, 2, 3};
    tinygltf::Accessor indices;
    indices.bufferView = view(quad.data(), quad.size() * 4);
    indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    indices.type = TINYGLTF_TYPE_SCALAR;
    indices.count = quad.size();
    gltf.accessors.push_back(indices);
    skin.indices = static_cast<int>(gltf.accessors.size() - 1);
    skin.mode = TINYGLTF_MODE_TRIANGLES;
    // jawOpen lowers the bottom edge; mouthSmileLeft (sparse) lifts vertex 1; viseme_aa pushes vertex 0 out.
    skin.targets.push_back(
        {{"POSITION", accessor({0, -1, 0, 0, -1, 0, 0, 0, 0, 0, 0, 0}, TINYGLTF_TYPE_VEC3, true)}});
    tinygltf::Accessor sparse;
    sparse.bufferView = -1;
    sparse.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    sparse.type = TINYGLTF_TYPE_VEC3;
    sparse.count = 4;
    sparse.minValues = {0, 0, 0};
    sparse.maxValues = {0, 0.5, 0};
    sparse.sparse.isSparse = true;
    sparse.sparse.count = 1;
    const std::uint32_t one = 1;
    const std::vector<float> lift{0, 0.5f, 0};
    sparse.sparse.indices.bufferView = view(&one, 4);
    sparse.sparse.indices.byteOffset = 0;
    sparse.sparse.indices.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    sparse.sparse.values.bufferView = view(lift.data(), 12);
    sparse.sparse.values.byteOffset = 0;
    gltf.accessors.push_back(sparse);
    skin.targets.push_back({{"POSITION", static_cast<int>(gltf.accessors.size() - 1)}});
    skin.targets.push_back(
        {{"POSITION", accessor({0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0}, TINYGLTF_TYPE_VEC3, true)}});
    skin.targets.push_back(
        {{"POSITION", accessor({0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1}, TINYGLTF_TYPE_VEC3, true)}});
    tinygltf::Primitive eye;
    eye.attributes["POSITION"] =
        accessor({0.2f, 0.5f, 0.1f, 0.4f, 0.5f, 0.1f, 0.3f, 0.7f, 0.1f}, TINYGLTF_TYPE_VEC3, true);
    eye.mode = TINYGLTF_MODE_TRIANGLES;
    for (int t = 0; t < 4; ++t) {
      const float z = t == 0 ? 0.5f : 0.0f;  // only jawOpen moves the second primitive
      eye.targets.push_back({{"POSITION", accessor({0, 0, z, 0, 0, z, 0, 0, z}, TINYGLTF_TYPE_VEC3, true)}});
    }
    tinygltf::Mesh mesh;
    mesh.name = "Head";
    mesh.primitives = {skin, eye};
    mesh.extras = tinygltf::Value(tinygltf::Value::Object{
        {"targetNames",
         tinygltf::Value(tinygltf::Value::Array{
             tinygltf::Value(std::string("jawOpen")), tinygltf::Value(std::string("mouthSmileLeft")),
             tinygltf::Value(std::string("viseme_aa")), tinygltf::Value(std::string("Key 1"))})}});
    gltf.meshes.push_back(mesh);
    tinygltf::Node node;
    node.mesh = 0;
    node.translation = {0, 10, 0};
    node.scale = {2, 2, 2};
    gltf.nodes.push_back(node);
    gltf.scenes.emplace_back();
    gltf.scenes[0].nodes = {0};
  }

  fs::path write(const std::string& name) {
    const fs::path file = scratch(name);
    fs::remove(fs::path(file).replace_extension(".fdp.json"));
    tinygltf::TinyGLTF io;
    EXPECT_TRUE(io.WriteGltfSceneToFile(&gltf, file.string(), true, true, false, true));
    return file;
  }
};

TEST(MorphLoader, TinyHeadLoadsPlaysAndReportsWhatIsMissing) {
  TinyHead head;
  const fs::path file = head.write("tiny_head.glb");
  std::vector<std::string> warnings;
  const auto face = loadMorphFace(file.string(), &warnings);
  ASSERT_NE(face, nullptr);
  ASSERT_EQ(face->targetCount(), 4u);
  EXPECT_EQ(face->targetNames()[0], "jawOpen");
  EXPECT_EQ(face->targetNames()[3], "Key 1");
  ASSERT_EQ(face->model().meshes.size(), 2u);
  EXPECT_EQ(face->model().meshes[0].name, "Head_0");
  EXPECT_EQ(face->model().meshes[0].positions[2], glm::vec3(2, 12, 0));  // (1,1,0) scaled by 2, moved up 10

  // By hand: weights jawOpen 0.5, mouthSmileLeft 1, viseme_aa 0.25, Key 1 2; deltas scaled by the
  // node's 2 but not moved by its translation.
  MorphPoser poser(face);
  ASSERT_TRUE(poser.apply(std::vector<float>{0.5f, 1.0f, 0.25f, 2.0f}));
  const auto skin = poser.positions(0);
  EXPECT_EQ(skin[0], glm::vec3(0, 10 - 0.5f * 2, 0.25f * 2));     // jawOpen -1 and viseme_aa +1, times 2
  EXPECT_EQ(skin[1], glm::vec3(2, 10 - 0.5f * 2 + 1.0f * 1, 0));  // jawOpen, then the sparse +0.5 times 2
  EXPECT_EQ(skin[2], glm::vec3(2, 12, 0));
  EXPECT_EQ(skin[3], glm::vec3(0 + 2 * 2, 12 + 2 * 2, 0 + 2 * 2));  // Key 1: +(1,1,1) x 2, weight 2
  EXPECT_LT(glm::distance(poser.positions(1)[0], glm::vec3(0.4f, 11, 0.2f + 0.5f * 0.5f * 2)), 1e-6f);

  // Reported once, each kind on one line.
  std::string missing_arkit;
  for (std::string_view name : kArkitBlendshapeNames) {
    if (name != "jawOpen" && name != "mouthSmileLeft")
      missing_arkit += (missing_arkit.empty() ? "" : ", ") + std::string(name);
  }
  ASSERT_EQ(warnings.size(), 3u) << testing::PrintToString(warnings);
  EXPECT_EQ(warnings[0], file.string() + ": no morph target " + missing_arkit +
                             " (50 of ARKit's 52): their weights do nothing");
  EXPECT_EQ(warnings[1],
            file.string() +
                ": no morph target viseme_sil, viseme_PP, viseme_FF, viseme_TH, viseme_DD, viseme_kk, "
                "viseme_CH, viseme_SS, viseme_nn, viseme_RR, viseme_E, viseme_ih, viseme_oh, viseme_ou "
                "(14 of Oculus's 15 visemes): their weights do nothing");
  EXPECT_EQ(
      warnings[2],
      file.string() + ": morph target Key 1 is neither an ARKit blendshape nor an Oculus viseme: not driven");

  // ARKit weights in canonical order reach the face's own slots by name.
  const MorphBinding arkit = bindArkitBlendshapes(*face);
  EXPECT_EQ(arkit.bound(), 2u);
  std::vector<float> canonical(kArkitBlendshapeCount, 0.0f), face_weights(face->targetCount(), 0.0f);
  canonical[17] = 1.0f;  // jawOpen
  arkit.scatter(canonical, face_weights);
  EXPECT_EQ(face_weights, (std::vector<float>{1, 0, 0, 0}));
}

TEST(MorphLoader, PerPrimitiveNamesUnnamedTargetsAndRpmVisemes) {
  TinyHead head;
  head.gltf.meshes[0].extras = {};
  const auto names = [](std::initializer_list<const char*> list) {
    tinygltf::Value::Array array;
    for (const char* name : list) array.emplace_back(std::string(name));
    return tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(array)}});
  };
  head.gltf.meshes[0].primitives[0].extras = names({"viseme_I", "viseme_O", "", "viseme_U"});
  const fs::path file = head.write("per_primitive.glb");
  std::vector<std::string> warnings;
  const auto face = loadMorphFace(file.string(), &warnings);
  ASSERT_NE(face, nullptr);
  // The second primitive has no names of its own nor its mesh's: its 4 targets are unnamed too.
  EXPECT_EQ(face->targetCount(), 3u);
  const MorphBinding oculus = bindOculusVisemes(*face);
  EXPECT_EQ(oculus.bound(), 3u);
  ASSERT_EQ(warnings.size(), 2u) << testing::PrintToString(warnings);
  EXPECT_EQ(warnings[1], file.string() + ": 5 morph target(s) without a name in extras.targetNames: skipped");

  // A model with an FDP sidecar is a FAP face; so is one without morph targets.
  std::ofstream(fs::path(file).replace_extension(".fdp.json")) << "{}";
  EXPECT_EQ(loadMorphFace(file.string()), nullptr);
  EXPECT_EQ(loadMorphFace("default"), nullptr);
}

TEST(MorphLoader, HostileTargetsAreRejectedWithTheirField) {
  const auto error = [](auto edit) {
    TinyHead head;
    edit(head);
    const fs::path file = head.write("hostile.glb");
    return inputError([&] { loadMorphFace(file.string()); });
  };
  const std::string where = scratch("hostile.glb").string() + ": face::offline::readGltf(): ";
  EXPECT_EQ(error([](TinyHead& h) {
              h.gltf.meshes[0].extras = tinygltf::Value(tinygltf::Value::Object{
                  {"targetNames",
                   tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(std::string("jawOpen"))})}});
            }),
            where +
                "meshes[0].extras.targetNames, expected 4 names (one per morph target of "
                "meshes[0].primitives[0]) but got 1");
  EXPECT_EQ(error([](TinyHead& h) {
              h.gltf.meshes[0].extras = tinygltf::Value(
                  tinygltf::Value::Object{{"targetNames", tinygltf::Value(std::string("jawOpen"))}});
            }),
            where + "meshes[0].extras.targetNames, expected an array of names but got another JSON type");
  EXPECT_EQ(
      error([](TinyHead& h) { h.gltf.meshes[0].primitives[1].targets[2]["POSITION"] = 0; }),
      where +
          "meshes[0].primitives[1].targets[2].POSITION, expected 3 elements (as the primitive's POSITION) "
          "but got 4");
  EXPECT_EQ(error([](TinyHead& h) {
              const int sparse = h.gltf.meshes[0].primitives[0].targets[1].at("POSITION");
              h.gltf.accessors[sparse].count = 5'000'000;
              h.gltf.meshes[0].primitives[0].attributes["POSITION"] = sparse;
            }),
            where +
                "meshes[0].primitives[0].POSITION, expected a sparse-only accessor of at most 4194304 "
                "elements but got 5000000");
  EXPECT_EQ(error([](TinyHead& h) { h.gltf.meshes[0].primitives[1].attributes["COLOR_0"] = 0; }),
            where + "meshes[0].primitives[1].COLOR_0, expected 3 elements (as POSITION) but got 4");
  EXPECT_EQ(error([](TinyHead& h) { h.gltf.meshes[0].primitives[0].targets[0]["POSITION"] = 99; }),
            where + "meshes[0].primitives[0].targets[0].POSITION, expected an accessor index but got 99");
  EXPECT_EQ(
      error([](TinyHead& h) {
        const int view =
            h.gltf.accessors[h.gltf.meshes[0].primitives[0].targets[0].at("POSITION")].bufferView;
        const float inf = INFINITY;
        std::memcpy(h.data().data() + h.gltf.bufferViews[view].byteOffset + 4, &inf, 4);
      }),
      where +
          "meshes[0].primitives[0].targets[0].POSITION[0], expected finite displacements (after the node "
          "transforms) but got NaN or infinity");
  EXPECT_EQ(error([](TinyHead& h) {
              h.gltf.accessors[h.gltf.meshes[0].primitives[0].targets[1].at("POSITION")].sparse.count = 5;
            }),
            where + "meshes[0].primitives[0].targets[1].POSITION sparse.count, expected 1..4 but got 5");
  EXPECT_EQ(error([](TinyHead& h) {
              auto& sparse =
                  h.gltf.accessors[h.gltf.meshes[0].primitives[0].targets[1].at("POSITION")].sparse;
              std::memcpy(h.data().data() + h.gltf.bufferViews[sparse.indices.bufferView].byteOffset,
                          std::array<std::uint32_t, 1>{4}.data(), 4);
            }),
            where +
                "meshes[0].primitives[0].targets[1].POSITION sparse.indices[0], expected strictly increasing "
                "indices below 4 but got 4");
}

// A two-sub-mesh face with two targets, and a three-frame animation.
std::shared_ptr<const MorphFace> exportFace() {
  FaceModel model = triangleModel();
  SubMesh second = model.meshes[0];
  second.name = "eye_left";
  for (glm::vec3& p : second.positions) p += glm::vec3(3, 0, 0);
  second.colors = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  model.meshes.push_back(second);
  SubMesh still = model.meshes[0];
  still.name = "upper_teeth";
  model.meshes.push_back(still);
  return std::make_shared<const MorphFace>(
      model, std::vector<std::string>{"jawOpen", "tongueOut"},
      std::vector<std::vector<MeshMorphTarget>>{
          {{.target = 0, .deltas = {{2, {0, -0.5f, 0}}}}},
          {{.target = 0, .deltas = {{0, {0, 0, 0.25f}}}}, {.target = 1, .deltas = {}}},
          {}},
      "export");
}

TEST(MorphExport, WrittenGlbValidatesAndReadsBackTheSameWeights) {
  const auto face = exportFace();
  const MorphAnimation animation{.fps = 25, .weights = {0, 0, 0.5f, 0.25f, 1, 1}};
  const fs::path file = scratch("export.glb");
  writeMorphGltf(file, *face, &animation);

  tinygltf::Model gltf;
  tinygltf::TinyGLTF io;
  std::string error, warning;
  ASSERT_TRUE(io.LoadBinaryFromFile(&gltf, &error, &warning, file.string())) << error;
  // Every accessor inside its view, every view inside the buffer.
  ASSERT_EQ(gltf.buffers.size(), 1u);
  for (const tinygltf::BufferView& view : gltf.bufferViews) {
    EXPECT_LE(view.byteOffset + view.byteLength, gltf.buffers[0].data.size());
  }
  const auto inView = [&](int view_index, std::size_t offset, std::size_t bytes) {
    ASSERT_GE(view_index, 0);
    ASSERT_LT(view_index, static_cast<int>(gltf.bufferViews.size()));
    EXPECT_LE(offset + bytes, gltf.bufferViews[view_index].byteLength);
    EXPECT_EQ((gltf.bufferViews[view_index].byteOffset + offset) % 4, 0u);
  };
  std::size_t sparse = 0;
  for (const tinygltf::Accessor& a : gltf.accessors) {
    const std::size_t element =
        tinygltf::GetNumComponentsInType(a.type) * tinygltf::GetComponentSizeInBytes(a.componentType);
    if (a.sparse.isSparse) {
      ++sparse;
      EXPECT_EQ(a.bufferView, -1);
      EXPECT_GE(a.sparse.count, 1);
      EXPECT_LE(static_cast<std::size_t>(a.sparse.count), a.count);
      inView(a.sparse.indices.bufferView, a.sparse.indices.byteOffset, a.sparse.count * 4u);
      inView(a.sparse.values.bufferView, a.sparse.values.byteOffset, a.sparse.count * element);
    } else {
      inView(a.bufferView, a.byteOffset, a.count * element);
    }
  }
  EXPECT_GT(sparse, 0u);  // targets that move one vertex of three are written sparse
  // A node and a mesh per sub-mesh; the two that move carry both targets, the third none.
  ASSERT_EQ(gltf.meshes.size(), 3u);
  ASSERT_EQ(gltf.nodes.size(), 3u);
  ASSERT_EQ(gltf.scenes.size(), 1u);
  EXPECT_EQ(gltf.scenes[0].nodes, (std::vector<int>{0, 1, 2}));
  for (int m = 0; m < 3; ++m) {
    const tinygltf::Mesh& mesh = gltf.meshes[m];
    EXPECT_EQ(gltf.nodes[m].mesh, m);
    EXPECT_EQ(gltf.nodes[m].name, face->model().meshes[m].name);
    ASSERT_EQ(mesh.primitives.size(), 1u);
    const tinygltf::Primitive& p = mesh.primitives[0];
    const auto& position = gltf.accessors[p.attributes.at("POSITION")];
    EXPECT_EQ(position.count, 3u);
    EXPECT_EQ(position.minValues.size(), 3u);
    EXPECT_EQ(position.maxValues.size(), 3u);
    EXPECT_EQ(gltf.accessors[p.indices].count, 3u);
    if (m == 2) {
      EXPECT_TRUE(p.targets.empty());
      EXPECT_FALSE(mesh.extras.Has("targetNames"));
      continue;
    }
    ASSERT_TRUE(mesh.extras.Has("targetNames"));
    ASSERT_EQ(mesh.extras.Get("targetNames").ArrayLen(), 2u);
    EXPECT_EQ(mesh.extras.Get("targetNames").Get(0).Get<std::string>(), "jawOpen");
    EXPECT_EQ(mesh.extras.Get("targetNames").Get(1).Get<std::string>(), "tongueOut");
    EXPECT_EQ(mesh.weights, (std::vector<double>{0, 0}));
    ASSERT_EQ(p.targets.size(), 2u);
    for (const auto& target : p.targets) {
      const auto& delta = gltf.accessors[target.at("POSITION")];
      EXPECT_EQ(delta.count, 3u);
      EXPECT_EQ(delta.minValues.size(), 3u);  // glTF 2.0 §3.7.2.2: target POSITION has min and max
    }
  }
  EXPECT_EQ(gltf.meshes[1].primitives[0].attributes.count("COLOR_0"), 1u);
  ASSERT_EQ(gltf.animations.size(), 1u);
  const tinygltf::Animation& clip = gltf.animations[0];
  ASSERT_EQ(clip.samplers.size(), 1u);
  ASSERT_EQ(clip.channels.size(), 2u);
  EXPECT_EQ(clip.samplers[0].interpolation, "LINEAR");
  for (int c = 0; c < 2; ++c) {
    EXPECT_EQ(clip.channels[c].sampler, 0);
    EXPECT_EQ(clip.channels[c].target_path, "weights");
    EXPECT_EQ(clip.channels[c].target_node, c);
  }
  const auto& input = gltf.accessors[clip.samplers[0].input];
  EXPECT_EQ(input.count, 3u);
  EXPECT_EQ(input.minValues, std::vector<double>{0.0});
  EXPECT_NEAR(input.maxValues[0], 0.08, 1e-7);  // frame 2 at 25 fps
  EXPECT_EQ(gltf.accessors[clip.samplers[0].output].count, 6u);

  // Read back: the same targets and the same weights.
  std::vector<std::string> warnings;
  const auto back = loadMorphFace(file.string(), &warnings);
  ASSERT_NE(back, nullptr);
  ASSERT_EQ(back->targetCount(), 2u);
  ASSERT_EQ(back->model().meshes.size(), 3u);
  EXPECT_EQ(back->model().meshes[0].name, "skin");
  EXPECT_TRUE(back->meshTargets(2).empty());
  ASSERT_EQ(back->meshTargets(0).size(), 2u);
  ASSERT_EQ(back->meshTargets(0)[0].deltas.size(), 1u);
  EXPECT_EQ(back->meshTargets(0)[0].deltas[0].vertex, 2u);
  EXPECT_EQ(back->meshTargets(0)[0].deltas[0].offset, glm::vec3(0, -0.5f, 0));
  ASSERT_EQ(back->meshTargets(1).size(), 2u);
  ASSERT_EQ(back->meshTargets(1)[0].deltas.size(), 1u);
  EXPECT_EQ(back->meshTargets(1)[0].deltas[0].offset, glm::vec3(0, 0, 0.25f));
  EXPECT_EQ(back->model().meshes[1].role, PartRole::kLeftEye);
  EXPECT_EQ(back->model().meshes[2].role, PartRole::kUpperTeeth);
  EXPECT_EQ(back->model().meshes[1].colors, face->model().meshes[1].colors);  // COLOR_0
  EXPECT_TRUE(back->model().meshes[0].colors.empty());
  const GltfWeightsTrack track = readGltfWeightsAnimation(file);
  EXPECT_EQ(track.names, (std::vector<std::string>{"jawOpen", "tongueOut"}));
  EXPECT_EQ(track.weights, animation.weights);
  ASSERT_EQ(track.times.size(), 3u);
  std::vector<float> at(2);
  track.sample(0.06, at);  // halfway between frames 1 and 2
  EXPECT_NEAR(at[0], 0.75f, 1e-6f);
  EXPECT_NEAR(at[1], 0.625f, 1e-6f);

  EXPECT_EQ(
      inputError([&] {
        const MorphAnimation odd{.fps = 25, .weights = {0, 0, 1}};
        writeMorphGltf(file, *face, &odd);
      }),
      "face::offline::writeMorphGltf(): animation weights, expected one or more frames of 2 weights but got "
      "3 weights");
  const fs::path still = TinyHead().write("still_head.glb");
  EXPECT_EQ(
      inputError([&] { readGltfWeightsAnimation(still); }),
      still.string() +
          ": face::offline::readGltf(): animations, expected an animation channel of morph target weights "
          "(target.path \"weights\") but got none");
}

// The exporter's targets on the default head: target b at weight 1 is the deformer's pose of the
// shipped map's row b, vertex for vertex; tongueOut (a row of zeros) moves nothing.
TEST(MorphExport, ArkitTargetsAreTheDeformerPosedByEachRow) {
  const FaceModel model = loadFaceModel("default");
  const InfluenceTable table = buildInfluence(model);
  const ArkitFapRows rows = loadArkitFapRows(shippedArkitFapFile());
  auto face = std::make_shared<const MorphFace>(poseArkitTargets(model, table, rows));
  ASSERT_EQ(face->targetCount(), kArkitBlendshapeCount);
  EXPECT_EQ(face->targetNames()[17], "jawOpen");
  FaceDeformer deformer(model, table);
  MorphPoser poser(face);
  for (const std::size_t b : {std::size_t{0}, std::size_t{17}, std::size_t{23}}) {
    deformer.apply(rows[b]);
    std::vector<float> weights(kArkitBlendshapeCount, 0.0f);
    weights[b] = 1.0f;
    ASSERT_TRUE(poser.apply(weights));
    float worst = 0, moved = 0;
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
      for (std::size_t v = 0; v < model.meshes[m].positions.size(); ++v) {
        worst = std::max(worst, glm::distance(poser.positions(m)[v], deformer.positions(m)[v]));
        moved = std::max(moved, glm::distance(poser.positions(m)[v], model.meshes[m].positions[v]));
      }
    }
    EXPECT_GT(moved, 0.0f) << kArkitBlendshapeNames[b];
    EXPECT_LT(worst, 1e-5f * moved) << kArkitBlendshapeNames[b];
  }
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    for (const MeshMorphTarget& target : face->meshTargets(m)) {
      if (target.target == 51) {
        EXPECT_TRUE(target.deltas.empty()) << model.meshes[m].name;
      }
    }
  }
}

}  // namespace
}  // namespace mien::face
