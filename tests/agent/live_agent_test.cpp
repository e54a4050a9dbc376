// The live agent with real espeak-ng and the shipped Ekman model: marks, events, held
// expressions, interruption, and the exact texts of its errors.
#include "agent/live_agent.h"

#include <gtest/gtest.h>

#include "config/error.h"

namespace {

using mien::agent::LiveAgent;
using mien::agent::parseMarks;

// FAP 12 (raise_l_cornerlip) is part of the joy profile; index k-1 holds FAP k.
float cornerLip(const mien::face::FapFrame& frame) { return frame.values[11]; }

double emotionOf(LiveAgent& agent, std::string_view name) {
  return agent.emotion().emotions()[static_cast<std::size_t>(agent.model().emotionIndex(name))];
}

TEST(LiveAgent, SpeaksForTheLengthOfItsAudioAndThenStops) {
  LiveAgent agent({});
  const auto& spoken = agent.say(parseMarks("Hello there, how are you today?", "say"));
  const double seconds = spoken.speech.utterance.duration();
  ASSERT_GT(seconds, 1.0);
  EXPECT_EQ(spoken.start_frame, 0);
  EXPECT_TRUE(agent.speaking());
  const auto frames = static_cast<int>(seconds * agent.fps());
  float jaw_max = 0.0f;
  for (int i = 0; i < frames; ++i) jaw_max = std::max(jaw_max, agent.step().values[2]);
  EXPECT_GT(jaw_max, 50.0f);  // the jaw opens while speaking (FAP 3, FAPU)
  for (int i = 0; i < 3; ++i) agent.step();
  EXPECT_FALSE(agent.speaking());
}

TEST(LiveAgent, AnEmotionMarkFiresWhenSpeechReachesItsWord) {
  LiveAgent agent({});
  const auto& spoken = agent.say(parseMarks("One two three four five six [joy 0.9] seven eight nine.", "say"));
  const auto& words = spoken.speech.utterance.words;
  ASSERT_GE(words.size(), 7u);
  const double mark_time = spoken.speech.utterance.seconds(words[6].start);
  const double before = emotionOf(agent, "joy");
  while (agent.time() + 1.0 / agent.fps() < mark_time) agent.step();
  EXPECT_NEAR(emotionOf(agent, "joy"), before, 1e-3) << "joy rose before the word 'seven'";
  for (int i = 0; i < 2; ++i) agent.step();
  EXPECT_GT(emotionOf(agent, "joy"), before + 0.3);
}

TEST(LiveAgent, APauseMarkLengthensTheAudio) {
  LiveAgent agent({});
  // espeak-ng adds its own clause pause at a break, the same for both; the difference is ours.
  const double plain = agent.say(parseMarks("Wait for it.", "say")).speech.utterance.duration();
  const double short_pause = agent.say(parseMarks("Wait [pause 0.2] for it.", "say")).speech.utterance.duration();
  const double long_pause = agent.say(parseMarks("Wait [pause 0.8] for it.", "say")).speech.utterance.duration();
  EXPECT_GT(short_pause, plain + 0.2);
  EXPECT_NEAR(long_pause - short_pause, 0.6, 0.03);
}

TEST(LiveAgent, InterruptStopsSpeechAtOnce) {
  LiveAgent agent({});
  agent.say(parseMarks("This is a rather long sentence that will be cut off early.", "say"));
  for (int i = 0; i < 10; ++i) agent.step();
  agent.interrupt();
  EXPECT_FALSE(agent.speaking());
  EXPECT_EQ(agent.step().values[2], 0.0f);  // the jaw closes: no emotion, no speech
}

TEST(LiveAgent, AppraisalVariablesAndImpulsesReachTheEngine) {
  LiveAgent agent({});
  const double joy = emotionOf(agent, "joy");
  agent.appraise({"gift", {{"desirability", 0.8}}});
  EXPECT_GT(emotionOf(agent, "joy"), joy + 0.1);
  const double fear = emotionOf(agent, "fear");
  agent.appraise({"boo", {{"fear", 0.7}}});
  EXPECT_GT(emotionOf(agent, "fear"), fear + 0.3);
}

TEST(LiveAgent, AHeldExpressionShowsForItsDurationOnly) {
  LiveAgent agent({});
  const float neutral = cornerLip(agent.step());
  agent.express({.name = "joy", .intensity = 1.0, .duration = 0.4});
  EXPECT_GT(cornerLip(agent.step()), neutral + 100.0f);  // the joy profile raises the corners by 200 FAPU
  for (int i = 0; i < 10; ++i) agent.step();
  EXPECT_NEAR(cornerLip(agent.step()), neutral, 1.0f);
}

TEST(LiveAgent, BadNamesAreRejectedWithTheModelsNames) {
  LiveAgent agent({});
  std::string emotions;
  for (const std::string& name : agent.model().emotion_names) emotions += (emotions.empty() ? "" : ", ") + name;
  try {
    agent.appraise({"odd", {{"gladness", 0.5}}});
    FAIL() << "no error";
  } catch (const mien::InputError& error) {
    EXPECT_EQ(std::string(error.what()),
                 "agent::LiveAgent::appraise(): values.gladness, expected an appraisal variable or an emotion of "
                 "model ekman (desirability, desirability_for_other, likelihood, importance, praiseworthiness, "
                 "appealingness, liking, " + emotions + ") but got \"gladness\"");
  }
  try {
    agent.appraise({"odd", {{"likelihood", 1.5}}});
    FAIL() << "no error";
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(error.what(),
                 "agent::LiveAgent::appraise(): values.likelihood, expected a number in [0, 1] but got 1.5");
  }
  try {
    agent.express({.name = "smug"});
    FAIL() << "no error";
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(error.what(),
                 "agent::LiveAgent::express(): expression, expected an expression of model ekman (joy, sadness, "
                 "anger, fear, disgust, surprise) but got \"smug\"");
  }
  try {
    agent.say(parseMarks("Hi [glee 0.5] there", "say"));
    FAIL() << "no error";
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(error.what(),
                 "agent::LiveAgent::say(): mark [glee], expected an emotion of model ekman (joy, sadness, anger, "
                 "fear, disgust, surprise) but got \"glee\"");
  }
  EXPECT_FALSE(agent.speaking());  // a bad mark leaves the agent as it was
}

}  // namespace
