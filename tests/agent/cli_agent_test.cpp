// The agent's commands through the real `mien` executable: fap encode/decode, behave, script.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "config/paths.h"
#include "face/fap_file.h"
#include "speech/wav.h"
#include "tests/support/run_mien.h"
#include "tests/support/shared_data.h"

namespace {

using mien::test::CommandResult;

CommandResult mien(const std::string& args) {
  return mien::test::runMien(args);
}

std::filesystem::path temp(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("mien_cli_agent_" + std::to_string(::getpid()) + "_" + name);
}

TEST(CliAgent, FapEncodeDecodeRoundTrip) {
  const auto stream = temp("example.mfs");
  const auto back = temp("example.fap");
  const std::string example = mien::test::testData("fap/example.fap").string();
  const CommandResult encode = mien("fap encode " + example + " -o " + stream.string() + " --quant 1");
  ASSERT_EQ(encode.code, 0) << encode.out;
  EXPECT_EQ(encode.out.rfind("{\"frames\":10,\"bytes\":", 0), 0u) << encode.out;
  const CommandResult decode = mien("fap decode " + stream.string() + " -o " + back.string());
  ASSERT_EQ(decode.code, 0) << decode.out;
  const auto original = mien::face::readFapFile(example);
  const auto decoded = mien::face::readFapFile(back);
  ASSERT_EQ(decoded.frames.size(), original.frames.size());
  for (std::size_t f = 0; f < original.frames.size(); ++f) {
    EXPECT_EQ(decoded.frames[f].mask, original.frames[f].mask);
    for (int k = 3; k <= 68; ++k) {
      EXPECT_LE(std::abs(decoded.frames[f].values[static_cast<std::size_t>(k - 1)] -
                         original.frames[f].values[static_cast<std::size_t>(k - 1)]),
                mien::face::fapInfo(k).quant_step / 2.0f);
    }
  }
  std::filesystem::remove(stream);
  std::filesystem::remove(back);
}

TEST(CliAgent, FapDecodeRejectsGarbageWithTheMessage) {
  const auto garbage = temp("garbage.mfs");
  std::ofstream(garbage, std::ios::binary) << "hello";
  const CommandResult run = mien("fap decode " + garbage.string() + " -o " + temp("x.fap").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(
      run.out,
      "mien: " + garbage.string() +
          ": agent::decodeFapStream(): packet 0 length, expected 104 bytes but got 4 left in the stream\n");
  std::filesystem::remove(garbage);
  EXPECT_EQ(
      mien("fap encode " + mien::test::testData("fap/example.fap").string() + " -o /tmp/x.mfs --quant 0")
          .code,
      2);
}

TEST(CliAgent, BehaveAtLivelinessZeroOnlyBlinks) {
  const auto out = temp("behave.fap");
  const CommandResult run = mien("behave --seconds 20 --liveliness 0 -o " + out.string());
  ASSERT_EQ(run.code, 0) << run.out;
  const auto sequence = mien::face::readFapFile(out);
  EXPECT_EQ(sequence.frames.size(), 500u);
  EXPECT_EQ(sequence.fapsUsed(), (std::vector<int>{19, 20, 21, 22}));
  const CommandResult lively = mien("behave --seconds 20 --fps 30 --liveliness 1 -o " + out.string());
  ASSERT_EQ(lively.code, 0) << lively.out;
  const auto moving = mien::face::readFapFile(out);
  EXPECT_EQ(moving.frames.size(), 600u);
  EXPECT_EQ(moving.fps, 30.0);
  EXPECT_EQ(moving.fapsUsed(), (std::vector<int>{19, 20, 21, 22, 23, 24, 25, 26, 48, 49, 50}));
  EXPECT_EQ(mien("behave --seconds 1 --fps 24 -o " + out.string()).out,
            "mien: agent::Timeline(): frame rate, expected 25, 30 or 60 fps but got 24\n");
  std::filesystem::remove(out);
}

TEST(CliAgent, BehaveWithSharedSpeech) {
  MIEN_REQUIRE_SHARED_DATA(test_fap, "xface/Faps/test.fap");
  const auto out = temp("speech.fap");
  const CommandResult run = mien("behave --seconds 2 --speech " + test_fap.string() + " -o " + out.string());
  ASSERT_EQ(run.code, 0) << run.out;
  const auto sequence = mien::face::readFapFile(out);
  const auto speech = mien::face::readFapFile(test_fap);
  // Speech owns the mouth: the jaw comes out exactly as recorded.
  for (std::size_t f = 0; f < std::min<std::size_t>(speech.frames.size(), 50); ++f) {
    EXPECT_EQ(sequence.frames[f].values[2], speech.frames[f].values[2]) << f;
  }
  std::filesystem::remove(out);
}

TEST(CliAgent, ScriptCheckAndRun) {
  const std::string quiz = (mien::config::shippedConfigDir() / "scripts/quiz.yaml").string();
  const CommandResult check = mien("script check " + quiz);
  EXPECT_EQ(check.code, 0);
  EXPECT_EQ(check.out, quiz + ": ok (3 scenes, 6 triggers, 1 variables)\n");
  const auto out = temp("quiz.fap");
  const CommandResult run = mien("script run " + quiz + " --input Paris --input five -o " + out.string());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("\"type\":\"event\",\"name\":\"praise_user\",\"values\":{\"desirability\":0.8,"
                         "\"praiseworthiness\":0.5}"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("\"text\":\"You scored 1 out of 2.\""), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("\"type\":\"end\",\"scene\":\"result\""), std::string::npos) << run.out;
  const auto sequence = mien::face::readFapFile(out);
  EXPECT_GT(sequence.frames.size(), 100u);
  // Real speech: the WAV beside the track covers it exactly, and holds sound.
  const auto wav = std::filesystem::path(out).replace_extension(".wav");
  const mien::speech::Audio audio = mien::speech::readWav(wav);
  EXPECT_NEAR(static_cast<double>(audio.pcm.size()) / audio.sample_rate, sequence.duration(), 1e-3);
  EXPECT_GT(*std::max_element(audio.pcm.begin(), audio.pcm.end()), 1000);
  std::filesystem::remove(out);
  std::filesystem::remove(wav);
}

TEST(CliAgent, ScriptRunRejectsAnOutputThatIsNeitherFapNorMp4) {
  const std::string quiz = (mien::config::shippedConfigDir() / "scripts/quiz.yaml").string();
  const CommandResult run = mien("script run " + quiz + " -o /tmp/quiz.avi");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out, "mien: agent::runScript(): -o /tmp/quiz.avi, expected a .fap or .mp4 file but got \".avi\"\n");
}

TEST(CliAgent, ScriptCheckReportsFileLineColumn) {
  const auto bad = temp("bad.yaml");
  std::ofstream(bad) << "start: a\nscenes:\n  a:\n    on_enter: [{goto: b}]\n";
  const CommandResult run = mien("script check " + bad.string());
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(
      run.out,
      "mien: " + bad.string() +
          ":4:16: agent::loadScript(): scenes.a.on_enter[0].goto, expected one of the scenes: a but got "
          "\"b\"\n");
  EXPECT_EQ(mien("config check dialogue-script " + bad.string()).code, 2);
  std::filesystem::remove(bad);
}

TEST(CliAgent, ConfigKindsAreRegisteredAndTheirDumpsLoad) {
  const CommandResult kinds = mien("config kinds");
  EXPECT_NE(kinds.out.find("behaviour\t"), std::string::npos);
  EXPECT_NE(kinds.out.find("dialogue-script\t"), std::string::npos);
  for (const char* kind : {"behaviour", "dialogue-script"}) {
    const auto file = temp(std::string(kind) + ".yaml");
    const CommandResult dump = mien(std::string("--dump-default-config ") + kind);
    ASSERT_EQ(dump.code, 0);
    std::ofstream(file) << dump.out;
    const CommandResult check = mien(std::string("config check ") + kind + " " + file.string());
    EXPECT_EQ(check.code, 0) << check.out;
    std::filesystem::remove(file);
  }
}

}  // namespace
