// An agent: an emotion engine, a voice and non-verbal behaviour advanced on one clock.
// `mien say`, `mien script run`, `mien serve` and `mien view` all drive one of these.
//
//   LiveAgent agent({.emotion_model = "ekman", .personality = "average"});
//   agent.impulse("joy", 0.7);
//   agent.say(parseMarks("Hello [nod] there!", "say"));
//   for (...) { const face::FapFrame& frame = agent.step(); ... }   // frame i at i / fps seconds
//
// Time is the timeline's frame clock. say() starts the utterance at the next frame; its gestures
// fire at once, its emotion marks when the speech reaches the word they stand before (the word
// events of espeak-ng; the frame rule is SpeechPlayback's, speech_playback.h), and each new
// utterance is shaped by the expression it starts under (speech/'s legibility constraints). Speech is
// synthesised whole at say(): espeak-ng runs at some hundred times real time, so a sentence costs
// milliseconds.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agent/emotion_port.h"
#include "agent/script.h"
#include "agent/speech_playback.h"
#include "agent/timeline.h"
#include "emotion/engine.h"
#include "emotion/model.h"
#include "speech/speak.h"

namespace mien::agent {

// The emotion engine as the timeline's emotion port. Valence and arousal come from the mood axes
// named pleasure/arousal (PAD) or good_bad, when the model has them. A held expression (a
// script's `expression:` reaction) adds to the engine's expression until it ends.
class EngineEmotion final : public EmotionPort {
 public:
  explicit EngineEmotion(emotion::Engine& engine);

  void advance(double dt) override;
  void expression(LayerFrame& out) const override;
  float valence() const override { return axis(valence_); }
  float arousal() const override { return axis(arousal_); }

  // Holds `faps` (FAPU, index k-1 = FAP k) for `seconds` (<= 0: until the next hold or release).
  void hold(const emotion::FapVector& faps, double seconds);
  void release() { held_seconds_.reset(); }

 private:
  float axis(int index) const;

  emotion::Engine& engine_;
  int valence_, arousal_;
  mutable emotion::FapVector faps_{};
  emotion::FapVector held_{};
  std::optional<double> held_seconds_;  // remaining; infinity = until changed
};

// "joy=0.7,surprise=0.3" (or "joy", intensity 1) -> one impulse per emotion of `model`; the
// arguments add up. Throws InputError naming the item, `where` prefixing the message.
std::vector<float> parseImpulses(const std::vector<std::string>& arguments, const emotion::Model& model,
                                 std::string_view where);

// The expression `model` shows for "joy=0.7,surprise=0.3" (expression names of the model, or
// "joy" for intensity 1; intensities in [0, 1]): Σ intensity · profile in FAPU, with the
// articulation `styles` of those expressions. Throws InputError naming the item, after `where`.
speech::ExpressionInput expressionOfModel(const emotion::Model& model, std::string_view argument,
                                          const speech::ArticulationConfig& styles, std::string_view where);
// The expression `engine` shows now (its FAPs and expression weights), shaped for speech.
speech::ExpressionInput speakingExpressionOf(const emotion::Engine& engine, const speech::ArticulationConfig& styles);

// The index of the word of `text` that starts at or after byte `offset` (words split at spaces;
// a mark inside a word belongs to that word): where an inline mark takes effect.
std::size_t wordAt(std::string_view text, std::size_t offset);
// `utterance` as SSML with a <break> at each pause mark, or nullopt when it has none.
std::optional<std::string> ssmlWithBreaks(const MarkedText& utterance);

struct LiveAgentConfig {
  int fps = 25;                         // 25, 30 or 60
  std::string emotion_model = "ekman";  // shipped name or YAML file (emotion::findModel)
  std::string personality = "average";  // shipped name or YAML file (emotion::findPersonality)
  std::string voice = "en";             // espeak-ng voice or language
  BehaviourConfig behaviour;
};

// What one say() started, for callers that stream or record the audio.
struct SpokenUtterance {
  std::int64_t start_frame = 0;  // the first frame of the utterance on the agent's clock
  speech::Speech speech;         // audio (speech.utterance.pcm), timings and the mouth track
};

class LiveAgent {
 public:
  // Loads the emotion model, the personality and the speech assets, and opens espeak-ng.
  // Throws InputError for a bad model, personality or frame rate.
  explicit LiveAgent(const LiveAgentConfig& config);
  ~LiveAgent();
  LiveAgent(const LiveAgent&) = delete;
  LiveAgent& operator=(const LiveAgent&) = delete;

  // Speaks `utterance` from the next frame, interrupting any utterance still playing. Throws
  // InputError for a bad voice or text, or a mark naming no emotion of the model.
  const SpokenUtterance& say(const MarkedText& utterance);
  // The direct impulse of a designer: `emotion` of the model at `intensity` in [0, 1].
  void impulse(std::string_view emotion, double intensity);
  // A script's or client's appraisal event, compiled by compileAppraisal (agent/emotion_port.h):
  // values name appraisal variables (desirability, likelihood, ... see emotion/model.h) or
  // emotions of the model (direct impulses in [-1, 1]). Throws InputError naming `values.KEY`.
  void appraise(const NamedEvent& event);
  // Shows expression `name` of the model at `intensity` for `seconds` (0 = until changed).
  void express(const ExpressionSpec& expression);
  void gesture(Gesture gesture) { timeline_.behaviour().trigger(gesture); }
  // Stops speech at once; the mouth returns to the expression.
  void interrupt();

  // Advances one frame: the emotion marks due at this frame fire first (SpeechPlayback::fireDue),
  // then the timeline steps. The frame-loop contract: step() has no precondition a caller can
  // break and no data it can reject, so it neither asserts nor fails. Everything it reads was
  // checked when it entered: mark names at say() (InputError), appraisals at appraise(), and a
  // mark's intensity is clamped to [0, 1] as it fires. Allocation-free once the emotion engine
  // has run a frame (tests/agent/live_agent_test.cpp counts).
  const face::FapFrame& step();

  bool speaking() const { return timeline_.speaking(); }
  double time() const { return timeline_.time(); }
  int fps() const { return timeline_.fps(); }
  Timeline& timeline() { return timeline_; }
  emotion::Engine& emotion() { return engine_; }
  const emotion::Model& model() const { return model_; }
  // The utterance playing or last played; nullptr before the first say().
  const SpokenUtterance* lastUtterance() const { return spoken_ ? &*spoken_ : nullptr; }

 private:
  LiveAgentConfig config_;
  emotion::Model model_;
  emotion::Engine engine_;
  speech::SpeechAssets assets_;
  std::unique_ptr<speech::TtsEngine> tts_;
  Timeline timeline_;
  EngineEmotion emotion_port_;
  std::optional<SpokenUtterance> spoken_;
  std::optional<SpeechPlayback> playback_;  // the utterance playing; empty when interrupted
  std::vector<float> impulses_;     // scratch, emotionCount()
  std::vector<std::string> goals_;  // goal names of appraisals (none from scripts yet)
  CompiledAppraisal appraisal_;     // scratch of appraise(), reused
};

}  // namespace mien::agent
