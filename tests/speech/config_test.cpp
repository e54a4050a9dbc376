// Speech config kinds: the shipped files load and cover espeak-ng's output; bad files are
// rejected with their place and the one wording.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "config/error.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using namespace mien;

std::string loadError(const std::function<void()>& load) {
  try {
    load();
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(SpeechConfig, ShippedFilesLoad) {
  const auto& assets = test::speechAssets();
  EXPECT_EQ(speech::shippedLanguages(), (std::vector<std::string>{"de", "en", "es", "fr"}));
  EXPECT_EQ(assets.lipsync.visemes().visemes.size(), 15u);
  EXPECT_EQ(assets.lipsync.visemes().visemes[1].name, "PP");
  EXPECT_EQ(assets.lipsync.visemes().visemes[1].constraintKind(), speech::Constraint::kBilabial);
  EXPECT_EQ(assets.lipsync.visemes().visemes[2].constraintKind(), speech::Constraint::kLabiodental);
  EXPECT_EQ(assets.lipsync.visemes().visemes[14].constraintKind(), speech::Constraint::kRounded);
  // The neutral viseme is all zeros; every other one moves the mouth.
  const auto targets = assets.lipsync.visemes().targets();
  for (float v : targets[0]) EXPECT_EQ(v, 0.0f);
  for (int v = 1; v < 15; ++v) {
    float energy = 0;
    for (float f : targets[static_cast<std::size_t>(v)]) energy += std::abs(f);
    EXPECT_GT(energy, 50.0f) << v;
  }
  // A style for each of the six expressions of the shipped emotion models.
  ASSERT_EQ(assets.articulation.expressions.size(), 6u);
  for (const char* expression : {"joy", "surprise", "anger", "sadness", "fear", "disgust"}) {
    EXPECT_TRUE(std::any_of(assets.articulation.expressions.begin(), assets.articulation.expressions.end(),
                            [&](const auto& entry) { return entry.first == expression; }))
        << expression;
  }
}

TEST(SpeechConfig, EveryPhonemeEspeakSaysHasAViseme) {
  const auto& assets = test::speechAssets();
  for (const char* language : {"en", "fr", "de", "es"}) {
    const auto& table = assets.table(language);
    int phonemes = 0;
    for (const auto& sentence : test::sentences(language)) {
      const auto u = test::espeak().synthesize({.text = sentence, .voice = language});
      for (const auto& p : u.phonemes) {
        EXPECT_NE(table.find(p.phoneme), nullptr) << language << ": " << p.phoneme << " in " << sentence;
        ++phonemes;
      }
    }
    EXPECT_GT(phonemes, 150) << language;
  }
  // The textbook mapping (phoneme_viseme.csv), spot-checked.
  const auto& en = assets.table("en");
  EXPECT_EQ(en.find("p")->viseme, 1);
  EXPECT_EQ(en.find("v")->viseme, 2);
  EXPECT_EQ(en.find("D")->viseme, 3);
  EXPECT_EQ(en.find("tS")->viseme, 6);
  EXPECT_EQ(en.find("u:")->viseme, 14);
  EXPECT_EQ(en.find("aI")->end_viseme, 12);
  EXPECT_EQ(en.find("t2")->viseme, 4);  // exact entry
  EXPECT_EQ(en.find("k2")->viseme, 5);  // variant: falls back to "k"
  EXPECT_EQ(en.find("Q9"), nullptr);
}

TEST(SpeechConfig, PhonemeTableErrorsNameThePlace) {
  EXPECT_EQ(loadError([] {
              config::loadText<speech::PhonemeTable>("language: en\nphonemes:\n  p: {viseme: 15}\n",
                                                     "t.yaml");
            }),
            "t.yaml:3:15: config::load(): phonemes.p.viseme, expected a value in [0, 14] but got 15");
  EXPECT_EQ(loadError([] {
              config::loadText<speech::PhonemeTable>("language: en\nphonemes:\n  p: {viseme: 1, vismee: 1}\n",
                                                     "t.yaml");
            }),
            "t.yaml:3:18: config::load(): unknown key phonemes.p.vismee, expected one of: viseme, "
            "end_viseme, amplitude, "
            "dominance but got \"vismee\"");
  EXPECT_EQ(loadError([] { config::loadText<speech::PhonemeTable>("phonemes: {}\n", "t.yaml"); }),
            "t.yaml:1:1: config::load(): missing key language, expected a value for it but got nothing");
}

TEST(SpeechConfig, VisemeConfigErrorsNameThePlace) {
  EXPECT_EQ(loadError([] { config::loadText<speech::VisemeConfig>("visemes:\n  - name: sil\n", "v.yaml"); }),
            "v.yaml:1:1: config::load(): visemes, expected 15 visemes (0-14) but got 1");
  EXPECT_EQ(loadError([] {
              config::loadText<speech::VisemeConfig>("visemes:\n  - name: PP\n    faps: {open_jwa: 3}\n",
                                                     "v.yaml");
            }),
            "v.yaml:2:5: config::load(): visemes[0]: faps.open_jwa, expected the name of a speech FAP (3-18, "
            "43-47, "
            "51-60) such as open_jaw but got \"open_jwa\"");
  EXPECT_EQ(loadError([] {
              config::loadText<speech::VisemeConfig>("visemes:\n  - name: PP\n    faps: {head_yaw: 3}\n",
                                                     "v.yaml");
            }),
            "v.yaml:2:5: config::load(): visemes[0]: faps.head_yaw, expected the name of a speech FAP (3-18, "
            "43-47, "
            "51-60) such as open_jaw but got \"head_yaw\"");
  EXPECT_EQ(loadError([] {
              config::loadText<speech::VisemeConfig>("visemes:\n  - name: PP\n    constraint: pressed\n",
                                                     "v.yaml");
            }),
            "v.yaml:3:17: config::load(): visemes[0].constraint, expected one of none, bilabial, labiodental, "
            "rounded but "
            "got \"pressed\"");
  EXPECT_EQ(loadError([] { speech::loadVisemeConfig("/nonexistent/visemes.yaml"); }),
            "config::load(): cannot read file /nonexistent/visemes.yaml, expected a readable file but got no "
            "such file");
}

TEST(SpeechConfig, ArticulationStylesAddUpByWeight) {
  speech::ArticulationConfig styles;
  styles.expressions = {{"joy", {.jaw_scale = 0.2, .lip_tension = 0.0}}, {"anger", {.jaw_scale = 0.1, .lip_tension = 0.8}}};
  face::FapValues faps{};
  faps[11] = 120.0f;
  const speech::ExpressionWeight weights[] = {{"joy", 0.5}, {"anger", 1.0}, {"anger", 0.5}, {"custom", 1.0}};
  const speech::ExpressionInput input = speech::speakingExpression(faps, styles, weights);
  EXPECT_EQ(input.faps[11], 120.0f);                     // the FAPs pass through
  EXPECT_DOUBLE_EQ(input.jaw_scale, 0.5 * 0.2 + 1.5 * 0.1);  // "custom" has no style: nothing
  EXPECT_DOUBLE_EQ(input.lip_tension, 1.0);              // 1.5 * 0.8, capped at 1
}

TEST(SpeechConfig, ArticulationErrorsNameTheKey) {
  const auto file = std::filesystem::temp_directory_path() / "mien_articulation_bad.yaml";
  std::ofstream(file) << "expressions:\n  joy: {jaw_scale: 0.2, faps: {open_jaw: 10}}\n";
  EXPECT_EQ(loadError([&] { speech::loadArticulationConfig(file); }),
            file.string() + ":2:25: config::load(): unknown key expressions.joy.faps, expected one of: jaw_scale, "
            "lip_tension but got \"faps\"");
  std::filesystem::remove(file);
}

TEST(SpeechConfig, UnknownLanguage) {
  EXPECT_EQ(loadError([] { test::speechAssets().table("xx"); }),
            "speech::SpeechAssets::table(): language, expected one with a phoneme table: de, en, es, fr but "
            "got \"xx\"");
}

}  // namespace
