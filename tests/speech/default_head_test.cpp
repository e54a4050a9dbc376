// Bilabial closure on the default head, through the real deformer: the inner-lip gap between FDP
// 2.2 and 2.3 at the middle of every p, b and m is at most 5 % of MNS0, also under joy and
// surprise at full intensity (the legibility rule of speech/lipsync.h: the lips close for p/b/m).
#include <gtest/gtest.h>

#include <iostream>

#include "face/offline/face_loader.h"
#include "face/offline/influence_builder.h"
#include "face/deformer.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using namespace mien;

struct Head {
  face::FaceModel model;
  face::InfluenceTable table;
  double mns0 = 0;  // model units
};

const Head& head() {
  static const Head value = [] {
    Head h;
    h.model = face::offline::loadFaceModel("default");
    h.table = face::offline::buildInfluence(h.model);
    h.mns0 = face::modelFapu(h.model).mns * 1024.0;
    return h;
  }();
  return value;
}

constexpr face::FdpId kUpperInner{2, 2}, kLowerInner{2, 3};

double gapOf(face::FaceDeformer& deformer, const face::FapValues& faps) {
  deformer.apply(faps);
  return deformer.featurePoint(kUpperInner).y - deformer.featurePoint(kLowerInner).y;
}

TEST(SpeechOnDefaultHead, BilabialsCloseUnderJoyAndSurprise) {
  const Head& h = head();
  face::FaceDeformer deformer(h.model, h.table);
  const double neutral_gap = gapOf(deformer, face::FapValues{});
  // How far the lower lip follows the jaw on this head (jaw_lip_coupling in visemes.yaml).
  face::FapValues jaw{};
  jaw[2] = 200;
  deformer.apply(jaw);
  const double lip_drop = deformer.featurePoint(kLowerInner).y;
  deformer.apply(face::FapValues{});
  const double coupling = (deformer.featurePoint(kLowerInner).y - lip_drop) / (200 * h.mns0 / 1024);
  std::cout << "[ figure ] default head: MNS0 " << h.mns0 << " model units, neutral inner-lip gap "
            << neutral_gap / h.mns0 * 100 << " % MNS0, lower lip follows open_jaw by " << coupling << "\n";
  // The shipped legibility rules must describe this rig, or p/b/m close only up to the jaw's share.
  EXPECT_NEAR(coupling, test::speechAssets().lipsync.visemes().legibility.jaw_lip_coupling, 0.05);

  const auto& assets = test::speechAssets();
  const std::vector<std::pair<std::string, speech::ExpressionInput>> cases = {
      {"neutral", {}},
      {"joy=1", test::ekmanExpression("joy")},
      {"surprise=1", test::ekmanExpression("surprise")}};
  for (const auto& [name, expression] : cases) {
    double worst = 0;
    int count = 0;
    for (const auto& sentence : test::sentences("en")) {
      const auto spoken =
          speech::speak(test::espeak(), {.text = sentence, .voice = "en-us"}, assets, expression, 25.0);
      for (const auto& p : spoken.utterance.phonemes) {
        if (!test::isBilabial(p.phoneme)) continue;
        face::FapFrame frame;
        assets.lipsync.frame(spoken.plan,
                             spoken.utterance.seconds(p.start) + 0.5 * spoken.utterance.seconds(p.duration),
                             expression, frame);
        const double gap = gapOf(deformer, frame.values);
        worst = std::max(worst, std::abs(gap));
        ++count;
        EXPECT_LE(std::abs(gap), 0.05 * h.mns0) << name << ": " << p.phoneme << " in \"" << sentence << "\"";
      }
    }
    std::cout << "[ figure ] default head, " << name << ": " << count << " p/b/m, worst |gap 2.2-2.3| "
              << worst / h.mns0 * 100 << " % MNS0\n";
    EXPECT_GT(count, 30);
  }
  // And the mouth does open on vowels (the measure can fail).
  face::FapValues open = assets.lipsync.visemes().targets()[10];
  EXPECT_GT(gapOf(deformer, open), 0.1 * h.mns0);
}

}  // namespace
