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
// Motion kept (FaceDeformer::lastMotionKept) over the same shapes, baseline 0.762 (paper) and 0.971
// (current rig) with the guard, 0.986 without: the paper's and the unguarded may not fall by more
// than 0.02, the current rig's mean holds the goal, 0.97 (docs/performance.md "Motion kept"). Its
// worst shape, jawOpen, keeps 0.60 (floor 0.58; the goal, 0.85, is missed there and on mouthClose,
// 0.67). The jaw's field does not fold the lower lip's inner side (open_jaw 1391 alone needs no
// guard: face/offline/influence_builder.h); what folds in jawOpen is that strip again under
// push_b_lip -934, which fitFaps reads from the lip's swing back with a jaw that turns (the chin goes
// 2.9 cm back, thrust_jaw is unidirectional), pulling the lower lip's midpoint 2.3 0.8 cm behind the
// corners (which no FAP moves along z), a thin crease behind each inner corner under the corners'
// drop, and the tongue. mouthClose is a corrective shape, made to be added to jawOpen: alone it asks
// the lower lip to rise through the upper one (MouthCloseAloneAsksTheLipsToCross).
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
  EXPECT_GE(head.worst_kept[1][0], 0.58) << "nearest-fellow, guard on";
  EXPECT_GE(head.mean_kept[1][1], 0.966) << "nearest-fellow, guard off";
}

// ICT's mouthClose closes the lips of a jaw opened by jawOpen. Alone, the scan itself moves the lower
// lip's outer midpoint 8.2 above the upper lip's 8.1 (3.1 cm up, against 0.05 down): no surface between
// them can follow without turning over, so the guard holds the shape back (motion kept 0.67).
TEST(IctRealism, MouthCloseAloneAsksTheLipsToCross) {
  MIEN_REQUIRE_SHARED_DATA(root, "ict-facekit");
  MIEN_REQUIRE_SHARED_DATA(shape_file, "ict-facekit/expressions/mouthClose.obj");
  const FaceModel neutral =
      test::rigged(offline::loadFaceModel((root / "generic_neutral_mesh.obj").string(), {}, nullptr),
                   offline::readLandmarks(root / "vertex_indices.json"));
  const FaceModel shape = offline::readObjPose(neutral, shape_file);
  const auto at = [](const FaceModel& model, FdpId id) {
    const FeaturePoint& point = *model.find(id);
    return model.meshes[point.mesh].positions[point.vertex];
  };
  EXPECT_GT(at(neutral, {8, 1}).y, at(neutral, {8, 2}).y);
  EXPECT_LT(at(shape, {8, 1}).y, at(shape, {8, 2}).y);
}

}  // namespace
}  // namespace mien::face
