// The timings JSON (out and in) and WAV files.
#include <gtest/gtest.h>

#include "config/error.h"
#include "speech/timings.h"
#include "speech/wav.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using namespace mien;

std::string timingsError(std::string_view json, double seconds = 1.0) {
  try {
    speech::utteranceFromTimings(json, "t.json",
                                 std::vector<std::int16_t>(static_cast<std::size_t>(seconds * 1000)), 1000,
                                 "en", &test::espeak());
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(Timings, FormatHasTheIssuesShape) {
  speech::Utterance u;
  u.sample_rate = 1000;
  u.pcm.assign(450, 0);
  u.phonemes = {{"_", 0, 100}, {"b", 100, 70}, {"0", 170, 200}, {"b", 370, 80}};
  u.words = {{"Bob", 100, 450}};
  speech::SpeechPlan plan;
  plan.phoneme_visemes = {0, 1, 10, 1};
  EXPECT_EQ(speech::formatTimings(u, plan),
            R"({
  "duration": 0.45,
  "phonemes": [
    {
      "phoneme": "_",
      "start": 0.0,
      "end": 0.1,
      "viseme": 0
    },
    {
      "phoneme": "b",
      "start": 0.1,
      "end": 0.17,
      "viseme": 1
    },
    {
      "phoneme": "0",
      "start": 0.17,
      "end": 0.37,
      "viseme": 10
    },
    {
      "phoneme": "b",
      "start": 0.37,
      "end": 0.45,
      "viseme": 1
    }
  ],
  "words": [
    {
      "word": "Bob",
      "start": 0.1,
      "end": 0.45
    }
  ]
}
)");
}

TEST(Timings, ExternalPhonemesBecomeAnUtterance) {
  const auto u = speech::utteranceFromTimings(
      R"({"duration": 1.0, "phonemes": [{"phoneme": "b", "start": 0.1, "end": 0.17, "viseme": 1},
          {"phoneme": "0", "start": 0.17, "end": 0.4}, {"phoneme": "b", "start": 0.5, "end": 0.6}],
          "words": [{"word": "Bob", "start": 0.1, "end": 0.6}]})",
      "t.json", std::vector<std::int16_t>(1000), 1000, "en-us", nullptr);
  EXPECT_EQ(u.language, "en");
  ASSERT_EQ(u.phonemes.size(), 4u);  // the gap 0.4-0.5 becomes a pause
  EXPECT_EQ(u.phonemes[0].phoneme, "b");
  EXPECT_EQ(u.phonemes[0].start, 100);
  EXPECT_EQ(u.phonemes[0].duration, 70);
  EXPECT_EQ(u.phonemes[2].phoneme, "_");
  EXPECT_EQ(u.phonemes[2].start, 400);
  EXPECT_EQ(u.phonemes[2].duration, 100);
  ASSERT_EQ(u.words.size(), 1u);
  EXPECT_EQ(u.words[0].end, 600);
}

TEST(Timings, ExternalWordsArePhonemised) {
  const auto u =
      speech::utteranceFromTimings(R"({"words": [{"word": "hello", "start": 0.2, "end": 0.6}]})", "t.json",
                                   std::vector<std::int16_t>(1000), 1000, "en-us", &test::espeak());
  // "hello" is h @ l oU: four phonemes sharing 0.4 s.
  ASSERT_EQ(u.phonemes.size(), 4u);
  EXPECT_EQ(u.phonemes[0].phoneme, "h");
  EXPECT_EQ(u.phonemes[3].phoneme, "oU");
  EXPECT_EQ(u.phonemes[0].start, 200);
  EXPECT_EQ(u.phonemes[0].duration, 100);
  EXPECT_EQ(u.phonemes[3].start + u.phonemes[3].duration, 600);
  // And the face follows: an open jaw inside the word, none at the start.
  const auto spoken = speech::animateUtterance(u, test::speechAssets(), {}, 100);
  EXPECT_GT(spoken.faps.frames[50].values[2], 50.0f);
  EXPECT_LT(spoken.faps.frames[5].values[2], 5.0f);
}

TEST(Timings, BadTimingsNameTheField) {
  EXPECT_EQ(timingsError("{\"phonemes\": ["),
            "t.json: speech::readTimings(): the document, expected JSON but got a syntax error at byte 15");
  EXPECT_EQ(timingsError("{}"),
            "t.json: speech::readTimings(): phonemes, expected phoneme or word timings but got neither");
  EXPECT_EQ(timingsError(R"({"phonemes": [], "speed": 2})"),
            "t.json: speech::readTimings(): unknown key speed, expected one of: duration, phonemes, words "
            "but got \"speed\"");
  EXPECT_EQ(
      timingsError(
          R"({"phonemes": [{"phoneme": "b", "start": 0.1, "end": 0.2}, {"phoneme": "a", "start": "x", "end": 0.3}]})"),
      "t.json: speech::readTimings(): phonemes[1].start, expected a number of seconds but got \"x\"");
  EXPECT_EQ(
      timingsError(
          R"({"phonemes": [{"phoneme": "b", "start": 0.1, "end": 0.2}, {"phoneme": "a", "start": 0.15, "end": 0.3}]})"),
      "t.json: speech::readTimings(): phonemes[1].start, expected seconds >= the previous end 0.200000 but "
      "got 0.15");
  EXPECT_EQ(timingsError(R"({"phonemes": [{"phoneme": "b", "start": 0.3, "end": 0.2}]})"),
            "t.json: speech::readTimings(): phonemes[0].end, expected seconds >= start 0.3 but got 0.2");
  EXPECT_EQ(timingsError(R"({"phonemes": [{"phoneme": "b", "start": 0.1, "end": 2.5}]})"),
            "t.json: speech::readTimings(): phonemes[0].end, expected seconds within the audio's 1.000000 "
            "but got 2.5");
  EXPECT_EQ(timingsError(R"({"phonemes": [{"phone": "b", "start": 0.1, "end": 0.2}]})"),
            "t.json: speech::readTimings(): phonemes[0].phone, expected one of: phoneme, start, end, viseme "
            "but got \"phone\"");
  EXPECT_EQ(timingsError(R"({"phonemes": [{"phoneme": 3, "start": 0.1, "end": 0.2}]})"),
            "t.json: speech::readTimings(): phonemes[0].phoneme, expected a string but got 3");
  EXPECT_EQ(
      timingsError(R"({"words": [{"word": "ok", "start": 0.1, "end": 0.2, "viseme": 1}]})"),
      "t.json: speech::readTimings(): words[0].viseme, expected one of: word, start, end but got \"viseme\"");
  EXPECT_EQ(timingsError(R"({"phonemes": {"b": 1}})"),
            "t.json: speech::readTimings(): phonemes, expected an array but got object");
  EXPECT_EQ(timingsError("{\"words\": [{\"word\": \"caf\xc3\", \"start\": 0.1, \"end\": 0.2}]}"),
            "t.json: speech::readTimings(): the document, expected JSON in UTF-8 but got ill-formed UTF-8 at "
            "byte 26");
}

TEST(Timings, HostileTimingsAreRejectedByField) {
  std::string deep = R"({"duration": )";
  for (int i = 0; i < 100000; ++i) deep += '[';
  std::string path = "duration";  // the object is the first level, then 63 arrays
  for (int i = 0; i < 63; ++i) path += "[0]";
  EXPECT_EQ(timingsError(deep), "t.json: speech::readTimings(): " + path +
                                    ", expected arrays and objects at most 64 deep but got deeper");
  std::string deep_value = R"({"duration": )";
  for (int i = 0; i < 60; ++i) deep_value += '[';
  for (int i = 0; i < 60; ++i) deep_value += ']';
  EXPECT_EQ(timingsError(deep_value + R"(, "phonemes": []})"),
            "t.json: speech::readTimings(): duration, expected a number of seconds but got an array");
  EXPECT_EQ(timingsError(R"({"phonemes": [{"phoneme": "b", "start": 0.1, "end": 0.2, "viseme": 99}]})"),
            "t.json: speech::readTimings(): phonemes[0].viseme, expected an integer 0-14 but got 99");
  EXPECT_EQ(timingsError(R"({"phonemes": [{"phoneme": "b", "start": 0.1, "end": 0.2, "viseme": -1}]})"),
            "t.json: speech::readTimings(): phonemes[0].viseme, expected an integer 0-14 but got -1");
  EXPECT_EQ(
      timingsError(
          R"({"phonemes": [{"phoneme": "b", "start": 0.1, "end": 0.2}, {"phoneme": "a", "start": 1e999}]})"),
      "t.json: speech::readTimings(): phonemes[1].start, expected a number within the range of a double but "
      "got "
      "\"1e999\"");
  EXPECT_EQ(timingsError(R"({"phonemes": [{"phoneme": ")" + std::string(5000, 'a') + R"(", "start": "x"}]})"),
            "t.json: speech::readTimings(): phonemes[0].start, expected a number of seconds but got \"x\"");
}

TEST(Wav, RoundTripAndErrors) {
  const auto file = std::filesystem::temp_directory_path() / "mien_speech_wav_test.wav";
  speech::writeWav(file, {22050, {0, 1000, -1000, 32767, -32768}});
  const auto back = speech::readWav(file);
  EXPECT_EQ(back.sample_rate, 22050);
  EXPECT_EQ(back.pcm, (std::vector<std::int16_t>{0, 1000, -1000, 32767, -32768}));
  std::filesystem::remove(file);
  try {
    speech::parseWav("RIFX....WAVE", "x.wav");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "x.wav: speech::readWav(): header, expected a RIFF WAVE file but got \"RIFX\"");
  }
  try {
    speech::readWav("/nonexistent.wav");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "speech::readWav(): cannot read file /nonexistent.wav, expected a readable WAV file but got "
                 "no such file");
  }
}

TEST(Wav, ReadsRealStereoOrMonoFiles) {
  MIEN_REQUIRE_SHARED_DATA(sample, "xface/Faps/sample.wav");
  const auto audio = speech::readWav(sample);
  EXPECT_GE(audio.sample_rate, 8000);
  EXPECT_GT(audio.pcm.size(), 10000u);
}

}  // namespace
