// `mien face info`: the real executable's output and exit codes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "tests/support/run_mien.h"
#include "tests/support/shared_data.h"

namespace {

using mien::test::runMien;

TEST(FaceCli, InfoOnTheDefaultHead) {
  const auto run = runMien("face info default");
  ASSERT_EQ(run.code, 0) << run.out;
  const auto info = nlohmann::json::parse(run.out);
  EXPECT_EQ(info["name"], "default");
  // The scanned head has no hair mesh, so the top of the hair (11.5) is the one FDP missing.
  EXPECT_EQ(info["fdps_found"], 83);
  EXPECT_EQ(info["fdps_missing"], nlohmann::json::array({"11.5"}));
  EXPECT_EQ(info["fapu_source"], "measured");
  EXPECT_NEAR(info["fapu"]["ES0"].get<double>(), 63.85, 0.01);  // millimetres
  EXPECT_NEAR(info["fapu"]["MW0"].get<double>(), 50.70, 0.01);
  EXPECT_EQ(info["meshes"][0]["role"], "skin");
  EXPECT_EQ(info["meshes"].size(), 9u);
}

TEST(FaceCli, InfoOnTheProceduralHead) {
  const auto run = runMien("face info procedural");
  ASSERT_EQ(run.code, 0) << run.out;
  const auto info = nlohmann::json::parse(run.out);
  EXPECT_EQ(info["name"], "procedural");
  EXPECT_EQ(info["fdps_found"], 84);
  EXPECT_TRUE(info["fdps_missing"].empty());
  EXPECT_EQ(info["fapu_source"], "measured");
  EXPECT_NEAR(info["fapu"]["IRISD0"].get<double>(), 11.8, 0.05);
  EXPECT_EQ(info["meshes"][0]["role"], "skin");
  EXPECT_EQ(info["meshes"].size(), 8u);
}

TEST(FaceCli, InfoOnATinyObjExactly) {
  const std::string file = mien::test::testData("face/tiny.obj").string();
  // stderr (the warning, unbuffered) comes first, then the JSON.
  const auto run = runMien("face info " + file);
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_EQ(run.out.substr(0, run.out.find("\"fdps_missing\"")),
            "mien: warning: " + file +
                ": no right_eye, upper_teeth, lower_teeth, tongue mesh: the FAPs that move them do nothing\n"
                "{\"name\":\"tiny\",\"vertices\":7,\"triangles\":3,\"meshes\":[{\"name\":\"skin\",\"role\":\"skin\","
            "\"vertices\":4,\"triangles\":2},{\"name\":\"eye_left\",\"role\":\"left_eye\",\"vertices\":3,"
            "\"triangles\":1}],\"fdps_found\":2,");
  EXPECT_NE(run.out.find("\"fapu\":null,\"fapu_source\":\"face::computeFapu(): feature points for FAPU of tiny"),
            std::string::npos);
}

TEST(FaceCli, BadModelExitsWithTwo) {
  const auto run = runMien("face info /nonexistent/head.glb");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: face::offline::loadFaceModel(): cannot read model /nonexistent/head.glb, expected \"default\", \"procedural\" or a readable "
            ".gltf, .glb, .obj, .fdp, .wrl or .wfm file but got no such file\n");
  EXPECT_EQ(runMien("face info").code, 2);
  EXPECT_EQ(runMien("face").code, 2);
}

TEST(FaceCli, InfoOnSong) {
  MIEN_REQUIRE_SHARED_DATA(fdp, "crystal-ttvs/Song/song.fdp");
  const auto run = runMien("face info " + fdp.string());
  ASSERT_EQ(run.code, 0) << run.out;
  const auto info = nlohmann::json::parse(run.out.substr(run.out.rfind("\n{") + 1));
  EXPECT_EQ(info["vertices"], 6379);
  EXPECT_EQ(info["fdps_found"], 46);
  EXPECT_EQ(info["fapu_source"], "declared");
  EXPECT_NEAR(info["fapu"]["ES0"].get<double>(), 35.3143, 1e-3);
}

}  // namespace

namespace {

// `mien face place-fdp` and `mien face fit-faps` on the ICT FaceKit head (shared data).
TEST(FaceCli, PlaceFdpAndFitFapsOnTheIctHead) {
  MIEN_REQUIRE_SHARED_DATA(neutral, "ict-facekit/generic_neutral_mesh.obj");
  MIEN_REQUIRE_SHARED_DATA(indices, "ict-facekit/vertex_indices.json");
  MIEN_REQUIRE_SHARED_DATA(jaw, "ict-facekit/expressions/jawOpen.obj");
  const std::filesystem::path dir = std::filesystem::path(MIEN_BINARY_DIR) / "tests" / "face_cli_scratch";
  std::filesystem::create_directories(dir);
  const std::string sidecar = (dir / "ict.fdp.json").string();
  const auto run = runMien("face place-fdp " + neutral.string() + " --landmarks " + indices.string() + " -o " + sidecar);
  ASSERT_EQ(run.code, 0) << run.out;
  const auto report = nlohmann::json::parse(run.out.substr(run.out.rfind("\n{") + 1));
  EXPECT_EQ(report["placed"], 83);
  EXPECT_EQ(report["missing"], nlohmann::json({{"11.5", "no hair mesh"}}));
  EXPECT_EQ(report["rules"]["8.1"], "landmark 51");

  const std::string fap = (dir / "jawOpen.fap").string();
  const auto fit = runMien("face fit-faps " + neutral.string() + " --fdp-sidecar " + sidecar + " --pose " +
                           jaw.string() + " -o " + fap);
  ASSERT_EQ(fit.code, 0) << fit.out;
  const auto faps = nlohmann::json::parse(fit.out.substr(fit.out.rfind("\n{") + 1));
  EXPECT_GT(faps["faps"]["3"].get<double>(), 500);  // the jaw drops by more than half an MNS0
  EXPECT_TRUE(std::filesystem::exists(fap));

  const auto bad = runMien("face place-fdp " + neutral.string() + " --landmarks " + neutral.string() + " -o " + sidecar);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("face::offline::readLandmarks(): the document, expected JSON but got a syntax error"), std::string::npos) << bad.out;
}

}  // namespace
