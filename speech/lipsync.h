// Phonemes -> visemes -> co-articulated mouth trajectories in PCA space -> FAPs, blended with an
// expression under legibility constraints (Garchery, Egges and Magnenat-Thalmann 2005 §3.1 steps
// 1-2, after Kshirsagar et al. 2001; docs/speech-and-affect.md §4).
//
// Co-articulation: Cohen & Massaro (1993) dominance functions, evaluated in PC space
// (docs/speech-and-affect.md §5):
//     D_s(t) = α_s · exp(−θ_s · |c_s − t|^c)      θ_s = anticipation before the centre c_s, carry-over after
//     P(t)   = Σ_s D_s(t) · T_s / Σ_s D_s(t)       T_s: the segment's viseme, a point in PC space
// A pause holds its dominance at α over its length but `pause_edge` seconds at either end (the
// distance |c_s − t| is taken from that plateau), so that a long silence stays neutral instead of
// being averaged with the speech around it.
// Why this rather than Kshirsagar's smoothing and interpolation: dominance is per segment, so
// p/b/m and f/v can be made to win over their neighbours while h, schwa and flaps take their
// neighbours' shape, and asymmetric θ gives early lip rounding; keyframe smoothing treats every
// phoneme alike and averages closures away. A weighted mean of PC points is a convex combination
// of visemes, so every frame stays inside the space of plausible mouth shapes, and it is cheap:
// K numbers per segment within reach of the frame.
//
// Jaw and loudness (JawLoudnessConfig, speech/loudness.h): when the plan carries its audio's
// loudness envelope e(t), the back-projected open_jaw becomes (1 − w) · open_jaw + w · J · e(t)
// before the expression and the constraints, so a loud vowel opens the jaw more than a quiet
// one of the same viseme and a stop's silent closure less; the other FAPs keep the co-articulated
// PC point. Plans without audio (timings alone) keep the visemes' jaw.
//
// Legibility (docs/speech-and-affect.md §6): after the expression is added, the constraints
// of the visemes at time t are re-imposed with an activity a(t) in [0, 1] that is 1 over the
// phoneme and fades over `closure_ramp` seconds around it:
//   bilabial (p b m): open_jaw <= closure_jaw_max, and each inner-lip pair (4/5, 8/10, 9/11)
//     closes: neutral_lip_gap − upper − lower + jaw_lip_coupling · open_jaw = 0 (outer lips follow);
//   labiodental (f v): open_jaw <= labiodental_jaw_max and the lower lip reaches the upper teeth;
//   rounded (o u w): corner stretch <= rounding_stretch_max, protrusion >= rounding_protrusion_min.
// So a smile may widen the mouth but never keeps a bilabial open.
//
// Offline vs run time: plan() builds the segments of an utterance (allocates, may throw);
// evaluate() and frame() are per-frame code (no allocation, no throw).
//
// Frame loop contract of frame() (as ozz-animation's jobs validate): a caller's bug asserts; bad
// data returns false and is counted.
//   * A caller's bug (assert, debug builds): a plan that plan() did not make, i.e. segments not
//     sorted by centre, or a reach that is negative or not finite.
//   * Bad data (frame() returns false, rejectedFrames() counts it, `out` holds no FAPs): a time
//     that is not finite or lies outside [0, plan.duration + plan.reach] seconds, or an expression
//     whose FAP values, jaw_scale or lip_tension are not finite.
// With good data the frames are those of the same calls without these checks.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <span>
#include <vector>

#include "face/fap_file.h"
#include "speech/mouth_pca.h"
#include "speech/speech_config.h"
#include "speech/tts.h"

namespace mien::speech {

inline constexpr int kMaxComponents = 24;  // largest K a model may have

// The expression the face wears while speaking, and how it shapes articulation.
struct ExpressionInput {
  face::FapValues faps{};  // expression FAPs, already scaled by intensity (FAPU, AU for rotations)
  double jaw_scale = 0;    // speech open_jaw *= 1 + jaw_scale (arousal widens the jaw range)
  double lip_tension =
      0;  // lip opening and protrusion of speech *= 1 − lip_tension (anger tightens the lips)
};

// One stretch of time with one viseme target.
struct Segment {
  double start = 0;   // seconds
  double end = 0;     // seconds
  double centre = 0;  // seconds
  int viseme = 0;
  int phoneme = -1;          // index into Utterance::phonemes; -1 for the leading/trailing silence
  double alpha = 1;          // dominance magnitude
  double theta_before = 12;  // 1/s
  double theta_after = 14;   // 1/s
  double hold = 0;  // seconds either side of the centre over which the dominance stays at α (pauses)
  Constraint constraint = Constraint::kNone;
  std::array<double, kMaxComponents> target{};  // PC coordinates
};

struct SpeechPlan {
  std::vector<Segment> segments;     // sorted by centre
  std::vector<int> phoneme_visemes;  // per Utterance phoneme: its (first) viseme
  double duration = 0;               // seconds of audio
  double reach = 0.5;  // seconds from a centre beyond which a dominance function is negligible (< 1e-4 α)
  // Loudness envelope in [0, 1] (speech/loudness.h): value k at loudness_start + k · kLoudnessStep
  // seconds; empty: no audio, the jaw follows the visemes alone.
  std::vector<float> loudness;
  double loudness_start = 0;
  // e(t), linearly interpolated; 0 outside the envelope. Per frame.
  double loudnessAt(double t) const;
};

class LipSync {
 public:
  // Throws InputError when the model has more than kMaxComponents components.
  LipSync(VisemeConfig visemes, MouthPca model);

  const MouthPca& model() const { return model_; }
  const VisemeConfig& visemes() const { return visemes_; }
  // The PC coordinates of viseme v (0..14).
  std::span<const double> visemePoint(int v) const;

  // Segments of `utterance`, its phonemes mapped through `table`. Throws InputError
  // `speech::LipSync::plan(): phoneme of language en, expected a mnemonic listed in its table but got "xx"`.
  SpeechPlan plan(const Utterance& utterance, const PhonemeTable& table) const;

  // One segment over [start, end] seconds showing `viseme` as `rule` says (amplitude, dominance);
  // `phoneme` is its index in the utterance (-1: silence). What plan() makes of each phoneme, for
  // callers that build a plan as audio arrives (speech/streaming_lipsync.h).
  Segment segment(double start, double end, int viseme, int phoneme, double amplitude,
                  double dominance) const;
  // The reach of `segments` (SpeechPlan::reach) as plan() computes it.
  double reachOf(std::span<const Segment> segments) const;

  // The co-articulated PC point at `t` seconds. Per frame.
  void evaluate(const SpeechPlan& plan, double t, std::span<double> coordinates) const;
  // The normalised dominance D_s(t) / Σ D(t) of segment `segment` at `t`: its share of the mouth. Per frame.
  double weight(const SpeechPlan& plan, std::size_t segment, double t) const;
  // Activity in [0, 1] of each constraint at `t` (index: Constraint). Per frame.
  std::array<double, 4> constraintActivity(const SpeechPlan& plan, double t) const;
  // The whole frame at `t` seconds: speech FAPs, articulation shaped, expression added,
  // constraints re-imposed. Sets `out.mask` to the speech FAPs plus the expression's. Per frame.
  // False on bad data (see the contract above).
  bool frame(const SpeechPlan& plan, double t, const ExpressionInput& expression, face::FapFrame& out) const;
  // Calls of frame() that returned false, over every thread, since construction.
  std::uint64_t rejectedFrames() const { return rejected_frames_.count.load(std::memory_order_relaxed); }

  // Frames at `fps` covering `samples` samples at `sample_rate` Hz: frame i is at exactly
  // i / fps seconds, i.e. sample i · sample_rate / fps; ceil(samples · fps / sample_rate) frames.
  face::FapSequence animate(const SpeechPlan& plan, const ExpressionInput& expression, double fps,
                            std::int64_t samples, int sample_rate) const;

 private:
  VisemeConfig visemes_;
  MouthPca model_;
  std::array<std::array<double, kMaxComponents>, kVisemeCount> points_{};
  std::array<double, kMaxComponents> neutral_{};
  // A count that const per-frame code bumps from any thread; a copy starts from the same value.
  struct Counter {
    mutable std::atomic<std::uint64_t> count{0};
    Counter() = default;
    Counter(const Counter& other) : count(other.count.load(std::memory_order_relaxed)) {}
    Counter& operator=(const Counter& other) {
      count.store(other.count.load(std::memory_order_relaxed), std::memory_order_relaxed);
      return *this;
    }
  };
  Counter rejected_frames_;
};

// Inner-lip gap at the middle of the lips implied by a frame, MNS FAPU (the measure of the
// bilabial test before a head is involved): neutral_gap − FAP 4 − FAP 5 (+ coupling · FAP 3).
double innerLipGap(const face::FapValues& faps, double neutral_gap, double jaw_coupling);

}  // namespace mien::speech
