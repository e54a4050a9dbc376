// Headless video through ffmpeg: WAV headers, the encoder's errors, and a rendered MP4 checked with
// ffprobe (duration, frame count, audio stream), its audio alignment and its pictures.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "config/error.h"
#include "render/audio_output.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/offscreen.h"
#include "render/video.h"
#include "tests/render/test_head.h"
#include "tests/render/video_support.h"

namespace {

using namespace mien::render;
namespace face = mien::face;

std::filesystem::path outputDir() {
  const auto dir = std::filesystem::path(MIEN_BINARY_DIR) / "tests/render/out";
  std::filesystem::create_directories(dir);
  return dir;
}

void writeBytes(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream(file, std::ios::binary) << bytes;
}

TEST(Wav, HeaderOfAHandMadeFile) {
  const auto file = outputDir() / "tone.wav";
  mien::test::writeToneWav(file, 1.5, 0.5);
  const WavInfo info = readWavInfo(file);
  EXPECT_EQ(info.sample_rate, 22050);
  EXPECT_EQ(info.channels, 1);
  EXPECT_EQ(info.bits_per_sample, 16);
  EXPECT_EQ(info.frames, 33075u);
  EXPECT_DOUBLE_EQ(info.duration(), 1.5);
}

TEST(Wav, BadFilesAreRejectedWithTheReason) {
  const auto file = outputDir() / "bad.wav";
  const auto message = [&](const std::string& bytes) {
    writeBytes(file, bytes);
    try {
      readWavInfo(file);
    } catch (const mien::InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("RIFX"), "render::readWavInfo(): header of " + file.string() +
                                 ", expected 12 bytes but got a shorter file");
  EXPECT_EQ(message(std::string("RIFF\x04\0\0\0AVI ", 12)),
            "render::readWavInfo(): header of " + file.string() +
                ", expected RIFF....WAVE but got \"RIFF....AVI \"");
  EXPECT_EQ(message(std::string(
                "RIFF\x04\0\0\0WAVEfmt \x10\0\0\0\x02\0\x01\0\x22\x56\0\0\x44\xac\0\0\x02\0\x10\0", 36)),
            "render::readWavInfo(): audio format of " + file.string() +
                ", expected PCM (1), float (3) or extensible (65534) but got 2");
  EXPECT_EQ(message(std::string("RIFF\x04\0\0\0WAVE", 12)),
            "render::readWavInfo(): chunks of " + file.string() +
                ", expected a \"data\" chunk but got neither \"fmt \" nor \"data\"");
  try {
    readWavInfo(outputDir() / "missing.wav");
    FAIL();
  } catch (const mien::InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "render::readWavInfo(): cannot open " + (outputDir() / "missing.wav").string());
  }
}

TEST(Video, JobErrors) {
  const face::FaceModel model = mien::test::makeTestHead();
  VideoJob job{.frame_count = 0, .fps = 25, .output = outputDir() / "never.mp4"};
  try {
    renderVideo(model, job);
    FAIL();
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(
        error.what(),
        "render::renderVideo(): length of the video, expected at least one frame or some sound but got 0 "
        "frames and no sound");
  }
  job.frame_count = 3;
  job.fps = 0.5;
  EXPECT_THROW(renderVideo(model, job), mien::InputError);
  job.fps = 25;
  job.output.clear();
  EXPECT_THROW(renderVideo(model, job), mien::InputError);
}

TEST(Video, MissingFfmpegIsARuntimeErrorWithItsMessage) {
  const face::FaceModel model = mien::test::makeTestHead();
  VideoOptions options{.width = 64, .height = 64};
  options.encoder.ffmpeg = "/nonexistent/ffmpeg";
  const VideoJob job{.frame_count = 2, .fps = 25, .output = outputDir() / "never.mp4"};
  try {
    renderVideo(model, job, options);
    FAIL();
  } catch (const mien::RuntimeError& error) {
    const std::string text = error.what();
    EXPECT_EQ(
        text.rfind("render::VideoEncoder(): ffmpeg failed, expected exit status 0 but got status 127: ", 0),
        0u)
        << text;
    EXPECT_NE(text.find("/nonexistent/ffmpeg"), std::string::npos) << text;
  }
}

TEST(Video, EncoderRejectsOddSizes) {
  try {
    VideoEncoder encoder(outputDir() / "never.mp4", 63, 64, 25, 1.0, {});
    FAIL();
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(error.what(),
                 "render::VideoEncoder(): frame size, expected positive even width and height (yuv420p) but "
                 "got 63x64");
  }
}

// 10 animation frames at 25 fps with 1.3 s of sound: 33 frames cover the sound, the last pose is
// held, and both streams end at 33 / 25 = 1.32 s.
TEST(Video, Mp4HasTheFramesTheSoundAndThePictures) {
  const face::FaceModel model = mien::test::makeTestHead();
  const auto wav = outputDir() / "video_tone.wav";
  mien::test::writeToneWav(wav, 1.3, 0.5);
  const auto mp4 = outputDir() / "video.mp4";
  std::filesystem::remove(mp4);
  std::vector<std::vector<glm::vec3>> positions, normals;
  std::vector<std::size_t> posed;
  const VideoJob job{.frame_count = 10,
                     .fps = 25,
                     .wav = wav,
                     .output = mp4,
                     .pose = [&](std::size_t frame, FaceRenderer& renderer) {
                       posed.push_back(frame);
                       mien::test::poseTestHead(model, {.jaw = frame >= 5 ? 1.0f : 0.0f}, positions, normals);
                       for (std::size_t m = 0; m < model.meshes.size(); ++m)
                         renderer.upload(m, positions[m], normals[m]);
                     }};
  std::vector<std::size_t> progress;
  VideoOptions options{.width = 128, .height = 128};
  options.progress = [&](std::size_t done, std::size_t total) {
    EXPECT_EQ(total, 33u);
    progress.push_back(done);
  };
  const VideoStats stats = renderVideo(model, job, options);
  EXPECT_EQ(stats.frames, 33u);
  EXPECT_DOUBLE_EQ(stats.duration, 1.32);
  EXPECT_NEAR(stats.audio_duration, 1.3, 1e-9);
  EXPECT_EQ(posed.size(), 10u);  // frames past the animation hold its last pose
  ASSERT_EQ(progress.size(), 33u);
  EXPECT_EQ(progress.back(), 33u);

  EXPECT_EQ(mien::test::probe(mp4, "v", "codec_name"), "h264");
  EXPECT_EQ(mien::test::probe(mp4, "v", "nb_read_frames"), "33");
  EXPECT_EQ(mien::test::probe(mp4, "v", "pix_fmt"), "yuv420p");
  EXPECT_EQ(mien::test::probe(mp4, "v", "r_frame_rate"), "25/1");
  EXPECT_NEAR(std::atof(mien::test::probe(mp4, "v", "duration").c_str()), 1.32, 1e-6);
  EXPECT_EQ(mien::test::probe(mp4, "a", "codec_name"), "aac");
  EXPECT_EQ(mien::test::probe(mp4, "a", "sample_rate"), "22050");
  EXPECT_EQ(mien::test::probe(mp4, "a", "channels"), "1");
  // The audio is padded to the video's end, within one AAC frame (1024 samples = 46 ms).
  EXPECT_NEAR(std::atof(mien::test::probe(mp4, "a", "duration").c_str()), 1.32, 1024.0 / 22050);

  // Alignment: the tone starts at 0.5 s in the WAV and in the MP4, to the millisecond.
  const std::vector<std::int16_t> audio = mien::test::decodeAudio(mp4);
  std::size_t onset = audio.size();
  for (std::size_t i = 0; i < audio.size(); ++i)
    if (std::abs(audio[i]) > 6000) {
      onset = i;
      break;
    }
  EXPECT_NEAR(static_cast<double>(onset) / 22050.0, 0.5, 0.002) << "onset at sample " << onset;
  EXPECT_NEAR(static_cast<double>(audio.size()) / 22050.0, 1.32, 1024.0 / 22050);

  // Pictures: frames 2 (closed) and 20 (open, held) decode to what the renderer draws, upright.
  HeadlessContext context;
  FaceRenderer renderer(model);
  OffscreenTarget target(128, 128, 4);
  for (const auto& [frame, jaw] : {std::pair{2, 0.0f}, std::pair{20, 1.0f}}) {
    mien::test::poseTestHead(model, {.jaw = jaw}, positions, normals);
    for (std::size_t m = 0; m < model.meshes.size(); ++m) renderer.upload(m, positions[m], normals[m]);
    target.bind();
    renderer.draw(frameFace(model, 1.0f), {128, 128});
    const RgbaImage expected = target.readImage();
    const auto png = outputDir() / ("video_frame_" + std::to_string(frame) + ".png");
    std::filesystem::remove(png);
    mien::test::capture("ffmpeg -v error -i '" + mp4.string() + "' -vf \"select=eq(n\\," +
                        std::to_string(frame) + ")\" -frames:v 1 -y '" + png.string() + "'");
    const RgbaImage decoded = readPng(png);
    const ImageDiff diff = compareImages(decoded, expected, 40);
    EXPECT_LT(diff.mean_abs, 3.0) << "frame " << frame;
    EXPECT_LT(diff.fraction_over, 0.01) << "frame " << frame;
    const ImageDiff flipped = compareImages(
        decoded,
        [&] {
          RgbaImage upside_down = expected;
          for (int y = 0; y < 128; ++y)
            std::copy_n(expected.pixel(0, 127 - y), 128 * 4, upside_down.pixel(0, y));
          return upside_down;
        }(),
        40);
    EXPECT_GT(flipped.mean_abs, 3 * diff.mean_abs + 3.0) << "frame " << frame;
  }
}

TEST(Video, PngFramesWithoutVideo) {
  const face::FaceModel model = mien::test::makeTestHead();
  const auto dir = outputDir() / "png_frames";
  std::filesystem::remove_all(dir);
  VideoOptions options{.width = 64, .height = 48, .samples = 0, .png_dir = dir};
  const VideoStats stats = renderVideo(model, VideoJob{.frame_count = 3, .fps = 30}, options);
  EXPECT_EQ(stats.frames, 3u);
  for (const char* name : {"frame_00000.png", "frame_00001.png", "frame_00002.png"}) {
    const RgbaImage image = readPng(dir / name);
    EXPECT_EQ(image.width, 64);
    EXPECT_EQ(image.height, 48);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_00003.png"));
}

// The live view's sound and clock (render/audio_output.h).
TEST(Audio, BadSampleRatesAreRejected) {
  try {
    AudioPlayer player(4000, "none");
    FAIL() << "a 4 kHz player was made";
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(error.what(), "render::AudioPlayer(): sample rate, expected 8000..192000 Hz but got 4000");
  }
}

// No such device (no machine has card 99): silent, on the system clock, and says why.
TEST(Audio, WithoutADeviceThePlayerIsSilentOnTheSystemClock) {
  AudioPlayer player(22050, "hw:99");
  EXPECT_FALSE(player.hasDevice());
  EXPECT_EQ(player.error().rfind("ALSA hw:99: ", 0), 0u) << player.error();
  const double t0 = player.now();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double t1 = player.now();
  EXPECT_GE(t1 - t0, 0.095);
  EXPECT_LT(t1 - t0, 1.0);
  // Sounds queue one after the other: 11025 samples are 0.5 s.
  const std::vector<std::int16_t> half_second(11025, 0);
  const double first = player.play(half_second);
  const double second = player.play(half_second);
  EXPECT_GE(first, t1);
  EXPECT_NEAR(second - first, 0.5, 1e-9);
  // Interrupting starts at once instead of after the queue.
  const double cut_in = player.play(half_second, /*interrupt=*/true);
  EXPECT_LT(cut_in, first + 0.1);
  EXPECT_NEAR(player.play(half_second), cut_in + 0.5, 1e-9);
  player.stop();
  EXPECT_GE(player.play(half_second), player.now() - 1e-3);
  EXPECT_EQ(AudioPlayer(22050, "none").error(), "audio output disabled (--audio-device none)");
}

// ALSA's null device: a real ALSA PCM without a card; its clock is paced to real time.
TEST(Audio, TheNullDeviceClockKeepsRealTime) {
  AudioPlayer player(22050, "null");
  ASSERT_TRUE(player.hasDevice()) << player.error();
  EXPECT_EQ(player.error(), "");
  const std::vector<std::int16_t> half_second(11025, 1000);
  const double first = player.play(half_second);
  const double second = player.play(half_second);
  EXPECT_NEAR(second - first, 0.5, 1e-9);
  const auto wall_start = std::chrono::steady_clock::now();
  const double t0 = player.now();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double t1 = player.now();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  EXPECT_NEAR(t1 - t0, wall, 0.1);
  // An interruption drops the queue (second ends 1 s after first) and starts within a write.
  const double cut_in = player.play(half_second, /*interrupt=*/true);
  EXPECT_NEAR(cut_in, player.now(), 0.05);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_NEAR(player.play(half_second), cut_in + 0.5, 0.05);
  double previous = player.now();
  for (int i = 0; i < 1000; ++i) {  // monotonic
    const double t = player.now();
    EXPECT_GE(t, previous);
    previous = t;
  }
}

}  // namespace
