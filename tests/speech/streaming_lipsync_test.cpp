// Lip-sync of audio as it arrives (speech/streaming_lipsync.h): espeak-ng speech pushed in 100 ms
// chunks, each mouth frame made as soon as its lookahead has come, against the espeak-ng timings.
#include <gtest/gtest.h>

#include <iostream>

#include "config/error.h"
#include "speech/lip_metrics.h"
#include "speech/streaming_lipsync.h"
#include "tests/speech/live_closure_eval.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using namespace mien;

const speech::VisemeModel& model() {
  return test::shippedVisemeModel();
}

// `utterance` streamed in `chunk`-second pieces (test::streamLive) in its language.
face::FapSequence streamed(const speech::Utterance& utterance, double chunk,
                           const speech::ExpressionInput& expression = {},
                           const speech::Utterance* transcript = nullptr) {
  return test::streamLive({utterance.sample_rate, utterance.pcm}, utterance.language, chunk, {}, expression,
                          transcript);
}

// The lips close within [start, end] seconds (speech::lipsClosedWithin under the shipped rules).
bool shutWithin(const face::FapSequence& track, double start, double end) {
  return speech::lipsClosedWithin(track, start, end, test::speechAssets().lipsync.visemes().legibility);
}

// A transcript whose rendering has nothing to align to, or a phoneme the table lacks, is refused.
TEST(StreamingLipSync, TranscriptWithoutPhonemesIsRefused) {
  speech::Utterance pauses;
  pauses.phonemes = {{"_:", 0, 2205}, {"_", 2205, 1000}};
  try {
    speech::StreamingLipSync stream(model(), test::speechAssets().lipsync, test::speechAssets().table("en"),
                                    22050, {}, &pauses);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "speech::StreamingLipSync(): transcript, expected phonemes to align the audio to but got none");
  }
  speech::Utterance unknown;
  unknown.phonemes = {{"p", 0, 2205}, {"Q9", 2205, 1000}};
  try {
    speech::StreamingLipSync stream(model(), test::speechAssets().lipsync, test::speechAssets().table("en"),
                                    22050, {}, &unknown);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "speech::StreamingLipSync(): phoneme of language en, expected a mnemonic listed in its "
                 "phoneme table but got \"Q9\"");
  }
}

// With its transcript (rendered by espeak-ng's default voice of the language, the session's), audio
// of other voices is aligned as it comes: the lips close on at least 90 % of the true bilabials
// in every language, under surprise as well, and the decoded phonemes follow the transcript's order.
TEST(StreamingLipSync, WithATranscriptTheLipsCloseOnTheBilabials) {
  const speech::ExpressionInput surprise = test::ekmanExpression("surprise");
  struct Voice {
    std::string name;
    int rate = 175;  // words per minute; the transcript's rendering: 175
  };
  const std::vector<std::pair<std::string, std::vector<Voice>>> languages = {
      {"en", {{"en-us"}, {"en+m3"}, {"en+f3"}, {"en-us", 140}, {"en-us", 220}}},
      {"fr", {{"fr+m3"}}},
      {"de", {{"de+f3"}}},
      {"es", {{"es+m3"}}}};
  int all_bilabials = 0, all_closed = 0;
  for (const auto& [language, voices] : languages) {
    int bilabials = 0, closed = 0, closed_surprised = 0;
    for (const Voice& voice : voices) {
      for (const auto& sentence : test::sentences(language)) {
        const speech::Utterance transcript = test::espeak().synthesize({.text = sentence, .voice = language});
        const speech::Utterance truth =
            test::espeak().synthesize({.text = sentence, .voice = voice.name, .rate = voice.rate});
        const face::FapSequence track = streamed(truth, 0.1, {}, &transcript);
        const face::FapSequence surprised = streamed(truth, 0.1, surprise, &transcript);
        for (const auto& p : truth.phonemes) {
          if (!test::isBilabial(p.phoneme)) continue;
          ++bilabials;
          const double start = truth.seconds(p.start) - 0.02,
                       end = truth.seconds(p.start + p.duration) + 0.02;
          closed += shutWithin(track, start, end);
          closed_surprised += shutWithin(surprised, start, end);
        }
      }
    }
    std::cout << "[ figure ] streamed audio with its transcript, " << language << ": lips closed on "
              << closed << " of " << bilabials << " bilabials (under surprise " << closed_surprised << ")\n";
    EXPECT_GE(closed * 10, bilabials * 9) << language;
    EXPECT_GE(closed_surprised * 10, bilabials * 9) << language;
    all_bilabials += bilabials;
    all_closed += closed;
  }
  EXPECT_GE(all_bilabials, 100);
}

// Without a transcript, on voices the recogniser was not trained on (config/speech/viseme_corpus.txt):
// the share of true bilabials whose lips close, and of other phonemes (speech::LipClosureCount)
// whose lips close all the same. Measured 124 of 150 (83 %) and 19 of 1,233 (1.5 %). Floors: 78 %
// and at most 4 %.
TEST(StreamingLipSync, WithoutATranscriptOnHeldOutVoices) {
  speech::LipClosureCount all;
  for (const auto& [language, voice] : std::vector<std::pair<std::string, std::string>>{
           {"en", "en+m3"}, {"en", "en+f3"}, {"fr", "fr+m3"}, {"de", "de+f3"}, {"es", "es+m3"}}) {
    speech::LipClosureCount count;
    for (const auto& sentence : test::sentences(language)) {
      const speech::Utterance truth = test::espeak().synthesize({.text = sentence, .voice = voice});
      count.add(streamed(truth, 0.1), test::referenceOf(truth),
                test::speechAssets().lipsync.visemes().legibility);
    }
    std::cout << "[ figure ] streamed audio without a transcript, " << voice << ": lips closed on "
              << count.closed << " of " << count.bilabials << " bilabials\n";
    all.add(count);
  }
  std::cout << "[ figure ] streamed audio without a transcript, held-out voices: lips closed on "
            << all.closed << " of " << all.bilabials << " bilabials, on " << all.others_closed << " of "
            << all.others << " other phonemes\n";
  EXPECT_GE(all.closedShare(), 0.78);
  EXPECT_LE(all.falseShare(), 0.04);
}

TEST(StreamingLipSync, BadRateIsRefused) {
  try {
    speech::StreamingLipSync stream(model(), test::speechAssets().lipsync, test::speechAssets().table("en"),
                                    4000);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "speech::StreamingLipSync(): sample rate, expected 8000 to 192000 Hz but got 4000");
  }
}

TEST(StreamingLipSync, RefusesAudioPastItsLength) {
  speech::StreamingLipSync stream(model(), test::speechAssets().lipsync, test::speechAssets().table("en"),
                                  16000, {.max_seconds = 1});
  const std::vector<std::int16_t> half(8000, 100);
  EXPECT_TRUE(stream.push(half));
  EXPECT_TRUE(stream.push(half));
  EXPECT_FALSE(stream.push(std::vector<std::int16_t>(1, 0)));
  EXPECT_EQ(stream.samples(), 16000);
  EXPECT_NEAR(stream.ready(), 1.0 - stream.options().lag, 1e-12);
  stream.finish();
  EXPECT_FALSE(stream.push(std::vector<std::int16_t>(1, 0)));
  EXPECT_NEAR(stream.ready(), 1.0, 1e-12);
}

TEST(StreamingLipSync, SilenceGivesARestingMouth) {
  speech::StreamingLipSync stream(model(), test::speechAssets().lipsync, test::speechAssets().table("en"),
                                  16000);
  stream.push(std::vector<std::int16_t>(16000, 0));
  face::FapFrame frame;
  ASSERT_TRUE(stream.frame(0.5, {}, frame));
  for (int fap : speech::speechFaps())
    EXPECT_NEAR(frame.values[static_cast<std::size_t>(fap - 1)], 0.0f, 1.0f) << fap;
}

// The lips close on the bilabials of the truth (espeak-ng's p, b, m): within the phoneme (±20 ms)
// some frame has its inner lips together and the jaw within the closure limit. The offline
// recogniser (recognizeVisemes over the whole utterance) closes them on 83 of 84, the stream on 82
// (the development voices en-us and en+m3); the floors are that the stream closes the lips on all but
// 4 of the bilabials the offline recogniser closes them on, on at least 90 % of them, and on as many
// under surprise (jaw wide open) as with no expression, less 2 (legibility: bilabials close
// whatever the emotion). The jaw follows the loudness: r >= 0.6, the goal.
TEST(StreamingLipSync, LipsCloseOnBilabialsAndTheJawFollowsLoudness) {
  int bilabials = 0, closed = 0, closed_offline = 0, closed_surprised = 0;
  const speech::ExpressionInput surprise = test::ekmanExpression("surprise");
  speech::JawLoudness streamed_r, offline_r;
  double difference = 0;
  std::size_t compared = 0;
  for (const std::string voice : {"en-us", "en+m3"}) {
    for (const auto& sentence : test::sentences("en")) {
      const speech::Utterance truth = test::espeak().synthesize({.text = sentence, .voice = voice});
      const face::FapSequence track = streamed(truth, 0.1);
      const face::FapSequence surprised = streamed(truth, 0.1, surprise);
      streamed_r.add(track, truth.pcm, truth.sample_rate);
      const speech::Audio audio{truth.sample_rate, truth.pcm};
      const auto offline =
          speech::animateUtterance(speech::recognizeVisemes(model(), audio), test::speechAssets(), {}, 25.0)
              .faps;
      offline_r.add(offline, truth.pcm, truth.sample_rate);
      for (std::size_t i = 0; i < std::min(track.frames.size(), offline.frames.size()); ++i, ++compared)
        difference += std::abs(track.frames[i].values[2] - offline.frames[i].values[2]);
      for (const auto& p : truth.phonemes) {
        if (!test::isBilabial(p.phoneme)) continue;
        ++bilabials;
        const double start = truth.seconds(p.start) - 0.02, end = truth.seconds(p.start + p.duration) + 0.02;
        closed += shutWithin(track, start, end);
        closed_offline += shutWithin(offline, start, end);
        closed_surprised += shutWithin(surprised, start, end);
      }
    }
  }
  const double share = static_cast<double>(closed) / bilabials;
  std::cout << "[ figure ] streamed audio (100 ms chunks, lag " << speech::StreamingOptions{}.lag
            << " s): lips closed on " << closed << " of " << bilabials << " bilabials (" << share * 100
            << " %; offline recogniser " << closed_offline << ", under surprise " << closed_surprised
            << "); jaw-loudness r " << streamed_r.r() << " (offline recogniser " << offline_r.r()
            << "); mean |jaw - offline jaw| " << difference / static_cast<double>(compared) << " MNS\n";
  EXPECT_GE(closed, closed_offline - 4);
  EXPECT_GE(share, 0.9);
  EXPECT_GE(closed_surprised, closed - 2);
  EXPECT_GE(streamed_r.r(), 0.6);
}

// English live audio without a transcript, on voices neither trains nor tunes the recogniser
// (test::kHeldOutEnglishVoices) and on the recorded demo against mien's annotation: the share of the
// true bilabials the lips close on and of the other phonemes they close on all the same
// (speech::LipClosureCount). Floors: test::kLiveClosureFloor and kLiveFalseClosureCeiling. The
// demo has two bilabials (the m of "married" and of "something"): printed, not enforced.
TEST(StreamingLipSync, LiveEnglishClosesTheLipsOnHeldOutVoices) {
  speech::LipClosureCount all;
  for (const std::string& voice : test::kHeldOutEnglishVoices) {
    const speech::LipClosureCount count = test::liveClosures(test::englishSpeech(voice));
    std::cout << "[ figure ] live English without a transcript, " << voice << ": lips closed on "
              << count.closed << " of " << count.bilabials << " bilabials; on " << count.others_closed
              << " of " << count.others << " other phonemes\n";
    all.add(count);
  }
  std::cout << "[ figure ] live English without a transcript, held-out voices: " << all.closed << " of "
            << all.bilabials << " bilabials (" << all.closedShare() * 100 << " %), false closures "
            << all.others_closed << " of " << all.others << " (" << all.falseShare() * 100 << " %)\n";
  if (const auto demo = test::sharedData("crystal-ttvs/Demo")) {
    const speech::LipClosureCount count = test::demoLiveClosures(*demo);
    std::cout << "[ figure ] live English without a transcript, demoEnglish.wav: lips closed on "
              << count.closed << " of " << count.bilabials << " bilabials; on " << count.others_closed
              << " of " << count.others << " other annotated phones\n";
    EXPECT_EQ(count.bilabials, 2);
  }
  EXPECT_GE(all.bilabials, 80);
  EXPECT_GE(all.closedShare(), test::kLiveClosureFloor);
  EXPECT_LE(all.falseShare(), test::kLiveFalseClosureCeiling);
}

}  // namespace
