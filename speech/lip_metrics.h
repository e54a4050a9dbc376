// How well a FAP track follows its audio: one definition shared by the tests and the benchmarks.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "face/fap_file.h"
#include "speech/speech_config.h"

namespace mien::speech {

// Pearson's r between jaw opening (FAP 3, open_jaw) and the audio's loudness, pooled over every
// track added: frame i of a track (at i / fps seconds) is paired with the RMS of the samples in a
// window of one frame period (1 / fps seconds) centred on it, cut at the ends of the audio.
class JawLoudness {
 public:
  void add(const face::FapSequence& track, std::span<const std::int16_t> pcm, int sample_rate);
  // r over the frames added so far; 0 when fewer than two frames or either side is constant.
  double r() const;
  std::size_t frames() const { return jaw_.size(); }

 private:
  std::vector<double> jaw_;       // FAP 3, MNS FAPU
  std::vector<double> loudness_;  // RMS, 16-bit sample units
};

// r of one track against its audio (JawLoudness with one track).
double jawLoudnessCorrelation(const face::FapSequence& track, std::span<const std::int16_t> pcm,
                              int sample_rate);

// Whether the lips are closed in some frame of `track` (frame i at i / fps seconds) whose time lies
// in [start, end] seconds: the inner lips together (|innerLipGap| of speech/lipsync.h below
// kLipsTogether MNS FAPU) and open_jaw (FAP 3) within `rules.closure_jaw_max`, what the bilabial
// legibility constraint demands (speech/lipsync.h).
inline constexpr double kLipsTogether = 2.0;
bool lipsClosedWithin(const face::FapSequence& track, double start, double end,
                      const LegibilityConfig& rules);

// A phoneme of the reference a track is scored against: its span in seconds and whether it is a
// bilabial (p, b, m) or a pause.
struct ReferencePhoneme {
  double start = 0, end = 0;
  bool bilabial = false;
  bool pause = false;
};

// The legibility of lip-sync from audio, one definition for the tests and the benchmarks: of the
// reference's bilabials, how many the lips close on (lipsClosedWithin the phoneme widened by
// kClosureSlack each side: a closure may lead or trail by a frame), and of its other phonemes of
// kOtherMinSeconds or more, how many the lips close on all the same (false closures: within the
// phoneme's middle, half of kClosureSlack in from each end).
struct LipClosureCount {
  static constexpr double kClosureSlack = 0.02;     // seconds
  static constexpr double kOtherMinSeconds = 0.04;  // shorter phonemes are not scored as others
  int bilabials = 0, closed = 0;
  int others = 0, others_closed = 0;

  void add(const face::FapSequence& track, std::span<const ReferencePhoneme> reference,
           const LegibilityConfig& rules);
  void add(const LipClosureCount& more);
  double closedShare() const { return bilabials ? static_cast<double>(closed) / bilabials : 0.0; }
  double falseShare() const { return others ? static_cast<double>(others_closed) / others : 0.0; }
};

}  // namespace mien::speech
