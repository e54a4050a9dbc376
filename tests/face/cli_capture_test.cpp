// `mien capture import` and `mien face fit-arkit` end to end: the mien binary of the build tree.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "face/arkit.h"
#include "face/fap_file.h"
#include "face/morph_face.h"
#include "face/offline/arkit_fit.h"
#include "face/offline/morph_loader.h"
#include "tests/support/run_mien.h"

namespace mien::face {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "mien-cli-capture-test";
  fs::create_directories(dir);
  return dir / name;
}

// A two-frame Live Link Face take: jawOpen 0.5 and HeadYaw 0.1 rad, then all zero.
std::string take(const std::string& extra_header = "") {
  std::string header = "Timecode,BlendShapeCount", first = "00:00:00:00.000,52",
              second = "00:00:00:01.000,52";
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    header += "," + std::string(kArkitBlendshapeNames[b]);
    first += b == 17 ? ",0.5" : ",0";
    second += ",0";
  }
  return header + ",HeadYaw" + extra_header + "\n" + first + ",0.1\n" + second + ",0\n";
}

TEST(CaptureCli, LiveLinkTakeToFapFile) {
  const fs::path csv = scratch("take.csv"), fap = scratch("take.fap");
  std::ofstream(csv) << take();
  const test::CommandResult run =
      test::runMien("capture import " + csv.string() + " --fps 30 -o " + fap.string());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("\"frames\":2"), std::string::npos) << run.out;
  const FapSequence sequence = readFapFile(fap);
  ASSERT_EQ(sequence.frames.size(), 2u);
  EXPECT_EQ(sequence.fps, 30);
  // open_jaw: half the shipped jawOpen row (1390.69 FAPU), whole FAPU in the file; head_yaw 0.1 rad.
  EXPECT_EQ(sequence.frames[0].values[2], 695);
  EXPECT_EQ(sequence.frames[0].values[48], 10000);
  EXPECT_EQ(sequence.frames[1].values[2], 0);
}

TEST(CaptureCli, BadInputExitsTwoWithTheReason) {
  const fs::path csv = scratch("bad.csv");
  std::ofstream(csv) << take(",Mood");
  test::CommandResult run =
      test::runMien("capture import " + csv.string() + " -o " + scratch("bad.fap").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: " + csv.string() +
                ":1: face::offline::readLiveLinkCsv(): column \"Mood\", expected Timecode, BlendShapeCount, "
                "ARKit's 52 blendshapes, head and eye angles (face/offline/live_link.h) but got an unknown "
                "name\n");
  run = test::runMien("capture import take.trc --markers " + std::string(MIEN_SOURCE_DIR) +
                      "/config/examples/capture/markers-27.yaml -o x.fap");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: agent::capture import(): --markers, expected --model MODEL too but got no --model\n");
  run = test::runMien("face fit-arkit --ict " + scratch("no-such-kit").string() + " -o x.yaml");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.out.find("face::offline::fitArkitFaps(): ICT FaceKit folder"), std::string::npos) << run.out;
}

// A glTF weights animation (written by the exporter, on a one-triangle face with targets jawOpen,
// mouthSmileLeft and a non-ARKit "Key 1"), keys at 10 fps, imported at 20 fps: the frames between
// keys are the keys' mean, and each frame's FAPs are w_jawOpen * row(jawOpen) + w_smile *
// row(mouthSmileLeft) of the shipped map, whole FAPU in the file.
TEST(CaptureCli, GltfWeightsAnimationToFapFile) {
  FaceModel model;
  model.name = "tri";
  SubMesh mesh{.name = "skin"};
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}};
  mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  model.meshes.push_back(mesh);
  const MorphFace face(model, {"jawOpen", "mouthSmileLeft", "Key 1"},
                       {{{.target = 0, .deltas = {{2, {0, -1, 0}}}},
                         {.target = 1, .deltas = {{1, {1, 0, 0}}}},
                         {.target = 2, .deltas = {{0, {0, 0, 1}}}}}},
                       "tri");
  // Keys at 0, 0.1 and 0.2 s: (jawOpen, mouthSmileLeft, Key 1).
  const offline::MorphAnimation animation{.fps = 10, .weights = {0, 0, 1, 0.5f, 0.25f, 1, 1, 1, 0}};
  const fs::path glb = scratch("anim.glb"), fap = scratch("anim.fap");
  offline::writeMorphGltf(glb, face, &animation);
  const test::CommandResult run =
      test::runMien("capture import " + glb.string() + " --fps 20 -o " + fap.string());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("\"format\":\"gltf-weights\""), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\"ignored\":[\"Key 1\"]"), std::string::npos) << run.out;
  const FapSequence sequence = readFapFile(fap);
  ASSERT_EQ(sequence.frames.size(), 5u);  // 0, 0.05, ... 0.2 s
  EXPECT_EQ(sequence.fps, 20);
  const ArkitFapRows rows = offline::loadArkitFapRows(offline::shippedArkitFapFile());
  const float jaw[] = {0, 0.25f, 0.5f, 0.75f, 1}, smile[] = {0, 0.125f, 0.25f, 0.625f, 1};
  std::size_t compared = 0;
  for (std::size_t k = 0; k < 5; ++k) {
    for (std::size_t i = 2; i < kFapCount; ++i) {
      const float expected = jaw[k] * rows[17][i] + smile[k] * rows[23][i];
      EXPECT_EQ(sequence.frames[k].mask[i], rows[17][i] != 0 || rows[23][i] != 0) << k << " FAP " << i + 1;
      if (!sequence.frames[k].mask[i]) continue;
      EXPECT_NEAR(sequence.frames[k].values[i], expected, 0.5) << k << " FAP " << i + 1;
      ++compared;
    }
  }
  EXPECT_GT(compared, 5u * 10u);
  // open_jaw at jawOpen 1 and mouthSmileLeft 1: the two rows' open_jaw added.
  EXPECT_NEAR(sequence.frames[4].values[2], rows[17][2] + rows[23][2], 0.5);
  EXPECT_GT(sequence.frames[4].values[2], 1000);

  const fs::path bad = scratch("bad.glb");
  std::ofstream(bad) << "not a glTF";
  const test::CommandResult refused =
      test::runMien("capture import " + bad.string() + " -o " + scratch("bad-glb.fap").string());
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(refused.out.rfind("mien: " + bad.string() + ": face::offline::readGltf(): ", 0), 0u)
      << refused.out;
}

TEST(CaptureCli, ShippedMarkerMapChecks) {
  const test::CommandResult run =
      test::runMien("config check capture-markers " + std::string(MIEN_SOURCE_DIR) +
                    "/config/examples/capture/markers-27.yaml");
  EXPECT_EQ(run.code, 0) << run.out;
}

}  // namespace
}  // namespace mien::face
