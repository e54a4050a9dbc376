// Quality on real espeak-ng output, over the fixed sentence lists in tests/data/speech:
// bilabial closure (also under joy and surprise at full intensity), viseme peaks near their
// phoneme's middle, neutral silence, track duration, and the jaw against the audio's loudness.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "speech/lip_metrics.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using namespace mien;
using mien::test::espeak;
using mien::test::speechAssets;

constexpr double kMns0 = 1024;  // MNS0 in MNS FAPU: the neutral mouth-nose separation

struct Spoken {
  speech::Utterance utterance;
  speech::SpeechPlan plan;
};

const std::vector<Spoken>& english() {
  static const std::vector<Spoken> spoken = [] {
    std::vector<Spoken> out;
    for (const auto& sentence : test::sentences("en")) {
      speech::Utterance u = espeak().synthesize({.text = sentence, .voice = "en-us"});
      speech::SpeechPlan plan = speechAssets().lipsync.plan(u, speechAssets().table("en"));
      out.push_back({std::move(u), std::move(plan)});
    }
    return out;
  }();
  return spoken;
}

// Largest inner-lip gap at the middle of any p, b, m over the sentences, in MNS FAPU: the gap is
// the neutral gap minus FAPs 4 and 5 (the closure measure in MNS FAPU), and, stricter, also with the
// lower lip following open_jaw (jaw_lip_coupling 1).
std::pair<double, double> worstClosure(const speech::ExpressionInput& expression, int* count) {
  const auto& lipsync = speechAssets().lipsync;
  const double neutral = lipsync.visemes().legibility.neutral_lip_gap;
  double worst_plain = 0;
  double worst_coupled = 0;
  *count = 0;
  for (const auto& [u, plan] : english()) {
    for (const auto& p : u.phonemes) {
      if (!test::isBilabial(p.phoneme)) continue;
      face::FapFrame frame;
      lipsync.frame(plan, u.seconds(p.start) + 0.5 * u.seconds(p.duration), expression, frame);
      worst_plain = std::max(worst_plain, std::abs(speech::innerLipGap(frame.values, neutral, 0.0)));
      worst_coupled = std::max(worst_coupled, std::abs(speech::innerLipGap(frame.values, neutral, 1.0)));
      ++*count;
    }
  }
  return {worst_plain, worst_coupled};
}

TEST(SpeechQuality, BilabialsCloseUnderAnyExpression) {
  const std::vector<std::pair<std::string, speech::ExpressionInput>> cases = {
      {"neutral", {}},
      {"joy=1", test::ekmanExpression("joy")},
      {"surprise=1", test::ekmanExpression("surprise")},
      {"joy=1,surprise=1", test::combined(test::ekmanExpression("joy"), test::ekmanExpression("surprise"))}};
  for (const auto& [name, expression] : cases) {
    int count = 0;
    const auto [plain, coupled] = worstClosure(expression, &count);
    std::cout << "[ figure ] bilabial closure " << name << ": " << count << " p/b/m, worst gap "
              << plain / kMns0 * 100 << " % MNS0 (with jaw coupling " << coupled / kMns0 * 100 << " %)\n";
    EXPECT_GT(count, 30);
    EXPECT_LE(plain, 0.05 * kMns0) << name;
    EXPECT_LE(coupled, 0.05 * kMns0) << name;
  }
}

TEST(SpeechQuality, SurpriseOpensTheMouthOutsideBilabials) {
  // The constraint must bite only where it should: surprise keeps its open mouth on vowels.
  const auto& lipsync = speechAssets().lipsync;
  const auto surprise = test::ekmanExpression("surprise");
  const auto& [u, plan] = english().front();
  for (const auto& p : u.phonemes) {
    if (p.phoneme != "a") continue;
    face::FapFrame neutral_frame, surprised;
    const double t = u.seconds(p.start) + 0.5 * u.seconds(p.duration);
    lipsync.frame(plan, t, {}, neutral_frame);
    lipsync.frame(plan, t, surprise, surprised);
    EXPECT_GT(speech::innerLipGap(surprised.values, 0, 0),
              speech::innerLipGap(neutral_frame.values, 0, 0) + 100);
  }
}

TEST(SpeechQuality, LabiodentalsAndRoundingHoldUnderJoy) {
  const auto& lipsync = speechAssets().lipsync;
  const auto& rules = lipsync.visemes().legibility;
  const auto joy = test::ekmanExpression("joy");
  int labiodentals = 0, rounded = 0;
  for (const auto& [u, plan] : english()) {
    for (std::size_t i = 0; i < u.phonemes.size(); ++i) {
      const auto& p = u.phonemes[i];
      const double t = u.seconds(p.start) + 0.5 * u.seconds(p.duration);
      face::FapFrame frame;
      lipsync.frame(plan, t, joy, frame);
      const auto& f = frame.values;
      if (p.phoneme == "f" || p.phoneme == "v") {
        ++labiodentals;
        EXPECT_LE(f[2], rules.labiodental_jaw_max + 0.5);
        EXPECT_GE(f[4], rules.labiodental_lower_lip + rules.jaw_lip_coupling * f[2] - 0.5);
      }
      if (p.phoneme == "u:" || p.phoneme == "U" || p.phoneme == "O:" || p.phoneme == "w") {
        ++rounded;
        EXPECT_LE(f[5], rules.rounding_stretch_max + 0.5) << p.phoneme;  // joy's +120 stretch is undone
        EXPECT_GE(f[16], rules.rounding_protrusion_min - 0.5) << p.phoneme;
      }
    }
  }
  EXPECT_GT(labiodentals, 5);
  EXPECT_GT(rounded, 5);
}

TEST(SpeechQuality, VisemePeaksLieNearTheirPhonemesMiddle) {
  const auto& lipsync = speechAssets().lipsync;
  std::vector<double> offsets;
  for (const auto& [u, plan] : english()) {
    for (std::size_t s = 0; s < plan.segments.size(); ++s) {
      const auto& segment = plan.segments[s];
      if (segment.viseme == 0 || segment.phoneme < 0) continue;
      // Phonemes split in two (diphthongs) and neighbours of the same viseme have no single peak.
      const bool split = (s > 0 && plan.segments[s - 1].phoneme == segment.phoneme) ||
                         (s + 1 < plan.segments.size() && plan.segments[s + 1].phoneme == segment.phoneme);
      const bool same = (s > 0 && plan.segments[s - 1].viseme == segment.viseme) ||
                        (s + 1 < plan.segments.size() && plan.segments[s + 1].viseme == segment.viseme);
      if (split || same) continue;
      // The peak: where the segment's share of the mouth (its normalised dominance) is largest, 1 ms steps.
      double best = -1, best_t = segment.centre;
      for (double t = segment.centre - 0.1; t <= segment.centre + 0.1; t += 0.001) {
        const double w = lipsync.weight(plan, s, t);
        if (w > best) {
          best = w;
          best_t = t;
        }
      }
      offsets.push_back(best_t - segment.centre);
      EXPECT_LE(std::abs(offsets.back()), 0.020)
          << u.phonemes[static_cast<std::size_t>(segment.phoneme)].phoneme << " of " << u.duration()
          << " s utterance at " << segment.centre << " s, " << (segment.end - segment.start) * 1000
          << " ms long";
    }
  }
  ASSERT_GT(offsets.size(), 100u);
  std::vector<double> magnitudes;
  for (double o : offsets) magnitudes.push_back(std::abs(o));
  std::sort(magnitudes.begin(), magnitudes.end());
  double mean = 0;
  for (double m : magnitudes) mean += m;
  mean /= static_cast<double>(magnitudes.size());
  std::cout << "[ figure ] viseme peak offset over " << magnitudes.size() << " phonemes: mean " << mean * 1000
            << " ms, median " << magnitudes[magnitudes.size() / 2] * 1000 << " ms, 95th percentile "
            << magnitudes[magnitudes.size() * 95 / 100] * 1000 << " ms, max " << magnitudes.back() * 1000
            << " ms\n";
  EXPECT_LE(magnitudes.back(), 0.020);
}

TEST(SpeechQuality, SilenceGivesANeutralMouth) {
  const auto& assets = speechAssets();
  const speech::Speech spoken = speech::speak(
      espeak(),
      {.text = "<speak>Hello there. <break time=\"1500ms\"/> Good bye.</speak>", .ssml = true, .voice = "en"},
      assets, {}, 25.0);
  // The longest pause, and the frames well inside it (over 250 ms from speech). Within 2 FAPU
  // (0.2 % of MNS0): anticipatory rounding of the next "Good" starts that early, faintly.
  const speech::PhonemeEvent* longest = nullptr;
  for (const auto& p : spoken.utterance.phonemes) {
    if (p.phoneme[0] == '_' && (!longest || p.duration > longest->duration)) longest = &p;
  }
  ASSERT_NE(longest, nullptr);
  const double start = spoken.utterance.seconds(longest->start),
               end = start + spoken.utterance.seconds(longest->duration);
  ASSERT_GT(end - start, 1.0);
  int checked = 0;
  for (std::size_t i = 0; i < spoken.faps.frames.size(); ++i) {
    const double t = static_cast<double>(i) / 25.0;
    if (t < start + 0.25 || t > end - 0.25) continue;
    for (int fap : speech::speechFaps()) {
      EXPECT_NEAR(spoken.faps.frames[i].values[static_cast<std::size_t>(fap - 1)], 0.0f, 2.0f)
          << "FAP " << fap << " at " << t;
    }
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(SpeechQuality, TrackDurationEqualsAudioDuration) {
  for (double fps : {25.0, 30.0, 60.0}) {
    for (const auto& [u, plan] : english()) {
      const auto track = speechAssets().lipsync.animate(
          plan, {}, fps, static_cast<std::int64_t>(u.pcm.size()), u.sample_rate);
      EXPECT_LE(std::abs(track.duration() - u.duration()), 1.0 / fps);
      EXPECT_GE(track.duration(), u.duration());  // the last sound is covered
    }
  }
}

TEST(SpeechQuality, JawFollowsLoudness) {
  speech::JawLoudness jaw;
  for (const auto& [u, plan] : english()) {
    const auto track = speechAssets().lipsync.animate(plan, {}, 25.0, static_cast<std::int64_t>(u.pcm.size()),
                                                      u.sample_rate);
    jaw.add(track, u.pcm, u.sample_rate);
  }
  const double r = jaw.r();
  std::cout << "[ figure ] jaw opening vs RMS loudness (25 fps, 40 ms windows, " << jaw.frames()
            << " frames): Pearson r = " << r << " (Xface's own files: 0.41-0.59)\n";
  EXPECT_GE(r, 0.6);
}

// The same measure (speech::JawLoudness) in every language, pooled over its sentences and per
// sentence (mean), with each language's plain voice and en-us. Floor: the goal, 0.6, for both in
// every language (the jaw follows the loudness envelope in part, speech/lipsync.h; with the
// visemes alone the figures were 0.40-0.52 pooled).
TEST(SpeechQuality, JawFollowsLoudnessInEveryLanguage) {
  for (const std::string voice : {"en-us", "en", "fr", "de", "es"}) {
    const std::string language = speech::languageOfVoice(voice);
    speech::JawLoudness pooled;
    double sum = 0;
    int count = 0;
    for (const auto& sentence : test::sentences(language)) {
      const speech::Speech spoken =
          speech::speak(espeak(), {.text = sentence, .voice = voice}, speechAssets(), {}, 25.0);
      pooled.add(spoken.faps, spoken.utterance.pcm, spoken.utterance.sample_rate);
      sum += speech::jawLoudnessCorrelation(spoken.faps, spoken.utterance.pcm, spoken.utterance.sample_rate);
      ++count;
    }
    std::cout << "[ figure ] jaw-loudness r, " << voice << ": pooled " << pooled.r() << ", per sentence "
              << sum / count << "\n";
    EXPECT_GE(pooled.r(), 0.6) << voice;
    EXPECT_GE(sum / count, 0.6) << voice << " per sentence";
  }
}

}  // namespace
