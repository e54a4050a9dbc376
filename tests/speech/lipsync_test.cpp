// Co-articulation and constraints on tiny hand-made cases.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "config/error.h"
#include "tests/speech/speech_fixtures.h"
#include "tests/support/allocation_counter.h"

namespace {

using namespace mien;

// Visemes: 10 (aa) opens the jaw 300 and lifts the upper lip 100; 1 (PP) is closed, bilabial;
// every dominance 1 and θ 10/s; the space is open_jaw x lower_t_midlip x raise_b_midlip.
speech::LipSync tinyLipSync() {
  speech::VisemeConfig config;
  config.visemes.resize(15);
  for (auto& v : config.visemes) {
    v.name = "v";
    v.anticipation = 10;
    v.carryover = 10;
  }
  config.visemes[10].faps = {{"open_jaw", 300}, {"lower_t_midlip", -100}};
  config.visemes[1].constraint = "bilabial";
  const auto spec = speech::speechFaps();
  Eigen::MatrixXd basis = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(spec.size()), 3);
  basis(0, 0) = basis(1, 1) = basis(2, 2) = 1;  // FAPs 3, 4, 5
  return speech::LipSync(
      config, speech::MouthPca(std::vector<int>(spec.begin(), spec.end()),
                               Eigen::VectorXd::Zero(static_cast<Eigen::Index>(spec.size())), basis,
                               {0.5, 0.3, 0.2}));
}

speech::PhonemeTable tinyTable() {
  speech::PhonemeTable table;
  table.phonemes = {{"a", {.viseme = 10}}, {"p", {.viseme = 1}}, {"_", {.viseme = 0}}};
  return table;
}

// 1000 Hz audio, 0.4 s: "a" over 0-0.2 s, then a pause over 0.2-0.4 s.
speech::Utterance tinyUtterance() {
  speech::Utterance u;
  u.sample_rate = 1000;
  u.pcm.assign(400, 0);
  u.phonemes = {{"a", 0, 200}, {"_", 200, 200}};
  return u;
}

TEST(LipSync, DominanceBlendByHand) {
  const auto lipsync = tinyLipSync();
  const auto plan = lipsync.plan(tinyUtterance(), tinyTable());
  // Segments: rest before (-0.3-0), a (0-0.2), the pause (0.2-0.4), rest after (0.4-0.7).
  ASSERT_EQ(plan.segments.size(), 4u);
  EXPECT_DOUBLE_EQ(plan.segments[1].centre, 0.1);
  EXPECT_NEAR(plan.segments[2].hold, 0.1 - 0.08, 1e-12);  // pause_edge 0.08 s
  std::array<double, speech::kMaxComponents> c{};
  lipsync.evaluate(plan, 0.1, c);
  // D = exp(-10 * distance beyond the hold): a 1; pause e^-1.8; rest before e^-1.8; rest after e^-3.8.
  const double total = 1 + 2 * std::exp(-1.8) + std::exp(-3.8);
  EXPECT_NEAR(c[0], 300 / total, 1e-9);
  EXPECT_NEAR(c[1], -100 / total, 1e-9);
  EXPECT_NEAR(lipsync.weight(plan, 1, 0.1), 1 / total, 1e-12);
  // Inside the rest after the audio: the a fades (e^-4.5) against the rest's plateau (1).
  lipsync.evaluate(plan, 0.55, c);
  const double late = std::exp(-4.5) + std::exp(-10 * (0.25 - 0.02)) + 1 + std::exp(-10 * (0.7 - 0.07));
  EXPECT_NEAR(c[0], 300 * std::exp(-4.5) / late, 1e-9);
  // The frame's FAPs are the back-projection; FAPs the expression sets are masked in.
  speech::ExpressionInput smile;
  smile.faps[5] = 50;   // stretch_l_cornerlip
  smile.faps[30] = 20;  // raise_l_i_eyebrow
  face::FapFrame frame;
  lipsync.frame(plan, 0.1, smile, frame);
  EXPECT_NEAR(frame.values[2], 300 / total, 1e-3);
  EXPECT_NEAR(frame.values[5], 50, 1e-4);
  EXPECT_NEAR(frame.values[30], 20, 1e-4);
  EXPECT_TRUE(frame.mask[2] && frame.mask[30]);
  EXPECT_FALSE(frame.mask[47]);  // head pitch: neither speech nor expression
}

// The jaw and the loudness (JawLoudnessConfig's defaults: weight 0.5, open_jaw_loud 250): a square wave of
// ±1000 over the "a" is its own reference level, so e = 1 there (the Gaussian's 3σ stays inside it) and 0 in
// the digital silence after it.
TEST(LipSync, JawFollowsLoudnessByHand) {
  const auto lipsync = tinyLipSync();
  speech::Utterance u = tinyUtterance();
  for (std::size_t i = 0; i < 200; ++i) u.pcm[i] = i % 2 ? 1000 : -1000;
  const auto plan = lipsync.plan(u, tinyTable());
  const auto silent = lipsync.plan(tinyUtterance(), tinyTable());
  EXPECT_TRUE(silent.loudness.empty());  // no loudness to follow
  ASSERT_EQ(plan.loudness.size(), 41u);  // 0.4 s every 10 ms
  EXPECT_NEAR(plan.loudnessAt(0.1), 1.0, 1e-6);
  EXPECT_NEAR(plan.loudnessAt(0.35), 0.0, 1e-6);
  face::FapFrame visemes_only, loud;
  lipsync.frame(silent, 0.1, {}, visemes_only);
  lipsync.frame(plan, 0.1, {}, loud);
  const auto& jaw = lipsync.visemes().jaw_loudness;
  ASSERT_EQ(jaw.weight, 0.5);
  EXPECT_NEAR(loud.values[2], 0.5 * visemes_only.values[2] + 0.5 * 250, 1e-3);
  EXPECT_NEAR(loud.values[3], visemes_only.values[3], 1e-4);  // the lips keep their co-articulation
}

TEST(LipSync, ArticulationShapedByEmotion) {
  const auto lipsync = tinyLipSync();
  const auto plan = lipsync.plan(tinyUtterance(), tinyTable());
  face::FapFrame calm, aroused, tense;
  lipsync.frame(plan, 0.1, {}, calm);
  lipsync.frame(plan, 0.1, {.jaw_scale = 0.5}, aroused);
  lipsync.frame(plan, 0.1, {.lip_tension = 0.5}, tense);
  EXPECT_NEAR(aroused.values[2], 1.5f * calm.values[2], 1e-3);
  EXPECT_NEAR(tense.values[3], 0.5f * calm.values[3], 1e-3);
  EXPECT_NEAR(tense.values[2], calm.values[2], 1e-3);
}

TEST(LipSync, BilabialClosesAgainstAnOpenExpression) {
  const auto lipsync = tinyLipSync();
  auto u = tinyUtterance();
  u.phonemes = {{"a", 0, 100}, {"p", 100, 100}, {"a", 200, 200}};
  const auto plan = lipsync.plan(u, tinyTable());
  speech::ExpressionInput surprise;
  surprise.faps[2] = 250;   // open_jaw
  surprise.faps[3] = -80;   // upper lip up
  surprise.faps[4] = -150;  // lower lip down
  face::FapFrame frame;
  lipsync.frame(plan, 0.15, surprise, frame);
  EXPECT_LE(frame.values[2], 30.0f);  // closure_jaw_max
  const double coupling =
      lipsync.visemes().legibility.jaw_lip_coupling;  // 1 by default: mien's jaw carries the lip
  EXPECT_EQ(coupling, 1.0);
  EXPECT_NEAR(speech::innerLipGap(frame.values, 0, coupling), 0.0, 1e-3);
  // Outside the p and its 30 ms ramp, surprise keeps its open mouth.
  lipsync.frame(plan, 0.3, surprise, frame);
  EXPECT_GT(frame.values[2], 250.0f);
  EXPECT_GT(speech::innerLipGap(frame.values, 0, coupling), 200.0);
  const auto activity = lipsync.constraintActivity(plan, 0.215);  // halfway down the ramp
  EXPECT_NEAR(activity[static_cast<std::size_t>(speech::Constraint::kBilabial)], 0.5, 1e-9);
}

TEST(LipSync, TrackFramesSitOnExactSamples) {
  const auto lipsync = tinyLipSync();
  const auto plan = lipsync.plan(tinyUtterance(), tinyTable());
  // 400 samples at 1000 Hz and 30 fps: 12 frames, the last at 0.3667 s.
  const auto track = lipsync.animate(plan, {}, 30, 400, 1000);
  ASSERT_EQ(track.frames.size(), 12u);
  face::FapFrame at;
  lipsync.frame(plan, 11.0 / 30.0, {}, at);
  EXPECT_EQ(track.frames[11], at);
  EXPECT_EQ(lipsync.animate(plan, {}, 25, 0, 1000).frames.size(), 0u);
}

TEST(LipSync, UnknownPhonemeIsAnError) {
  const auto lipsync = tinyLipSync();
  auto u = tinyUtterance();
  u.phonemes[0].phoneme = "Q9";
  try {
    lipsync.plan(u, tinyTable());
    FAIL();
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "speech::LipSync::plan(): phoneme of language en, expected a mnemonic listed in its phoneme "
                 "table but "
                 "got \"Q9\"");
  }
}

// Frame-loop contract (speech/lipsync.h): bad data returns false, is counted and leaves `out`
// without FAPs; good data is unchanged by the checks; a caller's bug asserts.
TEST(LipSyncContract, BadDataReturnsFalseAndIsCounted) {
  const auto lipsync = tinyLipSync();
  const auto plan = lipsync.plan(tinyUtterance(), tinyTable());
  face::FapFrame frame;
  EXPECT_TRUE(lipsync.frame(plan, 0.1, {}, frame));
  EXPECT_TRUE(lipsync.frame(plan, 0.0, {}, frame));
  EXPECT_TRUE(lipsync.frame(plan, plan.duration + plan.reach, {}, frame));
  EXPECT_EQ(lipsync.rejectedFrames(), 0u);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const double t : {nan, inf, -inf, -0.01, plan.duration + plan.reach + 0.01}) {
    frame.mask.set(2);
    EXPECT_FALSE(lipsync.frame(plan, t, {}, frame)) << t;
    EXPECT_TRUE(frame.mask.none()) << t;
  }
  speech::ExpressionInput bad;
  bad.faps[30] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(lipsync.frame(plan, 0.1, bad, frame));
  EXPECT_FALSE(lipsync.frame(plan, 0.1, {.jaw_scale = inf}, frame));
  EXPECT_FALSE(lipsync.frame(plan, 0.1, {.lip_tension = nan}, frame));
  EXPECT_EQ(lipsync.rejectedFrames(), 8u);
  // A copy starts from the same count.
  const speech::LipSync copy = lipsync;
  EXPECT_EQ(copy.rejectedFrames(), 8u);
}

#ifndef NDEBUG
TEST(LipSyncContractDeathTest, APlanThatPlanDidNotMakeAsserts) {
  const auto lipsync = tinyLipSync();
  auto plan = lipsync.plan(tinyUtterance(), tinyTable());
  std::swap(plan.segments.front(), plan.segments.back());  // no longer sorted by centre
  face::FapFrame frame;
  EXPECT_DEATH(lipsync.frame(plan, 0.1, {}, frame), "not sorted by centre");
  plan = lipsync.plan(tinyUtterance(), tinyTable());
  plan.reach = -1;
  EXPECT_DEATH(lipsync.frame(plan, 0.1, {}, frame), "plan\\(\\) did not make");
}
#endif

TEST(LipSyncContract, FramesAllocateNothing) {
  const auto lipsync = tinyLipSync();
  const auto plan = lipsync.plan(tinyUtterance(), tinyTable());
  speech::ExpressionInput smile;
  smile.faps[5] = 50;
  face::FapFrame frame;
  lipsync.frame(plan, 0.0, smile, frame);
  const std::size_t before = test::allocationCount();
  for (int i = 0; i < 400; ++i) lipsync.frame(plan, i / 1000.0, smile, frame);
  EXPECT_EQ(test::allocationCount(), before);
}

}  // namespace
