// One clock for the whole agent: each tick advances the emotion state, samples the speech track,
// runs non-verbal behaviour and mixes every layer into one MPEG-4 FAP frame (layers.h).
//
// Time is kept as a frame count, t = n / fps, so a long session never drifts. Emotion and speech
// plug in behind two small interfaces, EmotionPort and SpeechPort; either may be absent (an agent
// with neither still blinks, looks around and breathes). FapSequenceSpeech adapts a FapSequence
// plus mono audio samples to SpeechPort.
//
// Frame loop contract (as ozz-animation's jobs validate): a caller's bug asserts; bad data
// returns false and is counted.
//   * A caller's bug (assert, debug builds): calling advance(), step(), attachEmotion(),
//     attachSpeech() or resumeAt() from inside a port's callback while the timeline is stepping.
//   * Bad data (advance() returns false, rejectedFrames() counts it): a value that is not finite
//     from a port or in the manual layer (a FAP value or layer weight, arousal, valence, loudness,
//     stress), or a speech track whose duration is not finite. The frame is still made, without
//     the bad values: a FAP value is unmasked and set to 0, a weight or prosody value is taken as
//     0, the track is detached. resumeAt() with a negative frame returns false, counts it and
//     starts at frame 0.
// With good data the frames are those of the same calls without these checks.
#pragma once

#include <cassert>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "agent/behaviour.h"
#include "agent/layers.h"
#include "face/fap_file.h"

namespace mien::agent {

// The emotion state as the timeline sees it (agent::EngineEmotion in agent/live_agent.h wraps an
// emotion::Engine; serve's FixedAffect holds a set state).
class EmotionPort {
 public:
  virtual ~EmotionPort() = default;
  // Advances the state by `dt` seconds (decay, mood drift). Called once per frame; must not allocate.
  virtual void advance(double dt) = 0;
  // Writes the current facial expression into `out` (values in FAPU, mask of FAPs it drives).
  virtual void expression(LayerFrame& out) const = 0;
  // -1..1: arousal and valence (PAD A and P) that modulate blinks and head motion.
  virtual float arousal() const = 0;
  virtual float valence() const = 0;
};

// What a speech track says about one instant.
struct SpeechSample {
  bool speaking = false;  // inside an utterance (between its first and last phoneme)
  float loudness = 0.0f;  // 0..1 loudness envelope
  float stress = 0.0f;    // 0..1 when a stressed syllable starts in this frame, else 0
  bool pause = false;     // a pause starts in this frame
};

// A speech track as the timeline sees it (FapSequenceSpeech below; agent/live_agent.h feeds it
// mien::speech's utterances).
class SpeechPort {
 public:
  virtual ~SpeechPort() = default;
  // Seconds the track lasts; the timeline plays it from 0.
  virtual double duration() const = 0;
  // Samples the track over the frame [t, t + dt): the mouth FAPs into `mouth` (already cleared;
  // legibility constraints applied), prosody into the return value. Must not allocate.
  virtual SpeechSample sample(double t, double dt, LayerFrame& mouth) = 0;
};

// A speech track from a recorded FapSequence (its mouth FAPs) and its audio, mono floats at
// `sample_rate` Hz. Loudness is the RMS over each frame normalised by the track's 95th
// percentile; a pause is a drop below 10 % of it for at least `min_pause` seconds.
class FapSequenceSpeech final : public SpeechPort {
 public:
  FapSequenceSpeech(face::FapSequence sequence, std::span<const float> audio, int sample_rate,
                    double min_pause = 0.15);
  // The same from 16-bit PCM (a synthesiser's samples), each sample s read as the float s / 32768:
  // the envelope equals the float constructor's over that conversion, without a copy of the audio.
  FapSequenceSpeech(face::FapSequence sequence, std::span<const std::int16_t> pcm, int sample_rate,
                    double min_pause = 0.15);
  double duration() const override { return duration_; }
  SpeechSample sample(double t, double dt, LayerFrame& mouth) override;
  // Loudness of the envelope at time t (0..1).
  float loudnessAt(double t) const;

 private:
  // The loudness envelope and pauses of `audio` (floats, or int16 read as s / 32768).
  template <class Sample>
  void measure(std::span<const Sample> audio, int sample_rate, double min_pause);

  face::FapSequence sequence_;
  std::vector<float> envelope_;  // one value per FAP frame
  std::vector<bool> pause_start_;
  double duration_ = 0.0;
};

struct TimelineConfig {
  int fps = 25;  // frames per second: 25, 30 or 60
  BehaviourConfig behaviour;
};

class Timeline {
 public:
  // Throws InputError when fps is not one of 25, 30, 60.
  explicit Timeline(const TimelineConfig& config);

  void attachEmotion(EmotionPort* emotion) {
    assert(!stepping_ && "Timeline::attachEmotion() called from a port's callback");
    emotion_ = emotion;
  }
  // Starts `speech` at the next frame; nullptr stops speech. The timeline does not own it.
  void attachSpeech(SpeechPort* speech);
  bool speaking() const { return speech_ != nullptr; }

  // The manual layer: an explicit pose that wins over everything (see layers.h). Weight 0 = off.
  LayerFrame& manual() { return stack_[Layer::kManual]; }
  Behaviour& behaviour() { return behaviour_; }
  const LayerStack& layers() const { return stack_; }

  // Advances one frame into frame(). False when bad data reached it (see the contract above).
  // Allocation-free, no throw.
  bool advance();
  // Advances one frame and returns it: advance() without its verdict. Allocation-free, no throw.
  const face::FapFrame& step() {
    advance();
    return out_;
  }
  // The frame made by the last advance() (neutral before the first).
  const face::FapFrame& frame() const { return out_; }
  // Calls of advance() that returned false, plus resumeAt() calls with a negative frame.
  std::int64_t rejectedFrames() const { return rejected_frames_; }
  // Steps `count` frames into a sequence (for tools and tests; allocates).
  face::FapSequence run(std::int64_t count);

  int fps() const { return fps_; }
  std::int64_t frameIndex() const { return frame_; }
  double time() const { return static_cast<double>(frame_) / fps_; }
  // Continues the clock at frame `frame` (a resumed session); stops speech. A negative frame is
  // bad data: the clock starts at 0 and the call returns false.
  bool resumeAt(std::int64_t frame);

 private:
  int fps_;
  std::int64_t frame_ = 0;
  Behaviour behaviour_;
  LayerStack stack_;
  face::FapFrame out_;
  EmotionPort* emotion_ = nullptr;
  SpeechPort* speech_ = nullptr;
  double speech_start_ = 0.0;
  std::int64_t rejected_frames_ = 0;
  bool stepping_ = false;  // inside advance(): the ports' callbacks run
};

}  // namespace mien::agent
