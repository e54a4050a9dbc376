// Models, personalities and event logs from config: the shipped files, a custom model end to end,
// and the exact errors for bad files.
#include <gtest/gtest.h>

#include "config/paths.h"
#include "emotion/events.h"
#include "emotion/model.h"
#include "emotion/personality.h"
#include "emotion/simulation.h"
#include "helpers.h"
#include "tests/support/shared_data.h"

namespace mien::emotion {
namespace {

std::string modelError(std::string_view text) {
  try {
    compileModel(config::loadText<ModelConfig>(text, "m.yaml"));
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

std::string eventsError(std::string_view text) {
  try {
    eventsFromText(text, "e.yaml", test::occModel());
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

std::string personalityError(std::string_view text) {
  try {
    personalityFromText(text, "p.yaml", test::occModel());
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(Models, ShippedModelsLoadWithTheirSizes) {
  const auto models = shippedModels();
  ASSERT_EQ(models.size(), 3u);
  EXPECT_EQ(models[0].name, "ekman");
  EXPECT_EQ(models[0].emotions, 6u);
  EXPECT_EQ(models[0].mood_axes, 1u);  // the single good/bad axis
  EXPECT_EQ(models[1].name, "occ");
  EXPECT_EQ(models[1].emotions, 24u);
  EXPECT_EQ(models[1].mood_axes, 3u);
  EXPECT_EQ(models[1].traits, 5u);
  EXPECT_EQ(models[2].name, "pad");
  EXPECT_EQ(models[2].emotions, 3u);
  for (const ModelEntry& entry : models) {
    const Model model = loadModel(entry.file);
    EXPECT_EQ(model.expressionCount(), 6u) << entry.name;
    EXPECT_FALSE(model.rules.empty()) << entry.name;
    for (const FapVector& profile : model.expression_faps) {
      EXPECT_EQ(profile[0], 0.0f);  // FAP 1 and 2 are high-level; profiles are low-level FAPs
      EXPECT_EQ(profile[1], 0.0f);
    }
  }
}

TEST(Models, ShippedOccFileIsTheInCodeDefault) {
  const ModelConfig shipped = config::load<ModelConfig>(config::shippedConfigDir() / "emotion" / "occ.yaml");
  EXPECT_EQ(config::dump(shipped, ""), config::dump(ModelConfig{}, ""));
}

TEST(Models, EveryShippedModelShowsTheSameEkmanFaces) {
  // The six profiles are tuned once (ekmanExpressions()); every shipped model must carry them
  // unchanged, whatever it maps onto them.
  const auto reference = ekmanExpressions();
  for (const ModelEntry& entry : shippedModels()) {
    const ModelConfig config = config::load<ModelConfig>(entry.file);
    ASSERT_EQ(config.expressions.size(), reference.size()) << entry.name;
    for (std::size_t x = 0; x < reference.size(); ++x) {
      EXPECT_EQ(config.expressions[x].name, reference[x].name) << entry.name;
      EXPECT_EQ(config.expressions[x].faps, reference[x].faps) << entry.name << " " << reference[x].name;
    }
  }
}

TEST(Models, EkmanProfilesFollowTheFacsDirections) {
  // Signs from expressions_fap.csv: joy raises the lip corners (FAP 12), sadness lowers them,
  // surprise and fear open the jaw (FAP 3), disgust raises the nose (FAP 63).
  const auto expressions = ekmanExpressions();
  ASSERT_EQ(expressions.size(), 6u);
  auto fap = [&](std::string_view name, std::string_view number) {
    for (const auto& expression : expressions) {
      if (expression.name != name) continue;
      for (const auto& [key, value] : expression.faps) {
        if (key == number) return value;
      }
    }
    return 0.0;
  };
  EXPECT_GT(fap("joy", "12"), 0);
  EXPECT_LT(fap("sadness", "12"), 0);
  EXPECT_GT(fap("surprise", "3"), 0);
  EXPECT_GT(fap("fear", "3"), 0);
  EXPECT_LT(fap("anger", "31"), 0);
  EXPECT_GT(fap("disgust", "63"), 0);
  for (int code = 1; code <= 6; ++code)
    EXPECT_EQ(expressions[static_cast<std::size_t>(code - 1)].mpeg4_code, code);
}

TEST(Models, ACustomTwoDimensionModelEndToEnd) {
  const Model model = loadModel(mien::test::testData("emotion/tiny.yaml"));
  EXPECT_EQ(model.emotion_names, (std::vector<std::string>{"content", "annoyed"}));
  EXPECT_EQ(model.trait_names, (std::vector<std::string>{"calm", "warmth"}));
  EXPECT_EQ(model.mood_names, (std::vector<std::string>{"good_bad"}));
  EXPECT_EQ(model.rules.size(), 2u);
  EXPECT_DOUBLE_EQ(model.mood_gain_traits[0], 0.0);  // the OCEAN default was dropped with OCEAN
  const auto personality = loadPersonality(mien::test::testData("emotion/tiny_person.yaml"), model);
  EXPECT_EQ(personality, (std::vector<double>{0.4, 0.0}));
  const EventLog log = loadEvents(mien::test::testData("emotion/tiny_events.yaml"), model);
  ASSERT_EQ(log.events.size(), 3u);
  const Trajectory trajectory = simulate(model, personality, log, {.rate = 2, .duration = 2.5});
  EXPECT_EQ(trajectoryCsv(trajectory),
            "time,content,annoyed,good_bad,weight_smile,weight_frown\n"
            "0.000000,0.000000,0.000000,0.000000,0.000000,0.000000\n"
            "0.500000,0.800000,0.000000,0.400000,0.800000,0.000000\n"
            "1.000000,0.672717,0.000000,0.386375,0.672717,0.000000\n"
            "1.500000,0.565685,0.000000,0.373213,0.565685,0.000000\n"
            "2.000000,0.475683,0.480000,0.060500,0.475683,0.449750\n"
            "2.500000,0.400000,0.416832,0.058439,0.400000,0.387613\n");
  // By hand: content 0.8 halves every 2 s (0.4 at 2.5 s); annoyed = 0.6 · (1 - 0.5 · calm) = 0.48;
  // good_bad = 0.5 · 0.8, decayed 1.5 s with a 10 s half-life, minus 0.5 · 0.6.
  EXPECT_NEAR(0.4 * std::exp2(-0.15) - 0.3, 0.060500, 1e-6);
}

TEST(ModelErrors, UnknownKeysNameFileLineAndPath) {
  EXPECT_EQ(modelError("emotions:\n  - name: joy\n    halflife: 3\n"),
            "m.yaml:3:5: config::load(): unknown key emotions[0].halflife, expected one of: name, low, high, "
            "valence, "
            "baseline, baseline_traits, half_life, half_life_traits, traits, mood_congruence, mood but got "
            "\"halflife\"");
  EXPECT_EQ(modelError("update: {mood_gain: 0.3, moodgain: 1}\n"),
            "m.yaml:1:26: config::load(): unknown key update.moodgain, expected one of: mood_gain, "
            "mood_gain_traits, "
            "inhibition, saturation, max_prospects but got \"moodgain\"");
}

TEST(ModelErrors, UnknownNamesAreRejectedWhereTheyAreUsed) {
  EXPECT_EQ(
      modelError("emotions:\n  - {name: joy, traits: {extravert: 0.3}}\n"),
      "m.yaml:2:5: config::load(): emotions[0]: traits.extravert, expected a trait of the model (openness, "
      "conscientiousness, extraversion, agreeableness, neuroticism) but got \"extravert\"");
  EXPECT_EQ(modelError("emotions:\n  - {name: joy}\nappraisal:\n  - {emotion: jo}\n"),
            "m.yaml:4:15: config::load(): appraisal[0].emotion, expected one of joy but got \"jo\"");
  EXPECT_EQ(modelError("appraisal:\n  - {emotion: joy, factors: [desirablity]}\n"),
            "m.yaml:2:30: config::load(): appraisal[0].factors[0], expected one of desirability, "
            "desirability_for_other, "
            "likelihood, importance, praiseworthiness, appealingness, liking but got \"desirablity\"");
  EXPECT_EQ(modelError("mood:\n  - {name: good_bad, from_personality: {warmth: 1}}\n"),
            "m.yaml:2:5: config::load(): mood[0]: from_personality.warmth, expected a trait of the model "
            "(openness, "
            "conscientiousness, extraversion, agreeableness, neuroticism) but got \"warmth\"");
}

TEST(ModelErrors, RangesDuplicatesAndFaps) {
  EXPECT_EQ(
      modelError("emotions:\n  - {name: joy, low: 1, high: 0}\n"),
      "m.yaml:2:5: config::load(): emotions[0]: range, expected low < high but got 1.000000 >= 0.000000");
  EXPECT_EQ(modelError("emotions:\n  - {name: joy}\n  - {name: joy}\n"),
            "m.yaml:1:1: config::load(): emotions[1].name, expected unique names but got a second \"joy\"");
  EXPECT_EQ(modelError("emotions:\n  - {name: joy, half_life: 0}\n"),
            "m.yaml:2:28: config::load(): emotions[0].half_life, expected a value >= 0.001 but got 0");
  EXPECT_EQ(modelError("expressions:\n  - {name: smile, faps: {2: 10}}\n"),
            "m.yaml:2:5: config::load(): expressions[0]: faps.2, expected a low-level FAP number from 3 to "
            "68 but got "
            "\"2\"");
  EXPECT_EQ(modelError("emotions: []\n"),
            "m.yaml:1:1: config::load(): emotions, expected at least one emotion but got none");
}

TEST(PersonalityErrors, MissingUnknownAndOutOfRangeTraits) {
  EXPECT_EQ(
      personalityError("traits: {openness: 0, conscientiousness: 0, extraversion: 0, agreeableness: 0}\n"),
      "p.yaml:1:1: config::load(): traits, expected a value for every trait of model \"occ\" but got none "
      "for "
      "neuroticism");
  EXPECT_EQ(personalityError("traits: {openness: 0, conscientiousness: 0, extraversion: 0, agreeableness: 0, "
                             "neuroticism: 0, humour: 1}\n"),
            "p.yaml:1:1: config::load(): traits.humour, expected a trait of the model (openness, "
            "conscientiousness, "
            "extraversion, agreeableness, neuroticism) but got \"humour\"");
  EXPECT_EQ(personalityError("traits: {openness: 2, conscientiousness: 0, extraversion: 0, agreeableness: 0, "
                             "neuroticism: 0}\n"),
            "p.yaml:1:1: config::load(): traits.openness, expected a value in [-1, 1] but got 2");
}

TEST(EventErrors, BadEventLogsNameTheEvent) {
  EXPECT_EQ(eventsError("events:\n  - {time: 1, impulses: {jy: 0.5}}\n"),
            "e.yaml:2:5: config::load(): events[0]: impulses.jy, expected an emotion of the model (joy, "
            "distress, hope, "
            "fear, satisfaction, fears_confirmed, relief, disappointment, happy_for, pity, gloating, "
            "resentment, pride, "
            "shame, admiration, reproach, gratification, remorse, gratitude, anger, love, hate, liking, "
            "disliking) but "
            "got \"jy\"");
  EXPECT_EQ(eventsError("events:\n  - {time: 2}\n  - {time: 1}\n"),
            "e.yaml:3:5: config::load(): events[1]: time, expected times in order, at least 2 but got 1");
  EXPECT_EQ(
      eventsError("events:\n  - {time: 1, goal: exam, prospect: confirmed}\n"),
      "e.yaml:2:5: config::load(): events[0]: goal, expected a goal made pending by an earlier event but got "
      "\"exam\"");
  EXPECT_EQ(eventsError("events:\n  - {time: 1, prospect: pending}\n"),
            "e.yaml:2:5: config::load(): events[0]: goal, expected a goal for prospect pending but got none");
  EXPECT_EQ(eventsError("events:\n  - {time: 1, other: bob, desirability_for_other: 0.5}\n"),
            "e.yaml:2:5: config::load(): events[0]: other, expected an agent of relations or a liking but "
            "got \"bob\"");
  EXPECT_EQ(eventsError("events:\n  - {time: 1, desirability: 1.5}\n"),
            "e.yaml:2:29: config::load(): events[0].desirability, expected a value in [-1, 1] but got 1.5");
  EXPECT_EQ(eventsError("events:\n  - {time: 1, likelyhood: 0.5}\n"),
            "e.yaml:2:15: config::load(): unknown key events[0].likelyhood, expected one of: time, label, "
            "desirability, "
            "desirability_for_other, likelihood, importance, praiseworthiness, appealingness, liking, "
            "prospect, goal, "
            "agent, other, impulses but got \"likelyhood\"");
}

TEST(Events, RelationsGiveLikingAndGoalsGetIds) {
  const EventLog log = eventsFromText(
      "relations: {bob: 0.8}\nevents:\n  - {time: 1, other: bob, desirability_for_other: 0.5}\n"
      "  - {time: 2, goal: a, prospect: pending, desirability: 0.5, likelihood: 0.5}\n"
      "  - {time: 3, goal: a, prospect: confirmed}\n",
      "e.yaml", test::occModel());
  ASSERT_EQ(log.events.size(), 3u);
  EXPECT_TRUE(log.events[0].event.has(Variable::kLiking));
  EXPECT_FLOAT_EQ(log.events[0].event.get(Variable::kLiking), 0.8f);
  EXPECT_EQ(log.events[1].event.goal, 0);
  EXPECT_EQ(log.events[2].event.goal, 0);
  EXPECT_EQ(log.events[2].event.prospect, ProspectState::kConfirmed);
  EXPECT_EQ(log.goal_names, std::vector<std::string>{"a"});
}

}  // namespace
}  // namespace mien::emotion
