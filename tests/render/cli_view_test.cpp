// `mien view` end to end under Xvfb (ctest wraps this program in `xvfb-run -a`): the real
// executable opens its window, draws the face, reacts to scripted keys and a typed line, falls
// back to the system clock without a sound device, and quits on Esc.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "render/face_renderer.h"
#include "render/image.h"

namespace {

using nlohmann::json;

std::filesystem::path outputDir() {
  const auto dir = std::filesystem::path(MIEN_BINARY_DIR) / "tests/render/out";
  std::filesystem::create_directories(dir);
  return dir;
}

struct ViewRun {
  int code = -1;
  std::string out, err;
};

std::string slurp(const std::filesystem::path& file) {
  std::ifstream stream(file);
  std::ostringstream text;
  text << stream.rdbuf();
  return text.str();
}

// Runs `[ENV] mien view ARGS` with stdout and stderr kept apart.
ViewRun runView(const std::string& args, const std::string& env = "") {
  const auto out = outputDir() / "view_stdout.txt", err = outputDir() / "view_stderr.txt";
  const std::string command = env + " '" + std::string(MIEN_BINARY_DIR) + "/mien' view " + args + " >'" +
                              out.string() + "' 2>'" + err.string() + "'";
  const int status = std::system(command.c_str());
  ViewRun run;
  run.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.out = slurp(out);
  run.err = slurp(err);
  return run;
}

int countOf(const std::string& text, const std::string& part) {
  int count = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++count;
  return count;
}

TEST(CliView, BadScriptsAreRejectedBeforeAnyWindowOpens) {
  ViewRun run = runView("--script-keys '1{jump}'", "env -u DISPLAY");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(
      run.err,
      "mien: agent::view(): --script-keys token 2 (byte 1), expected one of {enter} {esc} {backspace} {left} "
      "{right} {up} {down} {wait:S} {{ but got \"{jump}\"\n");
  run = runView("--script-keys 'ab{wait:x}'", "env -u DISPLAY");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(
      run.err,
      "mien: agent::view(): --script-keys token 3 (byte 2), expected {wait:SECONDS} with 0..3600 seconds but "
      "got \"{wait:x}\"\n");
  run = runView("--script-keys 'ab{enter'", "env -u DISPLAY");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err,
            "mien: agent::view(): --script-keys token 3 (byte 2), expected a closing } but got \"{enter\"\n");
  run = runView("--fps 24", "env -u DISPLAY");
  EXPECT_EQ(run.code, 2) << run.err;
  run = runView("--emotion glee=0.5", "env -u DISPLAY");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.err,
            "mien: agent::view(): --emotion glee=0.5, expected an emotion of model ekman (joy, sadness, "
            "anger, fear, "
            "disgust, surprise) but got \"glee\"\n");
}

TEST(CliView, WithoutADisplayTheErrorSaysWhy) {
  const ViewRun run = runView("--audio-device none --max-seconds 1", "env -u DISPLAY");
  EXPECT_EQ(run.code, 1);
  EXPECT_NE(
      run.err.find("mien: render::GlfwWindow(): glfwInit failed, expected a display and an OpenGL 3.3 core "
                   "context but got X11: The DISPLAY environment variable is missing (65544)\n"),
      std::string::npos)
      << run.err;
}

// The face, drawn: the backdrop in the corner, skin (warm: red > green > blue) in the middle of
// the forehead, and a face that covers a sensible share of the window.
void expectFace(const mien::render::RgbaImage& image) {
  ASSERT_EQ(image.width, 256);
  ASSERT_EQ(image.height, 256);
  const auto at = [&](int x, int y) {
    const std::uint8_t* p = &image.pixels[(static_cast<std::size_t>(y) * 256 + x) * 4];
    return glm::ivec3(p[0], p[1], p[2]);
  };
  const glm::ivec3 backdrop =
      glm::ivec3(glm::round(mien::render::srgbEncode(mien::render::Look{}.background) * 255.0f));
  EXPECT_EQ(at(2, 2), backdrop);
  int face = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) face += at(x, y) != backdrop;
  const double share = face / (256.0 * 256.0);
  EXPECT_GT(share, 0.2);
  EXPECT_LT(share, 0.8);
  const glm::ivec3 cheek = at(128, 150);
  EXPECT_GT(cheek.r, cheek.g);
  EXPECT_GT(cheek.g, cheek.b);
}

TEST(CliView, OpensDrawsReactsToKeysAndATypedLineThenQuitsOnEscape) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display: run under xvfb-run -a (ctest does)";
  const auto shot = outputDir() / "view_screenshot.png";
  std::filesystem::remove(shot);
  // A device that exists nowhere: the fallback, reported once.
  const ViewRun run =
      runView("--size 256 --audio-device hw:99 --screenshot '" + shot.string() +
              "' --script-keys '1Hi there{enter}{right}{left}{wait:2}x{backspace}h\xC3\xA9{backspace}{esc}'");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(countOf(run.err, "mien view: no audio output (ALSA hw:99: "), 1) << run.err;
  EXPECT_EQ(countOf(run.err, "); speech is silent and the animation follows the system clock\n"), 1)
      << run.err;
  const json summary = json::parse(run.out);
  EXPECT_EQ(summary["clock"], "system");
  EXPECT_EQ(summary["emotions_triggered"], json::array({"joy"}));
  EXPECT_EQ(summary["spoken"], json::array({"Hi there"}));
  EXPECT_EQ(summary["typed"], "h");  // x, Backspace, h, é, Backspace: UTF-8 edited by code point
  // The title shows the line being typed (and the strongest emotion).
  const std::string title = summary["title"];
  EXPECT_EQ(title.rfind("mien - joy 0.", 0), 0u) << title;
  EXPECT_EQ(title.substr(title.size() - 5), " > h_") << title;
  EXPECT_GT(summary["peak_emotions"]["joy"].get<double>(), 0.5);
  EXPECT_EQ(summary["peak_emotions"]["anger"].get<double>(), 0.0);
  EXPECT_GT(summary["max_open_jaw"].get<double>(), 50.0);  // the lips moved while it spoke
  EXPECT_GE(summary["seconds"].get<double>(), 2.0);
  EXPECT_GE(summary["frames_drawn"].get<int>(), 10);
  // The system clock drives the animation: one timeline frame per 1/30 s.
  // The animation lags the clock by the synthesis time of the line (its first frame meets its sound).
  // (It may be up to a frame early: a line starts at the next frame.)
  const double lag = summary["animation_lag"].get<double>();
  EXPECT_GE(lag, -1.0 / 30.0 - 1e-6);
  EXPECT_LT(lag, 1.0);
  EXPECT_NEAR(summary["animation_frames"].get<double>(), (summary["seconds"].get<double>() - lag) * 30.0,
              3.0);
  expectFace(mien::render::readPng(shot));
}

// A morph-target face (the default head baked into ARKit targets by `mien fap export-gltf`, no
// FDP sidecar) plays by weights: it speaks, and the screenshot shows it.
TEST(CliView, PlaysAMorphTargetFace) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display: run under xvfb-run -a (ctest does)";
  const auto avatar = outputDir() / "view_avatar.glb", shot = outputDir() / "view_avatar.png";
  std::filesystem::remove(shot);
  const std::string mien = "'" + std::string(MIEN_BINARY_DIR) + "/mien'";
  ASSERT_EQ(std::system((mien + " fap export-gltf '" + std::string(MIEN_SOURCE_DIR) +
                         "/tests/data/fap/example.fap' -o '" + avatar.string() + "' >/dev/null")
                            .c_str()),
            0);
  const ViewRun run = runView("'" + avatar.string() + "' --size 256 --audio-device none --say 'Open wide' " +
                              "--max-seconds 2 --screenshot '" + shot.string() + "'");
  ASSERT_EQ(run.code, 0) << run.err;
  const json summary = json::parse(run.out);
  EXPECT_EQ(summary["face"], "morph");
  EXPECT_GT(summary["max_open_jaw"].get<double>(), 50.0);
  EXPECT_GE(summary["frames_drawn"].get<int>(), 10);
  const mien::render::RgbaImage image = mien::render::readPng(shot);
  ASSERT_EQ(image.width, 256);
  const glm::ivec3 backdrop = glm::ivec3(glm::round(glm::sqrt(mien::render::Look{}.background) * 255.0f));
  int face = 0;
  for (std::size_t i = 0; i + 3 < image.pixels.size(); i += 4)
    face += glm::ivec3(image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]) != backdrop;
  EXPECT_GT(face / (256.0 * 256.0), 0.1);
  const std::uint8_t* centre = &image.pixels[(128u * 256u + 128u) * 4u];
  EXPECT_GT(centre[0], centre[2]);  // skin, not the backdrop's blue-grey
}

// ALSA's null device has no sound card behind it but is a real ALSA device: the audio clock path.
TEST(CliView, TheAudioDeviceClockDrivesTheAnimation) {
  if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no X display: run under xvfb-run -a (ctest does)";
  const ViewRun run = runView("--size 128 --fps 25 --audio-device null --say 'Hello' --max-seconds 1.5");
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const json summary = json::parse(run.out);
  EXPECT_EQ(summary["clock"], "audio");
  EXPECT_EQ(summary["audio_error"], "");
  EXPECT_EQ(summary["spoken"], json::array({"Hello"}));
  EXPECT_GT(summary["max_open_jaw"].get<double>(), 50.0);
  const double seconds = summary["seconds"].get<double>();
  EXPECT_GE(seconds, 1.5);
  EXPECT_LT(seconds, 3.0);
  const double lag = summary["animation_lag"].get<double>();
  EXPECT_GE(lag, -1.0 / 25.0 - 1e-6);
  EXPECT_LT(lag, 1.0);
  EXPECT_NEAR(summary["animation_frames"].get<double>(), (seconds - lag) * 25.0, 3.0);
}

}  // namespace
