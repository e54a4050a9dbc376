// The live agent with real espeak-ng and the shipped Ekman model: marks, events, held
// expressions, interruption, and the exact texts of its errors.
#include "agent/live_agent.h"

#include <gtest/gtest.h>

#include "agent/speech_playback.h"
#include "config/error.h"
#include "tests/support/allocation_counter.h"

namespace {

using mien::agent::EmotionCue;
using mien::agent::LiveAgent;
using mien::agent::parseMarks;
using mien::agent::SpeechPlayback;

// A hand-made utterance of "One two three four": 2 s of silence at 22050 Hz whose synthesiser
// reported only the first three words.
mien::speech::Speech handMadeSpeech() {
  mien::speech::Speech speech;
  speech.utterance.sample_rate = 22050;
  speech.utterance.pcm.assign(44100, 0);
  speech.utterance.words = {{"One", 0, 4410}, {"two", 4410, 25578}, {"three", 25578, 30000}};
  speech.faps.fps = 25.0;
  speech.faps.frames.resize(50);
  return speech;
}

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

TEST(SpeechPlayback, AMarkFiresInTheFrameThatHoldsItsWordsFirstSample) {
  const mien::speech::Speech speech = handMadeSpeech();
  const std::string text = "One two three four";
  // "three" starts at byte 8 and at sample 25578 = 1.16 s exactly: 25578 · 25 / 22050 = 29, the
  // first sample of frame 29, [1.16 s, 1.20 s). (Through seconds in floating point,
  // 25578 / 22050 · 25 = 28.999..., which would round down to frame 28.)
  EXPECT_EQ(SpeechPlayback::cueFrame(speech.utterance, text, 8, 25), 29);
  // "two" (byte 4) at sample 4410 = 0.2 s: 4410 · 25 / 22050 = 5; at 30 fps 4410 · 30 / 22050 = 6.
  EXPECT_EQ(SpeechPlayback::cueFrame(speech.utterance, text, 4, 25), 5);
  EXPECT_EQ(SpeechPlayback::cueFrame(speech.utterance, text, 4, 30), 6);
  // A mark inside a word belongs to that word: byte 9 is inside "three".
  EXPECT_EQ(SpeechPlayback::cueFrame(speech.utterance, text, 9, 25), 29);
  // "four" (byte 14) has no word event: 14/18 of the 44100 samples is sample 34300, and
  // 34300 · 25 / 22050 = 38.9, frame 38.
  EXPECT_EQ(SpeechPlayback::cueFrame(speech.utterance, text, 14, 25), 38);

  // Played from frame 100, the cues fire in frame order once their frame is reached.
  const EmotionCue cues[] = {{14, 2, 0.5f}, {8, 1, 0.8f}};
  SpeechPlayback playback(speech, text, cues, 25, 100);
  ASSERT_EQ(playback.cues().size(), 2u);
  EXPECT_EQ(playback.cues()[0].frame, 129);
  EXPECT_EQ(playback.cues()[1].frame, 138);
  std::vector<std::pair<std::int64_t, std::size_t>> fired;
  for (std::int64_t frame = 100; frame < 150; ++frame)
    playback.fireDue(frame, [&](std::size_t emotion, float) { fired.emplace_back(frame, emotion); });
  EXPECT_EQ(fired, (std::vector<std::pair<std::int64_t, std::size_t>>{{129, 1}, {138, 2}}));
  EXPECT_DOUBLE_EQ(playback.duration(), 2.0);
}

TEST(LiveAgent, StepAcceptsEveryStateAndDoesNotFail) {
  // step() has no precondition a caller can break (live_agent.h): it runs before any say(),
  // after an interrupt, past the end of an utterance, and with a mark already due.
  LiveAgent agent({});
  for (int i = 0; i < 3; ++i) agent.step();
  agent.interrupt();
  agent.step();
  agent.say(parseMarks("[joy 1] Hi.", "say"));
  const double before = emotionOf(agent, "joy");
  agent.step();  // the mark stands before the first word: frame 0 of the utterance
  EXPECT_GT(emotionOf(agent, "joy"), before + 0.3);
  for (int i = 0; i < 100; ++i) agent.step();
  EXPECT_FALSE(agent.speaking());
  EXPECT_EQ(agent.timeline().frameIndex(), 105);
}

TEST(LiveAgent, ASteadyStateStepAllocatesNothing) {
  LiveAgent agent({});
  const std::size_t at_say = mien::test::allocationCount();
  agent.say(parseMarks("Hello there, how are you today? [joy 0.5] Fine.", "say"));
  ASSERT_GT(mien::test::allocationCount(), at_say);  // the counter counts: say() allocates
  for (int i = 0; i < 2; ++i) agent.step();  // warm up: the engine and the layers size their scratch
  const std::size_t before = mien::test::allocationCount();
  for (int i = 0; i < 100; ++i) agent.step();  // speaking, the mark firing, then idle
  EXPECT_EQ(mien::test::allocationCount() - before, 0u);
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
