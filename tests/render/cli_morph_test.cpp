// Morph-target faces end to end through the real executable: `mien fap export-gltf` bakes the
// default head into a GLB of ARKit targets, which then plays as a morph-target face in `mien render`
// and `mien say --model avatar.glb`, into real MP4s (ffprobe) whose mouth pixels move; `mien say
// --gltf` writes the same kind of file; a face with Oculus visemes only plays too.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "tests/render/video_support.h"
#include "tests/support/run_mien.h"
#include "tests/support/shared_data.h"

namespace {

namespace fs = std::filesystem;
using mien::test::CommandResult;
using mien::test::runMien;

constexpr int kSize = 128;

fs::path outputDir() {
  const auto dir = fs::path(MIEN_BINARY_DIR) / "tests/render/morph_out";
  fs::create_directories(dir);
  return dir;
}

// The video's frames as 8-bit grey, kSize x kSize each.
std::vector<std::vector<std::uint8_t>> greyFrames(const fs::path& mp4) {
  const std::string raw =
      mien::test::capture("ffmpeg -v error -i '" + mp4.string() + "' -f rawvideo -pix_fmt gray -");
  const std::size_t frame = kSize * kSize;
  std::vector<std::vector<std::uint8_t>> frames;
  for (std::size_t at = 0; at + frame <= raw.size(); at += frame)
    frames.emplace_back(raw.begin() + static_cast<std::ptrdiff_t>(at),
                        raw.begin() + static_cast<std::ptrdiff_t>(at + frame));
  return frames;
}

// The largest mean absolute change from frame 0 within rows [top, bottom) and columns
// [left, right) (fractions of the frame), over all frames: grey levels.
double largestChange(const std::vector<std::vector<std::uint8_t>>& frames, double top, double bottom,
                     double left, double right) {
  double largest = 0;
  for (const auto& f : frames) {
    double sum = 0;
    int n = 0;
    for (int y = static_cast<int>(top * kSize); y < static_cast<int>(bottom * kSize); ++y) {
      for (int x = static_cast<int>(left * kSize); x < static_cast<int>(right * kSize); ++x) {
        sum += std::abs(static_cast<int>(f[y * kSize + x]) - static_cast<int>(frames[0][y * kSize + x]));
        ++n;
      }
    }
    largest = std::max(largest, sum / n);
  }
  return largest;
}

// The default head baked into a GLB of ARKit targets, once per test program.
const fs::path& avatar() {
  static const fs::path file = [] {
    const fs::path glb = outputDir() / "avatar.glb";
    const CommandResult run = runMien("fap export-gltf " + mien::test::testData("fap/example.fap").string() +
                                      " -o " + glb.string());
    EXPECT_EQ(run.code, 0) << run.out;
    return glb;
  }();
  return file;
}

TEST(CliMorph, ExportGltfBakesArkitTargetsAndWeights) {
  const fs::path glb = outputDir() / "export.glb";
  const CommandResult run =
      runMien("fap export-gltf " + mien::test::testData("fap/example.fap").string() + " -o " + glb.string());
  ASSERT_EQ(run.code, 0) << run.out;
  const auto summary = nlohmann::json::parse(run.out);
  EXPECT_EQ(summary["face"], "fdp");
  EXPECT_EQ(summary["targets"], 52);
  EXPECT_EQ(summary["frames"], 10);
  tinygltf::Model gltf;
  tinygltf::TinyGLTF io;
  std::string error, warning;
  ASSERT_TRUE(io.LoadBinaryFromFile(&gltf, &error, &warning, glb.string())) << error;
  ASSERT_EQ(gltf.animations.size(), 1u);
  EXPECT_EQ(gltf.animations[0].samplers[0].interpolation, "LINEAR");
  EXPECT_EQ(gltf.accessors[gltf.animations[0].samplers[0].output].count, 10u * 52u);
  EXPECT_FALSE(gltf.animations[0].channels.empty());
  for (const auto& channel : gltf.animations[0].channels) {
    const tinygltf::Mesh& mesh = gltf.meshes[gltf.nodes[channel.target_node].mesh];
    ASSERT_EQ(mesh.extras.Get("targetNames").ArrayLen(), 52u);
    EXPECT_EQ(mesh.extras.Get("targetNames").Get(17).Get<std::string>(), "jawOpen");
  }

  const CommandResult bad = runMien("fap export-gltf /nonexistent.fap -o " + glb.string());
  EXPECT_EQ(bad.code, 2) << bad.out;
}

TEST(CliMorph, SayOnAMorphTargetFaceMovesTheMouth) {
  const fs::path mp4 = outputDir() / "say_avatar.mp4", glb = outputDir() / "say_avatar.glb";
  const CommandResult run =
      runMien("say 'Hello, how are you?' --model " + avatar().string() + " --size " + std::to_string(kSize) +
              " -o " + mp4.string() + " --gltf " + glb.string());
  ASSERT_EQ(run.code, 0) << run.out;
  const auto summary = nlohmann::json::parse(run.out.substr(run.out.find('{')));
  EXPECT_EQ(summary["gltf"]["face"], "morph");  // the avatar's own 52 targets
  EXPECT_EQ(summary["gltf"]["targets"], 52);
  EXPECT_GT(summary["gltf"]["max_weight"].get<double>(), 0.05);
  EXPECT_EQ(mien::test::probe(mp4, "v", "codec_name"), "h264");
  EXPECT_EQ(mien::test::probe(mp4, "a", "codec_name"), "aac");
  const auto frames = greyFrames(mp4);
  ASSERT_GT(frames.size(), 10u);
  EXPECT_EQ(std::to_string(frames.size()), mien::test::probe(mp4, "v", "nb_read_frames"));
  // The mouth (lower middle of the portrait) moves; the brow and eyes (upper band) far less.
  const double mouth = largestChange(frames, 0.55, 0.85, 0.3, 0.7);
  const double brow = largestChange(frames, 0.15, 0.35, 0.3, 0.7);
  std::cout << "say on the avatar: largest mean grey change, mouth " << mouth << ", brow " << brow << "\n";
  EXPECT_GT(mouth, 4.0);
  EXPECT_GT(mouth, 2 * brow);
}

TEST(CliMorph, RenderPlaysFapFilesAndWeightsAnimations) {
  // A speech track of mien's own, then played on the avatar by FAPs and by its baked weights.
  const fs::path fap = outputDir() / "speech.fap", wav = outputDir() / "speech.wav";
  CommandResult run =
      runMien("speech say 'Open wide, say ah.' --fap " + fap.string() + " --wav " + wav.string());
  ASSERT_EQ(run.code, 0) << run.out;
  const fs::path by_faps = outputDir() / "render_faps.mp4";
  run = runMien("render " + fap.string() + " --wav " + wav.string() + " --model " + avatar().string() +
                " -o " + by_faps.string() + " --width 128 --height 128 --progress never");
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_EQ(nlohmann::json::parse(run.out.substr(run.out.find('{')))["face"], "morph");
  const double by_fap_mouth = largestChange(greyFrames(by_faps), 0.55, 0.85, 0.3, 0.7);
  std::cout << "render by FAPs: mouth change " << by_fap_mouth << "\n";
  EXPECT_GT(by_fap_mouth, 4.0);

  const fs::path baked = outputDir() / "speech.glb", by_weights = outputDir() / "render_weights.mp4";
  run = runMien("fap export-gltf " + fap.string() + " -o " + baked.string());
  ASSERT_EQ(run.code, 0) << run.out;
  run = runMien("render " + baked.string() + " --fps 25 --model " + avatar().string() + " -o " +
                by_weights.string() + " --width 128 --height 128 --progress never");
  ASSERT_EQ(run.code, 0) << run.out;
  const double by_weight_mouth = largestChange(greyFrames(by_weights), 0.55, 0.85, 0.3, 0.7);
  std::cout << "render by baked weights: mouth change " << by_weight_mouth << "\n";
  EXPECT_GT(by_weight_mouth, 4.0);
  // The same weights through the FAP face: an ARKit weights track drives the default head too.
  const fs::path on_default = outputDir() / "render_weights_default.mp4";
  run = runMien("render " + baked.string() + " --fps 25 -o " + on_default.string() +
                " --width 128 --height 128 --progress never");
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_EQ(nlohmann::json::parse(run.out.substr(run.out.find('{')))["face"], "fdp");

  run = runMien("render " + mien::test::testData("fap/example.fap").string() + " --model " +
                (outputDir() / "nothing.glb").string() + " -o " + by_weights.string());
  EXPECT_EQ(run.code, 2) << run.out;
}

// The avatar with its targets renamed to Oculus visemes (jawOpen -> viseme_aa ...) and the rest
// unnamed: a face with visemes only, played through the viseme fit.
TEST(CliMorph, OculusVisemeOnlyFaceMovesTheMouth) {
  tinygltf::Model gltf;
  tinygltf::TinyGLTF io;
  std::string error, warning;
  ASSERT_TRUE(io.LoadBinaryFromFile(&gltf, &error, &warning, avatar().string())) << error;
  const std::map<std::string, std::string> rename{
      {"jawOpen", "viseme_aa"},    {"mouthClose", "viseme_PP"},      {"mouthFunnel", "viseme_O"},
      {"mouthPucker", "viseme_U"}, {"mouthStretchLeft", "viseme_E"}, {"mouthRollLower", "viseme_FF"}};
  for (tinygltf::Mesh& mesh : gltf.meshes) {
    if (!mesh.extras.Has("targetNames")) continue;
    tinygltf::Value::Array names;
    for (std::size_t t = 0; t < mesh.extras.Get("targetNames").ArrayLen(); ++t) {
      const std::string name = mesh.extras.Get("targetNames").Get(static_cast<int>(t)).Get<std::string>();
      names.emplace_back(rename.contains(name) ? rename.at(name) : std::string());
    }
    mesh.extras = tinygltf::Value(tinygltf::Value::Object{{"targetNames", tinygltf::Value(names)}});
  }
  const fs::path glb = outputDir() / "visemes.glb", mp4 = outputDir() / "say_visemes.mp4";
  ASSERT_TRUE(io.WriteGltfSceneToFile(&gltf, glb.string(), true, true, false, true));
  const CommandResult run = runMien("say 'Hello, how are you?' --model " + glb.string() + " --size " +
                                    std::to_string(kSize) + " -o " + mp4.string());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("(9 of Oculus's 15 visemes): their weights do nothing"), std::string::npos)
      << run.out;
  const double mouth = largestChange(greyFrames(mp4), 0.55, 0.85, 0.3, 0.7);
  std::cout << "say on the viseme-only face: mouth change " << mouth << "\n";
  EXPECT_GT(mouth, 2.0);
}

}  // namespace
