#include "face/deformer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "config/error.h"
#include "face/deform_kernels.h"
#include "face/deform_plan.h"
#include "face/fap_file.h"
#include "face/high_level.h"
#include "face/offline/face_loader.h"
#include "face/offline/influence_builder.h"
#include "face/offline/procedural_face.h"
#include "tests/face/face_fixtures.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/shared_data.h"

namespace mien::face {
namespace {

using namespace offline;

using offline::buildInfluence;
using offline::proceduralFace;

using test::faps;

TEST(Deformer, NeutralFrameIsTheRestPose) {
  const FaceModel face = proceduralFace({.columns = 31});
  FaceDeformer deformer(face, buildInfluence(face));
  deformer.apply(faps({{3, 400}, {49, 20000}}));
  deformer.apply(FapValues{});
  for (std::size_t m = 0; m < face.meshes.size(); ++m) {
    ASSERT_EQ(deformer.positions(m).size(), face.meshes[m].positions.size());
    for (std::size_t v = 0; v < face.meshes[m].positions.size(); ++v) {
      EXPECT_EQ(deformer.positions(m)[v], face.meshes[m].positions[v]) << "mesh " << m << " vertex " << v;
    }
  }
}

TEST(Deformer, AFapMovesItsFdpExactly) {
  const FaceModel face = proceduralFace({.columns = 31});
  const Fapu fapu = computeFapu(face);
  FaceDeformer deformer(face, buildInfluence(face));
  deformer.apply(faps({{5, 100}, {6, -50}, {31, 200}}));
  const glm::vec3 lip = *face.fdpPosition({2, 3}), corner = *face.fdpPosition({2, 4}),
                  brow = *face.fdpPosition({4, 1});
  EXPECT_NEAR(deformer.featurePoint({2, 3}).y - lip.y, 100 * fapu.mns, 1e-6f);    // raise_b_midlip: +y
  EXPECT_NEAR(deformer.featurePoint({2, 4}).x - corner.x, -50 * fapu.mw, 1e-6f);  // stretch_l_cornerlip: +x
  EXPECT_NEAR(deformer.featurePoint({4, 1}).y - brow.y, 200 * fapu.ens, 1e-6f);
  EXPECT_EQ(deformer.featurePoint({4, 2}), *face.fdpPosition({4, 2}));  // another FDP of the y pass stays
}

// Motion kept is read from the posed positions: 1 for a pose the rig delivers whole, under 1 when
// the fold guard holds a region back, and 1 again with the guard off. By hand: FAP 5 at 100 asks 2.3
// for 100 MNS up, FAP 3 at 200 drops the jaw, which carries 2.3, by 200 MNS: 2.3's request is 100
// MNS down; 6 at -50 asks 2.4 for 50 MW along -x and 31 at 200 asks 4.1 for 200 ENS up.
TEST(Deformer, MotionKept) {
  const FaceModel face = proceduralFace({.columns = 31});
  FaceDeformer deformer(face, buildInfluence(face));
  deformer.apply(FapValues{});
  EXPECT_EQ(deformer.lastMotionKept().share, 1.0f);
  EXPECT_EQ(deformer.lastMotionKept().requested, 0.0);
  EXPECT_EQ(deformer.lastMotionKept().fdps, 0u);
  EXPECT_FALSE(deformer.lastMotionKept().worst_fdp.valid());
  deformer.apply(faps({{5, 100}, {6, -50}, {31, 200}}));
  const Fapu& fapu = deformer.fapu();
  EXPECT_EQ(deformer.lastMotionKept().fdps, 3u);
  EXPECT_NEAR(deformer.lastMotionKept().requested, 100 * fapu.mns + 50 * fapu.mw + 200 * fapu.ens, 1e-5);
  EXPECT_NEAR(deformer.lastMotionKept().share, 1.0f, 1e-5f);
  // The jaw at 200 and 2.3 raised by 100: 2.1 and the other FDPs the jaw carries are asked for
  // 200 MNS down each, 2.3 for 100.
  deformer.apply(faps({{5, 100}, {3, 200}}));
  int carried = 0;
  for (const FdpId id : {FdpId{2, 8}, FdpId{2, 9}, FdpId{2, 10}, FdpId{8, 2}, FdpId{8, 7}, FdpId{8, 8}})
    carried += face.find(id) != nullptr;
  EXPECT_EQ(deformer.lastMotionKept().fdps, 2u + carried);
  EXPECT_NEAR(deformer.lastMotionKept().requested, (200.0 + 100 + 200.0 * carried) * fapu.mns, 1e-4);
  EXPECT_NEAR(deformer.featurePoint({2, 3}).y - face.fdpPosition({2, 3})->y, -100 * fapu.mns, 1e-6f);
  // Inner brows squeezed past each other: the guard must scale them down.
  const FapValues squeeze = faps({{37, 2000}, {38, 2000}});
  deformer.apply(squeeze);
  ASSERT_GT(deformer.lastFoldGuard().rounds, 0);
  EXPECT_LT(deformer.lastMotionKept().share, 0.9f);
  EXPECT_GT(deformer.lastMotionKept().share, 0.0f);
  const FdpId worst = deformer.lastMotionKept().worst_fdp;
  EXPECT_TRUE(worst == (FdpId{4, 1}) || worst == (FdpId{4, 2})) << worst.text();
  EXPECT_LE(deformer.lastMotionKept().worst_fdp_share, deformer.lastMotionKept().share);
  deformer.setFoldGuard(false);
  deformer.apply(squeeze);
  EXPECT_NEAR(deformer.lastMotionKept().share, 1.0f, 1e-5f);
}

TEST(Deformer, AcrossTheMouthTheOtherLipStaysStill) {
  const FaceModel face = proceduralFace({.columns = 61});
  const InfluenceTable table = buildInfluence(face);
  FaceDeformer deformer(face, table);
  const SubMesh& skin = face.meshes[0];
  const float mouth_y = face.fdpPosition({2, 2})->y - 1e-3f;  // between the lips' rows
  const auto check = [&](const FapValues& values, bool upper_still) {
    deformer.apply(values);
    float moved = 0, still = 0;
    for (std::size_t v = 0; v < skin.positions.size(); ++v) {
      const glm::vec3 p = skin.positions[v];
      if (std::abs(p.x) >= 0.3f || std::abs(p.y - mouth_y) > 0.25f) continue;  // the lips
      const float d = glm::distance(deformer.positions(0)[v], p);
      ((p.y > mouth_y) == upper_still ? still : moved) =
          std::max((p.y > mouth_y) == upper_still ? still : moved, d);
    }
    EXPECT_GT(moved, 0.01f);
    EXPECT_EQ(still, 0.0f) << (upper_still ? "upper" : "lower") << " lip moved";
  };
  // Lower lip FAPs: inner 5, 10, 11 and outer 52, 57, 58, pushed hard.
  check(faps({{5, 300}, {10, 300}, {11, 300}, {52, 300}, {57, 300}, {58, 300}, {16, 200}}), true);
  // Upper lip FAPs: inner 4, 8, 9 and outer 51, 55, 56.
  check(faps({{4, 300}, {8, 300}, {9, 300}, {51, 300}, {55, 300}, {56, 300}, {17, 200}}), false);
}

TEST(Deformer, DensityIndependence) {
  // The same surface with the same feature points at 41 and 81 columns: the fine grid holds every
  // coarse vertex, and each of the fine face's FDPs is put on the coarse one's vertex (proceduralFace
  // snaps them to its own grid: 4.1 and 4.2 lay 0.035 apart, 6 % of ES0, on the two faces, and the
  // inner brows' regions made the 95th percentile 6.6 %). A mixed expression displaces matching
  // vertices alike.
  // Tolerance, relative to the largest displacement: mean difference under 1 %, 95th percentile
  // under 3 % (measured: 0.41 % and 1.69 %). The worst single vertex differs more (7.4 %, below the
  // mouth corners: the umbrella smoothing spreads the jaw's and the corners' y regions there a little
  // differently on each grid; with smoothing_es 0 the worst is 1.7 %).
  const FapValues expression = faps({{3, 300},
                                     {5, -150},
                                     {12, 200},
                                     {13, 200},
                                     {31, 150},
                                     {32, 150},
                                     {19, 300},
                                     {39, 100},
                                     {53, 80},
                                     {54, 80}});
  const FaceModel coarse = proceduralFace({.columns = 41, .eyes = false, .teeth = false, .tongue = false});
  FaceModel fine = proceduralFace({.columns = 81, .eyes = false, .teeth = false, .tongue = false});
  int moved_fdps = 0;
  for (FeaturePoint& point : fine.feature_points) {
    const FeaturePoint* on_coarse = coarse.find(point.id);
    const glm::vec3 at = coarse.meshes[0].positions[on_coarse->vertex];
    const auto& fine_positions = fine.meshes[0].positions;
    for (std::uint32_t u = 0; u < fine_positions.size(); ++u) {
      if (glm::distance(fine_positions[u], at) > 1e-5f) continue;
      moved_fdps += u != point.vertex;
      point.vertex = u;
      break;
    }
  }
  fine.validateFeaturePoints(fine.name);
  EXPECT_EQ(moved_fdps, 12);  // the brows 4.1-4.6, the outer lip midpoints 8.1, 8.2, 8.5-8.8
  FaceDeformer a(coarse, buildInfluence(coarse)), b(fine, buildInfluence(fine));
  a.apply(expression);
  b.apply(expression);
  const auto& pc = coarse.meshes[0].positions;
  const auto& pf = fine.meshes[0].positions;
  float largest = 0;
  std::vector<float> differences;
  for (std::size_t v = 0; v < pc.size(); ++v) {
    std::size_t best = 0;
    float best_d = 1e9f;
    for (std::size_t u = 0; u < pf.size(); ++u) {
      const float d = glm::distance(pc[v], pf[u]);
      if (d < best_d) best_d = d, best = u;
    }
    if (best_d > 0.004f) continue;  // lip copies of the slit differ in gap; skip them
    const glm::vec3 da = a.positions(0)[v] - pc[v], db = b.positions(0)[best] - pf[best];
    largest = std::max(largest, glm::length(da));
    differences.push_back(glm::distance(da, db));
  }
  std::sort(differences.begin(), differences.end());
  double total = 0;
  for (float d : differences) total += d;
  const double mean = total / static_cast<double>(differences.size());
  const float p95 = differences[differences.size() * 95 / 100];
  std::printf(
      "density independence (41 vs 81 columns): largest displacement %.4f; difference mean %.2f %%, "
      "95th percentile %.2f %%, worst %.1f %%\n",
      largest, 100 * mean / largest, 100 * p95 / largest, 100 * differences.back() / largest);
  EXPECT_LT(mean, 0.01 * largest);
  EXPECT_LT(p95, 0.03f * largest);
}

TEST(Deformer, RigidParts) {
  const FaceModel face = proceduralFace({.columns = 31});
  const InfluenceTable table = buildInfluence(face);
  FaceDeformer deformer(face, table);
  const auto mesh_of = [&](PartRole role) {
    for (std::size_t m = 0; m < face.meshes.size(); ++m) {
      if (face.meshes[m].role == role) return m;
    }
    return std::size_t{0};
  };
  // Left eye yaw 0.1 rad: its front pole turns about the centre towards +x (the face's left).
  deformer.apply(faps({{23, 10000}}));
  const std::size_t eye = mesh_of(PartRole::kLeftEye);
  const glm::vec3 c = table.rigid().left_eye_centre, front = face.meshes[eye].positions[0] - c;
  const glm::vec3 expected = c + glm::vec3(front.z * std::sin(0.1f) + front.x * std::cos(0.1f), front.y,
                                           front.z * std::cos(0.1f) - front.x * std::sin(0.1f));
  EXPECT_NEAR(glm::distance(deformer.positions(eye)[0], expected), 0, 1e-5f);
  EXPECT_EQ(deformer.positions(mesh_of(PartRole::kRightEye))[0],
            face.meshes[mesh_of(PartRole::kRightEye)].positions[0]);
  // Open jaw: lower teeth and tongue go down, upper teeth stay.
  deformer.apply(faps({{3, 500}}));
  const std::size_t lower = mesh_of(PartRole::kLowerTeeth), upper = mesh_of(PartRole::kUpperTeeth),
                    tongue = mesh_of(PartRole::kTongue);
  EXPECT_LT(deformer.positions(lower)[0].y, face.meshes[lower].positions[0].y - 0.01f);
  EXPECT_LT(deformer.positions(tongue)[0].y, face.meshes[tongue].positions[0].y - 0.01f);
  EXPECT_EQ(deformer.positions(upper)[0], face.meshes[upper].positions[0]);
  // The jaw turns so that its arc at 2.1 equals 2.1's drop: distance to the pivot is kept.
  const glm::vec3 pivot = table.rigid().jaw_pivot;
  EXPECT_NEAR(glm::distance(deformer.positions(lower)[3], pivot),
              glm::distance(face.meshes[lower].positions[3], pivot), 1e-5f);
  // Tongue tip raise: 6.1 moves up by v * MNS before the jaw (here closed).
  const Fapu fapu = computeFapu(face);
  deformer.apply(faps({{44, 100}}));
  EXPECT_NEAR(deformer.featurePoint({6, 1}).y - face.fdpPosition({6, 1})->y, 100 * fapu.mns, 1e-6f);
  // Head yaw: everything turns about the neck pivot; a point in front of it goes to +x.
  deformer.apply(faps({{49, 20000}}));
  const glm::vec3 nose = *face.fdpPosition({9, 3}), neck = table.rigid().neck_pivot;
  const glm::vec3 turned = deformer.featurePoint({9, 3});
  EXPECT_NEAR(glm::distance(turned, neck), glm::distance(nose, neck), 1e-5f);
  EXPECT_GT(turned.x, nose.x + 0.01f);
}

TEST(Deformer, MissingPartsMakeTheirFapsDoNothing) {
  const FaceModel face = proceduralFace({.columns = 21, .eyes = false, .teeth = false, .tongue = false});
  FaceDeformer deformer(face, buildInfluence(face));
  deformer.apply(faps({{23, 10000}, {25, 5000}, {44, 300}, {47, 300}}));
  for (std::size_t v = 0; v < face.meshes[0].positions.size(); ++v) {
    EXPECT_EQ(deformer.positions(0)[v], face.meshes[0].positions[v]);
  }
}

TEST(Deformer, NonFiniteValuesCountAsZero) {
  const FaceModel face = proceduralFace({.columns = 21});
  FaceDeformer deformer(face, buildInfluence(face));
  FapValues values =
      faps({{3, std::numeric_limits<float>::quiet_NaN()}, {49, std::numeric_limits<float>::infinity()}});
  deformer.apply(values);
  for (std::size_t m = 0; m < deformer.meshCount(); ++m) {
    for (const glm::vec3& p : deformer.positions(m)) EXPECT_TRUE(std::isfinite(p.x + p.y + p.z));
  }
}

TEST(Deformer, ApplyAllocatesNothing) {
  const FaceModel face = proceduralFace({.columns = 41});
  FaceDeformer deformer(face, buildInfluence(face));
  FapValues values{};
  const std::size_t before = mien::test::allocationCount();
  for (int frame = 0; frame < 100; ++frame) {
    for (int k = 3; k <= 68; ++k)
      values[static_cast<std::size_t>(k - 1)] = 200.0f * std::sin(0.1f * static_cast<float>(frame + k));
    deformer.apply(values);
  }
  EXPECT_EQ(mien::test::allocationCount() - before, 0u);
}

// The smallest procedural face whose skin two threads split (FaceDeformer::kSplitVertices).
FaceModel splitSizedFace() {
  int columns = 9;
  while (offline::proceduralSkinVertices(columns) < FaceDeformer::kSplitVertices) columns += 2;
  return proceduralFace({.columns = columns});
}

// Every frame kind the passes take different paths for: guarded (several rounds), the head and
// the eyes turned, ordinary, neutral, one squeezed brow, the lids shut.
std::vector<FapValues> framesOfEveryKind() {
  std::vector<FapValues> frames(3);
  for (int k = 3; k <= kFapCount; ++k) {
    frames[0][static_cast<std::size_t>(k - 1)] = 600.0f * std::sin(0.7f * static_cast<float>(k));
    frames[1][static_cast<std::size_t>(k - 1)] = 150.0f * std::sin(0.7f * static_cast<float>(k));
    frames[2][static_cast<std::size_t>(k - 1)] = 15.0f * std::cos(1.3f * static_cast<float>(k));
  }
  for (int k : {23, 24, 25, 26, 48, 49, 50}) frames[1][static_cast<std::size_t>(k - 1)] = 8000.0f;
  frames.push_back(FapValues{});
  frames.push_back(faps({{37, 4000}}));
  frames.push_back(faps({{19, 1500}, {20, 1500}, {21, -300}, {22, -300}}));
  return frames;
}

// Positions and normals of every mesh, and the guard's report, equal bit for bit.
void expectSameBits(const FaceDeformer& a, const FaceDeformer& b, const char* frame) {
  ASSERT_EQ(a.meshCount(), b.meshCount());
  for (std::size_t m = 0; m < a.meshCount(); ++m) {
    ASSERT_EQ(a.positions(m).size(), b.positions(m).size());
    EXPECT_EQ(std::memcmp(a.positions(m).data(), b.positions(m).data(), a.positions(m).size_bytes()), 0)
        << frame << ": positions of mesh " << m;
    EXPECT_EQ(std::memcmp(a.normals(m).data(), b.normals(m).data(), a.normals(m).size_bytes()), 0)
        << frame << ": normals of mesh " << m;
  }
  EXPECT_EQ(a.lastFoldGuard().rounds, b.lastFoldGuard().rounds) << frame;
  EXPECT_EQ(a.lastFoldGuard().limited_regions, b.lastFoldGuard().limited_regions) << frame;
  EXPECT_EQ(a.lastFoldGuard().smallest_scale, b.lastFoldGuard().smallest_scale) << frame;
}

void expectTwoThreadsMatchOne(const FaceModel& face) {
  ASSERT_GE(face.meshes[0].positions.size(), FaceDeformer::kSplitVertices);
  const InfluenceTable table = buildInfluence(face);
  FaceDeformer one(face, table), two(face, table);
  two.setThreads(2);
  EXPECT_EQ(one.threads(), 1);
  EXPECT_EQ(two.threads(), 2);
  int guarded = 0;
  const std::vector<FapValues> frames = framesOfEveryKind();
  for (int pass = 0; pass < 2; ++pass) {  // the second time round, each frame follows another kind
    for (std::size_t f = 0; f < frames.size(); ++f) {
      one.apply(frames[f]);
      two.apply(frames[f]);
      guarded += one.lastFoldGuard().rounds > 0;
      expectSameBits(one, two, ("frame " + std::to_string(f)).c_str());
    }
  }
  EXPECT_GE(guarded, 2);  // the test reached the guard's passes
  // After a pause the worker sleeps; the next frame wakes it.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  one.apply(frames[1]);
  two.apply(frames[1]);
  expectSameBits(one, two, "after a pause");
  // A moved deformer takes its worker along.
  FaceDeformer moved = std::move(two);
  EXPECT_EQ(moved.threads(), 2);
  one.apply(frames[0]);
  moved.apply(frames[0]);
  expectSameBits(one, moved, "after a move");
  // And back to one thread.
  moved.setThreads(1);
  EXPECT_EQ(moved.threads(), 1);
  one.apply(frames[2]);
  moved.apply(frames[2]);
  expectSameBits(one, moved, "after setThreads(1)");
}

TEST(Deformer, TwoThreadsGiveTheSameBitsAsOne) {
  expectTwoThreadsMatchOne(splitSizedFace());
}

// The procedural head's skin is large enough for two threads to split (the default head's 14,062
// skin vertices are not: FaceDeformer::kSplitVertices).
TEST(Deformer, TwoThreadsGiveTheSameBitsAsOneOnTheProceduralHead) {
  expectTwoThreadsMatchOne(loadFaceModel("procedural"));
}

TEST(Deformer, ApplyOnTwoThreadsAllocatesNothing) {
  const FaceModel face = splitSizedFace();
  FaceDeformer deformer(face, buildInfluence(face));
  deformer.setThreads(2);
  const std::vector<FapValues> frames = framesOfEveryKind();
  deformer.apply(frames[0]);  // the worker thread has started and run once
  const std::size_t before = mien::test::allocationCount();
  for (int round = 0; round < 10; ++round) {
    for (const FapValues& values : frames) deformer.apply(values);
  }
  EXPECT_EQ(mien::test::allocationCount() - before, 0u);
}

TEST(Deformer, RejectsAThreadCountOtherThanOneOrTwo) {
  const FaceModel face = proceduralFace({.columns = 21});
  FaceDeformer deformer(face, buildInfluence(face));
  for (const int count : {0, 3, -1}) {
    try {
      deformer.setThreads(count);
      FAIL() << count;
    } catch (const InputError& error) {
      EXPECT_EQ(
          std::string(error.what()),
          "face::FaceDeformer::setThreads(): thread count, expected 1 or 2 but got " + std::to_string(count));
    }
  }
  EXPECT_EQ(deformer.threads(), 1);
}

// foldLimit by hand: a fat triangle folds at 5 % of its rest area (projected), a sliver (height 1 %
// of its longest edge, 1) only once it has turned over by more than a 5 % triangle on that edge.
TEST(Deformer, FoldLimitGivesASliverItsThinnessAsAllowance) {
  const glm::vec3 a(0, 0, 0), b(1, 0, 0);
  EXPECT_FLOAT_EQ(FaceDeformer::foldLimit(a, b, glm::vec3(0, 1, 0)), 0.05f);  // |n0|^2 = 1
  const glm::vec3 tip(0.5f, 0.01f, 0);                                        // |n0| = 0.01, L = 1
  const float limit = FaceDeformer::foldLimit(a, b, tip);
  EXPECT_FLOAT_EQ(limit, -0.05f * 1.0f * 0.01f);
  const glm::vec3 n0 = glm::cross(b - a, tip - a);
  const auto dot_when_tip_at = [&](float y) {
    return glm::dot(glm::cross(b - a, glm::vec3(0.5f, y, 0) - a), n0);
  };
  EXPECT_GT(dot_when_tip_at(-0.04f), limit);  // turned over, 4 % high: within the allowance
  EXPECT_LT(dot_when_tip_at(-0.06f), limit);  // 6 %: folded
  EXPECT_EQ(FaceDeformer::foldLimit(a, b, glm::vec3(2, 0, 0)), -std::numeric_limits<float>::infinity());
}

TEST(Deformer, RejectsATableOfAnotherModel) {
  const FaceModel a = proceduralFace({.columns = 21}), b = proceduralFace({.columns = 23});
  const InfluenceTable table = buildInfluence(a);
  try {
    FaceDeformer deformer(b, table);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(),
                 "face::FaceDeformer: face::checkTableMatches(): influence table for model "
                 "\"procedural:23\", expected "
                 "vertex counts [649 108 108 27 27 42] but got vertex counts [530 108 108 27 27 42]");
  }
}

// Plan and job: deformers sharing one DeformPlan give the same bits, frame after frame, as a
// deformer with a plan of its own, whatever the others did in between and on whichever thread;
// the plan needs neither the model nor the table it was built from.
TEST(Deformer, DeformersSharingAPlanGiveTheSameBitsAsOneWithItsOwn) {
  const FaceModel face = loadFaceModel("default");
  const InfluenceTable table = buildInfluence(face);
  FaceDeformer own(face, table);
  std::shared_ptr<const DeformPlan> plan;
  {
    const FaceModel model_copy = face;
    const InfluenceTable table_copy = table;
    plan = std::make_shared<const DeformPlan>(model_copy, table_copy);
  }
  FaceDeformer first(plan), second(plan);
  EXPECT_EQ(first.plan(), second.plan());
  EXPECT_EQ(first.meshCount(), own.meshCount());
  EXPECT_EQ(first.neckPivot(), own.neckPivot());
  const std::vector<FapValues> frames = framesOfEveryKind();
  int guarded = 0, turned = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t f = 0; f < frames.size(); ++f) {
      const std::string name = "frame " + std::to_string(f);
      own.apply(frames[f]);
      first.apply(frames[f]);
      second.apply(frames[frames.size() - 1 - f]);  // another frame on the same plan in between
      guarded += own.lastFoldGuard().rounds > 0;
      turned += own.headRotation() != glm::mat3(1.0f);
      expectSameBits(own, first, name.c_str());
      EXPECT_EQ(first.headRotation(), own.headRotation()) << name;
      EXPECT_EQ(first.featurePoint({4, 1}), own.featurePoint({4, 1})) << name;
      second.apply(frames[f]);
      expectSameBits(own, second, name.c_str());
    }
  }
  EXPECT_GE(guarded, 2);  // guarded frames, the head turned and the lids shut (framesOfEveryKind)
  EXPECT_GE(turned, 2);

  // Two deformers on one plan at once, on two threads (one of them with a worker of its own).
  const auto play = [&](FaceDeformer& deformer, std::vector<std::vector<glm::vec3>>& poses) {
    for (const FapValues& values : frames) {
      deformer.apply(values);
      std::vector<glm::vec3> pose;
      for (std::size_t m = 0; m < deformer.meshCount(); ++m) {
        pose.insert(pose.end(), deformer.positions(m).begin(), deformer.positions(m).end());
        pose.insert(pose.end(), deformer.normals(m).begin(), deformer.normals(m).end());
      }
      poses.push_back(std::move(pose));
    }
  };
  second.setThreads(2);
  std::vector<std::vector<glm::vec3>> expected, first_poses, second_poses;
  play(own, expected);
  std::thread other([&] { play(second, second_poses); });
  play(first, first_poses);
  other.join();
  ASSERT_EQ(first_poses.size(), expected.size());
  ASSERT_EQ(second_poses.size(), expected.size());
  for (std::size_t f = 0; f < expected.size(); ++f) {
    ASSERT_EQ(expected[f].size(), first_poses[f].size());
    const std::size_t bytes = expected[f].size() * sizeof(glm::vec3);
    EXPECT_EQ(std::memcmp(expected[f].data(), first_poses[f].data(), bytes), 0) << f;
    EXPECT_EQ(std::memcmp(expected[f].data(), second_poses[f].data(), bytes), 0) << f;
  }
}

// Frame-loop contract (deformer.h): bad data, a non-finite FAP value, is treated as 0, counted,
// and makes apply() return false; the pose is that of the frame with those values at 0.
TEST(DeformerContract, NonFiniteFapsAreCountedAndPoseAsZero) {
  const FaceModel face = proceduralFace({.columns = 21});
  const auto plan = std::make_shared<const DeformPlan>(face, buildInfluence(face));
  FaceDeformer bad(plan), clean(plan);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  FapValues values = faps({{3, nan}, {19, 300}, {37, -inf}, {49, inf}, {51, 120}});
  values[0] = nan;  // the high-level slots are not read here: not counted
  EXPECT_FALSE(bad.apply(values));
  EXPECT_EQ(bad.lastNonFiniteFaps(), 3u);
  EXPECT_TRUE(clean.apply(faps({{19, 300}, {51, 120}})));
  EXPECT_EQ(clean.lastNonFiniteFaps(), 0u);
  expectSameBits(bad, clean, "non-finite as 0");
  EXPECT_TRUE(bad.apply(faps({{19, 300}})));
  EXPECT_EQ(bad.lastNonFiniteFaps(), 0u);
}

// A caller's bug asserts (debug builds; release builds leave it undefined).
#ifndef NDEBUG
TEST(DeformerContractDeathTest, CallersBugsAssert) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const FaceModel face = proceduralFace({.columns = 21});
  FaceDeformer deformer(face, buildInfluence(face));
  EXPECT_DEATH((void)deformer.positions(deformer.meshCount()), "mesh index out of range");
  EXPECT_DEATH((void)deformer.normals(deformer.meshCount() + 3), "mesh index out of range");
  EXPECT_DEATH((void)deformer.featurePoint({15, 17}), "the model lacks this feature point");
  EXPECT_DEATH(FaceDeformer{std::shared_ptr<const DeformPlan>{}}, "the plan is null");
}
#endif

// Deformers over a shared plan allocate nothing per frame either, bad data included.
TEST(Deformer, ApplyOnASharedPlanAllocatesNothing) {
  const FaceModel face = proceduralFace({.columns = 41});
  const auto plan = std::make_shared<const DeformPlan>(face, buildInfluence(face));
  FaceDeformer first(plan), second(plan);
  std::vector<FapValues> frames = framesOfEveryKind();
  frames.push_back(
      faps({{3, std::numeric_limits<float>::quiet_NaN()}, {49, std::numeric_limits<float>::infinity()}}));
  const std::size_t before = mien::test::allocationCount();
  for (int round = 0; round < 5; ++round) {
    for (std::size_t f = 0; f < frames.size(); ++f) {
      first.apply(frames[f]);
      second.apply(frames[frames.size() - 1 - f]);
    }
  }
  EXPECT_EQ(mien::test::allocationCount() - before, 0u);
}

// Two vertices by hand: vertex 0 in groups 0 (weight 0.5) and 1 (weight 1), vertex 2 in group 1 only,
// vertex 1 untouched; group 1 leaves y alone (-0). The odd count runs the kernel's single-vertex tail.
TEST(DisplaceVertices, SumsEachVertexsGroupsAndLeavesTheRestAlone) {
  const std::vector<glm::vec3> rest = {{1, 2, 3}, {4, 5, 6}, {-0.0f, 0, 1}};
  std::vector<glm::vec3> positions(3, glm::vec3(9));
  const std::vector<std::uint32_t> vertices = {0, 2}, offsets = {0, 2, 3};
  const std::vector<VertexShare> shares = {{0, 0.5f}, {1, 1.0f}, {1, 0.25f}};
  const std::vector<glm::vec4> amounts = {{2, 4, -2, 0}, {1, -0.0f, 4, 0}};
  kernels::displaceVertices(rest.data(), vertices.data(), offsets.data(), shares.data(), amounts.data(), 0, 2,
                            positions.data());
  EXPECT_EQ(positions[0], glm::vec3(1 + 1 + 1, 2 + 2, 3 - 1 + 4));
  EXPECT_EQ(positions[1], glm::vec3(9));  // not in `vertices`: not written
  EXPECT_EQ(positions[2], glm::vec3(0.25f, 0, 2));
  // A -0 amount keeps even a -0 coordinate's sign: it adds nothing.
  const std::vector<glm::vec4> still = {{-0.0f, -0.0f, -0.0f, 0}, {-0.0f, -0.0f, -0.0f, 0}};
  kernels::displaceVertices(rest.data(), vertices.data(), offsets.data(), shares.data(), still.data(), 1, 2,
                            positions.data());
  EXPECT_TRUE(std::signbit(positions[2].x));
  EXPECT_EQ(positions[2], rest[2]);
}

// Plays every .fap file of the shared data on the procedural face; returns the flipped triangles
// (test::flippedTriangles).
int playSharedFapFiles(const std::filesystem::path& root, bool* all_finite) {
  const FaceModel face = proceduralFace({.columns = 61});
  FaceDeformer deformer(face, buildInfluence(face));
  const HighLevelTables tables{};  // no viseme geometry here: only the low-level FAPs act
  int files = 0, frames = 0, flipped = 0;
  *all_finite = true;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".fap") continue;
    const FapSequence sequence = readFapFile(entry.path());
    ++files;
    for (const FapFrame& frame : sequence.frames) {
      const FapValues values = expandHighLevel(frame, tables);
      deformer.apply(values);
      ++frames;
      for (std::size_t m = 0; m < deformer.meshCount(); ++m) {
        for (const glm::vec3& p : deformer.positions(m))
          *all_finite = *all_finite && std::isfinite(p.x + p.y + p.z);
      }
      flipped += test::flippedTriangles(face, deformer, values);
    }
  }
  std::printf("played %d .fap files, %d frames on the procedural face: %d flipped (triangle, frame) pairs\n",
              files, frames, flipped);
  EXPECT_GE(files, 10);
  return flipped;
}

TEST(Deformer, SharedFapFilesPlayWithoutNaN) {
  MIEN_REQUIRE_SHARED_DATA(root, "");
  bool finite = false;
  playSharedFapFiles(root, &finite);
  EXPECT_TRUE(finite);
}

TEST(Deformer, SharedFapFilesPlayWithoutFlippedTriangles) {
  MIEN_REQUIRE_SHARED_DATA(root, "");
  bool finite = false;
  EXPECT_EQ(playSharedFapFiles(root, &finite), 0);
}

// The fold guard: a brow squeezed far past its fellow would turn the skin over; the guard scales
// that region down just enough, and leaves a frame that folds nothing exact.
TEST(Deformer, FoldGuardStopsFoldsAndLeavesOrdinaryFramesExact) {
  const FaceModel face = proceduralFace({.columns = 31});
  FaceDeformer deformer(face, buildInfluence(face));
  const FapValues squeezed = faps({{37, 4000}});
  deformer.apply(squeezed);
  EXPECT_EQ(test::flippedTriangles(face, deformer, squeezed), 0);
  EXPECT_GT(deformer.lastFoldGuard().rounds, 0);
  EXPECT_GE(deformer.lastFoldGuard().limited_regions, 1u);
  EXPECT_LT(deformer.lastFoldGuard().smallest_scale, 1.0f);
  EXPECT_GE(deformer.lastFoldGuard().smallest_scale, 0.0f);
  const glm::vec3 brow = *face.fdpPosition({4, 1});
  EXPECT_LT(deformer.featurePoint({4, 1}).x, brow.x);  // still squeezed towards the midline (-x), less far
  EXPECT_GT(deformer.featurePoint({4, 1}).x, brow.x - 4000 * deformer.fapu().es);

  deformer.apply(faps({{37, 40}}));
  EXPECT_EQ(deformer.lastFoldGuard().rounds, 0);
  EXPECT_EQ(deformer.lastFoldGuard().limited_regions, 0u);
  EXPECT_EQ(deformer.lastFoldGuard().smallest_scale, 1.0f);
  EXPECT_NEAR(deformer.featurePoint({4, 1}).x, brow.x - 40 * deformer.fapu().es, 1e-6f);
}

// Every FAP at 600 FAPU folds the procedural face in many places: the guard's rounds (incremental
// after the first) must leave no flipped triangle, and the normals of the final pose, not of a
// round's: each mesh's normals are those computeNormals gives for its posed positions.
TEST(Deformer, FoldGuardRoundsEndWithNormalsOfTheFinalPose) {
  const FaceModel face = proceduralFace({.columns = 41});
  FaceDeformer deformer(face, buildInfluence(face));
  FapValues values{};
  for (int k = 3; k <= kFapCount; ++k)
    values[static_cast<std::size_t>(k - 1)] = 600.0f * std::sin(0.7f * static_cast<float>(k));
  for (int k : {48, 49, 50}) values[static_cast<std::size_t>(k - 1)] = 0;  // normals in the head's frame
  deformer.apply(values);
  EXPECT_GE(deformer.lastFoldGuard().rounds, 3);
  EXPECT_EQ(test::flippedTriangles(face, deformer, values), 0);
  for (std::size_t m = 0; m < face.meshes.size(); ++m) {
    if (face.meshes[m].role != PartRole::kSkin && face.meshes[m].role != PartRole::kTongue) continue;
    const std::vector<glm::vec3> expected = computeNormals(deformer.positions(m), face.meshes[m].triangles);
    float worst = 0;
    for (std::size_t v = 0; v < expected.size(); ++v)
      worst = std::max(worst, glm::distance(deformer.normals(m)[v], expected[v]));
    EXPECT_LT(worst, 1e-5f) << "mesh " << m;
  }
}

// The guard's per-frame state (scales, fold states, moved marks, lid sums) starts afresh: a frame
// gives the same pose whatever came before it.
TEST(Deformer, AFrameDoesNotDependOnThePreviousOne) {
  const FaceModel face = proceduralFace({.columns = 41});
  FaceDeformer deformer(face, buildInfluence(face));
  FapValues strong{}, other{};
  for (int k = 3; k <= kFapCount; ++k) {
    strong[static_cast<std::size_t>(k - 1)] = 600.0f * std::sin(0.7f * static_cast<float>(k));
    other[static_cast<std::size_t>(k - 1)] = 300.0f * std::cos(1.3f * static_cast<float>(k));
  }
  const auto pose = [&] {
    std::vector<glm::vec3> out;
    for (std::size_t m = 0; m < face.meshes.size(); ++m) {
      out.insert(out.end(), deformer.positions(m).begin(), deformer.positions(m).end());
      out.insert(out.end(), deformer.normals(m).begin(), deformer.normals(m).end());
    }
    return out;
  };
  deformer.apply(strong);
  const std::vector<glm::vec3> first = pose();
  const FoldGuardReport report = deformer.lastFoldGuard();
  ASSERT_GT(report.rounds, 0);
  for (const FapValues& before : {other, FapValues{}, faps({{37, 4000}}), strong}) {
    deformer.apply(before);
    deformer.apply(strong);
    EXPECT_EQ(pose(), first);
    EXPECT_EQ(deformer.lastFoldGuard().rounds, report.rounds);
    EXPECT_EQ(deformer.lastFoldGuard().limited_regions, report.limited_regions);
    EXPECT_EQ(deformer.lastFoldGuard().smallest_scale, report.smallest_scale);
  }
}

// With the guard off the same squeeze turns the skin over and the brow goes all the way.
TEST(Deformer, FoldGuardCanBeTurnedOffToMeasureTheRig) {
  const FaceModel face = proceduralFace({.columns = 31});
  FaceDeformer deformer(face, buildInfluence(face));
  EXPECT_TRUE(deformer.foldGuard());
  deformer.setFoldGuard(false);
  const FapValues squeezed = faps({{37, 4000}});
  deformer.apply(squeezed);
  EXPECT_GT(test::flippedTriangles(face, deformer, squeezed), 0);
  EXPECT_EQ(deformer.lastFoldGuard().rounds, 0);
  EXPECT_NEAR(deformer.featurePoint({4, 1}).x, face.fdpPosition({4, 1})->x - 4000 * deformer.fapu().es,
              1e-3f);
}

// The deformer animates with the FAPU the model declares, else with the measured ones.
TEST(Deformer, UsesTheDeclaredFapuWhenTheModelStatesThem) {
  FaceModel face = proceduralFace({.columns = 21});
  const Fapu measured = computeFapu(face);
  EXPECT_EQ(FaceDeformer(face, buildInfluence(face)).fapu().mns, measured.mns);
  Fapu declared = measured;
  declared.mns *= 1.5f;
  face.declared_fapu = declared;
  FaceDeformer deformer(face, buildInfluence(face));
  EXPECT_EQ(deformer.fapu().mns, declared.mns);
  deformer.apply(faps({{5, 100}}));
  EXPECT_NEAR(deformer.featurePoint({2, 3}).y - face.fdpPosition({2, 3})->y, 100 * declared.mns, 1e-6f);
}

// open_jaw carries the lower lip down with the chin; the upper lip and the corners stay.
TEST(Deformer, TheJawCarriesTheLowerLip) {
  const FaceModel face = proceduralFace({.columns = 41});
  FaceDeformer deformer(face, buildInfluence(face));
  const float mns = deformer.fapu().mns;
  deformer.apply(faps({{3, 200}}));
  EXPECT_NEAR(deformer.featurePoint({2, 1}).y - face.fdpPosition({2, 1})->y, -200 * mns, 1e-6f);
  EXPECT_NEAR(deformer.featurePoint({2, 3}).y - face.fdpPosition({2, 3})->y, -200 * mns, 1e-6f);
  EXPECT_NEAR(deformer.featurePoint({8, 2}).y - face.fdpPosition({8, 2})->y, -200 * mns, 1e-6f);
  EXPECT_EQ(deformer.featurePoint({2, 2}), *face.fdpPosition({2, 2}));
  EXPECT_EQ(deformer.featurePoint({8, 1}), *face.fdpPosition({8, 1}));
  EXPECT_EQ(deformer.featurePoint({2, 4}), *face.fdpPosition({2, 4}));
  // The lip FAPs then move the lower lip relative to the jaw.
  deformer.apply(faps({{3, 200}, {5, 50}}));
  EXPECT_NEAR(deformer.featurePoint({2, 3}).y - face.fdpPosition({2, 3})->y, -150 * mns, 1e-5f);
}

}  // namespace
}  // namespace mien::face
