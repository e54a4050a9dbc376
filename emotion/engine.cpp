#include "emotion/engine.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "config/error.h"

namespace mien::emotion {
namespace {

constexpr double kLn2 = 0.69314718055994530942;

double dot(const double* row, std::span<const double> values) {
  double sum = 0;
  for (std::size_t i = 0; i < values.size(); ++i) sum += row[i] * values[i];
  return sum;
}

}  // namespace

Engine::Engine(const Model& model, std::span<const double> personality)
    : model_(&model), personality_(personality.begin(), personality.end()) {
  const std::size_t n = model.traitCount(), k = model.moodCount(), m = model.emotionCount();
  if (personality.size() != n) {
    throw InputError(errorText("emotion::Engine", "personality of model " + quote(model.name),
                               std::to_string(n) + " trait values", std::to_string(personality.size())));
  }
  for (std::size_t t = 0; t < n; ++t) {
    const double value = personality[t];
    if (!(value >= model.trait_low[t] && value <= model.trait_high[t])) {
      throw InputError(errorText(
          "emotion::Engine", "trait " + model.trait_names[t],
          "a value in [" + numberText(model.trait_low[t]) + ", " + numberText(model.trait_high[t]) + "]",
          numberText(value)));
    }
  }
  emotion_baseline_.resize(m);
  emotion_rate_.resize(m);
  gain_base_.resize(m);
  for (std::size_t i = 0; i < m; ++i) {
    emotion_baseline_[i] =
        std::clamp(model.emotion_baseline[i] + dot(&model.emotion_baseline_traits[i * n], personality_),
                   model.emotion_low[i], model.emotion_high[i]);
    const double half_life =
        model.emotion_half_life[i] * std::exp(dot(&model.emotion_half_life_traits[i * n], personality_));
    emotion_rate_[i] = kLn2 / half_life;
    gain_base_[i] = 1.0 + dot(&model.emotion_traits[i * n], personality_);
  }
  mood_baseline_.resize(k);
  mood_rate_.resize(k);
  for (std::size_t j = 0; j < k; ++j) {
    mood_baseline_[j] =
        std::clamp(model.mood_bias[j] + dot(&model.mood_from_personality[j * n], personality_),
                   model.mood_low[j], model.mood_high[j]);
    const double half_life =
        model.mood_half_life[j] * std::exp(dot(&model.mood_half_life_traits[j * n], personality_));
    mood_rate_[j] = kLn2 / half_life;
  }
  mood_gain_ = model.mood_gain * std::max(0.0, 1.0 + dot(model.mood_gain_traits.data(), personality_));
  state_.emotion = emotion_baseline_;
  state_.mood = mood_baseline_;
  state_.prospects.reserve(static_cast<std::size_t>(model.max_prospects));
  state_.contributions.reserve(static_cast<std::size_t>(model.max_prospects) * m);
  influence_.assign(m, 0.0);
  pending_.assign(m, 0.0);
  gains_.assign(m, 0.0);
  delta_.assign(m, 0.0);
  before_.assign(m, 0.0);
  weights_.assign(model.expressionCount(), 0.0f);
  decay_factors_.assign(m + k, 1.0);
  for (std::size_t d = 0; d < m + k; ++d) {
    const double rate = d < m ? emotion_rate_[d] : mood_rate_[d - m];
    auto found = std::find(distinct_rates_.begin(), distinct_rates_.end(), rate);
    if (found == distinct_rates_.end()) found = distinct_rates_.insert(distinct_rates_.end(), rate);
    rate_index_.push_back(static_cast<std::uint32_t>(found - distinct_rates_.begin()));
  }
  distinct_factors_.assign(distinct_rates_.size(), 1.0);
}

bool Engine::advance(double dt) {
  if (!(dt >= 0) || !std::isfinite(dt)) return false;
  if (dt == 0) return true;
  const std::size_t m = state_.emotion.size(), k = state_.mood.size();
  if (dt != cached_dt_) {
    // Frame loops step with a fixed dt: the exponentials are computed once per distinct dt.
    for (std::size_t r = 0; r < distinct_rates_.size(); ++r)
      distinct_factors_[r] = std::exp(-distinct_rates_[r] * dt);
    for (std::size_t d = 0; d < m + k; ++d) decay_factors_[d] = distinct_factors_[rate_index_[d]];
    cached_dt_ = dt;
  }
  double* emotion = state_.emotion.data();
  for (std::size_t i = 0; i < m; ++i) {
    emotion[i] = emotion_baseline_[i] + (emotion[i] - emotion_baseline_[i]) * decay_factors_[i];
  }
  double* mood = state_.mood.data();
  for (std::size_t j = 0; j < k; ++j) {
    mood[j] = mood_baseline_[j] + (mood[j] - mood_baseline_[j]) * decay_factors_[m + j];
  }
  state_.time += dt;
  return true;
}

double Engine::saturate(double value, double delta, double low, double high) const {
  if (!model_->soft_saturation) return std::clamp(value + delta, low, high);
  const double range = high - low;
  if (delta > 0) return high - (high - value) * std::exp(-delta / range);
  if (delta < 0) return low + (value - low) * std::exp(delta / range);
  return value;
}

void Engine::endProspect(std::int32_t goal) {
  auto& contributions = state_.contributions;
  for (const ProspectContribution& item : contributions) {
    if (item.goal != goal) continue;
    const std::size_t i = item.emotion;
    const double remaining = item.amount * std::exp(-emotion_rate_[i] * (state_.time - item.time));
    double& value = state_.emotion[i];
    if (value > emotion_baseline_[i]) value = std::max(emotion_baseline_[i], value - remaining);
  }
  std::erase_if(contributions, [goal](const ProspectContribution& item) { return item.goal == goal; });
}

void Engine::appraise(const AppraisalEvent& input) {
  const Model& model = *model_;
  const std::size_t m = influence_.size();
  AppraisalEvent event = input;
  if (!event.has(Variable::kImportance)) event.set(Variable::kImportance, 1.0f);

  constexpr std::uint8_t kGoalBits = (1u << static_cast<unsigned>(Variable::kDesirability)) |
                                     (1u << static_cast<unsigned>(Variable::kLikelihood)) |
                                     (1u << static_cast<unsigned>(Variable::kImportance));
  if (event.goal >= 0 && event.prospect != ProspectState::kNone) {
    auto& prospects = state_.prospects;
    auto found = std::find_if(prospects.begin(), prospects.end(),
                              [&](const ProspectRecord& record) { return record.goal == event.goal; });
    endProspect(event.goal);  // a resolution, or a pending update that replaces the old prospect
    if (event.prospect == ProspectState::kPending) {
      ProspectRecord record;
      record.goal = event.goal;
      record.desirability = event.get(Variable::kDesirability);
      record.likelihood = event.get(Variable::kLikelihood);
      record.importance = event.get(Variable::kImportance);
      record.present = static_cast<std::uint8_t>(event.present & kGoalBits);
      if (found != prospects.end()) {
        *found = record;
      } else {
        if (prospects.size() == prospects.capacity()) {
          endProspect(prospects.front().goal);
          prospects.erase(prospects.begin());
        }
        prospects.push_back(record);
      }
    } else {
      event.present =
          static_cast<std::uint8_t>(event.present & ~(1u << static_cast<unsigned>(Variable::kLikelihood)));
      if (found != prospects.end()) {
        if (!input.has(Variable::kDesirability) &&
            found->present & (1u << static_cast<unsigned>(Variable::kDesirability))) {
          event.set(Variable::kDesirability, found->desirability);
        }
        if (!input.has(Variable::kImportance)) event.set(Variable::kImportance, found->importance);
        if (found->present & (1u << static_cast<unsigned>(Variable::kLikelihood))) {
          event.set(Variable::kLikelihood, found->likelihood);
        }
        prospects.erase(found);
      }
    }
  }

  std::fill(influence_.begin(), influence_.end(), 0.0);
  std::fill(pending_.begin(), pending_.end(), 0.0);
  if (event.impulses.size() == m) {
    for (std::size_t i = 0; i < m; ++i) influence_[i] = event.impulses[i];
  }
  const unsigned prospect_bit = 1u << static_cast<unsigned>(event.prospect);
  const unsigned agent_bit = 1u << static_cast<unsigned>(event.agent);
  const bool pending = event.prospect == ProspectState::kPending && event.goal >= 0;
  for (const CompiledRule& rule : model.rules) {
    if (!(rule.prospect_mask & prospect_bit) || !(rule.agent_mask & agent_bit)) continue;
    if ((event.present & rule.required) != rule.required) continue;
    bool match = true;
    for (unsigned bits = rule.positive; bits && match; bits &= bits - 1)
      match = event.values[std::countr_zero(bits)] > 0;
    for (unsigned bits = rule.negative; bits && match; bits &= bits - 1)
      match = event.values[std::countr_zero(bits)] < 0;
    if (!match) continue;
    float potential = rule.gain;
    for (unsigned bits = rule.factors; bits; bits &= bits - 1)
      potential *= std::fabs(event.values[std::countr_zero(bits)]);
    const float intensity = std::fabs(potential) - rule.threshold;
    if (intensity <= 0) continue;
    const double signed_intensity = potential < 0 ? -intensity : intensity;
    influence_[rule.emotion] += signed_intensity;
    if (pending) pending_[rule.emotion] += signed_intensity;
  }
  applyInfluence();
  if (pending) {
    for (std::size_t i = 0; i < m; ++i) {
      const double amount = state_.emotion[i] - before_[i];
      if (pending_[i] > 0 && amount > 0 && state_.contributions.size() < state_.contributions.capacity()) {
        state_.contributions.push_back({event.goal, static_cast<std::uint32_t>(i), amount, state_.time});
      }
    }
  }
}

void Engine::applyInfluence() {
  const Model& model = *model_;
  const std::size_t m = influence_.size(), k = state_.mood.size();
  // Ψm: mood first (PME order).
  for (std::size_t j = 0; j < k; ++j) {
    const double push = mood_gain_ * dot(&model.mood_push[j * m], influence_);
    state_.mood[j] = saturate(state_.mood[j], push, model.mood_low[j], model.mood_high[j]);
  }
  // Ψe with the new mood.
  double drive_positive = 0, drive_negative = 0;
  for (std::size_t i = 0; i < m; ++i) {
    gains_[i] = std::max(0.0, gain_base_[i] + dot(&model.emotion_mood_congruence[i * k], state_.mood));
    const double drive = gains_[i] * influence_[i];
    delta_[i] = drive;
    if (drive > 0 && model.emotion_valence[i] > 0) drive_positive += drive;
    if (drive > 0 && model.emotion_valence[i] < 0) drive_negative += drive;
  }
  for (std::size_t i = 0; i < m; ++i) {
    if (model.emotion_valence[i] > 0) delta_[i] -= model.inhibition * drive_negative;
    if (model.emotion_valence[i] < 0) delta_[i] -= model.inhibition * drive_positive;
    before_[i] = state_.emotion[i];
    if (delta_[i] != 0) {
      state_.emotion[i] = saturate(state_.emotion[i], delta_[i], model.emotion_low[i], model.emotion_high[i]);
    }
  }
}

std::size_t Engine::advanceTo(double time, std::span<const TimedEvent> events) {
  std::size_t used = 0;
  while (used < events.size() && events[used].time <= time) {
    if (events[used].time > state_.time) advance(events[used].time - state_.time);
    appraise(events[used].event);
    ++used;
  }
  if (time > state_.time) advance(time - state_.time);
  return used;
}

bool Engine::expressionWeights(std::span<float> out) const {
  const Model& model = *model_;
  const std::size_t x = model.expressionCount(), m = state_.emotion.size(), k = state_.mood.size();
  if (out.size() != x) return false;
  double total = 0;
  for (std::size_t e = 0; e < x; ++e) {
    const double weight = model.expression_bias[e] +
                          dot(&model.expression_from_emotions[e * m], state_.emotion) +
                          dot(&model.expression_from_mood[e * k], state_.mood);
    out[e] = static_cast<float>(std::clamp(weight, 0.0, 1.0));
    total += out[e];
  }
  if (total > model.expression_max_total && total > 0) {
    const float scale = static_cast<float>(model.expression_max_total / total);
    for (float& weight : out) weight *= scale;
  }
  return true;
}

void Engine::expressionFaps(FapVector& out) const {
  out.fill(0.0f);
  expressionWeights(weights_);
  for (std::size_t e = 0; e < weights_.size(); ++e) {
    const float weight = weights_[e];
    if (weight == 0) continue;
    const FapVector& profile = model_->expression_faps[e];
    for (std::size_t f = 0; f < out.size(); ++f) out[f] += weight * profile[f];
  }
}

FapVector Engine::expressionFaps() const {
  FapVector out;
  expressionFaps(out);
  return out;
}

void Engine::restore(const State& state) {
  const Model& model = *model_;
  auto fail = [](std::string what, std::string expected, std::string got) {
    throw InputError(errorText("emotion::Engine::restore", what, expected, got));
  };
  if (state.emotion.size() != model.emotionCount()) {
    fail("emotion values", std::to_string(model.emotionCount()), std::to_string(state.emotion.size()));
  }
  if (state.mood.size() != model.moodCount()) {
    fail("mood values", std::to_string(model.moodCount()), std::to_string(state.mood.size()));
  }
  for (std::size_t i = 0; i < state.emotion.size(); ++i) {
    if (!(state.emotion[i] >= model.emotion_low[i] && state.emotion[i] <= model.emotion_high[i])) {
      fail("emotion " + model.emotion_names[i], "a value in its range", numberText(state.emotion[i]));
    }
  }
  for (std::size_t j = 0; j < state.mood.size(); ++j) {
    if (!(state.mood[j] >= model.mood_low[j] && state.mood[j] <= model.mood_high[j])) {
      fail("mood " + model.mood_names[j], "a value in its range", numberText(state.mood[j]));
    }
  }
  if (state.prospects.size() > state_.prospects.capacity() ||
      state.contributions.size() > state_.contributions.capacity()) {
    fail("prospects", "at most " + std::to_string(model.max_prospects),
         std::to_string(state.prospects.size()));
  }
  for (const ProspectContribution& item : state.contributions) {
    if (item.emotion >= model.emotionCount())
      fail("prospect emotion index", "an emotion of the model", std::to_string(item.emotion));
  }
  // Assign element-wise to keep the reserved capacities.
  state_.time = state.time;
  state_.emotion = state.emotion;
  state_.mood = state.mood;
  state_.prospects.assign(state.prospects.begin(), state.prospects.end());
  state_.contributions.assign(state.contributions.begin(), state.contributions.end());
}

}  // namespace mien::emotion
