// `mien speech ...` end to end, with the real executable and real espeak-ng.
#include <gtest/gtest.h>

#include <cstdlib>

#include <nlohmann/json.hpp>

#include "emotion/model.h"
#include "face/fap_file.h"
#include "speech/wav.h"
#include "tests/support/run_mien.h"
#include "tests/support/shared_data.h"

namespace {

using mien::test::runMien;

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "mien_speech_cli_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

TEST(SpeechCli, SayWritesAlignedFapWavAndTimings) {
  const auto fap = scratch("bob.fap"), wav = scratch("bob.wav"), timings = scratch("bob.json");
  const auto run =
      runMien("speech say \"Bob bought a big blue map.\" --voice en --emotion joy=0.7 --fap " + fap.string() +
              " --wav " + wav.string() + " --timings " + timings.string() + " --fps 25");
  ASSERT_EQ(run.code, 0) << run.out;
  const auto sequence = mien::face::readFapFile(fap);
  const auto audio = mien::speech::readWav(wav);
  EXPECT_EQ(sequence.version, "2.1");
  EXPECT_EQ(sequence.fps, 25.0);
  const double duration = static_cast<double>(audio.pcm.size()) / audio.sample_rate;
  EXPECT_EQ(sequence.frames.size(), static_cast<std::size_t>(std::ceil(duration * 25 - 1e-9)));
  const auto json = nlohmann::json::parse(mien::test::readText(timings));
  EXPECT_NEAR(json["duration"].get<double>(), duration, 1e-4);
  ASSERT_GT(json["phonemes"].size(), 10u);
  EXPECT_EQ(json["phonemes"][0]["phoneme"], "b");
  EXPECT_EQ(json["phonemes"][0]["viseme"], 1);
  for (const auto& p : json["phonemes"]) {
    EXPECT_EQ(p.size(), 4u);
    EXPECT_LE(p["start"].get<double>(), p["end"].get<double>());
  }
  EXPECT_EQ(json["words"][0]["word"], "Bob");
  EXPECT_EQ(json["words"].size(), 6u);
  // Joy at 0.7 is in the frames: the cheeks are lifted (FAP 41) by 0.7 of the Ekman profile.
  const mien::emotion::Model ekman = mien::emotion::findModel("ekman");
  const float lift = ekman.expression_faps[static_cast<std::size_t>(ekman.emotionIndex("joy"))][40];
  ASSERT_GT(lift, 0.0f);
  EXPECT_TRUE(sequence.frames[10].mask[40]);
  EXPECT_NEAR(sequence.frames[10].values[40], 0.7f * lift, 0.5f);

  // The same WAV and timings through `speech animate` (the external-engine path) give a track too.
  const auto again = scratch("bob-again.fap");
  const auto animate = runMien("speech animate --wav " + wav.string() + " --timings " + timings.string() +
                               " --fap " + again.string() + " --fps 25");
  ASSERT_EQ(animate.code, 0) << animate.out;
  const auto replay = mien::face::readFapFile(again);
  ASSERT_EQ(replay.frames.size(), sequence.frames.size());
  // Same phonemes at the same times (to the 10 µs of the JSON), no emotion: the jaw agrees within a FAPU or
  // two.
  const auto plain = scratch("bob-plain.fap");
  ASSERT_EQ(runMien("speech animate --wav " + wav.string() + " --timings " + timings.string() + " --fap " +
                    plain.string() + " --emotion joy=0.7")
                .code,
            0);
  const auto replay_joy = mien::face::readFapFile(plain);
  for (std::size_t i = 0; i < sequence.frames.size(); ++i) {
    EXPECT_NEAR(replay_joy.frames[i].values[2], sequence.frames[i].values[2], 2.0f) << i;
  }

  // The same WAV and only its text (forced alignment): a track as long, the phonemes timed within the audio.
  const auto aligned = scratch("bob-aligned.fap"), aligned_timings = scratch("bob-aligned.json");
  const auto align =
      runMien("speech animate --wav " + wav.string() + " --text \"Bob bought a big blue map.\" --voice en" +
              " --fap " + aligned.string() + " --timings-out " + aligned_timings.string());
  ASSERT_EQ(align.code, 0) << align.out;
  EXPECT_EQ(mien::face::readFapFile(aligned).frames.size(), sequence.frames.size());
  const auto aligned_json = nlohmann::json::parse(mien::test::readText(aligned_timings));
  // English is aligned by PocketSphinx, which may time a stop's silent closure as a pause: the
  // spoken phonemes match one for one.
  const auto spoken = [](const nlohmann::json& phonemes) {
    std::size_t n = 0;
    for (const auto& p : phonemes) n += p["phoneme"].get<std::string>()[0] != '_';
    return n;
  };
  EXPECT_EQ(spoken(aligned_json["phonemes"]), spoken(json["phonemes"]));
  EXPECT_EQ(aligned_json["phonemes"][0]["phoneme"], "b");
  EXPECT_NEAR(aligned_json["phonemes"][0]["start"].get<double>(), json["phonemes"][0]["start"].get<double>(),
              0.02);
  EXPECT_EQ(aligned_json["words"].size(), 6u);

  // The audio alone (visemes recognised): a track as long.
  const auto recognised = scratch("bob-recognised.fap");
  const auto alone = runMien("speech animate --wav " + wav.string() + " --fap " + recognised.string());
  ASSERT_EQ(alone.code, 0) << alone.out;
  EXPECT_EQ(mien::face::readFapFile(recognised).frames.size(), sequence.frames.size());
}

TEST(SpeechCli, MissingPocketSphinxModelExitsWithTwo) {
  const auto wav = scratch("hello.wav"), fap = scratch("hello.fap");
  ASSERT_EQ(runMien("speech say hello --fap " + fap.string() + " --wav " + wav.string()).code, 0);
  ::setenv("MIEN_POCKETSPHINX_MODEL", "/nonexistent/model", 1);
  const auto run = runMien("speech animate --wav " + wav.string() + " --fap " + fap.string());
  ::unsetenv("MIEN_POCKETSPHINX_MODEL");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: speech::findSphinxModel(): PocketSphinx model, expected a folder with en-us/mdef and "
            "cmudict-en-us.dict (Debian package pocketsphinx-en-us) but got "
            "/nonexistent/model\n");
}

TEST(SpeechCli, BadInputExitsWithTwoAndOneWording) {
  const auto fap = scratch("x.fap").string(), wav = scratch("x.wav").string();
  auto run = runMien("speech say hello --voice xx-nonsense --fap " + fap + " --wav " + wav);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: speech::SpeechAssets::table(): language, expected one with a phoneme table: de, en, es, "
            "fr but got "
            "\"xx\"\n");
  run = runMien("speech say hello --voice en-nonsense --fap " + fap + " --wav " + wav);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(
      run.out,
      "mien: speech::EspeakEngine::synthesize(): voice, expected an espeak-ng voice or language such as en, "
      "en-us, en-gb, fr, de, es but got \"en-nonsense\"\n");
  run = runMien("speech say hello --emotion glee=1 --fap " + fap + " --wav " + wav);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(
      run.out,
      "mien: agent::speechSay(): --emotion glee=1, expected an expression of model ekman (joy, sadness, "
      "anger, fear, disgust, surprise) but got \"glee\"\n");
  run = runMien("speech say \"$(printf 'caf\\351')\" --fap " + fap + " --wav " + wav);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(
      run.out,
      "mien: speech::EspeakEngine::synthesize(): text, expected valid UTF-8 but got byte 0xE9 at offset 3\n");
  EXPECT_EQ(runMien("speech say hello --fap " + fap).code, 2);  // --wav is required
  const auto bad = scratch("bad.json");
  { std::ofstream(bad) << R"({"phonemes": [{"phoneme": "b", "start": 0.1}]})"; }
  mien::speech::writeWav(scratch("one.wav"), {1000, std::vector<std::int16_t>(1000)});
  run = runMien("speech animate --wav " + scratch("one.wav").string() + " --timings " + bad.string() +
                " --fap " + fap);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: " + bad.string() +
                ": speech::readTimings(): phonemes[0].end, expected a number of seconds but got nothing\n");
  const auto noise = scratch("noise.ogg");
  { std::ofstream(noise) << "not sound at all"; }
  run = runMien("speech animate --wav " + noise.string() + " --timings " + bad.string() + " --fap " + fap);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: " + noise.string() +
                ": speech::readAudioFile(): audio, expected a WAV, FLAC, Ogg Vorbis/Opus or MP3 file but "
                "got contents of no known audio format\n");
  run = runMien("speech train-pca " + bad.string() + " -o " + scratch("m.json").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out, "mien: agent::speechTrainPca(): training file " + bad.string() +
                         ", expected a .fap or .txt file but got \".json\"\n");
}

TEST(SpeechCli, ShippedVisemeModelIsReproducedByTheDocumentedCommand) {
  // speech/viseme_recognizer.h: `mien speech train-visemes config/speech/viseme_corpus.txt -o
  // config/speech/viseme_model.json`.
  const auto model = scratch("viseme_model.json");
  const auto run = runMien("speech train-visemes " + std::string(MIEN_SOURCE_DIR) +
                           "/config/speech/viseme_corpus.txt -o " + model.string());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_EQ(mien::test::readText(model),
            mien::test::readText(std::string(MIEN_SOURCE_DIR) + "/config/speech/viseme_model.json"));
}

TEST(SpeechCli, ShippedModelIsReproducedByTheDocumentedCommand) {
  // README: `mien speech train-pca config/speech/pca_corpus.txt -o config/speech/mouth_pca.json`.
  const auto model = scratch("mouth_pca.json");
  const auto run = runMien("speech train-pca " + std::string(MIEN_SOURCE_DIR) +
                           "/config/speech/pca_corpus.txt -o " + model.string());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("variance explained"), std::string::npos);
  EXPECT_EQ(mien::test::readText(model),
            mien::test::readText(std::string(MIEN_SOURCE_DIR) + "/config/speech/mouth_pca.json"));
}

TEST(SpeechCli, ConfigKindsDumpAndCheck) {
  for (const char* kind : {"speech-phonemes", "speech-visemes", "speech-articulation"}) {
    const auto dump = runMien(std::string("config dump ") + kind);
    ASSERT_EQ(dump.code, 0) << kind << dump.out;
    const auto file = scratch(std::string(kind) + ".yaml");
    { std::ofstream(file) << dump.out; }
    const auto check = runMien(std::string("config check ") + kind + " " + file.string());
    EXPECT_EQ(check.code, 0) << kind << ": " << check.out;
  }
  for (const char* language : {"en", "fr", "de", "es"}) {
    const auto check = runMien("config check speech-phonemes " + std::string(MIEN_SOURCE_DIR) +
                               "/config/speech/phonemes-" + language + ".yaml");
    EXPECT_EQ(check.code, 0) << check.out;
  }
  const auto bad = scratch("bad-visemes.yaml");
  { std::ofstream(bad) << "visemes: []\nexponent: 9\n"; }
  const auto check = runMien("config check speech-visemes " + bad.string());
  EXPECT_EQ(check.code, 2);
  EXPECT_EQ(check.out, "mien: " + bad.string() +
                           ":2:11: config::load(): exponent, expected a value in [0.5, 3] but got 9\n");
}

TEST(SpeechCli, OtherLanguagesSpeak) {
  for (const char* voice : {"fr", "de", "es"}) {
    const auto run = runMien(std::string("speech say \"Bonjour, guten Tag, buenos días.\" --voice ") + voice +
                             " --fap " + scratch(std::string(voice) + ".fap").string() + " --wav " +
                             scratch(std::string(voice) + ".wav").string());
    EXPECT_EQ(run.code, 0) << voice << ": " << run.out;
  }
}

}  // namespace
