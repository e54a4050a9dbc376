// Mel-frequency cepstral coefficients of speech: the acoustic features of forced alignment
// (speech/align.h) and of viseme recognition from audio alone (speech/viseme_recognizer.h).
//
// The classic front end (Davis & Mermelstein 1980, "Comparison of parametric representations for
// monosyllabic word recognition", IEEE Trans. ASSP 28(4); parameters as in the HTK Book 3.4 §5.4):
//   audio resampled to 16 kHz; pre-emphasis x[n] − 0.97 x[n−1]; 25 ms Hamming windows every
//   `step` seconds (window k centred at k · step); 512-point FFT power spectrum; 26 triangular
//   filters equally spaced on the mel scale m = 2595 log10(1 + f / 700) from 60 to 7600 Hz;
//   log filter energies (floored at 1e-10); DCT-II to cepstra c1..c12, liftered by
//   1 + 11 sin(π n / 22); plus c0 (the log energy of the frame).
//   Then deltas by regression over ±2 frames (HTK eq. 5.16), and cepstral mean and variance
//   normalisation over the utterance, so that two speakers, microphones and levels compare.
// A frame row is 26 numbers: c0..c12, then their deltas.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace mien::speech {

inline constexpr int kMfccRate = 16000;              // Hz, the analysis rate
inline constexpr int kMfccCepstra = 13;              // c0..c12
inline constexpr int kMfccWidth = 2 * kMfccCepstra;  // numbers per frame

struct MfccFrames {
  double step = 0.01;       // seconds between frames; frame k is centred at k · step
  std::vector<float> rows;  // frames × kMfccWidth, row-major
  std::size_t count() const { return rows.size() / kMfccWidth; }
  std::span<const float> frame(std::size_t k) const { return {rows.data() + k * kMfccWidth, kMfccWidth}; }
};

// Features of mono `pcm` at `sample_rate` Hz (resampled to kMfccRate first when it differs), one
// frame every `step` seconds; `normalise` applies the per-utterance mean and variance
// normalisation. Throws RuntimeError when resampling fails.
MfccFrames computeMfcc(std::span<const std::int16_t> pcm, int sample_rate, double step,
                       bool normalise = true);

// Log energy (dB, re full scale) of each frame, before normalisation: the loudness envelope.
std::vector<float> frameLogEnergy(std::span<const std::int16_t> pcm, int sample_rate, double step);

}  // namespace mien::speech
