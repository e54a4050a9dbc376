#include "speech/streaming_lipsync.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string_view>

#include "config/error.h"
#include "speech/loudness.h"
#include "speech/mfcc.h"

namespace mien::speech {
namespace {

constexpr double kImpossible = -std::numeric_limits<double>::infinity();

bool isPause(std::string_view mnemonic) {
  return !mnemonic.empty() && mnemonic.front() == '_';
}

// Stops, whose closure is silent.
bool isStop(std::string_view mnemonic) {
  return mnemonic == "p" || mnemonic == "b" || mnemonic == "t" || mnemonic == "d" || mnemonic == "k" ||
         mnemonic == "g";
}

}  // namespace

StreamingLipSync::StreamingLipSync(const VisemeModel& model, const LipSync& lipsync,
                                   const PhonemeTable& table, int sample_rate, StreamingOptions options,
                                   const Utterance* transcript)
    : model_(model), lipsync_(lipsync), table_(table), sample_rate_(sample_rate), options_(options) {
  if (sample_rate < 8000 || sample_rate > 192000) {
    throw InputError(errorText("speech::StreamingLipSync", "sample rate", "8000 to 192000 Hz",
                               std::to_string(sample_rate)));
  }
  // A slice of the audio must start exactly on a frame centre: n frames of step seconds span a
  // whole number of samples.
  for (int n = 1; n <= 1000; ++n) {
    const double samples = n * model_.step * sample_rate_;
    if (std::abs(samples - std::round(samples)) < 1e-9) {
      frame_grain_ = n;
      break;
    }
  }
  const auto max_samples = static_cast<std::size_t>(std::ceil(options_.max_seconds * sample_rate_));
  const auto max_frames = static_cast<std::size_t>(std::ceil(options_.max_seconds / model_.step)) + 2;
  const auto window = static_cast<std::size_t>(std::ceil(options_.window / model_.step)) + 1;
  pcm_.reserve(max_samples);
  raw_.reserve(max_frames * kMfccWidth);
  energy_.reserve(max_frames);
  rms_.reserve(max_frames);
  normalised_.resize(window * kMfccWidth);
  back_.resize(window);
  classes_.reserve(window);
  levels_.resize(window);
  plan_.segments.reserve(2 * window + 2);
  plan_.loudness.reserve(window);
  if (transcript) setTranscript(*transcript);
}

void StreamingLipSync::setTranscript(const Utterance& utterance) {
  assert(decoded_upto_ == 0 && classes_.empty() && states_.empty());
  const Utterance* transcript = &utterance;
  const PhonemeTable& table = table_;
  // The chain of states (header): silence, the phonemes, silence; a pause is merged with the one before.
  const auto pause = [&](int phoneme, double amplitude, double dominance) {
    if (!states_.empty() && states_.back().skippable) return;
    states_.push_back({.phoneme = phoneme,
                       .repeats = true,
                       .skippable = true,
                       .amplitude = amplitude,
                       .dominance = dominance});
  };
  pause(-1, 1, 1);
  bool speech = false;
  for (std::size_t i = 0; i < transcript->phonemes.size(); ++i) {
    const PhonemeEvent& p = transcript->phonemes[i];
    const PhonemeRule* rule = table.find(p.phoneme);
    if (!rule) {
      states_.clear();  // a refused transcript changes nothing
      throw InputError(errorText("speech::StreamingLipSync", "phoneme of language " + table.language,
                                 "a mnemonic listed in its phoneme table", quote(p.phoneme)));
    }
    const auto index = static_cast<int>(i);
    if (isPause(p.phoneme)) {
      pause(index, rule->amplitude, rule->dominance);
      continue;
    }
    speech = true;
    const bool diphthong = rule->end_viseme >= 0;
    const double frames = transcript->seconds(p.duration) / model_.step;
    int n = std::clamp(static_cast<int>(std::lround(kTranscriptMinShare * frames)), 1, kTranscriptMinFrames);
    if (diphthong) n = std::max(n, 2);
    for (int j = 0; j < n; ++j) {
      states_.push_back({.phoneme = index,
                         .viseme = diphthong && 2 * j >= n ? rule->end_viseme : rule->viseme,
                         .repeats = j == n - 1 || (diphthong && j == (n - 1) / 2),
                         .silent_score = isStop(p.phoneme) ? -kClosurePenalty : -kSilentSpeechPenalty,
                         .amplitude = rule->amplitude,
                         .dominance = rule->dominance});
    }
  }
  if (!speech) {
    states_.clear();
    throw InputError(
        errorText("speech::StreamingLipSync", "transcript", "phonemes to align the audio to", "none"));
  }
  pause(-1, 1, 1);
  const std::size_t window = back_.size();
  score_.assign(states_.size(), kImpossible);
  next_score_.assign(states_.size(), kImpossible);
  steps_.assign(window * states_.size(), 0);
  path_.resize(window);
  phonemes_.reserve(window);
}

void StreamingLipSync::align(const std::array<double, kMfccWidth>& mean,
                             const std::array<double, kMfccWidth>& deviation, double silence) {
  const std::size_t count = states_.size();
  const std::size_t ring = back_.size();
  // The normalised frames around the one scored (the model splices `context` either side; past the
  // newest measured frame, that frame repeats).
  std::array<float, (2 * kVisemeMaxContext + 1) * kMfccWidth> rows{};
  const auto context = static_cast<std::size_t>(model_.context);
  std::array<double, kVisemeCount> scores{};
  for (; aligned_ < energy_.size(); ++aligned_) {
    const std::size_t k = aligned_;
    const bool silent = energy_[k] < silence;
    if (!silent) {
      const std::size_t low = k >= context ? k - context : 0,
                        high = std::min(energy_.size(), k + context + 1);
      for (std::size_t j = low; j < high; ++j)
        for (std::size_t c = 0; c < kMfccWidth; ++c)
          rows[(j - low) * kMfccWidth + c] =
              static_cast<float>((raw_[j * kMfccWidth + c] - mean[c]) / deviation[c]);
      visemeFrameScores(model_, std::span<const float>(rows).first((high - low) * kMfccWidth), k - low,
                        scores);
      // Without the prior: the transcript says which class comes next.
      for (std::size_t v = 0; v < kVisemeCount; ++v)
        if (model_.frames[v] > 0) scores[v] -= model_.log_prior[v];
    }
    std::uint8_t* steps = steps_.data() + (k % ring) * count;
    double best_score = kImpossible;
    for (std::size_t s = 0; s < count; ++s) {
      const AlignState& state = states_[s];
      double from = kImpossible;
      std::uint8_t step = 0;
      if (k == 0) {
        from = s == 0 || (s == 1 && states_[0].skippable) ? 0.0 : kImpossible;
      } else {
        if (state.repeats) from = score_[s];
        if (s >= 1 && score_[s - 1] > from) {
          from = score_[s - 1];
          step = 1;
        }
        if (s >= 2 && states_[s - 1].skippable && score_[s - 2] > from) {
          from = score_[s - 2];
          step = 2;
        }
      }
      const double emission = silent ? state.silent_score : scores[static_cast<std::size_t>(state.viseme)];
      next_score_[s] = from + emission;
      steps[s] = step;
      best_score = std::max(best_score, next_score_[s]);
    }
    // Scores relative to the best: only their differences matter, and they stay small.
    for (std::size_t s = 0; s < count; ++s) score_[s] = next_score_[s] - best_score;
  }
}

void StreamingLipSync::traceAlignment(std::size_t first, std::size_t count) {
  const std::size_t states = states_.size();
  const std::size_t ring = back_.size();
  phonemes_.resize(count);
  if (count == 0) return;
  // The best state at the newest frame; at the end, the last phoneme or the silence after it.
  std::size_t from = 0;
  if (finished_) {
    from = states - 1;
    while (from > 0 && states_[from].skippable) --from;
  }
  std::size_t s = from;
  for (std::size_t t = from; t < states; ++t)
    if (score_[t] > score_[s]) s = t;
  for (std::size_t k = first + count; k-- > first;) {
    path_[k - first] = s;
    phonemes_[k - first] = states_[s].phoneme;
    classes_[k - first] = states_[s].viseme;
    s -= steps_[(k % ring) * states + s];
  }
}

bool StreamingLipSync::push(std::span<const std::int16_t> samples) {
  if (finished_ || pcm_.size() + samples.size() > pcm_.capacity()) return false;
  pcm_.insert(pcm_.end(), samples.begin(), samples.end());
  measure(false);
  return true;
}

void StreamingLipSync::finish() {
  if (finished_) return;
  finished_ = true;
  measure(true);
}

void StreamingLipSync::measure(bool all) {
  const double step = model_.step;
  const double duration = received();
  // Frames 0 .. last-1 are complete: their audio reaches kFeatureReach past them (or it all came).
  const auto last =
      all ? static_cast<std::size_t>(std::floor(duration / step)) + 1
          : static_cast<std::size_t>(std::max(0.0, std::floor((duration - kFeatureReach) / step) + 1));
  const std::size_t have = energy_.size();
  if (last <= have || pcm_.empty()) return;
  // Recompute from kFeatureMargin before the first new frame, on a frame whose start is a whole sample.
  const auto margin = static_cast<std::size_t>(std::ceil(kFeatureMargin / step));
  std::size_t first = have > margin ? have - margin : 0;
  first -= first % static_cast<std::size_t>(frame_grain_);
  const auto begin = static_cast<std::size_t>(std::llround(static_cast<double>(first) * step * sample_rate_));
  const std::span<const std::int16_t> slice = std::span<const std::int16_t>(pcm_).subspan(begin);
  const MfccFrames features = computeMfcc(slice, sample_rate_, step, false);
  const std::vector<float> energy = frameLogEnergy(slice, sample_rate_, step);
  for (std::size_t k = have; k < last; ++k) {
    const std::size_t j = k - first;
    if (j >= features.count() || j >= energy.size()) break;
    const auto row = features.frame(j);
    raw_.insert(raw_.end(), row.begin(), row.end());
    for (std::size_t c = 0; c < kMfccWidth; ++c) {
      sum_[c] += row[c];
      square_[c] += double(row[c]) * row[c];
    }
    energy_.push_back(energy[j]);
    loudest_ = std::max(loudest_, energy[j]);
    const auto rms = static_cast<float>(windowRms(pcm_, sample_rate_, static_cast<double>(k) * step));
    rms_.push_back(rms);
    loudest_rms_ = std::max(loudest_rms_, rms);
  }
}

void StreamingLipSync::decode() {
  decoded_upto_ = energy_.size();
  decoded_finished_ = finished_;
  const std::size_t count = std::min(energy_.size(), back_.size());
  const std::size_t first = energy_.size() - count;
  decoded_first_ = first;
  classes_.resize(count);
  plan_.segments.clear();
  plan_.loudness.clear();
  if (count == 0) return;
  // Normalise with the statistics of every frame so far.
  const auto n = static_cast<double>(energy_.size());
  std::array<double, kMfccWidth> mean{}, deviation{};
  for (std::size_t c = 0; c < kMfccWidth; ++c) {
    mean[c] = sum_[c] / n;
    deviation[c] = std::sqrt(std::max(0.0, square_[c] / n - mean[c] * mean[c])) + 1e-6;
  }
  for (std::size_t k = 0; !transcribed() && k < count; ++k)
    for (std::size_t c = 0; c < kMfccWidth; ++c)
      normalised_[k * kMfccWidth + c] =
          static_cast<float>((raw_[(first + k) * kMfccWidth + c] - mean[c]) / deviation[c]);
  const double silence = std::max(static_cast<double>(loudest_) - kVisemeSilenceRange, kVisemeSilenceFloor);
  const double step = model_.step;
  const auto edge = [&](std::size_t k) { return std::max(0.0, (static_cast<double>(k) - 0.5) * step); };
  if (first == 0) plan_.segments.push_back(lipsync_.segment(-0.3, 0.0, 0, -1, 1, 1));  // rest before
  if (transcribed()) {
    align(mean, deviation, silence);
    traceAlignment(first, count);
  } else {
    decodeVisemeFrames(model_, std::span<const float>(normalised_).first(count * kMfccWidth),
                       std::span<const float>(energy_).subspan(first, count), silence,
                       std::span(back_).first(count), classes_);
  }
  // Runs of one class (and, with a transcript, one phoneme): frame k covers [k − ½, k + ½) · step,
  // the last run open at the newest frame.
  for (std::size_t k = 0; transcribed() && k < count;) {
    std::size_t end = k;
    while (end < count && classes_[end] == classes_[k] && phonemes_[end] == phonemes_[k]) ++end;
    const double start = edge(first + k);
    const double stop = end == count ? (static_cast<double>(first + count) - 0.5) * step : edge(first + end);
    if (stop > start) {
      const AlignState& state = states_[path_[k]];
      plan_.segments.push_back(
          lipsync_.segment(start, stop, state.viseme, state.phoneme, state.amplitude, state.dominance));
    }
    k = end;
  }
  for (std::size_t k = 0; !transcribed() && k < count;) {
    std::size_t end = k;
    while (end < count && classes_[end] == classes_[k]) ++end;
    const double start = edge(first + k);
    const double stop = end == count ? (static_cast<double>(first + count) - 0.5) * step : edge(first + end);
    const PhonemeRule* rule = table_.find(kVisemeMnemonics[static_cast<std::size_t>(classes_[k])]);
    if (rule && stop > start) {
      const auto index = static_cast<int>(first + k);
      if (rule->end_viseme >= 0) {
        const double middle = 0.5 * (start + stop);
        plan_.segments.push_back(
            lipsync_.segment(start, middle, rule->viseme, index, rule->amplitude, rule->dominance));
        plan_.segments.push_back(
            lipsync_.segment(middle, stop, rule->end_viseme, index, rule->amplitude, rule->dominance));
      } else {
        plan_.segments.push_back(
            lipsync_.segment(start, stop, rule->viseme, index, rule->amplitude, rule->dominance));
      }
    }
    k = end;
  }
  std::sort(plan_.segments.begin(), plan_.segments.end(),
            [](const Segment& a, const Segment& b) { return a.centre < b.centre; });
  plan_.reach = lipsync_.reachOf(plan_.segments);
  plan_.duration = finished_ ? received() : static_cast<double>(first + count) * step;
  // The envelope over the window, against the loudest frame so far.
  const JawLoudnessConfig& jaw = lipsync_.visemes().jaw_loudness;
  if (jaw.weight > 0 && loudest_rms_ > 0) {
    for (std::size_t k = 0; k < count; ++k)
      levels_[k] = static_cast<float>(loudnessLevel(rms_[first + k], loudest_rms_, jaw.range_db));
    plan_.loudness.resize(count);
    smoothLoudness(std::span<const float>(levels_).first(count), jaw.smoothing, plan_.loudness);
    plan_.loudness_start = static_cast<double>(first) * step;
  }
}

bool StreamingLipSync::frame(double t, const ExpressionInput& expression, face::FapFrame& out) {
  refresh();
  // Past the newest frame the plan's last shape holds (LipSync::frame refuses times past its reach).
  const double at = std::clamp(t, 0.0, std::max(0.0, plan_.duration));
  return lipsync_.frame(plan_, at, expression, out);
}

}  // namespace mien::speech
