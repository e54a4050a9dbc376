// The frame-loop contract of agent::Timeline (agent/timeline.h): good data gives the same frames
// through step() and advance(); bad data returns false, is counted and leaves no trace in the
// frame; a caller's bug asserts; a steady frame allocates nothing.
#include "agent/timeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "config/error.h"
#include "tests/support/allocation_counter.h"

namespace {

using namespace mien;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// An emotion port with a fixed expression (FAP -> value) and fixed arousal and valence.
class FixedEmotion final : public agent::EmotionPort {
 public:
  std::vector<std::pair<int, float>> faps = {{31, 80.0f}, {32, 80.0f}, {6, 40.0f}};
  float arousal_value = 0.3f, valence_value = 0.5f;
  void advance(double) override {}
  void expression(agent::LayerFrame& out) const override {
    for (const auto& [fap, value] : faps) out.set(fap, value);
  }
  float arousal() const override { return arousal_value; }
  float valence() const override { return valence_value; }
};

// A speech track of `length` seconds that moves the jaw, at a set loudness.
class TestSpeech final : public agent::SpeechPort {
 public:
  double length = 1.0;
  float loudness = 0.5f;
  double duration() const override { return length; }
  agent::SpeechSample sample(double t, double, agent::LayerFrame& mouth) override {
    mouth.set(3, static_cast<float>(200.0 * std::sin(20.0 * t)));
    return {.speaking = true, .loudness = loudness};
  }
};

bool allFinite(const face::FapFrame& frame) {
  for (const float value : frame.values) {
    if (!std::isfinite(value)) return false;
  }
  return true;
}

TEST(TimelineContract, GoodDataGivesTheSameFramesThroughStepAndAdvance) {
  FixedEmotion emotion;
  TestSpeech speech_a, speech_b;
  agent::Timeline a({}), b({});
  a.attachEmotion(&emotion);
  b.attachEmotion(&emotion);
  a.attachSpeech(&speech_a);
  b.attachSpeech(&speech_b);
  for (int i = 0; i < 60; ++i) {
    const face::FapFrame& stepped = a.step();
    ASSERT_TRUE(b.advance());
    ASSERT_EQ(stepped, b.frame()) << i;
  }
  EXPECT_EQ(a.rejectedFrames(), 0);
  EXPECT_EQ(b.rejectedFrames(), 0);
  EXPECT_FALSE(b.speaking());  // the 1 s track ended within the 60 frames (2.4 s)
}

TEST(TimelineContract, BadDataReturnsFalseIsCountedAndIsDropped) {
  FixedEmotion clean, bad;
  bad.faps.push_back({33, kNaN});  // a NaN FAP value
  agent::Timeline reference({}), timeline({});
  reference.attachEmotion(&clean);
  timeline.attachEmotion(&bad);
  ASSERT_TRUE(reference.advance());
  EXPECT_FALSE(timeline.advance());
  EXPECT_EQ(timeline.rejectedFrames(), 1);
  EXPECT_EQ(timeline.frame(), reference.frame());  // the frame without the bad value

  bad.faps.pop_back();
  bad.arousal_value = std::numeric_limits<float>::infinity();  // taken as 0
  EXPECT_FALSE(timeline.advance());
  EXPECT_EQ(timeline.rejectedFrames(), 2);
  EXPECT_TRUE(allFinite(timeline.frame()));

  bad.arousal_value = 0.3f;
  timeline.manual().set(48, kNaN);  // the caller's manual pose
  timeline.manual().weight = 1.0f;
  EXPECT_FALSE(timeline.advance());
  EXPECT_FALSE(timeline.manual().mask[47]);
  EXPECT_TRUE(allFinite(timeline.frame()));

  TestSpeech speech;
  speech.loudness = kNaN;
  timeline.attachSpeech(&speech);
  EXPECT_FALSE(timeline.advance());
  speech.loudness = 0.5f;
  speech.length = std::numeric_limits<double>::quiet_NaN();  // detached
  EXPECT_FALSE(timeline.advance());
  EXPECT_FALSE(timeline.speaking());
  EXPECT_EQ(timeline.rejectedFrames(), 5);
  EXPECT_TRUE(timeline.advance());  // good data again
  EXPECT_EQ(timeline.rejectedFrames(), 5);
}

TEST(TimelineContract, ANegativeFrameIsBadData) {
  agent::Timeline timeline({});
  EXPECT_TRUE(timeline.resumeAt(250));
  EXPECT_EQ(timeline.frameIndex(), 250);
  EXPECT_FALSE(timeline.resumeAt(-3));
  EXPECT_EQ(timeline.frameIndex(), 0);
  EXPECT_EQ(timeline.rejectedFrames(), 1);
}

#ifndef NDEBUG
// A port that steps the timeline from its own callback: the caller's bug the contract asserts.
class ReentrantEmotion final : public agent::EmotionPort {
 public:
  agent::Timeline* timeline = nullptr;
  void advance(double) override { timeline->step(); }
  void expression(agent::LayerFrame&) const override {}
  float arousal() const override { return 0; }
  float valence() const override { return 0; }
};

TEST(TimelineContractDeathTest, SteppingFromAPortAsserts) {
  agent::Timeline timeline({});
  ReentrantEmotion emotion;
  emotion.timeline = &timeline;
  timeline.attachEmotion(&emotion);
  EXPECT_DEATH(timeline.step(), "called from a port's callback");
}
#endif

TEST(TimelineContract, SteadyFramesAllocateNothing) {
  FixedEmotion emotion;
  face::FapSequence sequence;
  sequence.fps = 25;
  sequence.frames.resize(100);
  for (std::size_t i = 0; i < sequence.frames.size(); ++i) {
    sequence.frames[i].mask.set(2);
    sequence.frames[i].values[2] = static_cast<float>(i % 10) * 30.0f;
  }
  std::vector<float> audio(4000);
  for (std::size_t i = 0; i < audio.size(); ++i) audio[i] = 0.3f * static_cast<float>(std::sin(0.05 * i));
  agent::FapSequenceSpeech speech(std::move(sequence), audio, 1000);
  agent::Timeline timeline({});
  timeline.attachEmotion(&emotion);
  timeline.attachSpeech(&speech);
  for (int i = 0; i < 10; ++i) timeline.step();
  const std::size_t before = test::allocationCount();
  for (int i = 0; i < 500; ++i) {
    if (i == 200) timeline.attachSpeech(&speech);  // a new utterance
    timeline.step();
  }
  EXPECT_EQ(test::allocationCount(), before);
}

// A constant expression: FAP 12 (raise_l_cornerlip) at 100 FAPU, arousal 0.5.
class SteadyEmotion final : public mien::agent::EmotionPort {
 public:
  void advance(double) override {}
  void expression(mien::agent::LayerFrame& out) const override { out.set(12, 100.0f); }
  float arousal() const override { return 0.5f; }
  float valence() const override { return 0.2f; }
};

// One second of mouth track (FAP 3, open_jaw, ramping) at 25 fps over a 440 Hz tone.
mien::agent::FapSequenceSpeech oneSecondOfSpeech(std::vector<float>& audio) {
  mien::face::FapSequence sequence;
  sequence.fps = 25.0;
  sequence.frames.resize(25);
  for (std::size_t f = 0; f < sequence.frames.size(); ++f) {
    sequence.frames[f].mask[2] = true;
    sequence.frames[f].values[2] = 10.0f * static_cast<float>(f);
  }
  audio.resize(22050);
  for (std::size_t i = 0; i < audio.size(); ++i) audio[i] = (i / 25) % 2 ? 0.5f : -0.5f;
  return mien::agent::FapSequenceSpeech(sequence, audio, 22050);
}

TEST(TimelineContract, SixteenBitAudioGivesTheEnvelopeOfItsFloats) {
  // Two seconds at 25 fps over 16-bit PCM: a tone, a 0.4 s silence (a pause), the tone again.
  mien::face::FapSequence sequence;
  sequence.fps = 25.0;
  sequence.frames.resize(50);
  std::vector<std::int16_t> pcm(2 * 22050);
  for (std::size_t i = 0; i < pcm.size(); ++i) {
    const bool silent = i >= 22050 && i < 22050 + 8820;
    pcm[i] = silent ? std::int16_t{0}
                    : static_cast<std::int16_t>(12000.0 * std::sin(0.07 * static_cast<double>(i)));
  }
  std::vector<float> floats(pcm.size());
  for (std::size_t i = 0; i < pcm.size(); ++i) floats[i] = static_cast<float>(pcm[i]) / 32768.0f;
  mien::agent::FapSequenceSpeech from_pcm(sequence, pcm, 22050);
  mien::agent::FapSequenceSpeech from_floats(sequence, floats, 22050);
  mien::agent::LayerFrame mouth;
  int pauses = 0;
  for (int f = 0; f < 50; ++f) {
    const double t = f / 25.0;
    EXPECT_EQ(from_pcm.loudnessAt(t), from_floats.loudnessAt(t)) << "frame " << f;
    mien::agent::LayerFrame other;
    const bool pause = from_pcm.sample(t, 0.04, mouth).pause;
    EXPECT_EQ(pause, from_floats.sample(t, 0.04, other).pause) << "frame " << f;
    pauses += pause ? 1 : 0;
  }
  EXPECT_EQ(pauses, 1);                       // the silence, where it starts
  EXPECT_EQ(from_pcm.loudnessAt(1.1), 0.0f);  // inside it
  EXPECT_GT(from_pcm.loudnessAt(0.5), 0.9f);  // the tone, at its 95th percentile level
}

TEST(TimelineContract, ABadFrameRateIsRejectedAtConstruction) {
  try {
    agent::Timeline timeline({.fps = 24});
    FAIL() << "no error";
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(error.what(), "agent::Timeline(): frame rate, expected 25, 30 or 60 fps but got 24");
  }
}

TEST(TimelineContract, StepRunsInEveryStateAndAFinishedTrackDetachesItself) {
  agent::Timeline timeline({.fps = 25});
  timeline.step();  // no ports at all
  SteadyEmotion emotion;
  timeline.attachEmotion(&emotion);
  EXPECT_EQ(timeline.step().values[11], 100.0f);
  std::vector<float> audio;
  mien::agent::FapSequenceSpeech speech = oneSecondOfSpeech(audio);
  timeline.attachSpeech(&speech);
  EXPECT_TRUE(timeline.speaking());
  for (int i = 0; i < 30; ++i) timeline.step();
  EXPECT_FALSE(timeline.speaking());  // 25 frames of speech, then the track let go
  timeline.attachSpeech(nullptr);
  timeline.attachEmotion(nullptr);
  timeline.step();
  EXPECT_EQ(timeline.frameIndex(), 33);
}

}  // namespace
