#include "speech/loudness.h"

#include <algorithm>
#include <cmath>

namespace mien::speech {

double windowRms(std::span<const std::int16_t> pcm, int sample_rate, double centre) {
  const double half = 0.5 * kLoudnessWindow * sample_rate;
  const double middle = centre * sample_rate;
  const auto size = static_cast<std::ptrdiff_t>(pcm.size());
  const auto begin = std::clamp<std::ptrdiff_t>(std::llround(middle - half), 0, size);
  const auto end = std::clamp<std::ptrdiff_t>(std::llround(middle + half), 0, size);
  if (end <= begin) return 0.0;
  double sum = 0;
  for (std::ptrdiff_t i = begin; i < end; ++i) {
    const double s = pcm[static_cast<std::size_t>(i)];
    sum += s * s;
  }
  return std::sqrt(sum / static_cast<double>(end - begin));
}

double loudnessLevel(double rms, double reference, double range_db) {
  if (!(rms > 0) || !(reference > 0)) return 0.0;
  return std::clamp(1.0 + 20.0 * std::log10(rms / reference) / range_db, 0.0, 1.0);
}

void smoothLoudness(std::span<const float> levels, double sigma, std::span<float> out) {
  const auto n = static_cast<std::ptrdiff_t>(levels.size());
  if (!(sigma > 0)) {
    std::copy(levels.begin(), levels.end(), out.begin());
    return;
  }
  const double s = sigma / kLoudnessStep;  // in steps
  const auto radius = static_cast<std::ptrdiff_t>(std::ceil(3 * s));
  for (std::ptrdiff_t k = 0; k < n; ++k) {
    double sum = 0, weights = 0;
    for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, k - radius); j <= std::min(n - 1, k + radius); ++j) {
      const double d = static_cast<double>(j - k) / s;
      const double w = std::exp(-0.5 * d * d);
      sum += w * levels[static_cast<std::size_t>(j)];
      weights += w;
    }
    out[static_cast<std::size_t>(k)] = static_cast<float>(sum / weights);
  }
}

std::vector<float> loudnessEnvelope(std::span<const std::int16_t> pcm, int sample_rate,
                                    const JawLoudnessConfig& config) {
  if (pcm.empty() || sample_rate <= 0) return {};
  const double duration = static_cast<double>(pcm.size()) / sample_rate;
  const auto count = static_cast<std::size_t>(std::floor(duration / kLoudnessStep)) + 1;
  std::vector<float> rms(count);
  for (std::size_t k = 0; k < count; ++k)
    rms[k] = static_cast<float>(windowRms(pcm, sample_rate, static_cast<double>(k) * kLoudnessStep));
  std::vector<float> sorted = rms;
  const auto at = static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(count - 1));
  std::nth_element(sorted.begin(), sorted.begin() + at, sorted.end());
  const double reference = sorted[static_cast<std::size_t>(at)];
  if (!(reference > 0)) return {};  // silent audio says nothing about loudness
  std::vector<float> levels(count);
  for (std::size_t k = 0; k < count; ++k)
    levels[k] = static_cast<float>(loudnessLevel(rms[k], reference, config.range_db));
  std::vector<float> out(count);
  smoothLoudness(levels, config.smoothing, out);
  return out;
}

}  // namespace mien::speech
