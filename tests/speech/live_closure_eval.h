// Shared by the streaming tests and benchmarks: audio streamed through speech::StreamingLipSync as a
// live session streams it, and the legibility figure of the result (speech::LipClosureCount) against
// espeak-ng's own phoneme times or the Crystal TTVS demo's annotation.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "speech/audio_file.h"
#include "speech/lip_metrics.h"
#include "speech/streaming_lipsync.h"
#include "tests/speech/alignment_eval.h"
#include "tests/speech/speech_fixtures.h"

namespace mien::test {

inline const speech::VisemeModel& shippedVisemeModel() {
  static const speech::VisemeModel value = speech::loadShippedVisemeModel();
  return value;
}

// Streams `audio` in `chunk`-second pieces; frame i (at i / 25 s) is made as soon as the stream is
// ready for it, as a live session makes it. `language`: its phoneme table ("en" without a
// transcript). With `transcript`: espeak-ng's rendering of the audio's text, aligned to as it comes.
// Throws std::logic_error when the stream refuses a chunk or a frame, or makes fewer frames than the
// audio lasts (a failure in a test and a benchmark alike).
inline face::FapSequence streamLive(const speech::Audio& audio, const std::string& language, double chunk,
                                    speech::StreamingOptions options = {},
                                    const speech::ExpressionInput& expression = {},
                                    const speech::Utterance* transcript = nullptr) {
  speech::StreamingLipSync stream(shippedVisemeModel(), speechAssets().lipsync,
                                  speechAssets().table(language), audio.sample_rate, options, transcript);
  face::FapSequence track;
  track.fps = 25;
  const auto step = static_cast<std::size_t>(chunk * audio.sample_rate);
  const double duration = static_cast<double>(audio.pcm.size()) / audio.sample_rate;
  const auto frames = static_cast<std::size_t>(std::ceil(duration * 25 - 1e-9));
  for (std::size_t at = 0; at < audio.pcm.size(); at += step) {
    const std::size_t count = std::min(step, audio.pcm.size() - at);
    if (!stream.push(std::span(audio.pcm).subspan(at, count)))
      throw std::logic_error("streamLive: chunk refused");
    if (at + count == audio.pcm.size()) stream.finish();
    while (track.frames.size() < frames && static_cast<double>(track.frames.size()) / 25 <= stream.ready()) {
      face::FapFrame frame;
      if (!stream.frame(static_cast<double>(track.frames.size()) / 25, expression, frame))
        throw std::logic_error("streamLive: frame refused");
      track.frames.push_back(frame);
    }
  }
  if (track.frames.size() != frames) throw std::logic_error("streamLive: frames missing");
  return track;
}

// espeak-ng's phonemes of `truth` as the reference of speech::LipClosureCount.
inline std::vector<speech::ReferencePhoneme> referenceOf(const speech::Utterance& truth) {
  std::vector<speech::ReferencePhoneme> out;
  for (const auto& p : truth.phonemes)
    out.push_back({truth.seconds(p.start), truth.seconds(p.start + p.duration), isBilabial(p.phoneme),
                   isPause(p.phoneme)});
  return out;
}

// The demo's phones whose span the annotation (demoEnglish.boundaries.yaml) fixes: a phone's start
// to the next phone's start (or its own end, where annotated); its bilabials are ARPAbet p, b, m.
inline std::vector<speech::ReferencePhoneme> annotatedDemoReference(const DemoAnnotation& annotation) {
  std::vector<double> start(annotation.phones.size(), -1), end(annotation.phones.size(), -1);
  for (const AnnotatedBoundary& b : annotation.boundaries) (b.end ? end : start)[b.phone] = b.time;
  std::vector<speech::ReferencePhoneme> out;
  for (std::size_t i = 0; i < annotation.phones.size(); ++i) {
    const double stop = end[i] >= 0 ? end[i] : i + 1 < start.size() ? start[i + 1] : -1;
    if (start[i] < 0 || stop <= start[i]) continue;
    const std::string& label = annotation.phones[i];
    out.push_back({start[i], stop, label == "p" || label == "b" || label == "m", false});
  }
  return out;
}

// Voices neither the recogniser's training (config/speech/viseme_corpus.txt) nor its tuning
// (en+f2, en-us+m4: speech/viseme_recognizer.h) used, for the live English figures.
inline const std::vector<std::string> kHeldOutEnglishVoices = {"en-us+f3", "en+m3"};

// The English test sentences spoken by `voice` (espeak-ng: their phoneme times are the truth).
inline std::vector<speech::Utterance> englishSpeech(const std::string& voice) {
  std::vector<speech::Utterance> out;
  for (const auto& sentence : sentences("en"))
    out.push_back(espeak().synthesize({.text = sentence, .voice = voice}));
  return out;
}

// `truths` streamed in 100 ms chunks with no transcript: the lips against their phoneme times.
inline speech::LipClosureCount liveClosures(const std::vector<speech::Utterance>& truths,
                                            speech::StreamingOptions options = {}) {
  speech::LipClosureCount count;
  for (const speech::Utterance& truth : truths) {
    const face::FapSequence track = streamLive({truth.sample_rate, truth.pcm}, "en", 0.1, options);
    count.add(track, referenceOf(truth), speechAssets().lipsync.visemes().legibility);
  }
  return count;
}

// Floors of the live English figure on kHeldOutEnglishVoices without a transcript
// (streaming_lipsync_test.cpp and voice_bench.cpp): measured 74-75 of 84 bilabials (88-89 %) and
// false closures 8 of 634 phonemes (1.3 %) (espeak-ng's run-to-run rendering moves a bilabial or
// two); the floor is that less 6 points (5 of the 84 bilabials), the ceiling about 3 points over it.
inline constexpr double kLiveClosureFloor = 0.82;
inline constexpr double kLiveFalseClosureCeiling = 0.04;

// The recorded demo (demoEnglish.wav) streamed in 100 ms chunks against the annotation.
inline speech::LipClosureCount demoLiveClosures(const std::filesystem::path& demo,
                                                speech::StreamingOptions options = {}) {
  const speech::Audio audio = speech::readAudioFile(demo / "demoEnglish.wav");
  const face::FapSequence track = streamLive(audio, "en", 0.1, options);
  speech::LipClosureCount count;
  count.add(track, annotatedDemoReference(readDemoAnnotation()), speechAssets().lipsync.visemes().legibility);
  return count;
}

}  // namespace mien::test
