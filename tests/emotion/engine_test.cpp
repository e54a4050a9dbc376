// The update equations by hand, decay, saturation, frame-rate independence, personality effects,
// persistence, the expression FAP vector, and no allocation in the per-frame calls.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "emotion/engine.h"
#include "emotion/events.h"
#include "emotion/personality.h"
#include "emotion/simulation.h"
#include "emotion/state_json.h"
#include "helpers.h"
#include "tests/support/shared_data.h"

#include "tests/support/allocation_counter.h"

namespace mien::emotion {
namespace {

using test::value;

const Model& tinyModel() {
  static const Model model = loadModel(mien::test::testData("emotion/tiny.yaml"));
  return model;
}

EventLog sceneEvents() {
  return loadEvents(mien::test::testData("emotion/scene.yaml"), test::occModel());
}

std::string engineError(const Model& model, std::vector<double> personality) {
  try {
    Engine engine(model, personality);
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(EngineDecay, ExactHalfLife) {
  Engine engine(tinyModel(), std::vector<double>{0.0, 0.0});
  const std::vector<float> impulse{0.8f, 0.0f};
  AppraisalEvent e;
  e.impulses = impulse;
  engine.appraise(e);
  EXPECT_DOUBLE_EQ(value(engine, "content"), static_cast<double>(0.8f));
  EXPECT_DOUBLE_EQ(test::moodValue(engine, "good_bad"), 0.5 * static_cast<double>(0.8f));
  engine.advance(2.0);  // content's half-life
  EXPECT_NEAR(value(engine, "content"), static_cast<double>(0.8f) / 2, 1e-15);
  engine.advance(2.0);
  EXPECT_NEAR(value(engine, "content"), static_cast<double>(0.8f) / 4, 1e-15);
  engine.advance(6.0);  // the mood's half-life is 10 s
  EXPECT_NEAR(test::moodValue(engine, "good_bad"), 0.5 * static_cast<double>(0.8f) / 2, 1e-15);
  EXPECT_DOUBLE_EQ(engine.time(), 10.0);
}

TEST(EngineDecay, PersonalityScalesHalfLifeGainAndBaseline) {
  // annoyed: half-life 3·exp(-0.5·calm), gain 1 - 0.5·calm; good_bad rests at 0.5·warmth.
  Engine engine(tinyModel(), std::vector<double>{0.4, 0.6});
  EXPECT_DOUBLE_EQ(engine.moodBaselines()[0], 0.3);
  EXPECT_DOUBLE_EQ(test::moodValue(engine, "good_bad"), 0.3);
  const std::vector<float> impulse{0.0f, 0.5f};
  AppraisalEvent e;
  e.impulses = impulse;
  engine.appraise(e);
  EXPECT_NEAR(value(engine, "annoyed"), 0.5 * 0.8, 1e-7);
  engine.advance(3.0 * std::exp(-0.2));
  EXPECT_NEAR(value(engine, "annoyed"), 0.5 * 0.8 / 2, 1e-7);
}

TEST(EngineDecay, RejectsNegativeAndNonFiniteSteps) {
  Engine engine(tinyModel(), std::vector<double>{0.0, 0.0});
  EXPECT_FALSE(engine.advance(-1.0));
  EXPECT_FALSE(engine.advance(std::nan("")));
  EXPECT_FALSE(engine.advance(INFINITY));
  EXPECT_EQ(engine.time(), 0.0);
}

TEST(EngineSaturation, ClipAndSoft) {
  Engine clip(test::occModel(), test::zeros(test::occModel()));
  for (int i = 0; i < 5; ++i) clip.appraise(AppraisalEvent{}.set(Variable::kDesirability, 0.6f));
  EXPECT_EQ(value(clip, "joy"), 1.0);
  const Model pad = findModel("pad");  // soft saturation
  Engine soft(pad, test::zeros(pad));
  double last = 0;
  for (int i = 0; i < 8; ++i) {
    soft.appraise(AppraisalEvent{}.set(Variable::kDesirability, 0.9f));
    EXPECT_GT(value(soft, "pleasure"), last);
    EXPECT_LT(value(soft, "pleasure"), 1.0);
    last = value(soft, "pleasure");
  }
  EXPECT_GT(last, 0.95);
  for (double mood : soft.mood()) EXPECT_LE(std::fabs(mood), 1.0);
}

TEST(EngineErrors, PersonalityOfTheWrongSizeOrRange) {
  EXPECT_EQ(engineError(test::occModel(), {0.0, 0.0}),
            "emotion::Engine(): personality of model \"occ\", expected 5 trait values but got 2");
  EXPECT_EQ(engineError(test::occModel(), {0.0, 0.0, 2.0, 0.0, 0.0}),
            "emotion::Engine(): trait extraversion, expected a value in [-1, 1] but got 2");
}

TEST(EngineTime, EventsApplyAtTheirExactTimes) {
  const std::vector<TimedEvent> events = {{0.55, AppraisalEvent{}.set(Variable::kDesirability, 0.8f)}};
  Engine stepped(tinyModel(), std::vector<double>{0.0, 0.0});
  std::span<const TimedEvent> pending = events;
  for (int k = 1; k <= 10; ++k) pending = pending.subspan(stepped.advanceTo(k * 0.1, pending));
  EXPECT_TRUE(pending.empty());
  EXPECT_NEAR(value(stepped, "content"), static_cast<double>(0.8f) * std::exp2(-(1.0 - 0.55) / 2), 1e-12);
}

TEST(EngineTime, TenHertzAndHundredHertzGiveTheSameTrajectory) {
  const EventLog log = sceneEvents();
  const auto personality = findPersonality("cheerful", test::occModel());
  const Trajectory slow = simulate(test::occModel(), personality, log, {.rate = 10});
  const Trajectory fast = simulate(test::occModel(), personality, log, {.rate = 100});
  ASSERT_EQ(slow.times.size(), 351u);
  ASSERT_EQ(fast.times.size(), 3501u);
  double worst = 0;
  for (std::size_t row = 0; row < slow.times.size(); ++row) {
    for (std::size_t c = 0; c < slow.columns.size(); ++c) {
      const double range = slow.high[c] - slow.low[c];
      worst = std::max(worst, std::fabs(slow.value(row, c) - fast.value(row * 10, c)) / range);
    }
  }
  EXPECT_LT(worst, 0.01);  // the contract
  EXPECT_LT(worst, 1e-9);  // what the closed form gives: the same values up to rounding
}

TEST(EnginePersonality, ExtravertedStablePeopleFeelMorePositiveAndLessNegative) {
  const EventLog log = sceneEvents();
  const Trajectory cheerful =
      simulate(test::occModel(), findPersonality("cheerful", test::occModel()), log, {.rate = 20});
  const Trajectory anxious =
      simulate(test::occModel(), findPersonality("anxious", test::occModel()), log, {.rate = 20});
  auto peak = [](const Trajectory& t, std::string_view name) {
    const auto c =
        static_cast<std::size_t>(std::find(t.columns.begin(), t.columns.end(), name) - t.columns.begin());
    double best = 0;
    for (std::size_t row = 0; row < t.times.size(); ++row) best = std::max(best, t.value(row, c));
    return best;
  };
  for (const char* positive : {"joy", "hope", "relief"}) {
    EXPECT_GT(peak(cheerful, positive), peak(anxious, positive) + 0.05) << positive;
  }
  for (const char* negative : {"distress", "fear", "disappointment", "pity", "anger", "reproach"}) {
    EXPECT_LT(peak(cheerful, negative), peak(anxious, negative) - 0.05) << negative;
  }
}

TEST(EnginePersonality, DefaultMoodFollowsMehrabian) {
  // ALMA's worked example (O .4, C .8, E .6, A .3, stability .4) rests at P .38, A -.08, D .50.
  Engine engine(test::occModel(), findPersonality("cheerful", test::occModel()));
  EXPECT_NEAR(test::moodValue(engine, "pleasure"), 0.38, 0.005);
  EXPECT_NEAR(test::moodValue(engine, "arousal"), -0.08, 0.005);
  EXPECT_NEAR(test::moodValue(engine, "dominance"), 0.50, 0.005);
}

TEST(EngineExpression, WeightsAndFapVectorByHand) {
  Engine engine(tinyModel(), std::vector<double>{0.0, 0.0});
  const std::vector<float> impulse{0.8f, 0.0f};
  AppraisalEvent e;
  e.impulses = impulse;
  engine.appraise(e);
  std::vector<float> weights(2);
  ASSERT_TRUE(engine.expressionWeights(weights));
  EXPECT_FLOAT_EQ(weights[0], 0.8f);  // smile = content
  EXPECT_FLOAT_EQ(weights[1], 0.0f);  // frown = annoyed - 0.5·good_bad < 0, clamped
  const FapVector faps = engine.expressionFaps();
  EXPECT_FLOAT_EQ(faps[11], 80.0f);  // FAP 12 raise_l_cornerlip
  EXPECT_FLOAT_EQ(faps[12], 80.0f);
  EXPECT_FLOAT_EQ(faps[30], 0.0f);
  std::vector<float> wrong(3);
  EXPECT_FALSE(engine.expressionWeights(wrong));
}

TEST(EngineExpression, OccWeightsStayWithinTheirTotalAndFollowTheFacs) {
  Engine engine(test::occModel(), test::zeros(test::occModel()));
  AppraisalEvent insult =
      AppraisalEvent{}.set(Variable::kPraiseworthiness, -0.6f).set(Variable::kDesirability, -0.5f);
  insult.agent = AgentRole::kOther;
  engine.appraise(insult);
  std::vector<float> weights(engine.model().expressionCount());
  engine.expressionWeights(weights);
  double total = 0;
  for (float w : weights) {
    EXPECT_GE(w, 0.0f);
    total += w;
  }
  EXPECT_LE(total, 1.0 + 1e-6);
  const auto anger = static_cast<std::size_t>(
      std::find(engine.model().expression_names.begin(), engine.model().expression_names.end(), "anger") -
      engine.model().expression_names.begin());
  EXPECT_EQ(std::max_element(weights.begin(), weights.end()) - weights.begin(), static_cast<long>(anger));
  const FapVector faps = engine.expressionFaps();
  EXPECT_LT(faps[30], 0.0f);  // FAP 31 raise_l_i_eyebrow: AU4 lowers the brows in anger
  EXPECT_GT(faps[36], 0.0f);  // FAP 37 squeeze_l_eyebrow
}

TEST(EngineAllocation, PerFrameCallsDoNotAllocate) {
  Engine engine(test::occModel(), findPersonality("cheerful", test::occModel()));
  const EventLog log = sceneEvents();
  FapVector faps{};
  std::vector<float> weights(engine.model().expressionCount());
  engine.advance(0.01);
  const std::size_t before = mien::test::allocationCount();
  std::span<const TimedEvent> pending = log.events;
  for (int frame = 1; frame <= 3000; ++frame) {
    pending = pending.subspan(engine.advanceTo(frame * 0.01, pending));
    engine.appraise(log.events[static_cast<std::size_t>(frame) % log.events.size()].event);
    engine.advance(0.01);
    engine.expressionWeights(weights);
    engine.expressionFaps(faps);
  }
  EXPECT_EQ(mien::test::allocationCount() - before, 0u);
  EXPECT_TRUE(pending.empty());
}

TEST(EngineJson, RoundTripIsExact) {
  const EventLog log = sceneEvents();
  const auto personality = findPersonality("anxious", test::occModel());
  Engine original(test::occModel(), personality);
  std::span<const TimedEvent> pending = log.events;
  pending = pending.subspan(original.advanceTo(12.345, pending));  // the diagnosis is pending
  ASSERT_FALSE(original.state().prospects.empty());
  ASSERT_FALSE(original.state().contributions.empty());
  const std::string text = saveState(original);
  Engine restored(test::occModel(), personality);
  loadState(restored, text, "state.json");
  EXPECT_EQ(restored.state(), original.state());
  EXPECT_EQ(saveState(restored), text);
  original.advanceTo(40, pending);
  restored.advanceTo(40, pending);
  EXPECT_EQ(restored.state(), original.state());
}

std::string stateError(std::string_view text) {
  Engine engine(test::occModel(), test::zeros(test::occModel()));
  try {
    loadState(engine, text, "state.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(EngineJson, BadStatesAreRejectedWithTheField) {
  Engine engine(test::occModel(), test::zeros(test::occModel()));
  std::string good = saveState(engine);
  // Read by config/json_input.h: no library text, nesting bounded (a deep document crashed the
  // reader), a repeated key named.
  EXPECT_EQ(stateError("{"),
            "state.json: emotion::loadState(): the document, expected JSON but got a syntax error at byte 2");
  EXPECT_EQ(
      stateError(std::string(100000, '[') + std::string(100000, ']')),
      "state.json: emotion::loadState(): " +
          [] {
            std::string path;
            for (int level = 0; level < 64; ++level) path += "[0]";
            return path;
          }() +
          ", expected arrays and objects at most 64 deep but got deeper");
  EXPECT_EQ(
      stateError(R"({"time": 1, "time": 2})"),
      "state.json: emotion::loadState(): time, expected unique keys in an object but got a second \"time\"");
  EXPECT_EQ(stateError(R"({"time": 1e999})"),
            "state.json: emotion::loadState(): time, expected a number within the range of a double but got "
            "\"1e999\"");
  std::string other = good;
  other.replace(other.find("\"occ\""), 5, "\"tiny\"");
  EXPECT_EQ(stateError(other), "state.json: emotion::loadState(): model, expected \"occ\" but got \"tiny\"");
  std::string unknown = good;
  unknown.replace(unknown.find("\"joy\""), 5, "\"joi\"");
  EXPECT_EQ(
      stateError(unknown),
      "state.json: emotion::loadState(): emotion.joi, expected a dimension of the model but got \"joi\"");
  std::string range = good;
  range.replace(range.find("\"distress\": 0.0"), 15, "\"distress\": 1.5");
  EXPECT_EQ(
      stateError(range),
      "state.json: emotion::Engine::restore(): emotion distress, expected a value in its range but got 1.5");
}

}  // namespace
}  // namespace mien::emotion
