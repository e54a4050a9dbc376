// Visemes from audio alone (speech/viseme_recognizer.h): frame agreement with the true visemes on
// espeak-ng voices the shipped model was not trained on (it was trained on en, fr, de and es) and on
// the recorded Crystal TTVS demo; the jaw of the resulting track against the loudness.
#include <gtest/gtest.h>

#include <iostream>

#include "config/error.h"
#include "speech/audio_file.h"
#include "speech/lip_metrics.h"
#include "speech/viseme_recognizer.h"
#include "tests/speech/alignment_eval.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using namespace mien;

const speech::VisemeModel& model() {
  static const speech::VisemeModel value = speech::loadShippedVisemeModel();
  return value;
}

struct Figures {
  double agreement = 0;
  double jaw_r = 0;
};

Figures espeakFigures(const std::string& language, const std::string& voice) {
  std::size_t same = 0, total = 0;
  speech::JawLoudness jaw;
  for (const auto& sentence : test::sentences(language)) {
    const speech::Utterance truth = test::espeak().synthesize({.text = sentence, .voice = voice});
    const speech::Audio audio{truth.sample_rate, truth.pcm};
    const auto recognised = speech::recognizeVisemeFrames(model(), audio);
    const auto expected =
        speech::timedVisemeFrames(truth, test::speechAssets().table(truth.language), model().step);
    const std::size_t n = std::min(recognised.size(), expected.size());
    for (std::size_t k = 0; k < n; ++k) same += recognised[k] == expected[k];
    total += n;
    const auto spoken =
        speech::animateUtterance(speech::recognizeVisemes(model(), audio), test::speechAssets(), {}, 25.0);
    jaw.add(spoken.faps, truth.pcm, truth.sample_rate);
  }
  return {static_cast<double>(same) / static_cast<double>(total), jaw.r()};
}

// Floors: the figures measured when the model was trained (53-58 % of frames, r 0.38-0.59), less
// about 0.05 (espeak-ng's run-to-run variation of a few samples moves them by less than 0.01); the
// commonest class alone would agree on about 20 % of frames. Far from the goal (70 %, r 0.6).
TEST(VisemeRecognition, EspeakVoicesNotTrainedOn) {
  const std::vector<std::pair<std::string, std::string>> voices = {
      {"en", "en-us+f3"}, {"en", "en+m3"}, {"fr", "fr+f2"}, {"de", "de+m3"}, {"es", "es+f3"}};
  for (const auto& [language, voice] : voices) {
    const Figures f = espeakFigures(language, voice);
    std::cout << "[ figure ] audio-only visemes, " << voice << ": " << f.agreement * 100
              << " % of frames agree; jaw-loudness r " << f.jaw_r << "\n";
    EXPECT_GE(f.agreement, 0.48) << voice;
    EXPECT_GE(f.jaw_r, 0.33) << voice;
  }
}

TEST(VisemeRecognition, RecordedDemo) {
  MIEN_REQUIRE_SHARED_DATA(demo, "crystal-ttvs/Demo");
  const auto reference = test::readDemoReference(demo / "demoEnglish.txt");
  const speech::Audio audio = speech::readAudioFile(demo / "demoEnglish.wav");
  const auto recognised = speech::recognizeVisemeFrames(model(), audio);
  const double raw =
      test::agreement(recognised, test::demoVisemeFrames(reference, recognised.size(), model().step));
  double best = 0, best_shift = 0;
  for (int ms = -300; ms <= 300; ms += 10) {
    const double a = test::agreement(
        recognised, test::demoVisemeFrames(reference, recognised.size(), model().step, ms / 1000.0));
    if (a > best) best = a, best_shift = ms / 1000.0;
  }
  const auto spoken =
      speech::animateUtterance(speech::recognizeVisemes(model(), audio), test::speechAssets(), {}, 25.0);
  const double r = speech::jawLoudnessCorrelation(spoken.faps, audio.pcm, audio.sample_rate);
  std::cout << "[ figure ] audio-only visemes, demoEnglish.wav: " << raw * 100 << " % of frames agree ("
            << best * 100 << " % with the reference shifted by " << best_shift * 1000
            << " ms); jaw-loudness r " << r << "\n";
  // Measured 21 % (36 % shifted) and r 0.75: the reference runs ahead of the audio (align_test.cpp).
  EXPECT_GE(raw, 0.16);
  EXPECT_GE(best, 0.30);
  EXPECT_GE(r, 0.65);
}

TEST(VisemeRecognition, SilenceGivesSilence) {
  const auto classes = speech::recognizeVisemeFrames(model(), {16000, std::vector<std::int16_t>(8000, 0)});
  ASSERT_EQ(classes.size(), 51u);
  for (int v : classes) EXPECT_EQ(v, 0);
}

TEST(VisemeRecognition, ModelErrorsNameTheFile) {
  try {
    speech::VisemeModel::fromJson(R"({"classes": []})", "m.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "m.json: speech::VisemeModel::fromJson(): classes, expected 15 classes but got 0");
  }
}

}  // namespace
