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
// Motion kept (FaceDeformer::lastMotionKept) over the same shapes, baseline 0.762 (paper) and 0.970
// (current rig) with the guard, 0.986 without: the paper's and the unguarded may not fall by more
// than 0.02, the current rig's mean holds the goal, 0.97 (docs/performance.md "Motion kept"). Its
// worst shape, jawOpen, keeps 0.56 (floor 0.54; the goal, 0.85, is missed there and on mouthClose,
// 0.67). What folds there: a thin strip of the lower lip's inner side next to each inner corner (2.4,
// 2.5), where the jaw's share rises towards the lips' line (open_jaw 1391 alone folds 20 of its
// triangles); the scans keep it whole by motion no fitted FAP asks for (jawOpen takes the chin 2.9 cm
// back, thrust_jaw is unidirectional; both shapes move the corners along z, which no FAP does).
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
  EXPECT_GE(head.mean_kept[0][0], 0.742) << "paper weights, guard on";
  EXPECT_GE(head.mean_kept[1][0], 0.97) << "nearest-fellow, guard on";
  EXPECT_GE(head.worst_kept[1][0], 0.54) << "nearest-fellow, guard on";
  EXPECT_GE(head.mean_kept[1][1], 0.966) << "nearest-fellow, guard off";
}

}  // namespace
}  // namespace mien::face
