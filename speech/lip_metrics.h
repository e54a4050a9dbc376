// How well a FAP track follows its audio: one definition shared by the tests and the benchmarks.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "face/fap_file.h"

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

}  // namespace mien::speech
