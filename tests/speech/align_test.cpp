// Forced alignment (speech/align.h) on espeak-ng audio in four languages, spoken by another voice
// at another rate than the template (true timings known), and on the recorded Crystal TTVS demo.
#include <gtest/gtest.h>

#include <iostream>

#include "config/error.h"
#include "speech/align.h"
#include "speech/audio_file.h"
#include "tests/speech/alignment_eval.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using namespace mien;

// A voice and rate unlike the template's (the language's plain voice at 175 wpm).
struct Speaker {
  std::string language;
  std::string voice;  // the template's voice
  std::string other;  // the voice that speaks the audio
  int rate;
};

const std::vector<Speaker>& speakers() {
  static const std::vector<Speaker> value = {{"en", "en-us", "en-us+f3", 140},
                                             {"fr", "fr", "fr+m3", 210},
                                             {"de", "de", "de+f2", 150},
                                             {"es", "es", "es+m2", 200}};
  return value;
}

std::vector<double> espeakErrors(const Speaker& speaker) {
  std::vector<double> errors;
  for (const auto& sentence : test::sentences(speaker.language)) {
    const speech::Utterance truth =
        test::espeak().synthesize({.text = sentence, .voice = speaker.other, .rate = speaker.rate});
    const speech::Utterance aligned =
        speech::alignText(test::espeak(), {truth.sample_rate, truth.pcm}, sentence, speaker.voice);
    const auto e = test::espeakBoundaryErrors(aligned, truth);
    EXPECT_GE(e.size() + 3, test::spokenPhonemes(truth).size()) << sentence;
    errors.insert(errors.end(), e.begin(), e.end());
  }
  return errors;
}

// Floors: the goal itself (median 20 ms, 90th percentile 50 ms); measured when the aligner was
// written: medians 1-4 ms, 90th percentiles 3-22 ms (en-us+f3 the hardest: another sex and rate).
TEST(ForcedAlignment, EspeakAudioOfAnotherVoiceAndRate) {
  for (const Speaker& speaker : speakers()) {
    const auto errors = espeakErrors(speaker);
    ASSERT_GT(errors.size(), 100u) << speaker.language;
    const double median = test::quantile(errors, 0.5), p90 = test::quantile(errors, 0.9);
    std::cout << "[ figure ] alignment " << speaker.other << " at " << speaker.rate << " wpm on a "
              << speaker.voice << " template: " << errors.size() << " boundaries, median " << median * 1000
              << " ms, 90th percentile " << p90 * 1000 << " ms\n";
    EXPECT_LE(median, 0.020) << speaker.language;
    EXPECT_LE(p90, 0.050) << speaker.language;
  }
}

// The demo's reference times run about 0.15-0.2 s ahead of its audio (its first burst, "g", is at
// 0.38 s in the audio and 0.22 s + closure in the file; its one pause is 0.30 s long in the audio and
// 0.22 s in the file), so the figure is given as is and after the best constant shift (-0.3..0.3 s,
// 10 ms steps). The floors are the figures measured when the aligner was written plus about 25 %:
// far from the goal (20 ms median, 50 ms 90th percentile), they catch regressions only.
TEST(ForcedAlignment, RecordedDemo) {
  MIEN_REQUIRE_SHARED_DATA(demo, "crystal-ttvs/Demo");
  const auto reference = test::readDemoReference(demo / "demoEnglish.txt");
  ASSERT_EQ(reference.size(), 39u);
  const speech::Audio audio = speech::readAudioFile(demo / "demoEnglish.wav");
  const speech::Utterance aligned = speech::alignText(test::espeak(), audio, test::kDemoEnglishText, "en-us");
  const auto& table = test::speechAssets().table("en");
  const auto errors = test::demoBoundaryErrors(aligned, reference, table);
  ASSERT_GT(errors.size(), 30u);
  double best_shift = 0, best_median = 1e9, best_p90 = 0;
  for (int ms = -300; ms <= 300; ms += 10) {
    auto shifted = reference;
    for (auto& p : shifted) p.start += ms / 1000.0, p.end += ms / 1000.0;
    const auto e = test::demoBoundaryErrors(aligned, shifted, table);
    if (test::quantile(e, 0.5) < best_median) {
      best_median = test::quantile(e, 0.5), best_p90 = test::quantile(e, 0.9), best_shift = ms / 1000.0;
    }
  }
  const double median = test::quantile(errors, 0.5), p90 = test::quantile(errors, 0.9);
  std::cout << "[ figure ] alignment on demoEnglish.wav: " << errors.size() << " boundaries, median "
            << median * 1000 << " ms, 90th percentile " << p90 * 1000 << " ms; reference shifted by "
            << best_shift * 1000 << " ms: median " << best_median * 1000 << " ms, 90th percentile "
            << best_p90 * 1000 << " ms\n";
  EXPECT_LE(median, 0.265);
  EXPECT_LE(p90, 0.430);
  EXPECT_LE(best_median, 0.100);
}

// Acoustic landmarks of demoEnglish.wav, read off its waveform in 5 ms steps (RMS and zero
// crossings): voicing onsets after a burst or a pause, the edges of the one long fricative, and the
// pause. Each names the phoneme of the espeak-ng rendering that starts there (its n-th occurrence).
struct Landmark {
  const char* phoneme;  // espeak-ng mnemonic ("_" any pause)
  int occurrence;       // 0-based among the phonemes of that name
  double time;          // seconds
};
constexpr Landmark kDemoLandmarks[] = {
    {"E", 0, 0.420},   // "Getting": voicing after the g burst (0.395)
    {"s", 0, 1.200},   // "something": frication starts
    {"V", 0, 1.385},   // and ends
    {"_", 0, 1.755},   // the pause: silence from here
    {"j", 0, 2.085},   // "you": voicing after the pause
    {"u:", 1, 2.310},  // "do": voicing after the d burst (2.285)
    {"eI", 0, 3.055},  // "take": voicing after the t burst (3.010)
    {"l", 0, 3.245},   // "lightly": voicing after the k burst (3.180)
};

TEST(ForcedAlignment, RecordedDemoLandmarks) {
  MIEN_REQUIRE_SHARED_DATA(demo, "crystal-ttvs/Demo");
  const speech::Audio audio = speech::readAudioFile(demo / "demoEnglish.wav");
  const speech::Utterance aligned = speech::alignText(test::espeak(), audio, test::kDemoEnglishText, "en-us");
  std::vector<double> errors;
  for (const Landmark& landmark : kDemoLandmarks) {
    int seen = 0;
    for (std::size_t i = 1; i < aligned.phonemes.size(); ++i) {
      const auto& p = aligned.phonemes[i];
      const bool named = std::string_view(landmark.phoneme) == "_" ? test::isPause(p.phoneme)
                                                                   : p.phoneme == landmark.phoneme;
      if (!named || seen++ != landmark.occurrence) continue;
      errors.push_back(std::abs(aligned.seconds(p.start) - landmark.time));
      std::cout << "  landmark " << landmark.phoneme << " at " << landmark.time << " s: aligned "
                << aligned.seconds(p.start) << " s\n";
      break;
    }
  }
  ASSERT_EQ(errors.size(), std::size(kDemoLandmarks));
  std::cout << "[ figure ] alignment on demoEnglish.wav's " << errors.size() << " acoustic landmarks: median "
            << test::quantile(errors, 0.5) * 1000 << " ms, worst " << test::quantile(errors, 1.0) * 1000
            << " ms\n";
  EXPECT_LE(test::quantile(errors, 0.5), 0.040);
}

TEST(ForcedAlignment, SilenceIsRejected) {
  try {
    speech::alignText(test::espeak(), {16000, std::vector<std::int16_t>(16000, 0)}, "hello", "en");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "speech::alignText(): audio, expected speech (a frame within 35 dB of the loudest) but got silence");
  }
}

}  // namespace
