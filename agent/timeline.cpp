#include "agent/timeline.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <type_traits>

#include "config/error.h"

namespace mien::agent {

FapSequenceSpeech::FapSequenceSpeech(face::FapSequence sequence, std::span<const float> audio,
                                     int sample_rate, double min_pause)
    : sequence_(std::move(sequence)) {
  measure(audio, sample_rate, min_pause);
}

FapSequenceSpeech::FapSequenceSpeech(face::FapSequence sequence, std::span<const std::int16_t> pcm,
                                     int sample_rate, double min_pause)
    : sequence_(std::move(sequence)) {
  measure(pcm, sample_rate, min_pause);
}

template <class Sample>
void FapSequenceSpeech::measure(std::span<const Sample> audio, int sample_rate, double min_pause) {
  const auto level = [](Sample sample) {
    if constexpr (std::is_same_v<Sample, float>) {
      return static_cast<double>(sample);
    } else {
      return static_cast<double>(static_cast<float>(sample) / 32768.0f);
    }
  };
  const std::size_t frames = sequence_.frames.size();
  const double fps = sequence_.fps > 0 ? sequence_.fps : 25.0;
  duration_ = static_cast<double>(frames) / fps;
  envelope_.assign(frames, 0.0f);
  pause_start_.assign(frames, false);
  if (sample_rate <= 0 || audio.empty() || frames == 0) return;
  for (std::size_t f = 0; f < frames; ++f) {
    const auto begin = static_cast<std::size_t>(static_cast<double>(f) / fps * sample_rate);
    const auto end =
        std::min(audio.size(), static_cast<std::size_t>(static_cast<double>(f + 1) / fps * sample_rate));
    double sum = 0.0;
    for (std::size_t i = begin; i < end; ++i) sum += level(audio[i]) * level(audio[i]);
    envelope_[f] = end > begin ? static_cast<float>(std::sqrt(sum / static_cast<double>(end - begin))) : 0.0f;
  }
  std::vector<float> sorted = envelope_;
  const auto p95 =
      sorted.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(sorted.size() - 1));
  std::nth_element(sorted.begin(), p95, sorted.end());
  const float reference = *p95 > 0.0f ? *p95 : 1.0f;
  for (float& value : envelope_) value = std::min(1.0f, value / reference);
  // A pause starts where the envelope falls below 10 % after sound and stays there min_pause seconds.
  const auto min_frames = static_cast<std::size_t>(std::ceil(min_pause * fps));
  bool sounded = false;
  for (std::size_t f = 0; f < frames; ++f) {
    if (envelope_[f] >= 0.1f) {
      sounded = true;
      continue;
    }
    if (!sounded) continue;
    std::size_t quiet = f;
    while (quiet < frames && envelope_[quiet] < 0.1f) ++quiet;
    if (quiet - f >= min_frames || quiet == frames) pause_start_[f] = true;
    sounded = false;
    f = quiet - 1;
  }
}

float FapSequenceSpeech::loudnessAt(double t) const {
  if (envelope_.empty() || t < 0.0) return 0.0f;
  const auto f = static_cast<std::size_t>(t * sequence_.fps + 1e-6);
  return f < envelope_.size() ? envelope_[f] : 0.0f;
}

SpeechSample FapSequenceSpeech::sample(double t, double dt, LayerFrame& mouth) {
  SpeechSample sample;
  if (sequence_.frames.empty() || t < 0.0 || t >= duration_) return sample;
  const double fps = sequence_.fps;
  // The small offsets keep t = n / fps on frame n despite rounding (29 / 25.0 * 25 = 28.999...).
  const auto first = static_cast<std::size_t>(t * fps + 1e-6);
  const auto last =
      std::min(sequence_.frames.size(), static_cast<std::size_t>(std::ceil((t + dt) * fps - 1e-6)));
  const face::FapFrame& frame = sequence_.frames[std::min(first, sequence_.frames.size() - 1)];
  for (int k = 3; k <= face::kFapCount; ++k) {
    const auto i = static_cast<std::size_t>(k - 1);
    if (frame.mask[i] && isMouthFap(k)) mouth.set(k, frame.values[i]);
  }
  sample.speaking = true;
  sample.loudness = loudnessAt(t);
  for (std::size_t f = first; f < std::max(last, first + 1) && f < pause_start_.size(); ++f) {
    sample.pause = sample.pause || pause_start_[f];
  }
  return sample;
}

namespace {

int checkedFps(int fps) {
  if (fps != 25 && fps != 30 && fps != 60) {
    throw InputError(errorText("agent::Timeline", "frame rate", "25, 30 or 60 fps", std::to_string(fps)));
  }
  return fps;
}

// Unmasks the values of `layer` that are not finite and sets them to 0; a weight that is not
// finite becomes 0. True when there were none.
bool dropNonFinite(LayerFrame& layer) {
  bool clean = true;
  for (std::size_t i = 0; i < layer.values.size(); ++i) {
    if (!std::isfinite(layer.values[i])) {
      layer.values[i] = 0.0f;
      layer.mask.reset(i);
      clean = false;
    }
  }
  if (!std::isfinite(layer.weight)) {
    layer.weight = 0.0f;
    clean = false;
  }
  return clean;
}

// `value` when finite, else 0 with `clean` set to false.
float finiteOrZero(float value, bool& clean) {
  if (std::isfinite(value)) return value;
  clean = false;
  return 0.0f;
}

}  // namespace

Timeline::Timeline(const TimelineConfig& config)
    : fps_(checkedFps(config.fps)), behaviour_(config.behaviour) {
  stack_.clear();
  stack_[Layer::kManual].weight = 0.0f;
}

void Timeline::attachSpeech(SpeechPort* speech) {
  assert(!stepping_ && "Timeline::attachSpeech() called from a port's callback");
  speech_ = speech;
  speech_start_ = time();
}

bool Timeline::resumeAt(std::int64_t frame) {
  assert(!stepping_ && "Timeline::resumeAt() called from a port's callback");
  speech_ = nullptr;
  if (frame < 0) {
    ++rejected_frames_;
    frame_ = 0;
    return false;
  }
  frame_ = frame;
  return true;
}

bool Timeline::advance() {
  assert(!stepping_ && "Timeline::advance() called from a port's callback");
  stepping_ = true;
  const double dt = 1.0 / fps_;
  const double t = time();
  bool clean = true;

  BehaviourInput input;
  LayerFrame& expression = stack_[Layer::kExpression];
  expression.clear();
  if (emotion_) {
    emotion_->advance(dt);
    emotion_->expression(expression);
    clean = dropNonFinite(expression) && clean;
    input.arousal = finiteOrZero(emotion_->arousal(), clean);
    input.valence = finiteOrZero(emotion_->valence(), clean);
  } else {
    expression.weight = 0.0f;
  }

  LayerFrame& mouth = stack_[Layer::kSpeech];
  mouth.clear();
  if (speech_ && !std::isfinite(speech_->duration())) {
    speech_ = nullptr;
    clean = false;
  }
  if (speech_) {
    const double local = t - speech_start_;
    if (local >= speech_->duration()) {
      speech_ = nullptr;  // finished: the next utterance attaches a new track
      input.pause = true;
      mouth.weight = 0.0f;
    } else {
      const SpeechSample sample = speech_->sample(local, dt, mouth);
      clean = dropNonFinite(mouth) && clean;
      input.speaking = sample.speaking;
      input.loudness = finiteOrZero(sample.loudness, clean);
      input.stress = finiteOrZero(sample.stress, clean);
      input.pause = sample.pause;
    }
  } else {
    mouth.weight = 0.0f;
  }
  clean = dropNonFinite(stack_[Layer::kManual]) && clean;

  behaviour_.advance(dt, input, stack_);
  mixLayers(stack_, out_);
  ++frame_;
  if (!clean) ++rejected_frames_;
  stepping_ = false;
  return clean;
}

face::FapSequence Timeline::run(std::int64_t count) {
  face::FapSequence sequence;
  sequence.fps = fps_;
  sequence.frames.reserve(static_cast<std::size_t>(std::max<std::int64_t>(count, 0)));
  for (std::int64_t i = 0; i < count; ++i) sequence.frames.push_back(step());
  return sequence;
}

}  // namespace mien::agent
