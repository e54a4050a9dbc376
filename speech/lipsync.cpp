#include "speech/lipsync.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "config/error.h"
#include "speech/loudness.h"

namespace mien::speech {
namespace {

constexpr std::size_t idx(int fap) {
  return static_cast<std::size_t>(fap - 1);
}

// Lip FAPs whose motion opens or protrudes the lips (scaled down by lip tension).
constexpr std::array<int, 14> kLipOpening = {4, 5, 8, 9, 10, 11, 16, 17, 51, 52, 55, 56, 57, 58};

// 1 over [start, end], a smooth fade over `ramp` seconds on either side.
double window(double t, double start, double end, double ramp) {
  double distance = 0;
  if (t < start) distance = start - t;
  if (t > end) distance = t - end;
  if (distance >= ramp) return 0;
  const double x = 1 - distance / ramp;
  return x * x * (3 - 2 * x);
}

double lerp(double a, double b, double t) {
  return a + (b - a) * t;
}

}  // namespace

double innerLipGap(const face::FapValues& faps, double neutral_gap, double jaw_coupling) {
  return neutral_gap - faps[idx(4)] - faps[idx(5)] + jaw_coupling * faps[idx(3)];
}

LipSync::LipSync(VisemeConfig visemes, MouthPca model)
    : visemes_(std::move(visemes)), model_(std::move(model)) {
  if (model_.components() > kMaxComponents || model_.components() < 1) {
    throw InputError(errorText("speech::LipSync", "model components",
                               "1 to " + std::to_string(kMaxComponents),
                               std::to_string(model_.components())));
  }
  const auto targets = visemes_.targets();
  for (int v = 0; v < kVisemeCount; ++v)
    model_.project(targets[static_cast<std::size_t>(v)], points_[static_cast<std::size_t>(v)]);
  model_.project(face::FapValues{}, neutral_);
}

std::span<const double> LipSync::visemePoint(int v) const {
  return std::span<const double>(points_[static_cast<std::size_t>(v)])
      .first(static_cast<std::size_t>(model_.components()));
}

Segment LipSync::segment(double start, double end, int viseme, int phoneme, double amplitude,
                         double dominance) const {
  const Viseme& v = visemes_.visemes[static_cast<std::size_t>(viseme)];
  Segment s;
  s.start = start;
  s.end = end;
  s.centre = 0.5 * (start + end);
  if (end - start < visemes_.min_duration) {
    s.start = s.centre - 0.5 * visemes_.min_duration;
    s.end = s.centre + 0.5 * visemes_.min_duration;
  }
  s.viseme = viseme;
  s.phoneme = phoneme;
  s.alpha = v.dominance * dominance;
  s.theta_before = v.anticipation;
  s.theta_after = v.carryover;
  s.constraint = v.constraintKind();
  if (viseme == 0) s.hold = std::max(0.0, 0.5 * (end - start) - visemes_.pause_edge);
  const auto& point = points_[static_cast<std::size_t>(viseme)];
  for (int k = 0; k < model_.components(); ++k) {
    const auto i = static_cast<std::size_t>(k);
    s.target[i] = neutral_[i] + amplitude * (point[i] - neutral_[i]);
  }
  return s;
}

double LipSync::reachOf(std::span<const Segment> segments) const {
  // Where the slowest-decaying function falls below 1e-4 of its magnitude; a pause's plateau
  // widens its reach by its hold.
  double theta_min = 1e9;
  double hold_max = 0;
  for (const Segment& s : segments) {
    theta_min = std::min({theta_min, s.theta_before, s.theta_after});
    hold_max = std::max(hold_max, s.hold);
  }
  return segments.empty() ? 0 : std::pow(std::log(1e4) / theta_min, 1.0 / visemes_.exponent) + hold_max;
}

double SpeechPlan::loudnessAt(double t) const {
  const double x = (t - loudness_start) / kLoudnessStep;
  if (loudness.empty() || !(x >= 0) || x > static_cast<double>(loudness.size() - 1)) return 0.0;
  const auto k = static_cast<std::size_t>(x);
  if (k + 1 >= loudness.size()) return loudness.back();
  const double f = x - static_cast<double>(k);
  return loudness[k] + f * (loudness[k + 1] - loudness[k]);
}

SpeechPlan LipSync::plan(const Utterance& utterance, const PhonemeTable& table) const {
  SpeechPlan plan;
  plan.duration = utterance.duration();
  const auto make = [&](double start, double end, int viseme, int phoneme, double amplitude,
                        double dominance) {
    plan.segments.push_back(segment(start, end, viseme, phoneme, amplitude, dominance));
  };
  const auto& phonemes = utterance.phonemes;
  const double first = phonemes.empty() ? plan.duration : utterance.seconds(phonemes.front().start);
  // The face is at rest before and after the utterance: silences reaching kRest seconds beyond the
  // audio give the first and last phonemes a neutral context to co-articulate with.
  constexpr double kRest = 0.3;
  make(std::min(0.0, first - kRest), first, 0, -1, 1, 1);
  for (std::size_t i = 0; i < phonemes.size(); ++i) {
    const PhonemeEvent& p = phonemes[i];
    const PhonemeRule* rule = table.find(p.phoneme);
    if (!rule) {
      throw InputError(errorText("speech::LipSync::plan", "phoneme of language " + table.language,
                                 "a mnemonic listed in its phoneme table", quote(p.phoneme)));
    }
    const double start = utterance.seconds(p.start);
    const double end = utterance.seconds(p.start + p.duration);
    plan.phoneme_visemes.push_back(rule->viseme);
    if (rule->end_viseme >= 0) {
      const double middle = 0.5 * (start + end);
      make(start, middle, rule->viseme, static_cast<int>(i), rule->amplitude, rule->dominance);
      make(middle, end, rule->end_viseme, static_cast<int>(i), rule->amplitude, rule->dominance);
    } else {
      make(start, end, rule->viseme, static_cast<int>(i), rule->amplitude, rule->dominance);
    }
  }
  const double last =
      phonemes.empty() ? plan.duration : utterance.seconds(phonemes.back().start + phonemes.back().duration);
  if (!phonemes.empty()) make(last, std::max(plan.duration, last + kRest), 0, -1, 1, 1);
  std::stable_sort(plan.segments.begin(), plan.segments.end(),
                   [](const Segment& a, const Segment& b) { return a.centre < b.centre; });
  plan.reach = reachOf(plan.segments);
  if (!utterance.pcm.empty() && visemes_.jaw_loudness.weight > 0)
    plan.loudness = loudnessEnvelope(utterance.pcm, utterance.sample_rate, visemes_.jaw_loudness);
  return plan;
}

void LipSync::evaluate(const SpeechPlan& plan, double t, std::span<double> coordinates) const {
  const auto k_count = static_cast<std::size_t>(model_.components());
  std::fill(coordinates.begin(), coordinates.begin() + static_cast<std::ptrdiff_t>(k_count), 0.0);
  const auto& segments = plan.segments;
  auto it = std::lower_bound(segments.begin(), segments.end(), t - plan.reach,
                             [](const Segment& s, double value) { return s.centre < value; });
  double total = 0;
  const double c = visemes_.exponent;
  for (; it != segments.end() && it->centre <= t + plan.reach; ++it) {
    const double tau = it->centre - t;  // > 0: before the centre (anticipation)
    const double theta = tau >= 0 ? it->theta_before : it->theta_after;
    const double distance = std::max(0.0, std::abs(tau) - it->hold);
    const double d = it->alpha * std::exp(-theta * (c == 1.0 ? distance : std::pow(distance, c)));
    total += d;
    for (std::size_t k = 0; k < k_count; ++k) coordinates[k] += d * it->target[k];
  }
  if (total <= 1e-300) {
    for (std::size_t k = 0; k < k_count; ++k) coordinates[k] = neutral_[k];
    return;
  }
  for (std::size_t k = 0; k < k_count; ++k) coordinates[k] /= total;
}

double LipSync::weight(const SpeechPlan& plan, std::size_t segment, double t) const {
  const double c = visemes_.exponent;
  const auto dominance = [&](const Segment& s) {
    const double tau = s.centre - t;
    const double distance = std::max(0.0, std::abs(tau) - s.hold);
    return s.alpha * std::exp(-(tau >= 0 ? s.theta_before : s.theta_after) * std::pow(distance, c));
  };
  double total = 0;
  for (const Segment& s : plan.segments) {
    if (std::abs(s.centre - t) <= plan.reach) total += dominance(s);
  }
  const double own = dominance(plan.segments[segment]);
  return total > 0 ? own / total : 0.0;
}

std::array<double, 4> LipSync::constraintActivity(const SpeechPlan& plan, double t) const {
  std::array<double, 4> activity{};
  const double ramp = visemes_.legibility.closure_ramp;
  const double span = plan.reach + 0.5;  // segments are at most this far from their centre when they matter
  auto it = std::lower_bound(plan.segments.begin(), plan.segments.end(), t - span,
                             [](const Segment& s, double value) { return s.centre < value; });
  for (; it != plan.segments.end() && it->centre <= t + span; ++it) {
    if (it->constraint == Constraint::kNone) continue;
    auto& a = activity[static_cast<std::size_t>(it->constraint)];
    a = std::max(a, window(t, it->start, it->end, ramp));
  }
  return activity;
}

bool LipSync::frame(const SpeechPlan& plan, double t, const ExpressionInput& expression,
                    face::FapFrame& out) const {
  assert(plan.reach >= 0 && std::isfinite(plan.reach) && "LipSync::frame(): a plan that plan() did not make");
  assert(std::is_sorted(plan.segments.begin(), plan.segments.end(),
                        [](const Segment& a, const Segment& b) { return a.centre < b.centre; }) &&
         "LipSync::frame(): a plan whose segments are not sorted by centre");
  bool clean = std::isfinite(t) && t >= 0 && t <= plan.duration + plan.reach &&
               std::isfinite(expression.jaw_scale) && std::isfinite(expression.lip_tension);
  for (const float value : expression.faps) clean = clean && std::isfinite(value);
  if (!clean) {
    out.values.fill(0.0f);
    out.mask.reset();
    rejected_frames_.count.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  std::array<double, kMaxComponents> coordinates{};
  evaluate(plan, t, coordinates);
  face::FapValues& f = out.values;
  f = expression.faps;
  face::FapValues speech{};
  model_.backProject(coordinates, speech);
  if (!plan.loudness.empty()) {
    const JawLoudnessConfig& jaw = visemes_.jaw_loudness;
    speech[idx(3)] = static_cast<float>((1 - jaw.weight) * speech[idx(3)] +
                                        jaw.weight * jaw.open_jaw_loud * plan.loudnessAt(t));
  }
  // Emotion shapes articulation: a wider jaw with arousal, tighter lips in anger.
  speech[idx(3)] *= static_cast<float>(1 + expression.jaw_scale);
  for (int fap : kLipOpening) speech[idx(fap)] *= static_cast<float>(1 - expression.lip_tension);
  const LegibilityConfig& rules = visemes_.legibility;
  const auto mouth_weight = static_cast<float>(rules.expression_mouth_weight);
  out.mask.reset();
  for (int fap : speechFaps()) {
    f[idx(fap)] = speech[idx(fap)] + mouth_weight * expression.faps[idx(fap)];
    out.mask.set(idx(fap));
  }
  for (int fap = 3; fap <= face::kFapCount; ++fap) {
    if (expression.faps[idx(fap)] != 0.0f) out.mask.set(idx(fap));
  }
  if (f[idx(3)] < 0) f[idx(3)] = 0;  // open_jaw is unidirectional

  const auto activity = constraintActivity(plan, t);
  const double coupling = rules.jaw_lip_coupling;
  if (const double a = activity[static_cast<std::size_t>(Constraint::kBilabial)]; a > 0) {
    f[idx(3)] = static_cast<float>(lerp(f[idx(3)], std::min<double>(f[idx(3)], rules.closure_jaw_max), a));
    // Upper, lower inner lip and the outer points that move with them.
    constexpr std::array<std::array<int, 4>, 3> kPairs = {{{4, 5, 51, 52}, {8, 10, 55, 57}, {9, 11, 56, 58}}};
    for (const auto& [upper, lower, outer_upper, outer_lower] : kPairs) {
      const double gap = rules.neutral_lip_gap - f[idx(upper)] - f[idx(lower)] + coupling * f[idx(3)];
      const auto shift = static_cast<float>(0.5 * a * gap);
      f[idx(upper)] += shift;
      f[idx(lower)] += shift;
      f[idx(outer_upper)] += shift;
      f[idx(outer_lower)] += shift;
    }
  }
  if (const double a = activity[static_cast<std::size_t>(Constraint::kLabiodental)]; a > 0) {
    f[idx(3)] =
        static_cast<float>(lerp(f[idx(3)], std::min<double>(f[idx(3)], rules.labiodental_jaw_max), a));
    const double reach = rules.labiodental_lower_lip + coupling * f[idx(3)];
    for (int fap : {5, 10, 11, 52, 57, 58}) {
      f[idx(fap)] = static_cast<float>(lerp(f[idx(fap)], std::max<double>(f[idx(fap)], reach), a));
    }
  }
  if (const double a = activity[static_cast<std::size_t>(Constraint::kRounded)]; a > 0) {
    for (int fap : {6, 7, 53, 54}) {
      f[idx(fap)] =
          static_cast<float>(lerp(f[idx(fap)], std::min<double>(f[idx(fap)], rules.rounding_stretch_max), a));
    }
    for (int fap : {16, 17}) {
      f[idx(fap)] = static_cast<float>(
          lerp(f[idx(fap)], std::max<double>(f[idx(fap)], rules.rounding_protrusion_min), a));
    }
  }
  return true;
}

face::FapSequence LipSync::animate(const SpeechPlan& plan, const ExpressionInput& expression, double fps,
                                   std::int64_t samples, int sample_rate) const {
  face::FapSequence sequence;
  sequence.fps = fps;
  const double exact = static_cast<double>(samples) * fps / sample_rate;
  const auto count = static_cast<std::size_t>(std::ceil(exact - 1e-9));
  sequence.frames.resize(count);
  for (std::size_t i = 0; i < count; ++i)
    frame(plan, static_cast<double>(i) / fps, expression, sequence.frames[i]);
  return sequence;
}

}  // namespace mien::speech
