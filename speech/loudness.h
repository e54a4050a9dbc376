// The loudness envelope that drives part of the jaw (JawLoudnessConfig, speech/speech_config.h).
//
//   rms(k)  = RMS of the samples in the kLoudnessWindow seconds centred at k · kLoudnessStep
//             (cut at the ends of the audio), 16-bit sample units;
//   e(k)    = clamp(1 + 20 log10(rms(k) / reference) / range_db, 0, 1): 1 at the reference level,
//             0 at range_db below it (a decibel scale, as loudness is heard, not the RMS itself);
//   then a Gaussian of σ = smoothing seconds over k (cut at the ends, weights renormalised).
// The reference of a whole utterance is the 95th percentile of its rms(k) (a level the loud vowels
// reach, robust to one clipped peak); a live stream, whose future is unknown, uses the largest
// rms(k) so far (speech/streaming_lipsync.h).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "speech/speech_config.h"

namespace mien::speech {

inline constexpr double kLoudnessStep = 0.01;    // seconds between envelope values
inline constexpr double kLoudnessWindow = 0.03;  // seconds of audio each RMS covers

// rms(k) of `pcm` for the window centred at `centre` seconds.
double windowRms(std::span<const std::int16_t> pcm, int sample_rate, double centre);
// e of one rms against `reference` (both 16-bit units); 0 when either is 0.
double loudnessLevel(double rms, double reference, double range_db);
// The Gaussian smoothing above of `levels` (σ in seconds, one value every kLoudnessStep) into
// `out` (same size). σ = 0 copies. No allocation.
void smoothLoudness(std::span<const float> levels, double sigma, std::span<float> out);

// The whole envelope of an utterance: e at k · kLoudnessStep for k = 0 .. floor(duration / step).
// Empty for empty audio and for audio whose reference is 0 (mostly digital silence): no loudness
// to follow.
std::vector<float> loudnessEnvelope(std::span<const std::int16_t> pcm, int sample_rate,
                                    const JawLoudnessConfig& config);

}  // namespace mien::speech
