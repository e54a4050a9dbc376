// `mien face influence` and `mien face pose`, through the real executable.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "face/offline/face_loader.h"
#include "tests/support/run_mien.h"
#include "tests/support/shared_data.h"

namespace mien::face {
namespace {

using namespace offline;
using test::runMien;

std::filesystem::path scratch(const std::string& name) {
  return std::filesystem::temp_directory_path() / ("mien_cli_face_" + name);
}

std::string lastLine(const std::string& text) {
  std::string trimmed = text;
  while (!trimmed.empty() && trimmed.back() == '\n') trimmed.pop_back();
  return trimmed.substr(trimmed.rfind('\n') == std::string::npos ? 0 : trimmed.rfind('\n') + 1);
}

TEST(CliFace, InfluenceThenPose) {
  const auto table = scratch("default.influence"), obj = scratch("posed.obj"), fdps = scratch("fdps.json");
  const auto built = runMien("face influence default -o " + table.string());
  ASSERT_EQ(built.code, 0) << built.out;
  const auto stats = nlohmann::json::parse(lastLine(built.out));
  EXPECT_GT(stats["regions"].get<int>(), 40);
  EXPECT_GT(stats["influences_per_vertex"].get<double>(), 1.0);
  EXPECT_GE(stats["build_ms"].get<double>(), 0.0);
  EXPECT_EQ(test::readText(table).find("mien-influence 1\n") != std::string::npos, true);

  const auto posed =
      runMien("face pose default --table " + table.string() + " --fap 3=300 --fap 49=0 --obj " +
              obj.string() + " --fdp-json " + fdps.string());
  ASSERT_EQ(posed.code, 0) << posed.out;
  const FaceModel model = loadFaceModel("default");
  const Fapu fapu = computeFapu(model);
  const auto json = nlohmann::json::parse(test::readText(fdps));
  EXPECT_EQ(json.size(), model.feature_points.size());
  EXPECT_NEAR(json["2.1"][1].get<float>(), model.fdpPosition({2, 1})->y - 300 * fapu.mns, 1e-4f);
  EXPECT_NEAR(json["9.3"][1].get<float>(), model.fdpPosition({9, 3})->y, 1e-6f);
  const std::string text = test::readText(obj);
  std::size_t objects = 0, vertices = 0;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t end = text.find('\n', at);
    const std::string line = text.substr(at, end - at);
    objects += line.rfind("o ", 0) == 0;
    vertices += line.rfind("v ", 0) == 0;
    at = end == std::string::npos ? text.size() : end + 1;
  }
  EXPECT_EQ(objects, model.meshes.size());
  EXPECT_EQ(vertices, model.vertexCount());
  std::filesystem::remove(table);
  std::filesystem::remove(obj);
  std::filesystem::remove(fdps);
}

TEST(CliFace, PoseFromAFapFile) {
  MIEN_REQUIRE_SHARED_DATA(joy, "xface/Faps/joy.fap");
  const auto ok = runMien("face pose default --fap-file " + joy.string() + " --frame 40");
  ASSERT_EQ(ok.code, 0) << ok.out;
  EXPECT_GT(nlohmann::json::parse(lastLine(ok.out))["moved_vertices"].get<int>(), 100);
  EXPECT_FALSE(nlohmann::json::parse(lastLine(ok.out)).contains("motion_kept_frames"));
  // Without --frame: frame 0 posed, and the motion kept of every frame.
  const auto all = runMien("face pose default --fap-file " + joy.string());
  ASSERT_EQ(all.code, 0) << all.out;
  const auto frames = nlohmann::json::parse(lastLine(all.out))["motion_kept_frames"];
  EXPECT_EQ(frames["frames"], 108);
  EXPECT_LE(frames["worst"].get<double>(), frames["mean"].get<double>());
  EXPECT_GT(frames["worst"].get<double>(), 0.0);
  EXPECT_LE(frames["mean"].get<double>(), 1.0);
  EXPECT_TRUE(frames["guarded_frames"].is_array());
  const auto late = runMien("face pose default --fap-file " + joy.string() + " --frame 5000");
  EXPECT_EQ(late.code, 2);
  EXPECT_EQ(lastLine(late.out),
            "mien: agent::face pose(): --frame of " + joy.string() + ", expected 0..107 but got 5000");
}

// mien's own speech under anger at full intensity, posed on the default head frame by frame: the
// inner brows squeezed by 120 ES in every frame fold nothing (their x shares follow a ramp,
// face/offline/influence_builder.h); the guard acts only where the corners are squeezed too (5 of the
// 96 frames: 7, 39, 88, 89, 90). Measured mean 0.9953, worst frame 0.908 (89); the floors lie below.
// With sin² shares between the brows the guard acted in all 96 (mean 0.970).
TEST(CliFace, AngrySpeechKeepsItsBrows) {
  const auto fap = scratch("anger.fap"), wav = scratch("anger.wav");
  const auto said =
      runMien("speech say \"The quick brown fox jumps over the lazy dog, and then it runs away.\" --fap " +
              fap.string() + " --wav " + wav.string() + " --emotion anger=1");
  ASSERT_EQ(said.code, 0) << said.out;
  const auto posed = runMien("face pose default --fap-file " + fap.string());
  ASSERT_EQ(posed.code, 0) << posed.out;
  const auto frames = nlohmann::json::parse(lastLine(posed.out))["motion_kept_frames"];
  EXPECT_GT(frames["frames"].get<int>(), 80);  // 96 with Debian 12's espeak-ng
  EXPECT_LE(frames["guarded_frames"].size(), 6u);
  EXPECT_GE(frames["mean"].get<double>(), 0.99);
  EXPECT_GE(frames["worst"].get<double>(), 0.89);
  std::filesystem::remove(fap);
  std::filesystem::remove(wav);
}

// --weights picks the rig the table is built with; --no-fold-guard poses it as built, and the
// report says what the guard did. A lip-corner raise of 330 MNS needs no guard with the default
// weights and folds the default head's corners with the paper's.
TEST(CliFace, WeightsAndFoldGuard) {
  const std::string smile = " --fap 12=330 --fap 13=330 --fap 59=330 --fap 60=330";
  const auto ours = runMien("face pose default" + smile),
             paper = runMien("face pose default --weights paper" + smile);
  const auto raw = runMien("face pose default --no-fold-guard" + smile);
  ASSERT_EQ(ours.code, 0) << ours.out;
  ASSERT_EQ(paper.code, 0) << paper.out;
  ASSERT_EQ(raw.code, 0) << raw.out;
  const auto guard = [](const test::CommandResult& run) {
    return nlohmann::json::parse(lastLine(run.out))["fold_guard"];
  };
  EXPECT_TRUE(guard(ours)["on"].get<bool>());
  EXPECT_GT(guard(ours)["smallest_scale"].get<double>(), guard(paper)["smallest_scale"].get<double>());
  EXPECT_FALSE(guard(raw)["on"].get<bool>());
  EXPECT_EQ(guard(raw)["rounds"].get<int>(), 0);
  EXPECT_EQ(guard(raw)["smallest_scale"].get<double>(), 1.0);
  // The default weights deliver the whole smile: guarded or not, the same pose.
  EXPECT_EQ(guard(ours)["rounds"].get<int>(), 0);
  EXPECT_EQ(nlohmann::json::parse(lastLine(raw.out))["max_displacement"].get<double>(),
            nlohmann::json::parse(lastLine(ours.out))["max_displacement"].get<double>());

  // Motion kept (FaceDeformer::lastMotionKept, face/deformer.h): all of it unguarded, less where the guard
  // acts, and all of a small frame the guard leaves alone.
  const auto kept = [](const test::CommandResult& run) {
    return nlohmann::json::parse(lastLine(run.out))["motion_kept"].get<double>();
  };
  EXPECT_NEAR(kept(raw), 1.0, 1e-3);
  EXPECT_LT(kept(paper), kept(raw));
  EXPECT_LE(kept(ours), 1.0);
  const auto small = runMien("face pose default --fap 12=30");
  ASSERT_EQ(small.code, 0) << small.out;
  EXPECT_NEAR(kept(small), 1.0, 1e-3);

  const auto built = runMien("face influence default --weights paper");
  ASSERT_EQ(built.code, 0) << built.out;
  const auto bad = runMien("face influence default --weights mean");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(
      bad.out,
      "mien: agent::cli(): option --weights of `mien face influence`, expected one of nearest-fellow, paper "
      "but got \"mean\"\n");
}

TEST(CliFace, ErrorTexts) {
  const auto bad = runMien("face pose default --fap 2=5");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(lastLine(bad.out),
            "mien: agent::face pose(): --fap, expected N=VALUE with N a low-level FAP 3..68 and VALUE in "
            "FAPU but got "
            "\"2=5\"");
  const auto neither = runMien("face pose default");
  EXPECT_EQ(neither.code, 2);
  EXPECT_EQ(
      lastLine(neither.out),
      "mien: agent::face pose(): FAP values, expected --fap N=VALUE ... or --fap-file F.fap but got neither");
  const auto missing = runMien("face pose default --table /nonexistent/t.influence --fap 3=1");
  EXPECT_EQ(missing.code, 2);
  EXPECT_EQ(lastLine(missing.out),
            "mien: face::readInfluenceTable(): cannot read file \"/nonexistent/t.influence\"");
  const auto edits = scratch("edits.yaml");
  { std::ofstream(edits) << "regions:\n  - fdp: \"2.3\"\n    exclude: [999999999]\n"; }
  const auto overridden = runMien("face influence default --overrides " + edits.string());
  EXPECT_EQ(overridden.code, 2);
  EXPECT_NE(lastLine(overridden.out).find("regions[0].exclude[0], expected a vertex index less than"),
            std::string::npos)
      << overridden.out;
  std::filesystem::remove(edits);
}

}  // namespace
}  // namespace mien::face
