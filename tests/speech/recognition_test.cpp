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

// How a voice's audio is recognised: the shipped Gaussian model, PocketSphinx's phones alone, or
// English as `mien speech animate` runs it (speech::recognizeSpeech: the Gaussian model's path with the
// phones as hints).
enum class Recogniser { kGaussian, kPhones, kEnglish };

speech::Utterance recognisedUtterance(Recogniser recogniser, const speech::Audio& audio) {
  if (recogniser == Recogniser::kGaussian) return speech::recognizeVisemes(model(), audio);
  if (recogniser == Recogniser::kPhones) return speech::recognizeEnglishPhonemes(audio);
  return speech::recognizeSpeech(model(), test::speechAssets().table("en"), audio, "en");
}

std::vector<int> recognisedFrames(Recogniser recogniser, const speech::Audio& audio) {
  if (recogniser == Recogniser::kGaussian) return speech::recognizeVisemeFrames(model(), audio);
  const speech::Utterance u = recognisedUtterance(recogniser, audio);
  // The Gaussian model's runs are named by kVisemeMnemonics, which the English table maps to their
  // visemes too.
  return speech::timedVisemeFrames(u, test::speechAssets().table("en"), model().step);
}

Figures espeakFigures(const std::string& language, const std::string& voice, Recogniser recogniser) {
  std::size_t same = 0, total = 0;
  speech::JawLoudness jaw;
  for (const auto& sentence : test::sentences(language)) {
    const speech::Utterance truth = test::espeak().synthesize({.text = sentence, .voice = voice});
    const speech::Audio audio{truth.sample_rate, truth.pcm};
    const auto recognised = recognisedFrames(recogniser, audio);
    const auto expected =
        speech::timedVisemeFrames(truth, test::speechAssets().table(truth.language), model().step);
    const std::size_t n = std::min(recognised.size(), expected.size());
    for (std::size_t k = 0; k < n; ++k) same += recognised[k] == expected[k];
    total += n;
    const auto spoken =
        speech::animateUtterance(recognisedUtterance(recogniser, audio), test::speechAssets(), {}, 25.0);
    jaw.add(spoken.faps, truth.pcm, truth.sample_rate);
  }
  return {static_cast<double>(same) / static_cast<double>(total), jaw.r()};
}

const char* nameOf(Recogniser recogniser) {
  if (recogniser == Recogniser::kGaussian) return "Gaussian model";
  return recogniser == Recogniser::kPhones ? "PocketSphinx phones" : "English recogniser";
}

// Floors: the figures measured less about 0.05 (espeak-ng's run-to-run variation of a few samples
// moves them by less than 0.01; PocketSphinx's results are the same on every run, sphinx_test.cpp);
// the commonest class alone would agree on about 20 % of frames. Measured: Gaussian model 53-58 %;
// PocketSphinx's phones 39 % (en-us+f3) and 36 % (en+m3); the English recogniser (the phones as hints
// on the Gaussian model's path) 53 % and 55 %. PocketSphinx's phones on fr+f2, de+m3 and es+f3 agreed
// on 16-23 % of frames, so those languages keep the Gaussian model. Jaw-loudness r: the goal, 0.6,
// everywhere (measured 0.69-0.81).
TEST(VisemeRecognition, EspeakVoicesNotTrainedOn) {
  struct Case {
    std::string language, voice;
    Recogniser recogniser;
    double floor, jaw_floor;
  };
  const std::vector<Case> cases = {{"en", "en-us+f3", Recogniser::kGaussian, 0.48, 0.6},
                                   {"en", "en+m3", Recogniser::kGaussian, 0.48, 0.6},
                                   {"fr", "fr+f2", Recogniser::kGaussian, 0.48, 0.6},
                                   {"de", "de+m3", Recogniser::kGaussian, 0.48, 0.6},
                                   {"es", "es+f3", Recogniser::kGaussian, 0.48, 0.6},
                                   {"en", "en-us+f3", Recogniser::kPhones, 0.33, 0.6},
                                   {"en", "en+m3", Recogniser::kPhones, 0.31, 0.6},
                                   {"en", "en-us+f3", Recogniser::kEnglish, 0.48, 0.6},
                                   {"en", "en+m3", Recogniser::kEnglish, 0.50, 0.6}};
  for (const Case& c : cases) {
    const Figures f = espeakFigures(c.language, c.voice, c.recogniser);
    std::cout << "[ figure ] audio-only visemes, " << c.voice << ", " << nameOf(c.recogniser) << ": "
              << f.agreement * 100 << " % of frames agree; jaw-loudness r " << f.jaw_r << "\n";
    EXPECT_GE(f.agreement, c.floor) << c.voice;
    EXPECT_GE(f.jaw_r, c.jaw_floor) << c.voice;
  }
}

// The recorded demo against mien's annotation (tests/data/speech/demoEnglish.boundaries.yaml: the
// frames between two annotated boundaries whose phones share a viseme) and against demoEnglish.txt
// as it is and after its best constant shift; the file runs ahead of the audio and its offsets vary
// inside phrases (align_test.cpp), so the floors hold against the annotation: measured 40 % (Gaussian
// model), 61 % (PocketSphinx's phones) and 62 % (the English recogniser) of 254 frames, less about
// 0.06 (a phone boundary 20 ms off moves the figure by about 0.01); jaw-loudness r the goal (measured
// 0.85-0.91).
TEST(VisemeRecognition, RecordedDemo) {
  MIEN_REQUIRE_SHARED_DATA(demo, "crystal-ttvs/Demo");
  const auto reference = test::readDemoReference(demo / "demoEnglish.txt");
  const auto annotation = test::readDemoAnnotation();
  const speech::Audio audio = speech::readAudioFile(demo / "demoEnglish.wav");
  for (const Recogniser recogniser : {Recogniser::kGaussian, Recogniser::kPhones, Recogniser::kEnglish}) {
    const auto recognised = recognisedFrames(recogniser, audio);
    std::size_t known = 0;
    const double annotated = test::knownAgreement(
        recognised, test::annotatedVisemeFrames(annotation, recognised.size(), model().step), &known);
    const double raw =
        test::agreement(recognised, test::demoVisemeFrames(reference, recognised.size(), model().step));
    double best = 0, best_shift = 0;
    for (int ms = -300; ms <= 300; ms += 10) {
      const double a = test::agreement(
          recognised, test::demoVisemeFrames(reference, recognised.size(), model().step, ms / 1000.0));
      if (a > best) best = a, best_shift = ms / 1000.0;
    }
    const auto spoken =
        speech::animateUtterance(recognisedUtterance(recogniser, audio), test::speechAssets(), {}, 25.0);
    const double r = speech::jawLoudnessCorrelation(spoken.faps, audio.pcm, audio.sample_rate);
    std::cout << "[ figure ] audio-only visemes, demoEnglish.wav, " << nameOf(recogniser) << ": "
              << annotated * 100 << " % of " << known << " annotated frames agree; against demoEnglish.txt "
              << raw * 100 << " % (" << best * 100 << " % shifted by " << best_shift * 1000
              << " ms); jaw-loudness r " << r << "\n";
    EXPECT_GT(known, 200u);
    EXPECT_GE(annotated, recogniser == Recogniser::kGaussian ? 0.34 : 0.55);
    EXPECT_GE(r, 0.6);
  }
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
  // A value of the wrong type or out of range names its field (a string step escaped as a
  // library exception).
  const std::string shipped = model().toJson({"test"});
  const auto error = [](const std::string& json) {
    try {
      speech::VisemeModel::fromJson(json, "m.json");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string step = shipped;
  step.replace(step.find("\"step\": "), 8, "\"step\": \"x\", \"was\": ");
  EXPECT_EQ(error(step),
            "m.json: speech::VisemeModel::fromJson(): step, expected a number in [0.0001, 1] but got \"x\"");
  std::string mean = shipped;
  const std::size_t first = mean.find("\"mean\": [") + 9;
  mean.replace(first, mean.find(',', first) - first, "1e39");  // a double, but no float
  EXPECT_EQ(
      error(mean),
      "m.json: speech::VisemeModel::fromJson(): classes[0].mean[0], expected a number in [-1e+30, 1e+30] "
      "but got 1e+39");
}

}  // namespace
