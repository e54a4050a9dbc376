// Realism floors on the ICT FaceKit neutral (shared data): the mean relative error of the 53 ARKit-
// named shapes (tests/face/ict_realism.h, face_realism_bench) must not get worse than the baseline.
//
// Baseline (FDPs placed from the landmarks, FAPs by the MPEG-4 definition, the lower lip's relative to
// the jaw: fap_fit.h): mean 0.819 under the paper's weights and 0.765 under the current rig
// (nearest-fellow), 0.768 / 0.762 with the fold guard off; the worst shape 1.001 / 1.111 (guard on).
// The current rig's worst is mouthRollUpper: the lip FAPs move the lip's FDPs and cannot express its
// roll about its own line (a guard that stopped the mouth whole would score 1 there).
// Each mean's floor is the baseline plus 0.02, about 2.5 % of the mean: a regression of one shape by
// 1.0 (53 shapes) or of every shape by 0.02 fails. The worst shape may not pass its baseline plus
// 0.04. Lower figures pass: lower the floors with them.
// Springs (face/offline/spring_fit.h, default options) on the current rig, guard on, held out (fitted on
// the other half of the shapes, a shape and its mirror in the same half): mean 0.761, worst 1.003
// (in-sample 0.735, not the result). Floors as above: +0.02 on the mean, +0.04 on the worst.
// Motion kept (FaceDeformer::lastMotionKept) over the same shapes, baseline 0.761 (paper) and 0.968
// (current rig) with the guard, 0.986 without: it may not fall by more than 0.02 either.
#include <gtest/gtest.h>

#include "tests/face/ict_realism.h"

namespace mien::face {
namespace {

TEST(IctRealism, NeutralMeansStayWithinTheBaselineFloors) {
  MIEN_REQUIRE_SHARED_DATA(neutral, "ict-facekit/generic_neutral_mesh.obj");
  const test::Study& study = test::study(false);
  ASSERT_TRUE(study.ok) << study.why;
  const test::HeadResult& head = study.neutral;
  EXPECT_EQ(head.shapes.size(), 53u);
  EXPECT_LE(head.mean[0][0], 0.839) << "paper weights, guard on";
  EXPECT_LE(head.mean[1][0], 0.785) << "nearest-fellow, guard on";
  EXPECT_LE(head.mean[0][1], 0.788) << "paper weights, guard off";
  EXPECT_LE(head.mean[1][1], 0.782) << "nearest-fellow, guard off";
  EXPECT_LE(head.worst[0][0], 1.04);
  EXPECT_LE(head.worst[1][0], 1.15);
  EXPECT_LE(head.springs_mean[1], 0.781) << "springs, held out";
  EXPECT_LE(head.springs_worst[1], 1.043) << "springs, held out";
  EXPECT_GE(head.mean_kept[0][0], 0.741) << "paper weights, guard on";
  EXPECT_GE(head.mean_kept[1][0], 0.948) << "nearest-fellow, guard on";
  EXPECT_GE(head.mean_kept[1][1], 0.966) << "nearest-fellow, guard off";
}

}  // namespace
}  // namespace mien::face
