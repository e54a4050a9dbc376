// Forced alignment (speech/align.h), both methods: on espeak-ng audio in four languages, spoken by
// another voice at another rate than the template (true timings known), and on the recorded Crystal
// TTVS demo against mien's annotation of it and against its own reference file.
#include <gtest/gtest.h>

#include <iostream>

#include "config/error.h"
#include "speech/align.h"
#include "speech/audio_file.h"
#include "speech/sphinx.h"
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

speech::AlignmentOptions withMethod(speech::AlignmentMethod method) {
  speech::AlignmentOptions options;
  options.method = method;
  return options;
}

// Boundary errors of `method` over the test sentences of `speaker`'s language; phonemes matched by
// name (the template warp names them as espeak-ng does) or by viseme (the acoustic model's phones).
std::vector<double> espeakErrors(const Speaker& speaker, speech::AlignmentMethod method, bool by_viseme) {
  std::vector<double> errors;
  const auto& table = test::speechAssets().table(speaker.language);
  for (const auto& sentence : test::sentences(speaker.language)) {
    const speech::Utterance truth =
        test::espeak().synthesize({.text = sentence, .voice = speaker.other, .rate = speaker.rate});
    const speech::Utterance aligned = speech::alignText(test::espeak(), {truth.sample_rate, truth.pcm},
                                                        sentence, speaker.voice, withMethod(method));
    const auto e = by_viseme ? test::espeakBoundaryErrorsByViseme(aligned, truth, table)
                             : test::espeakBoundaryErrors(aligned, truth);
    EXPECT_GE(e.size() + (by_viseme ? 6 : 3), test::spokenPhonemes(truth).size()) << sentence;
    errors.insert(errors.end(), e.begin(), e.end());
  }
  return errors;
}

// The template warp on espeak-ng audio. Floors: the goal itself (median 20 ms, 90th percentile
// 50 ms); measured: medians 1-4 ms, 90th percentiles 3-22 ms (en-us+f3 the hardest: another sex and
// rate).
TEST(ForcedAlignment, TemplateWarpOnEspeakAudioOfAnotherVoiceAndRate) {
  for (const Speaker& speaker : speakers()) {
    const auto errors = espeakErrors(speaker, speech::AlignmentMethod::kTemplateWarp, false);
    ASSERT_GT(errors.size(), 100u) << speaker.language;
    const double median = test::quantile(errors, 0.5), p90 = test::quantile(errors, 0.9);
    std::cout << "[ figure ] template-warp alignment " << speaker.other << " at " << speaker.rate
              << " wpm on a " << speaker.voice << " template: " << errors.size() << " boundaries, median "
              << median * 1000 << " ms, 90th percentile " << p90 * 1000 << " ms\n";
    EXPECT_LE(median, 0.020) << speaker.language;
    EXPECT_LE(p90, 0.050) << speaker.language;
  }
}

// English through the acoustic model on espeak-ng audio: a formant voice the model never heard, so
// this measures robustness, not the model's home ground (recorded speech, below). Phonemes matched
// by viseme, for both methods alike. Floors: measured (en-us+f3 at 140 wpm: median 18 ms, 90th
// percentile 54 ms) plus about 25 %.
TEST(ForcedAlignment, AcousticModelOnEspeakAudio) {
  const Speaker& speaker = speakers().front();
  const auto model = espeakErrors(speaker, speech::AlignmentMethod::kAcousticModel, true);
  const auto warp = espeakErrors(speaker, speech::AlignmentMethod::kTemplateWarp, true);
  ASSERT_GT(model.size(), 250u);
  const double median = test::quantile(model, 0.5), p90 = test::quantile(model, 0.9);
  std::cout << "[ figure ] acoustic-model alignment " << speaker.other << " at " << speaker.rate
            << " wpm: " << model.size() << " boundaries, median " << median * 1000 << " ms, 90th percentile "
            << p90 * 1000 << " ms (template warp, matched alike: " << warp.size() << " boundaries, median "
            << test::quantile(warp, 0.5) * 1000 << " ms, 90th percentile " << test::quantile(warp, 0.9) * 1000
            << " ms)\n";
  EXPECT_LE(median, 0.023);
  EXPECT_LE(p90, 0.068);
}

struct DemoFigures {
  double median = 0, p90 = 0;                             // against mien's annotation
  std::size_t boundaries = 0;                             // of the annotation's, matched
  double file_median = 0, file_p90 = 0;                   // against demoEnglish.txt as it is
  double shift = 0, shifted_median = 0, shifted_p90 = 0;  // and shifted by its best constant
};

DemoFigures demoFigures(const speech::Utterance& aligned, const std::filesystem::path& demo) {
  const auto& table = test::speechAssets().table("en");
  DemoFigures f;
  const auto errors =
      test::annotatedBoundaryErrors(aligned, test::readDemoAnnotation(), table, &f.boundaries);
  f.median = test::quantile(errors, 0.5);
  f.p90 = test::quantile(errors, 0.9);
  const auto reference = test::readDemoReference(demo / "demoEnglish.txt");
  const auto file = test::demoBoundaryErrors(aligned, reference, table);
  f.file_median = test::quantile(file, 0.5);
  f.file_p90 = test::quantile(file, 0.9);
  f.shifted_median = 1e9;
  for (int ms = -300; ms <= 300; ms += 10) {
    auto shifted = reference;
    for (auto& p : shifted) p.start += ms / 1000.0, p.end += ms / 1000.0;
    const auto e = test::demoBoundaryErrors(aligned, shifted, table);
    if (test::quantile(e, 0.5) < f.shifted_median) {
      f.shifted_median = test::quantile(e, 0.5), f.shifted_p90 = test::quantile(e, 0.9),
      f.shift = ms / 1000.0;
    }
  }
  return f;
}

void printDemo(const char* method, const DemoFigures& f) {
  std::cout << "[ figure ] " << method << " alignment on demoEnglish.wav: " << f.boundaries
            << " annotated boundaries, median " << f.median * 1000 << " ms, 90th percentile " << f.p90 * 1000
            << " ms; against demoEnglish.txt: median " << f.file_median * 1000 << " ms, 90th percentile "
            << f.file_p90 * 1000 << " ms, shifted by " << f.shift * 1000 << " ms: median "
            << f.shifted_median * 1000 << " ms, 90th percentile " << f.shifted_p90 * 1000 << " ms\n";
}

// The recorded demo against mien's annotation (tests/data/speech/demoEnglish.boundaries.yaml, 32
// boundaries read off the waveform), and against the demo's own demoEnglish.txt as it is and after
// its best constant shift (-0.3..0.3 s, 10 ms steps). The file is not a timing of this audio: its
// durations sum to 3.62 s with a 0.22 s lead and a 0.22 s pause, while the audio's first burst is at
// 0.395 s, its pause lasts 0.335 s and its offsets against the audio change inside phrases; so the
// goal is enforced against the annotation only. English's method (the acoustic model) must meet the
// goal (median 20 ms, 90th percentile 50 ms; measured 15 and 35 ms); the template warp's floors are
// its measured figures (31 and 139 ms) plus about 25 % (regressions only).
TEST(ForcedAlignment, RecordedDemo) {
  MIEN_REQUIRE_SHARED_DATA(demo, "crystal-ttvs/Demo");
  const speech::Audio audio = speech::readAudioFile(demo / "demoEnglish.wav");
  const auto model =
      demoFigures(speech::alignText(test::espeak(), audio, test::kDemoEnglishText, "en-us"), demo);
  const auto warp = demoFigures(speech::alignText(test::espeak(), audio, test::kDemoEnglishText, "en-us",
                                                  withMethod(speech::AlignmentMethod::kTemplateWarp)),
                                demo);
  printDemo("acoustic-model", model);
  printDemo("template-warp", warp);
  EXPECT_GE(model.boundaries, 30u);
  EXPECT_LE(model.median, 0.020);
  EXPECT_LE(model.p90, 0.050);
  EXPECT_GE(warp.boundaries, 28u);
  EXPECT_LE(warp.median, 0.040);
  EXPECT_LE(warp.p90, 0.175);
}

TEST(ForcedAlignment, WordsAndSentenceComeFromTheText) {
  const speech::Utterance truth =
      test::espeak().synthesize({.text = "Hello, brave new world.", .voice = "en-us+f3"});
  const speech::Utterance aligned =
      speech::alignText(test::espeak(), {truth.sample_rate, truth.pcm}, "Hello, brave new world.", "en-us");
  ASSERT_EQ(aligned.words.size(), 4u);
  EXPECT_EQ(aligned.words[0].text, "Hello");
  EXPECT_EQ(aligned.words[3].text, "world");
  for (std::size_t k = 0; k < aligned.words.size(); ++k) {
    EXPECT_LT(aligned.words[k].start, aligned.words[k].end);
    if (k) {
      EXPECT_LE(aligned.words[k - 1].end, aligned.words[k].start);
    }
    // Each word's time lies within 60 ms of espeak-ng's own.
    EXPECT_NEAR(aligned.seconds(aligned.words[k].start), truth.seconds(truth.words[k].start), 0.06) << k;
  }
  ASSERT_EQ(aligned.sentences.size(), 1u);
  EXPECT_EQ(aligned.sentences[0].text, "Hello, brave new world.");
  // Phonemes cover the audio contiguously.
  std::int64_t at = 0;
  for (const auto& p : aligned.phonemes) {
    EXPECT_EQ(p.start, at);
    at = p.start + p.duration;
  }
  EXPECT_EQ(at, static_cast<std::int64_t>(truth.pcm.size()));
}

// The annotation's scoring on a case worked by hand (times in seconds at 100 Hz).
TEST(ForcedAlignment, AnnotationScoringByHand) {
  test::DemoAnnotation annotation;
  annotation.phones = {"m", "aa", "ey"};
  annotation.boundaries = {{1, false, 0.10}, {2, false, 0.20}, {2, true, 0.40}};
  speech::Utterance aligned;
  aligned.sample_rate = 100;
  aligned.pcm.resize(50);
  aligned.phonemes = {{"_:", 0, 5}, {"m", 5, 7}, {"A:", 12, 9}, {"eI", 21, 17}, {"_:", 38, 12}};
  const auto errors = test::annotatedBoundaryErrors(aligned, annotation, test::speechAssets().table("en"));
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NEAR(errors[0], 0.02, 1e-9);  // aa: 0.12 against 0.10
  EXPECT_NEAR(errors[1], 0.01, 1e-9);  // ey: 0.21 against 0.20
  EXPECT_NEAR(errors[2], 0.02, 1e-9);  // ey's end: 0.38 against 0.40
  // Unknown before the first boundary and after the last; ey's second half takes its end viseme.
  EXPECT_EQ(test::annotatedVisemeFrames(annotation, 10, 0.05),
            (std::vector<int>{-1, -1, 10, 10, 11, 11, 12, 12, -1, -1}));
  std::size_t known = 0;
  EXPECT_DOUBLE_EQ(test::knownAgreement({0, 0, 10, 5, 11, 11, 12, 0, 0, 0},
                                        {-1, -1, 10, 10, 11, 11, 12, 12, -1, -1}, &known),
                   4.0 / 6.0);
  EXPECT_EQ(known, 6u);
}

// The committed annotation is well formed: phone indices in range, times increasing.
TEST(ForcedAlignment, DemoAnnotationIsWellFormed) {
  const test::DemoAnnotation annotation = test::readDemoAnnotation();
  ASSERT_EQ(annotation.phones.size(), 39u);
  ASSERT_EQ(annotation.boundaries.size(), 32u);
  for (std::size_t k = 0; k < annotation.boundaries.size(); ++k) {
    EXPECT_LT(annotation.boundaries[k].phone, annotation.phones.size()) << k;
    if (k) {
      EXPECT_GT(annotation.boundaries[k].time, annotation.boundaries[k - 1].time) << k;
    }
  }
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
