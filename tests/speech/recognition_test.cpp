// Visemes from audio alone (speech/viseme_recognizer.h): frame agreement with the true visemes on
// espeak-ng voices the shipped model was not trained on (config/speech/viseme_corpus.txt names those it was)
// and on the recorded Crystal TTVS demo; the jaw of the resulting track against the loudness.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "config/error.h"
#include "config/schema.h"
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

// How a voice's audio is recognised: the shipped model alone, PocketSphinx's phones alone, or
// English as `mien speech animate` runs it (speech::recognizeSpeech: the model's path with the phones
// as hints, or the phones alone on audio the model does not fit).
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
    if (language == "en") {
      EXPECT_GE(speech::visemeModelFit(model(), audio), speech::kEnglishModelFit) << voice;
    }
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
  if (recogniser == Recogniser::kGaussian) return "LDA + GMM model";
  return recogniser == Recogniser::kPhones ? "PocketSphinx phones" : "English recogniser";
}

// Floors: the figures measured less about 0.05 (espeak-ng's run-to-run variation of a few samples
// moves them by less than 0.01; PocketSphinx's results are the same on every run, sphinx_test.cpp);
// the commonest class alone would agree on about 20 % of frames. Measured: the model alone 77 %
// (en-us+f3), 82 % (en+m3), 76 % (fr+f2, de+m3), 69 % (es+f3); PocketSphinx's phones 39 % and 36 %;
// the English recogniser (the phones as hints on the model's path) 78 % and 83 %. PocketSphinx's
// phones on fr+f2, de+m3 and es+f3 agreed on 16-23 % of frames, so those languages keep the model
// alone. Jaw-loudness r: the goal, 0.6, everywhere (measured 0.69-0.81). Every English sentence is
// one the model fits (visemeModelFit at least kEnglishModelFit), so the English recogniser takes
// the combined path on them.
TEST(VisemeRecognition, EspeakVoicesNotTrainedOn) {
  struct Case {
    std::string language, voice;
    Recogniser recogniser;
    double floor, jaw_floor;
  };
  const std::vector<Case> cases = {{"en", "en-us+f3", Recogniser::kGaussian, 0.72, 0.6},
                                   {"en", "en+m3", Recogniser::kGaussian, 0.77, 0.6},
                                   {"fr", "fr+f2", Recogniser::kGaussian, 0.70, 0.6},
                                   {"de", "de+m3", Recogniser::kGaussian, 0.70, 0.6},
                                   {"es", "es+f3", Recogniser::kGaussian, 0.64, 0.6},
                                   {"en", "en-us+f3", Recogniser::kPhones, 0.33, 0.6},
                                   {"en", "en+m3", Recogniser::kPhones, 0.31, 0.6},
                                   {"en", "en-us+f3", Recogniser::kEnglish, 0.72, 0.6},
                                   {"en", "en+m3", Recogniser::kEnglish, 0.78, 0.6}};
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
// inside phrases (align_test.cpp), so the floors hold against the annotation: measured 41 % (the
// model alone) and 61 % (PocketSphinx's phones, and the English recogniser, which takes the phones
// alone here: the model fits the human voice less than kEnglishModelFit) of 254 frames, less about
// 0.06 (a phone boundary 20 ms off moves the figure by about 0.01); jaw-loudness r the goal (measured
// 0.87-0.88).
TEST(VisemeRecognition, RecordedDemo) {
  MIEN_REQUIRE_SHARED_DATA(demo, "crystal-ttvs/Demo");
  const auto reference = test::readDemoReference(demo / "demoEnglish.txt");
  const auto annotation = test::readDemoAnnotation();
  const speech::Audio audio = speech::readAudioFile(demo / "demoEnglish.wav");
  const double fit = speech::visemeModelFit(model(), audio);
  std::cout << "[ figure ] demoEnglish.wav: the model's fit " << fit << " (the English gate "
            << speech::kEnglishModelFit << ")\n";
  EXPECT_LT(fit, speech::kEnglishModelFit);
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
    EXPECT_GE(annotated, recogniser == Recogniser::kGaussian ? 0.35 : 0.55);
    EXPECT_GE(r, 0.6);
  }
}

TEST(VisemeRecognition, SilenceGivesSilence) {
  const auto classes = speech::recognizeVisemeFrames(model(), {16000, std::vector<std::int16_t>(8000, 0)});
  ASSERT_EQ(classes.size(), 51u);
  for (int v : classes) EXPECT_EQ(v, 0);
}

// The shipped model as JSON, for the reader's errors below.
nlohmann::json shippedModelJson() {
  return nlohmann::json::parse(
      config::readFile(std::string(MIEN_SOURCE_DIR) + "/config/speech/viseme_model.json", "test"));
}

std::string modelError(const nlohmann::json& json) {
  try {
    speech::VisemeModel::fromJson(json.dump(), "m.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(VisemeRecognition, ModelErrorsNameTheFile) {
  const std::string prefix = "m.json: speech::VisemeModel::fromJson(): ";
  EXPECT_EQ(modelError(nlohmann::json::parse(R"({"classes": []})")),
            prefix + "format, expected \"mien-viseme-model-2\" but got nothing");
  EXPECT_EQ(modelError(nlohmann::json::parse(R"({"format": "mien-viseme-model-1", "classes": []})")),
            prefix + "format, expected \"mien-viseme-model-2\" but got \"mien-viseme-model-1\"");
  const nlohmann::json shipped = shippedModelJson();
  ASSERT_EQ(modelError(shipped), "no error");
  nlohmann::json json = shipped;
  json["dims"] = 41;
  EXPECT_EQ(modelError(json), prefix + "dims, expected a whole number 1 to 40 but got 41");
  json = shipped;
  json["context"] = 1.5;
  EXPECT_EQ(modelError(json), prefix + "context, expected a whole number 0 to 6 but got 1.5");
  json = shipped;
  json["projection"]["mean"].erase(0);
  EXPECT_EQ(modelError(json), prefix + "projection.mean, expected 117 numbers but got 116");
  json = shipped;
  json["projection"]["rows"][2][5] = "x";
  EXPECT_EQ(modelError(json),
            prefix + "projection.rows[2][5], expected a number in [-1e+30, 1e+30] but got \"x\"");
  json = shipped;
  json["projection"]["rows"].erase(0);
  EXPECT_EQ(modelError(json), prefix + "projection.rows, expected 40 rows but got 39");
  json = shipped;
  json["classes"].erase(14);
  EXPECT_EQ(modelError(json), prefix + "classes, expected 15 classes but got 14");
  json = shipped;
  json["classes"][3]["components"][0]["mean"].push_back(1);
  EXPECT_EQ(modelError(json), prefix + "classes[3].components[0].mean, expected 40 numbers but got 41");
  json = shipped;
  json["classes"][3]["components"][0]["weight"] = 2;
  EXPECT_EQ(modelError(json), prefix + "classes[3].components[0].weight, expected a number 0 to 1 but got 2");
  json = shipped;
  const nlohmann::json component = json["classes"][0]["components"][0];
  for (int m = 0; m < 16; ++m) json["classes"][0]["components"].push_back(component);
  EXPECT_EQ(modelError(json), prefix + "classes[0].components, expected 1 to 16 components but got " +
                                  std::to_string(json["classes"][0]["components"].size()));
}

// The writer gives back what the reader took, to the digit.
TEST(VisemeRecognition, ModelJsonRoundTrips) {
  const std::string text =
      config::readFile(std::string(MIEN_SOURCE_DIR) + "/config/speech/viseme_model.json", "test");
  EXPECT_EQ(speech::VisemeModel::fromJson(text, "m.json").toJson({"viseme_corpus.txt"}), text);
}

// A model small enough to score by hand: no context, the projection keeps c0, class 1 one Gaussian at 0,
// class 2 two Gaussians at ±1 (weights ½), both of variance 1; the other classes unused.
TEST(VisemeRecognition, FrameScoresByHand) {
  nlohmann::json json = {{"format", "mien-viseme-model-2"}, {"context", 0}, {"dims", 1}, {"components", 2}};
  std::vector<double> row(13, 0.0);
  row[0] = 1;
  json["projection"] = {{"mean", std::vector<double>(13, 0.0)}, {"rows", {row}}};
  for (int v = 0; v < 15; ++v) {
    nlohmann::json item = {{"viseme", v},
                           {"frames", v == 1 || v == 2 ? 10 : 0},
                           {"log_prior", v == 1 || v == 2 ? std::log(0.5) : -1e9}};
    if (v == 2) {
      item["components"] = {{{"weight", 0.5}, {"mean", {-1.0}}, {"variance", {1.0}}},
                            {{"weight", 0.5}, {"mean", {1.0}}, {"variance", {1.0}}}};
    } else {
      item["components"] = {{{"weight", 1.0}, {"mean", {0.0}}, {"variance", {1.0}}}};
    }
    json["classes"].push_back(item);
  }
  const auto model = speech::VisemeModel::fromJson(json.dump(), "hand.json");
  // Two frames: c0 = 0, then c0 = 1 (the other numbers do not reach the projection).
  std::vector<float> features(2 * speech::kMfccWidth, 7.0f);
  features[0] = 0;
  features[speech::kMfccWidth] = 1;
  std::array<double, speech::kVisemeCount> scores{};
  const double half_log_2pi = 0.5 * std::log(2 * 3.141592653589793);
  speech::visemeFrameScores(model, features, 0, scores);
  EXPECT_NEAR(scores[1], std::log(0.5) - half_log_2pi, 1e-6);
  // ½ N(0; −1, 1) + ½ N(0; 1, 1) = N(0; 1, 1).
  EXPECT_NEAR(scores[2], std::log(0.5) - half_log_2pi - 0.5, 1e-6);
  EXPECT_EQ(scores[0], -std::numeric_limits<double>::infinity());
  speech::visemeFrameScores(model, features, 1, scores);
  EXPECT_NEAR(scores[1], std::log(0.5) - half_log_2pi - 0.5, 1e-6);
  // ½ N(1; −1, 1) + ½ N(1; 1, 1).
  EXPECT_NEAR(scores[2], std::log(0.5) + std::log(0.5 * std::exp(-2.0) + 0.5) - half_log_2pi, 1e-6);
}

// Splicing: with one frame of context either side, frame 0 sees itself twice (the edge repeats),
// so a projection that reads the left neighbour's c0 gives frame 0's own.
TEST(VisemeRecognition, SplicingRepeatsTheEdges) {
  nlohmann::json json = {{"format", "mien-viseme-model-2"}, {"context", 1}, {"dims", 1}, {"components", 1}};
  std::vector<double> row(39, 0.0);
  row[0] = 1;  // frame k − 1's c0
  json["projection"] = {{"mean", std::vector<double>(39, 0.0)}, {"rows", {row}}};
  for (int v = 0; v < 15; ++v)
    json["classes"].push_back({{"viseme", v},
                               {"frames", v == 1 ? 10 : 0},
                               {"log_prior", 0},
                               {"components", {{{"weight", 1.0}, {"mean", {0.0}}, {"variance", {1.0}}}}}});
  const auto model = speech::VisemeModel::fromJson(json.dump(), "hand.json");
  std::vector<float> features(3 * speech::kMfccWidth, 0.0f);
  features[0] = 2, features[speech::kMfccWidth] = 3, features[2 * speech::kMfccWidth] = 4;
  std::array<double, speech::kVisemeCount> scores{};
  const double half_log_2pi = 0.5 * std::log(2 * 3.141592653589793);
  for (const auto& [k, left] : std::vector<std::pair<std::size_t, double>>{{0, 2}, {1, 2}, {2, 3}}) {
    speech::visemeFrameScores(model, features, k, scores);
    EXPECT_NEAR(scores[1], -half_log_2pi - 0.5 * left * left, 1e-5) << k;
  }
}

TEST(VisemeRecognition, TrainingRejectsBadSizesAndCorpusLines) {
  try {
    speech::trainVisemeModel(test::espeak(), "Hello.\n", {test::speechAssets().table("en")}, {.dims = 41});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "speech::trainVisemeModel(): training.dims, expected 1 to 40 and at most the "
                 "spliced width but got 41");
  }
  try {
    speech::trainVisemeModel(test::espeak(), "voice: en\nrate: fast\nHello.\n",
                             {test::speechAssets().table("en")});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "speech::trainVisemeModel(): line 2 rate, expected a whole number but got \"fast\"");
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
            "m.json: speech::VisemeModel::fromJson(): step, expected 0.001 to 0.1 seconds but got \"x\"");
  std::string mean = shipped;
  const std::size_t first = mean.find("\"mean\": [") + 9;
  mean.replace(first, mean.find(',', first) - first, "1e39");  // a double, but no float
  EXPECT_EQ(
      error(mean),
      "m.json: speech::VisemeModel::fromJson(): projection.mean[0], expected a number in [-1e+30, 1e+30] "
      "but got 1e+39");
}

}  // namespace
