// The shipped expression profiles on real faces, through the real influence builder and
// deformer (fold guard included): each of the six Ekman expressions at full weight shows its FACS
// signature on the default head, and none gives a NaN or turns skin inside out on the default
// head or on Song (Crystal TTVS). On Song the brows of surprise rise less (over 0.05 ENS0 rather
// than 0.15): the outer brows' regions reach a shelf of skin inside the eye socket, behind the
// lower lids, which the fold guard keeps from turning over by holding the brows back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "emotion/model.h"
#include "face/offline/face_loader.h"
#include "face/offline/influence_builder.h"
#include "face/deformer.h"
#include "tests/face/face_fixtures.h"
#include "tests/support/shared_data.h"

namespace {

using namespace mien;
using face::FdpId;

struct Posed {
  const face::FaceModel& model;
  const face::FaceDeformer& deformer;
  face::Fapu fapu;
  // How far FDP `id` moved along `axis` (0 x, 1 y, 2 z), in FAPU0 of `unit` (e.g. MNS0).
  double moved(FdpId id, int axis, float unit0) const {
    const face::FeaturePoint* point = model.find(id);
    if (!point) return 0.0;
    const glm::vec3 rest = model.meshes[point->mesh].positions[point->vertex];
    return (deformer.featurePoint(id)[axis] - rest[axis]) / unit0;
  }
};

// What each expression must show, as FDP motions in FAPU0 (+y up, +x the face's own left).
void expectSignature(const std::string& expression, const Posed& face, double brow_rise) {
  const float mns = face.fapu.mns * 1024, ens = face.fapu.ens * 1024, mw = face.fapu.mw * 1024;
  const double corner_rise = (face.moved({8, 3}, 1, mns) + face.moved({8, 4}, 1, mns)) / 2;
  const double inner_brow_rise = (face.moved({4, 1}, 1, ens) + face.moved({4, 2}, 1, ens)) / 2;
  const double outer_brow_rise = (face.moved({4, 5}, 1, ens) + face.moved({4, 6}, 1, ens)) / 2;
  const double brow_squeeze = (face.moved({4, 2}, 0, mw) - face.moved({4, 1}, 0, mw)) / 2;  // > 0: together
  const double jaw_drop = -face.moved({2, 1}, 1, mns);
  const double upper_lip_rise = face.moved({8, 1}, 1, mns);
  if (expression == "joy") {
    EXPECT_GT(corner_rise, 0.1) << "the lip corners rise (AU12)";
  } else if (expression == "sadness") {
    EXPECT_LT(corner_rise, -0.1) << "the lip corners fall (AU15)";
    EXPECT_GT(inner_brow_rise, 0.1) << "the inner brows rise (AU1)";
  } else if (expression == "anger") {
    EXPECT_LT(inner_brow_rise, -0.05) << "the inner brows come down (AU4)";
    EXPECT_GT(brow_squeeze, 0.05) << "and together (AU4)";
  } else if (expression == "fear") {
    EXPECT_GT(inner_brow_rise, 0.1) << "the inner brows rise (AU1)";
    EXPECT_GT(jaw_drop, 0.12) << "the jaw drops (AU26)";
  } else if (expression == "disgust") {
    EXPECT_GT(upper_lip_rise, 0.05) << "the upper lip rises (AU10)";
  } else if (expression == "surprise") {
    EXPECT_GT(outer_brow_rise, brow_rise) << "the brows rise (AU1+2)";
    EXPECT_GT(jaw_drop, 0.2) << "the jaw drops (AU26)";
  } else {
    ADD_FAILURE() << "no signature for " << expression;
  }
}

void checkExpressions(const face::FaceModel& model, double brow_rise) {
  const emotion::Model ekman = emotion::findModel("ekman");
  const face::InfluenceTable table = face::offline::buildInfluence(model);
  face::FaceDeformer deformer(model, table);
  const Posed posed{model, deformer, face::modelFapu(model)};
  ASSERT_EQ(ekman.expressionCount(), 6u);
  for (std::size_t x = 0; x < ekman.expressionCount(); ++x) {
    SCOPED_TRACE(model.name + " " + ekman.expression_names[x]);
    face::FapValues faps{};
    std::copy(ekman.expression_faps[x].begin(), ekman.expression_faps[x].end(), faps.begin());
    deformer.apply(faps);
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
      for (const glm::vec3& p : deformer.positions(m)) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z));
    }
    EXPECT_EQ(face::test::flippedTriangles(model, deformer, faps), 0);
    expectSignature(ekman.expression_names[x], posed, brow_rise);
  }
}

TEST(ExpressionPose, TheSixShowOnTheDefaultHead) { checkExpressions(face::offline::loadFaceModel("default"), 0.15); }

TEST(ExpressionPose, TheSixShowOnSong) {
  MIEN_REQUIRE_SHARED_DATA(song, "crystal-ttvs/Song/song.fdp");
  checkExpressions(face::offline::loadFaceModel(song.string()), 0.05);
}

}  // namespace
