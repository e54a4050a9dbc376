#include "speech/lip_metrics.h"

#include <algorithm>
#include <cmath>

#include "speech/lipsync.h"

namespace mien::speech {

void JawLoudness::add(const face::FapSequence& track, std::span<const std::int16_t> pcm, int sample_rate) {
  const double window = sample_rate / track.fps;
  for (std::size_t i = 0; i < track.frames.size(); ++i) {
    const double centre = static_cast<double>(i) * window;
    const auto begin = static_cast<std::ptrdiff_t>(std::max(0.0, centre - window / 2));
    const auto end =
        std::min(static_cast<std::ptrdiff_t>(pcm.size()), static_cast<std::ptrdiff_t>(centre + window / 2));
    double sum = 0;
    for (std::ptrdiff_t k = begin; k < end; ++k) {
      const double s = pcm[static_cast<std::size_t>(k)];
      sum += s * s;
    }
    jaw_.push_back(track.frames[i].values[2]);
    loudness_.push_back(end > begin ? std::sqrt(sum / static_cast<double>(end - begin)) : 0.0);
  }
}

double JawLoudness::r() const {
  const std::size_t n = jaw_.size();
  if (n < 2) return 0;
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += jaw_[i];
    my += loudness_[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sxy += (jaw_[i] - mx) * (loudness_[i] - my);
    sxx += (jaw_[i] - mx) * (jaw_[i] - mx);
    syy += (loudness_[i] - my) * (loudness_[i] - my);
  }
  return sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

double jawLoudnessCorrelation(const face::FapSequence& track, std::span<const std::int16_t> pcm,
                              int sample_rate) {
  JawLoudness measure;
  measure.add(track, pcm, sample_rate);
  return measure.r();
}

bool lipsClosedWithin(const face::FapSequence& track, double start, double end,
                      const LegibilityConfig& rules) {
  for (std::size_t i = 0; i < track.frames.size(); ++i) {
    const double t = static_cast<double>(i) / track.fps;
    if (t < start || t > end) continue;
    const auto& f = track.frames[i].values;
    if (std::abs(innerLipGap(f, rules.neutral_lip_gap, rules.jaw_lip_coupling)) < kLipsTogether &&
        f[2] <= rules.closure_jaw_max + 1e-3)
      return true;
  }
  return false;
}

void LipClosureCount::add(const face::FapSequence& track, std::span<const ReferencePhoneme> reference,
                          const LegibilityConfig& rules) {
  for (const ReferencePhoneme& p : reference) {
    if (p.bilabial) {
      ++bilabials;
      closed += lipsClosedWithin(track, p.start - kClosureSlack, p.end + kClosureSlack, rules);
    } else if (!p.pause && p.end - p.start >= kOtherMinSeconds) {
      ++others;
      others_closed += lipsClosedWithin(track, p.start + kClosureSlack / 2, p.end - kClosureSlack / 2, rules);
    }
  }
}

void LipClosureCount::add(const LipClosureCount& more) {
  bilabials += more.bilabials;
  closed += more.closed;
  others += more.others;
  others_closed += more.others_closed;
}

}  // namespace mien::speech
