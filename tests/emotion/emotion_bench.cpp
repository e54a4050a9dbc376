// Appraisal + update steps per second on the 24-dimension OCC model, against a baseline measured in
// the same run: a plain loop of the same number of exp() decays (one per emotion and mood axis).
// Quality figure: the largest difference between the 10 Hz and the 100 Hz trajectories of the
// same scene, relative to each dimension's range (the contract is < 1 %).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <vector>

#include "emotion/engine.h"
#include "emotion/events.h"
#include "emotion/model.h"
#include "emotion/personality.h"
#include "emotion/simulation.h"

namespace {

using namespace mien::emotion;

constexpr int kStepsPerIteration = 1000;

// A mix of every appraisal branch: well-being, prospects and their outcomes, fortunes of others,
// attribution, compounds, attraction.
std::vector<AppraisalEvent> eventMix() {
  std::vector<AppraisalEvent> events;
  for (int i = 0; i < 64; ++i) {
    const float s = (i % 2) ? 1.0f : -1.0f;
    AppraisalEvent e;
    switch (i % 8) {
      case 0:
        e.set(Variable::kDesirability, 0.6f * s);
        break;
      case 1:
        e.set(Variable::kDesirability, 0.7f * s).set(Variable::kLikelihood, 0.5f);
        e.prospect = ProspectState::kPending;
        e.goal = i % 5;
        break;
      case 2:
        e.prospect = (i % 16) < 8 ? ProspectState::kConfirmed : ProspectState::kDisconfirmed;
        e.goal = (i - 1) % 5;
        break;
      case 3:
        e.set(Variable::kDesirabilityForOther, 0.5f * s).set(Variable::kLiking, (i % 3) ? 0.8f : -0.6f);
        break;
      case 4:
        e.set(Variable::kPraiseworthiness, 0.7f * s);
        e.agent = AgentRole::kSelf;
        break;
      case 5:
        e.set(Variable::kPraiseworthiness, 0.6f * s).set(Variable::kDesirability, 0.6f * s);
        e.agent = AgentRole::kOther;
        break;
      case 6:
        e.set(Variable::kAppealingness, 0.8f * s);
        break;
      default:
        e.set(Variable::kImportance, 0.5f).set(Variable::kDesirability, 0.3f * s);
        break;
    }
    events.push_back(e);
  }
  return events;
}

double baselineSeconds(int steps, std::size_t dims) {
  std::vector<double> value(dims, 0.5), rate(dims);
  for (std::size_t i = 0; i < dims; ++i) rate[i] = 0.1 + 0.01 * static_cast<double>(i);
  double best = 1e9;
  for (int repeat = 0; repeat < 5; ++repeat) {
    const auto start = std::chrono::steady_clock::now();
    for (int s = 0; s < steps; ++s) {
      const double dt = 0.01 + 1e-6 * (s & 7);
      for (std::size_t i = 0; i < dims; ++i) value[i] = 0.1 + (value[i] - 0.1) * std::exp(-rate[i] * dt);
      benchmark::DoNotOptimize(value.data());
    }
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

double frameRateError(const Model& model, const std::vector<double>& personality) {
  const EventLog log = loadEvents(std::string(MIEN_TEST_DATA) + "/emotion/scene.yaml", model);
  const Trajectory slow = simulate(model, personality, log, {.rate = 10});
  const Trajectory fast = simulate(model, personality, log, {.rate = 100});
  double worst = 0;
  for (std::size_t row = 0; row < slow.times.size(); ++row) {
    for (std::size_t c = 0; c < slow.columns.size(); ++c) {
      worst = std::max(
          worst, std::fabs(slow.value(row, c) - fast.value(row * 10, c)) / (slow.high[c] - slow.low[c]));
    }
  }
  return worst;
}

// state.range(0): 0 = fixed dt (a frame loop), 1 = a different dt every step (events between frames).
void BM_AppraiseAndUpdate(benchmark::State& state) {
  const Model model = findModel("occ");
  const std::vector<double> personality = findPersonality("cheerful", model);
  Engine engine(model, personality);
  const std::vector<AppraisalEvent> events = eventMix();
  const bool variable = state.range(0) == 1;
  const double baseline = baselineSeconds(kStepsPerIteration, model.emotionCount() + model.moodCount());
  double best = 1e9;
  std::size_t step = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for (int s = 0; s < kStepsPerIteration; ++s, ++step) {
      engine.appraise(events[step % events.size()]);
      engine.advance(variable ? 0.01 + 1e-6 * static_cast<double>(step & 7) : 0.01);
    }
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    benchmark::DoNotOptimize(engine.emotions().data());
  }
  for (std::size_t i = 0; i < model.emotionCount(); ++i) {
    const double v = engine.emotions()[i];
    if (!(v >= model.emotion_low[i] && v <= model.emotion_high[i])) {
      state.SkipWithError("an emotion left its range");
      return;
    }
  }
  double total = 0;
  for (double v : engine.emotions()) total += v;
  if (!(total > 0)) {
    state.SkipWithError("the events raised no emotion");
    return;
  }
  const double error = frameRateError(model, personality);
  if (!(error < 0.01)) {
    state.SkipWithError("10 Hz and 100 Hz trajectories differ by 1 % or more");
    return;
  }
  state.counters["steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * kStepsPerIteration, benchmark::Counter::kIsRate);
  state.counters["best_steps_per_s"] = kStepsPerIteration / best;
  state.counters["x_exp_decay_baseline"] = best / baseline;
  state.counters["rate_error_10_vs_100Hz"] = error;
  state.counters["dims"] = static_cast<double>(model.emotionCount());
}
BENCHMARK(BM_AppraiseAndUpdate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
