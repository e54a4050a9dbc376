// The timeline's frame-loop contract (agent/timeline.h): what it rejects (only a bad frame rate,
// at construction), that step() runs in every state without failing, and that a steady-state
// step allocates nothing.
#include "agent/timeline.h"

#include <gtest/gtest.h>

#include <vector>

#include "config/error.h"
#include "tests/support/allocation_counter.h"

namespace {

using mien::agent::Timeline;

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

TEST(Timeline, ABadFrameRateIsTheOneRejectedInput) {
  try {
    Timeline timeline({.fps = 24});
    FAIL() << "no error";
  } catch (const mien::InputError& error) {
    EXPECT_STREQ(error.what(), "agent::Timeline(): frame rate, expected 25, 30 or 60 fps but got 24");
  }
}

TEST(Timeline, StepRunsInEveryStateAndAFinishedTrackDetachesItself) {
  Timeline timeline({.fps = 25});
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

TEST(Timeline, ASteadyStateStepAllocatesNothing) {
  Timeline timeline({.fps = 25});
  SteadyEmotion emotion;
  timeline.attachEmotion(&emotion);
  std::vector<float> audio;
  mien::agent::FapSequenceSpeech speech = oneSecondOfSpeech(audio);
  timeline.step();  // warm up
  const std::size_t before = mien::test::allocationCount();
  timeline.attachSpeech(&speech);
  for (int i = 0; i < 200; ++i) timeline.step();  // speaking, then blinking and looking around
  EXPECT_EQ(mien::test::allocationCount() - before, 0u);
}

}  // namespace
