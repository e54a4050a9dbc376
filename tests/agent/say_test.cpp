// The main job end to end: real espeak-ng, the emotion engine, the timeline, the deformer, EGL
// and ffmpeg. Checks what a user gets: an MP4 with both streams, the .fap and .wav beside it.
#include <gtest/gtest.h>

#include <filesystem>

#include "face/fap_file.h"
#include "speech/wav.h"
#include "tests/support/run_mien.h"

namespace {

namespace fs = std::filesystem;
using mien::test::runMien;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("mien_say_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string probe(const fs::path& video, const std::string& stream) {
  const std::string command = "ffprobe -v error -select_streams " + stream +
                              " -show_entries stream=codec_name,nb_frames,duration -of csv=p=0 " + video.string();
  return mien::test::runCommand(command).out;
}

TEST(Say, WritesVideoFapAndWavThatAgree) {
  const fs::path dir = freshDir("hello");
  const auto run = runMien("say \"Hello, I am happy to see you.\" --emotion joy=0.7 --size 128 -o " +
                           (dir / "hello.mp4").string());
  ASSERT_EQ(run.code, 0) << run.out;
  ASSERT_TRUE(fs::exists(dir / "hello.mp4"));
  const mien::face::FapSequence faps = mien::face::readFapFile(dir / "hello.fap");
  const mien::speech::Audio audio = mien::speech::readWav(dir / "hello.wav");
  const double audio_seconds = static_cast<double>(audio.pcm.size()) / audio.sample_rate;
  // The FAP track covers the audio to within one frame.
  EXPECT_NEAR(faps.duration(), audio_seconds, 1.0 / faps.fps);
  // Joy shows while speaking: the lip corners are raised (FAPs 12, 13) in the middle frame.
  const auto& middle = faps.frames[faps.frames.size() / 2];
  EXPECT_GT(middle.values[11], 0.0f);
  EXPECT_GT(middle.values[12], 0.0f);

  const std::string video = probe(dir / "hello.mp4", "v:0");
  const std::string sound = probe(dir / "hello.mp4", "a:0");
  EXPECT_EQ(video.rfind("h264,", 0), 0u) << video;
  EXPECT_EQ(sound.rfind("aac,", 0), 0u) << sound;
  EXPECT_NE(video.find("," + std::to_string(faps.frames.size())), std::string::npos) << video;
}

TEST(Say, RejectsAnUnknownEmotionWithTheModelsNames) {
  const auto run = runMien("say hi --emotion glee=0.5 -o /tmp/never.mp4");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: agent::say(): --emotion glee=0.5, expected an emotion of model ekman (joy, sadness, anger, fear, "
            "disgust, surprise) but got \"glee\"\n");
  const auto range = runMien("say hi --emotion joy=1.5 -o /tmp/never.mp4");
  EXPECT_EQ(range.code, 2);
  EXPECT_EQ(range.out, "mien: agent::say(): --emotion joy=1.5, expected an intensity in [0, 1] but got \"1.5\"\n");
}

}  // namespace
