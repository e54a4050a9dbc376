// Non-verbal behaviour: spontaneous blinks, gaze saccades, head motion during speech and small
// idle motion, under one liveliness dial. Deterministic given a seed: each channel draws from its
// own random stream, so changing one channel's settings never moves another channel's events.
//
// Statistics (docs/speech-and-affect.md §1-3):
//   * blinks: log-normal inter-blink intervals with means for 17 /min at rest and 26 /min in
//     conversation (Bentivoglio et al. 1997); extra blinks at speech pauses (Nakano and Kitazawa
//     2010); close ~100 ms, hold 0-50 ms, open ~150 ms, closing faster than opening (Sforza et al.
//     2008); 10-20 % double blinks; the rate rises with arousal.
//   * gaze: saccade magnitude A = -6.9 ln(P / 15.7) deg, P ~ U(0, 15); duration 25 ms + 2.4 ms/deg;
//     8 direction sectors with the Eyes Alive weights; exponential inter-saccade intervals with
//     separate means for mutual and averted gaze, talking and listening (Lee, Badler and Badler 2002).
//   * head: rhythmic motion during speech that follows the loudness envelope (Munhall et al. 2004)
//     plus a nod on each stressed syllable (Graf et al. 2002); amplitude grows with arousal (Busso
//     et al. 2007); the head sinks a little at negative valence.
//   * idle: low-amplitude 1/f-like drift of the head (three Ornstein-Uhlenbeck octaves).
//
// Output goes to the blink, gaze and head layers of a LayerStack (see layers.h): eyelids 19-22
// (IRISD), eyeballs 23-26 and head 48-50 (AU = 1e-5 rad).
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "agent/layers.h"
#include "agent/random.h"
#include "config/schema.h"

namespace mien::agent {

struct BlinkConfig {
  double rest_rate = 17.0;    // blinks per minute, silent
  double talk_rate = 26.0;    // blinks per minute while speaking
  double spread = 0.45;       // log-space standard deviation of the inter-blink interval
  double min_interval = 0.5;  // seconds: no spontaneous blink sooner after the last one
  double close_time = 0.10;   // seconds from open to closed
  double hold_min = 0.0;      // seconds the lid stays closed, drawn in [hold_min, hold_max]
  double hold_max = 0.05;
  double open_time = 0.15;      // seconds from closed to open
  double double_chance = 0.12;  // probability that a blink is followed by a second one
  double pause_chance = 0.7;    // probability of an extra blink at a speech pause
  double pause_delay = 0.1;     // seconds after the pause starts
  double arousal_gain = 0.35;   // rate *= 1 + gain * arousal (arousal in -1..1)
  double upper_closed = 820.0;  // IRISD: top eyelid travel when closed (FAPs 19, 20)
  double lower_closed = 204.0;  // IRISD: bottom eyelid travel when closed (FAPs 21, 22)
  void describe(config::Schema& s);
};

struct GazeConfig {
  double talk_mutual_mean = 1.8;    // seconds of mutual gaze between saccades while talking
  double talk_away_mean = 2.1;      // seconds of averted gaze while talking
  double listen_mutual_mean = 2.5;  // ... while listening
  double listen_away_mean = 1.6;
  double talk_max = 27.5;    // degrees: largest saccade while talking
  double listen_max = 22.7;  // degrees: largest saccade while listening
  double scale = 0.5;        // fraction of the Eyes Alive magnitude used for averted gaze
  void describe(config::Schema& s);
};

struct HeadConfig {
  double speech_amplitude = 2.5;  // degrees (standard deviation) of head motion at full loudness
  double speech_time = 0.35;      // seconds: correlation time of the speech head motion
  double nod = 3.0;               // degrees of head pitch of a full-strength nod
  double nod_time = 0.45;         // seconds: one nod, down and back
  double shake = 5.0;             // degrees of a head shake gesture
  double arousal_gain = 0.5;      // amplitude *= 1 + gain * arousal
  double valence_pitch = 2.0;     // degrees of head-down posture at valence -1
  void describe(config::Schema& s);
};

struct IdleConfig {
  double head_amplitude = 1.0;  // degrees (standard deviation per axis) of idle head drift
  double arousal_gain = 0.3;    // amplitude *= 1 + gain * arousal
  void describe(config::Schema& s);
};

// The liveliness dial: 0 is a still receptionist that only blinks, 1 is fully animated.
// A channel's own value, when set, replaces `overall` for that channel.
struct LivelinessConfig {
  double overall = 0.7;
  std::optional<double> gaze;
  std::optional<double> head;
  std::optional<double> idle;
  double blink = 1.0;  // scales the blink rate; 0 switches blinks off (not tied to `overall`)
  void describe(config::Schema& s);
};

// The `behaviour` config kind.
struct BehaviourConfig {
  std::uint64_t seed = 1;
  LivelinessConfig liveliness;
  BlinkConfig blink;
  GazeConfig gaze;
  HeadConfig head;
  IdleConfig idle;
  void describe(config::Schema& s);
};

// What the rest of the agent tells behaviour each frame.
struct BehaviourInput {
  bool speaking = false;  // the agent is talking (conversation statistics apply)
  float loudness = 0.0f;  // 0..1: speech loudness envelope this frame
  float stress = 0.0f;    // 0..1: strength of a stressed syllable starting this frame; 0 = none
  bool pause = false;     // a speech pause (phrase end) starts this frame
  float arousal = 0.0f;   // -1..1, from the emotion state
  float valence = 0.0f;   // -1..1, from the emotion state
};

// Explicit gestures, e.g. from a script's inline marks ([nod], [blink] ...).
enum class Gesture : std::uint8_t { kNod, kShake, kBlink, kLookAway, kLookAt };
// The gesture called `name` ("nod", "shake", "blink", "look_away", "look_at"), or nullopt.
std::optional<Gesture> findGesture(std::string_view name);
// The gesture names, comma-separated, for messages.
std::string_view gestureNames();

class Behaviour {
 public:
  explicit Behaviour(const BehaviourConfig& config = {});

  // Advances by `dt` seconds (> 0) and writes the blink, gaze and head layers of `stack`
  // (other layers are left alone). Allocation-free; safe in the frame loop.
  void advance(double dt, const BehaviourInput& input, LayerStack& stack);

  void trigger(Gesture gesture, float strength = 1.0f);
  void setLiveliness(const LivelinessConfig& liveliness) { config_.liveliness = liveliness; }
  const BehaviourConfig& config() const { return config_; }

  // Observations for tests and state reports.
  double time() const { return time_; }
  std::int64_t blinkCount() const { return blink_count_; }  // blinks started so far
  float blinkClosure() const { return closure_; }           // 0 open .. 1 closed, last frame
  double gazeYaw() const { return gaze_yaw_; }              // degrees, last frame
  double gazePitch() const { return gaze_pitch_; }          // degrees, last frame

  double gazeLiveliness() const { return config_.liveliness.gaze.value_or(config_.liveliness.overall); }
  double headLiveliness() const { return config_.liveliness.head.value_or(config_.liveliness.overall); }
  double idleLiveliness() const { return config_.liveliness.idle.value_or(config_.liveliness.overall); }

 private:
  void advanceBlink(double dt, const BehaviourInput& input, LayerFrame& layer);
  void startBlink();
  void advanceGaze(double dt, const BehaviourInput& input, LayerFrame& layer);
  void startSaccade(bool speaking, bool away);
  void advanceHead(double dt, const BehaviourInput& input, LayerFrame& layer);
  void startNod(float strength, bool shake);

  BehaviourConfig config_;
  double time_ = 0.0;

  // Blinks: `progress` counts mean intervals elapsed, so a changing rate warps time smoothly.
  Random blink_rng_;
  double blink_progress_ = 0.0, blink_target_ = 1.0;
  double blink_start_ = -1e9, blink_hold_ = 0.0, since_blink_ = 1e9;
  double pending_blink_ = -1.0;  // absolute time of a scheduled extra blink, < 0 if none
  bool blinking_ = false;
  std::int64_t blink_count_ = 0;
  float closure_ = 0.0f;

  // Gaze: a minimum-jerk move from `from` to `to` over `duration`.
  Random gaze_rng_;
  bool gaze_away_ = false;
  double next_saccade_ = 0.0;
  double saccade_start_ = -1e9, saccade_duration_ = 0.0;
  double from_yaw_ = 0.0, from_pitch_ = 0.0, to_yaw_ = 0.0, to_pitch_ = 0.0;
  double gaze_yaw_ = 0.0, gaze_pitch_ = 0.0;

  // Head: speech-driven noise, nods, and the idle 1/f drift (three octaves per axis).
  Random head_rng_, idle_rng_;
  struct Noise {
    double x = 0.0, y = 0.0;  // Ornstein-Uhlenbeck state and its low-passed output
    double step(double dt, double tau, Random& rng);
  };
  std::array<Noise, 3> speech_noise_{};               // pitch, yaw, roll in units of the amplitude
  double loudness_ = 0.0;                             // smoothed envelope
  std::array<std::array<Noise, 3>, 3> idle_noise_{};  // [octave][axis]
  struct Nod {
    double start = -1e9;
    float strength = 0.0f;
    bool shake = false;
  };
  std::array<Nod, 4> nods_{};
  std::size_t next_nod_ = 0;
};

}  // namespace mien::agent
