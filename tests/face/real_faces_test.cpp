// Invariants of the influence rig on real assets: the built-in default head, Crystal TTVS's Song and
// the ICT FaceKit's neutral head rigged from its landmarks (shared data).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "face/deformer.h"
#include "face/fap_file.h"
#include "face/high_level.h"
#include "face/offline/face_loader.h"
#include "face/offline/geodesic.h"
#include "face/offline/influence_builder.h"
#include "face/offline/procedural_face.h"
#include "tests/face/face_fixtures.h"
#include "tests/face/ict_realism.h"
#include "tests/support/shared_data.h"

namespace mien::face {
namespace {

using namespace offline;

using test::faps;

// Lower-lip FAPs leave the upper lip still, and the reverse. The lips: skin vertices between the
// mouth corners (8.3, 8.4), within the lips' height (8.1 to 8.2) and depth; a vertex belongs to the
// upper lip when it is clearly nearer 2.2 than 2.3 along the mesh (by 10 %: the corners belong to both) (the
// lips' inner sides curl past the lip line inside the mouth, so height alone cannot tell them apart).
void checkMouth(const FaceModel& model) {
  const InfluenceTable table = offline::buildInfluence(model);
  FaceDeformer deformer(model, table);
  const glm::vec3 top = *model.fdpPosition({8, 1}), bottom = *model.fdpPosition({8, 2});
  const glm::vec3 upper_inner = *model.fdpPosition({2, 2}), lower_inner = *model.fdpPosition({2, 3});
  const float left = model.fdpPosition({8, 3})->x, right = model.fdpPosition({8, 4})->x;
  const float front = std::min(upper_inner.z, lower_inner.z) - 0.3f * (left - right);
  const std::uint32_t skin = model.find({2, 2})->mesh;
  const auto& rest = model.meshes[skin].positions;
  offline::GeodesicSolver solver(rest, model.meshes[skin].triangles);
  const auto distances = [&](std::uint32_t source) {
    std::vector<offline::Reached> reached;
    solver.distancesWithin(source, std::numeric_limits<float>::max(), reached);
    std::vector<float> d(rest.size(), std::numeric_limits<float>::infinity());
    for (const offline::Reached& r : reached) d[r.vertex] = r.distance;
    return d;
  };
  const std::vector<float> from_upper = distances(model.find({2, 2})->vertex);
  const std::vector<float> from_lower = distances(model.find({2, 3})->vertex);
  const auto lipMotion = [&](const FapValues& values, bool upper) {
    deformer.apply(values);
    float largest = 0;
    for (std::size_t v = 0; v < rest.size(); ++v) {
      const glm::vec3 p = rest[v];
      if (p.x >= left || p.x <= right || p.z < front) continue;
      if (p.y > top.y || p.y < bottom.y) continue;
      // The corners belong to both lips: a lip vertex is clearly nearer its own lip's midpoint.
      const bool in = upper ? from_upper[v] < 0.9f * from_lower[v] : from_lower[v] < 0.9f * from_upper[v];
      if (in) largest = std::max(largest, glm::distance(deformer.positions(skin)[v], p));
    }
    return largest;
  };
  const FapValues lower = faps({{5, 300}, {10, 300}, {11, 300}, {52, 300}, {57, 300}, {58, 300}});
  const FapValues upper = faps({{4, 300}, {8, 300}, {9, 300}, {51, 300}, {55, 300}, {56, 300}});
  const float lower_moves = lipMotion(lower, false), upper_still = lipMotion(lower, true);
  const float upper_moves = lipMotion(upper, true), lower_still = lipMotion(upper, false);
  std::printf(
      "%s: lower-lip FAPs move the lower lip up to %.4g, the upper lip %.4g; upper-lip FAPs %.4g and %.4g\n",
      model.name.c_str(), lower_moves, upper_still, upper_moves, lower_still);
  EXPECT_GT(lower_moves, 0);
  EXPECT_GT(upper_moves, 0);
  EXPECT_LE(upper_still, 0.01f * lower_moves) << model.name;
  EXPECT_LE(lower_still, 0.01f * upper_moves) << model.name;
}

// Plays every .fap file of the shared data; counts flipped (triangle, frame) pairs of the skin
// (test::flippedTriangles: posed normal against the rest normal turned with the head) and the
// frames in which the deformer's fold guard had to act.
int playAll(const FaceModel& model, const std::filesystem::path& root, bool* finite) {
  FaceDeformer deformer(model, offline::buildInfluence(model));
  int flipped = 0, frames = 0, guarded = 0;
  float smallest = 1;
  *finite = true;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".fap") continue;
    for (const FapFrame& frame : readFapFile(entry.path()).frames) {
      const FapValues values = expandHighLevel(frame, HighLevelTables{});
      deformer.apply(values);
      ++frames;
      guarded += deformer.lastFoldGuard().rounds > 0;
      smallest = std::min(smallest, deformer.lastFoldGuard().smallest_scale);
      for (std::size_t m = 0; m < model.meshes.size(); ++m) {
        for (const glm::vec3& p : deformer.positions(m)) *finite = *finite && std::isfinite(p.x + p.y + p.z);
      }
      flipped += test::flippedTriangles(model, deformer, values);
    }
  }
  std::printf(
      "%s: %d frames of the shared .fap files, %d flipped (triangle, frame) pairs; the fold guard acted "
      "in %d frames (smallest region scale %.3f)\n",
      model.name.c_str(), frames, flipped, guarded, smallest);
  return flipped;
}

// The FDP positions a frame asks for, in the head's own frame: `unguarded` (fold guard off) posed
// with the frame and the head held still (FAPs 48-50 at 0). An FDP's vertex belongs to its own regions
// alone (weight 1, and the jaw's where the jaw carries it), so it lands where the FAPs send it.
void poseRequest(FaceDeformer& unguarded, FapValues faps) {
  faps[47] = faps[48] = faps[49] = 0;
  unguarded.apply(faps);
}

// What the request posed by poseRequest asks that no skin can give, or nullptr: two FDPs that lie in
// one order along an axis at rest passing each other (or meeting), so that the skin between must turn
// over or pass through itself. The inner brows swapping sides (4.1 left of 4.2 along x), an upper lid
// reaching its lower lid (3.1 / 3.3, 3.2 / 3.4 along y), the lower lip over the upper (inner 2.3 / 2.2,
// outer 8.2 / 8.1), the lower lip under the chin's bottom (8.2 or 2.3 / 2.1). Pairs that coincide at
// rest along the axis (a procedural head's closed inner lips) are not judged.
const char* crossing(const FaceModel& model, const FaceDeformer& asked) {
  struct Pair {
    FdpId high, low;  // high lies above low (or left of it, x) at rest
    int axis;
    const char* what;
  };
  static constexpr Pair kPairs[] = {{{4, 1}, {4, 2}, 0, "inner brows swap sides"},
                                    {{3, 1}, {3, 3}, 1, "an upper lid on its lower lid"},
                                    {{3, 2}, {3, 4}, 1, "an upper lid on its lower lid"},
                                    {{2, 2}, {2, 3}, 1, "the lower lip over the upper"},
                                    {{8, 1}, {8, 2}, 1, "the lower lip over the upper"},
                                    {{8, 2}, {2, 1}, 1, "the lower lip under the chin"},
                                    {{2, 3}, {2, 1}, 1, "the lower lip under the chin"}};
  for (const Pair& pair : kPairs) {
    const auto high = model.fdpPosition(pair.high), low = model.fdpPosition(pair.low);
    if (!high || !low || !((*high)[pair.axis] > (*low)[pair.axis])) continue;
    if (asked.featurePoint(pair.high)[pair.axis] <= asked.featurePoint(pair.low)[pair.axis]) return pair.what;
  }
  return nullptr;
}

// Motion kept (FaceDeformer::lastMotionKept) over every frame of every shared .fap file: its mean
// and worst frame, the frames in which the fold guard acted, and the flipped (triangle, frame) pairs.
// Prints the kWorstFrames worst frames with what the guard did in each: the FDP that kept the least of
// its motion, the smallest region scale and the regions scaled, and what the frame asks that crosses;
// and the same figures over the frames that ask no crossing.
struct FapFilesMotion {
  int frames = 0, guarded = 0, flipped = 0;
  double mean = 0;
  float worst = 1;
  int possible = 0;  // frames whose request crosses nothing (crossing())
  double possible_mean = 0;
  float possible_worst = 1;
};

constexpr std::size_t kWorstFrames = 10;

FapFilesMotion motionKept(const FaceModel& model, const std::filesystem::path& root) {
  const InfluenceTable table = offline::buildInfluence(model);
  FaceDeformer deformer(model, table), unguarded(model, table);
  unguarded.setFoldGuard(false);
  FapFilesMotion kept;
  double total = 0, possible_total = 0;
  struct Frame {
    float share;
    std::string where;
    MotionKept motion;
    FoldGuardReport guard;
    const char* crosses;
  };
  std::vector<Frame> frames;
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() == ".fap") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const std::filesystem::path& file : files) {
    int index = 0;
    for (const FapFrame& frame : readFapFile(file).frames) {
      const FapValues values = expandHighLevel(frame, HighLevelTables{});
      deformer.apply(values);
      ++kept.frames;
      kept.guarded += deformer.lastFoldGuard().rounds > 0;
      kept.flipped += test::flippedTriangles(model, deformer, values);
      const float share = deformer.lastMotionKept().share;
      total += share;
      kept.worst = std::min(kept.worst, share);
      poseRequest(unguarded, values);
      const char* crosses = crossing(model, unguarded);
      if (!crosses) {
        ++kept.possible;
        possible_total += share;
        kept.possible_worst = std::min(kept.possible_worst, share);
      }
      frames.push_back({share, file.filename().string() + ":" + std::to_string(index),
                        deformer.lastMotionKept(), deformer.lastFoldGuard(), crosses});
      ++index;
    }
  }
  kept.mean = kept.frames ? total / kept.frames : 1.0;
  kept.possible_mean = kept.possible ? possible_total / kept.possible : 1.0;
  std::stable_sort(frames.begin(), frames.end(),
                   [](const Frame& a, const Frame& b) { return a.share < b.share; });
  std::printf(
      "%s: motion kept over %d frames of the shared .fap files: mean %.4f, worst %.4f; the fold guard acted "
      "in %d frames; %d flipped (triangle, frame) pairs; over the %d frames that ask no crossing: mean %.4f, "
      "worst %.4f. Worst frames:\n",
      model.name.c_str(), kept.frames, kept.mean, kept.worst, kept.guarded, kept.flipped, kept.possible,
      kept.possible_mean, kept.possible_worst);
  for (std::size_t i = 0; i < std::min(kWorstFrames, frames.size()); ++i) {
    const Frame& f = frames[i];
    std::printf(
        "  %-28s kept %.3f; least kept: FDP %s, %.3f; guard: %d rounds, %u regions, smallest scale %.3f; "
        "%s\n",
        f.where.c_str(), f.share, f.motion.worst_fdp.valid() ? f.motion.worst_fdp.text().c_str() : "-",
        f.motion.worst_fdp_share, f.guard.rounds, f.guard.limited_regions, f.guard.smallest_scale,
        f.crosses ? f.crosses : "asks no crossing");
  }
  std::printf("%s: the worst frames that ask no crossing:\n", model.name.c_str());
  std::size_t listed = 0;
  for (const Frame& f : frames) {
    if (listed == kWorstFrames) break;
    if (f.crosses) continue;
    ++listed;
    std::printf(
        "  %-28s kept %.3f; least kept: FDP %s, %.3f; guard: %d rounds, %u regions, smallest scale %.3f\n",
        f.where.c_str(), f.share, f.motion.worst_fdp.valid() ? f.motion.worst_fdp.text().c_str() : "-",
        f.motion.worst_fdp_share, f.guard.rounds, f.guard.limited_regions, f.guard.smallest_scale);
  }
  return kept;
}

// The ICT FaceKit's neutral head rigged from its 68 landmarks (tests/face/ict_realism.h), or nullopt
// when the shared data lacks it.
std::optional<FaceModel> ictHead() {
  const auto root = mien::test::sharedData("ict-facekit");
  if (!root || !std::filesystem::exists(*root / "generic_neutral_mesh.obj")) return std::nullopt;
  FaceModel head = test::rigged(loadFaceModel((*root / "generic_neutral_mesh.obj").string(), {}, nullptr),
                                readLandmarks(*root / "vertex_indices.json"));
  head.name = "ict-neutral";
  return head;
}

// What the rig keeps today, as a floor: a change that throws more motion away fails here. Measured
// (FaceDeformer::lastMotionKept, mean / worst frame): proceduralFace({}) 0.963 / 0.589, ICT neutral
// 0.961 / 0.543, the shipped procedural head 0.951 / 0.610, default 0.949 / 0.544, Song 0.910 / 0.477;
// over the frames whose request crosses nothing (crossing(): 985, 965, 1024, 965 and 970 of the 1,145)
// 0.995 / 0.869, 0.996 / 0.756, 0.974 / 0.626, 0.982 / 0.712, 0.943 / 0.676. Each floor lies about
// 0.01 below. The worst frames ask for the impossible (TheWorstSharedFramesAskTheImpossible):
// interpolation_emot.fap squeezes the inner brows past each other, and xface fear.fap drops the lower
// lip with the jaw and again by its own FAPs (open_jaw 688 and raise_b_midlip -862, authored for a jaw
// that does not carry the lip) below Song's chin.
TEST(RealFaces, MotionKeptOverTheSharedFapFiles) {
  MIEN_REQUIRE_SHARED_DATA(root, "");
  MIEN_REQUIRE_SHARED_DATA(song, "crystal-ttvs/Song/song.fdp");
  MIEN_REQUIRE_SHARED_DATA(ict, "ict-facekit/generic_neutral_mesh.obj");
  const struct {
    FaceModel model;
    double mean;
    float worst;
    double possible_mean;
    float possible_worst;
  } heads[] = {{proceduralFace({}), 0.953, 0.579f, 0.985, 0.859f},
               {*ictHead(), 0.951, 0.533f, 0.986, 0.746f},
               {loadFaceModel("procedural"), 0.941, 0.60f, 0.964, 0.616f},
               {loadFaceModel("default"), 0.939, 0.534f, 0.972, 0.702f},
               {loadFaceModel(song.string()), 0.900, 0.467f, 0.933, 0.666f}};
  for (const auto& head : heads) {
    const FapFilesMotion kept = motionKept(head.model, root);
    EXPECT_EQ(kept.flipped, 0) << head.model.name;
    EXPECT_GE(kept.mean, head.mean) << head.model.name;
    EXPECT_GE(kept.worst, head.worst) << head.model.name;
    EXPECT_GE(kept.possible_mean, head.possible_mean) << head.model.name;
    EXPECT_GE(kept.possible_worst, head.possible_worst) << head.model.name;
  }
}

// The goal: no flipped triangle, mean motion kept >= 0.97 and worst frame >= 0.85 on every head.
// Not met (MotionKeptOverTheSharedFapFiles prints where each head stands, docs/performance.md
// "Motion kept" why): run it with --gtest_also_run_disabled_tests.
TEST(RealFaces, DISABLED_MotionKeptGoal) {
  MIEN_REQUIRE_SHARED_DATA(root, "");
  MIEN_REQUIRE_SHARED_DATA(song, "crystal-ttvs/Song/song.fdp");
  MIEN_REQUIRE_SHARED_DATA(ict, "ict-facekit/generic_neutral_mesh.obj");
  for (const FaceModel& model : {proceduralFace({}), *ictHead(), loadFaceModel("procedural"),
                                 loadFaceModel("default"), loadFaceModel(song.string())}) {
    const FapFilesMotion kept = motionKept(model, root);
    EXPECT_EQ(kept.flipped, 0) << model.name;
    EXPECT_GE(kept.mean, 0.97) << model.name;
    EXPECT_GE(kept.worst, 0.85f) << model.name;
  }
}

// A rounded, smiling "o" of mien's speech (joy at full intensity): the lips pushed forward (FAPs 16,
// 17 move 2.3 and 2.2 along z) while the corners rise. The lip corners anchor the z pass
// (influence_builder.h), so the two lips' z regions meet at 0 across each corner's crease and the
// ICT head's sub-millimetre triangles there stay unfolded with the guard off, and the guard has
// nothing to do.
TEST(RealFaces, LipsPushedForwardFoldNothingRoundTheCorners) {
  MIEN_REQUIRE_SHARED_DATA(ict, "ict-facekit/generic_neutral_mesh.obj");
  const FaceModel head = *ictHead();
  FaceDeformer deformer(head, offline::buildInfluence(head));
  const FapValues rounded =
      faps({{3, 105},  {4, -135},  {5, -111},  {6, -48},  {7, -48},  {8, -147},  {9, -147},  {10, -64},
            {11, -64}, {12, 329},  {13, 329},  {16, 178}, {17, 176}, {51, -129}, {52, -104}, {53, -48},
            {54, -48}, {55, -144}, {56, -144}, {57, -60}, {58, -60}, {59, 329},  {60, 329}});
  deformer.apply(rounded);
  EXPECT_EQ(deformer.lastFoldGuard().rounds, 0);
  EXPECT_NEAR(deformer.lastMotionKept().share, 1.0f, 1e-5f);
  deformer.setFoldGuard(false);
  deformer.apply(rounded);
  EXPECT_EQ(test::flippedTriangles(head, deformer, rounded), 0);
}

// Anger's brows as mien's speech sets them at full intensity (emotion/): lowered (FAPs 31-36),
// squeezed towards each other by 120 ES each (37, 38, a third of the inner brows' gap on `default`
// and the ICT head) and the lids opened (19-22). The inner brows share the x pass along a ramp
// (influence_builder.h), so the skin between them compresses evenly: nothing turns over with the
// guard off and the guard has nothing to do. (With sin² shares the skin between them turned over
// at 2 / pi of the gap: the guard held every frame of anger's speech to 0.90 of the squeeze.)
TEST(RealFaces, AngersSqueezedBrowsFoldNothing) {
  MIEN_REQUIRE_SHARED_DATA(song, "crystal-ttvs/Song/song.fdp");
  MIEN_REQUIRE_SHARED_DATA(ict, "ict-facekit/generic_neutral_mesh.obj");
  const FapValues brows = faps({{19, -150},
                                {20, -150},
                                {21, 150},
                                {22, 150},
                                {31, -200},
                                {32, -200},
                                {33, -150},
                                {34, -150},
                                {35, -60},
                                {36, -60},
                                {37, 120},
                                {38, 120}});
  for (const FaceModel& head :
       {loadFaceModel("default"), loadFaceModel("procedural"), *ictHead(), loadFaceModel(song.string())}) {
    FaceDeformer deformer(head, offline::buildInfluence(head));
    deformer.apply(brows);
    EXPECT_EQ(deformer.lastFoldGuard().rounds, 0) << head.name;
    // The inner brows get all of their squeeze.
    const float squeeze = 120 * deformer.fapu().es;
    EXPECT_NEAR(deformer.featurePoint({4, 1}).x, head.fdpPosition({4, 1})->x - squeeze, 1e-3f * squeeze)
        << head.name;
    EXPECT_NEAR(deformer.featurePoint({4, 2}).x, head.fdpPosition({4, 2})->x + squeeze, 1e-3f * squeeze)
        << head.name;
    deformer.setFoldGuard(false);
    deformer.apply(brows);
    EXPECT_EQ(test::flippedTriangles(head, deformer, brows), 0) << head.name;
  }
}

// The worst frames of MotionKeptOverTheSharedFapFiles ask for motion no surface can give: the FDPs
// they move cross. interpolation_emot.fap frame 31 (the worst on every head but Song) squeezes the
// inner brows 4.1 and 4.2 toward each other by 408 ES each (FAPs 37, 38), so far that they swap sides;
// xface fear.fap frame 31 (Song's worst) drops the lower lip with the jaw (open_jaw 688) and again by
// its own FAPs (raise_b_midlip_o -862), below Song's chin (2.1): the skin between must turn over or
// stay behind.
FapValues sharedFrame(const std::filesystem::path& file, std::size_t index) {
  return expandHighLevel(readFapFile(file).frames.at(index), HighLevelTables{});
}

TEST(RealFaces, TheWorstSharedFramesAskTheImpossible) {
  MIEN_REQUIRE_SHARED_DATA(emot, "crystal-ttvs/Expression/interpolation_emot.fap");
  MIEN_REQUIRE_SHARED_DATA(fear, "xface/Faps/fear.fap");
  MIEN_REQUIRE_SHARED_DATA(song_path, "crystal-ttvs/Song/song.fdp");
  for (const FaceModel& model : {loadFaceModel("default"), loadFaceModel("procedural")}) {
    ASSERT_GT(model.fdpPosition({4, 1})->x, model.fdpPosition({4, 2})->x) << model.name;  // left is +x
    FaceDeformer asked(model, offline::buildInfluence(model));
    asked.setFoldGuard(false);
    poseRequest(asked, sharedFrame(emot, 31));
    EXPECT_LT(asked.featurePoint({4, 1}).x, asked.featurePoint({4, 2}).x) << model.name;
    EXPECT_STREQ(crossing(model, asked), "inner brows swap sides") << model.name;
  }
  const FaceModel song = loadFaceModel(song_path.string());
  ASSERT_GT(song.fdpPosition({8, 2})->y, song.fdpPosition({2, 1})->y);
  FaceDeformer asked(song, offline::buildInfluence(song));
  asked.setFoldGuard(false);
  poseRequest(asked, sharedFrame(fear, 31));
  EXPECT_LT(asked.featurePoint({8, 2}).y, asked.featurePoint({2, 1}).y);
  EXPECT_NE(crossing(song, asked), nullptr);
}

// The jaw's field does not rise upward along the skin faster than 0.9 / (1500 MNS) per model unit
// (face/offline/influence_builder.h): on every skin triangle the in-plane gradient of the jaw's y
// weights, dotted with +y, is at most that. So open_jaw up to 1500 MNS alone folds nothing and needs no
// guard. (Without the limit the field rises towards the lips' line on the lower lip's inner side
// beside each inner corner: the default head keeps 0.35 of open_jaw 1500, the ICT head 0.67 of its
// jawOpen's 1391.)
void checkJawRise(const FaceModel& model) {
  const InfluenceTable table = offline::buildInfluence(model);
  const float limit = 0.9f / (1500 * modelFapu(model).mns);
  float steepest = 0;
  for (const InfluenceRegion& region : table.regions()) {
    if (region.fdp != FdpId{2, 1} || region.axis != 1) continue;
    const SubMesh& mesh = model.meshes[region.mesh];
    std::vector<float> w(mesh.positions.size(), 0.0f);
    for (const InfluenceEntry& e : table.entries(region)) w[e.vertex] = e.weight;
    for (const glm::uvec3& t : mesh.triangles) {
      const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
      const glm::vec3 n = glm::cross(b - a, c - a);
      if (!(glm::dot(n, n) > 0)) continue;
      // grad w = n x (w_a (c - b) + w_b (a - c) + w_c (b - a)) / |n|^2
      const glm::vec3 gradient =
          glm::cross(n, w[t.x] * (c - b) + w[t.y] * (a - c) + w[t.z] * (b - a)) / glm::dot(n, n);
      steepest = std::max(steepest, gradient.y);
    }
  }
  std::printf("%s: the jaw's field rises upward at most %.4g per model unit (limit %.4g)\n",
              model.name.c_str(), steepest, limit);
  EXPECT_GT(steepest, 0) << model.name;  // it does rise somewhere (towards the chin from the neck)
  EXPECT_LE(steepest, limit * 1.002f) << model.name;
  FaceDeformer deformer(model, table);
  for (const float open : {700.0f, 1500.0f}) {
    const FapValues values = faps({{3, open}});
    deformer.setFoldGuard(true);
    deformer.apply(values);
    EXPECT_EQ(deformer.lastFoldGuard().rounds, 0) << model.name << " " << open;
    EXPECT_NEAR(deformer.lastMotionKept().share, 1.0f, 1e-5f) << model.name << " " << open;
    deformer.setFoldGuard(false);
    deformer.apply(values);
    EXPECT_EQ(test::flippedTriangles(model, deformer, values), 0) << model.name << " " << open;
  }
}

TEST(RealFaces, TheJawsFieldRisesNoFasterThanAWideOpenJawCanTake) {
  checkJawRise(loadFaceModel("default"));
  checkJawRise(loadFaceModel("procedural"));
  MIEN_REQUIRE_SHARED_DATA(song, "crystal-ttvs/Song/song.fdp");
  MIEN_REQUIRE_SHARED_DATA(ict, "ict-facekit/generic_neutral_mesh.obj");
  checkJawRise(loadFaceModel(song.string()));
  checkJawRise(*ictHead());
}

TEST(RealFaces, DefaultHeadMouth) {
  checkMouth(loadFaceModel("default"));
}

// open_jaw parts the lips: the lower lip goes down with the chin, the upper lip stays, and no opening
// up to 1500 MNS needs the fold guard (TheJawsFieldRisesNoFasterThanAWideOpenJawCanTake).
TEST(RealFaces, DefaultHeadLipsPartWhenTheJawOpens) {
  const FaceModel model = loadFaceModel("default");
  FaceDeformer deformer(model, offline::buildInfluence(model));
  for (const float open : {150.0f, 400.0f, 550.0f, 1500.0f}) {
    deformer.apply(faps({{3, open}}));
    const float drop = open * deformer.fapu().mns;
    EXPECT_NEAR(deformer.featurePoint({2, 1}).y, model.fdpPosition({2, 1})->y - drop, 1e-3f) << open;
    EXPECT_NEAR(deformer.featurePoint({2, 3}).y, model.fdpPosition({2, 3})->y - drop, 1e-3f) << open;
    EXPECT_EQ(deformer.featurePoint({2, 2}), *model.fdpPosition({2, 2})) << open;
    EXPECT_EQ(deformer.lastFoldGuard().rounds, 0) << open;
  }
}

TEST(RealFaces, ProceduralHeadLipsPartWhenTheJawOpens) {
  const FaceModel model = loadFaceModel("procedural");
  FaceDeformer deformer(model, offline::buildInfluence(model));
  for (const float open : {150.0f, 400.0f, 550.0f}) {
    deformer.apply(faps({{3, open}}));
    const float drop = open * deformer.fapu().mns;
    EXPECT_NEAR(deformer.featurePoint({2, 1}).y, model.fdpPosition({2, 1})->y - drop, 1e-3f) << open;
    EXPECT_NEAR(deformer.featurePoint({2, 3}).y, model.fdpPosition({2, 3})->y - drop, 1e-3f) << open;
    EXPECT_EQ(deformer.featurePoint({2, 2}), *model.fdpPosition({2, 2})) << open;
    EXPECT_EQ(deformer.lastFoldGuard().rounds, 0) << open;
  }
}

// A full smile (FAPs 12, 13, 59, 60 at 330 MNS) needs little of the fold guard: the lip-corner
// regions carry the skin round the corners along (influence_builder.h, kNearestFellow). With the
// paper's balanced distance (--weights paper) the guard keeps 0.45 of it on the default head and
// 0.24 on Song.
TEST(RealFaces, ASmileKeepsMostOfItsMotion) {
  const FapValues smile = faps({{12, 330}, {13, 330}, {59, 330}, {60, 330}});
  const FaceModel head = loadFaceModel("default");
  FaceDeformer deformer(head, offline::buildInfluence(head));
  deformer.apply(smile);
  EXPECT_GE(deformer.lastFoldGuard().smallest_scale, 0.7f);
  EXPECT_GT(deformer.featurePoint({2, 4}).y - head.fdpPosition({2, 4})->y, 0.7f * 330 * deformer.fapu().mns);
  EXPECT_EQ(test::flippedTriangles(head, deformer, smile), 0);

  MIEN_REQUIRE_SHARED_DATA(song, "crystal-ttvs/Song/song.fdp");
  const FaceModel song_model = loadFaceModel(song.string());
  FaceDeformer on_song(song_model, offline::buildInfluence(song_model));
  on_song.apply(smile);
  EXPECT_EQ(on_song.lastFoldGuard().rounds, 0);
  EXPECT_NEAR(on_song.featurePoint({2, 4}).y - song_model.fdpPosition({2, 4})->y, 330 * on_song.fapu().mns,
              1e-4f);
}

// Song's outer eye corners each have a sliver (rest height 3 % of its longest edge) that the brows
// and lids turn over at once. Guarded as any other triangle it held anger's brows to 0.14 of their
// motion; with a sliver's allowance (FaceDeformer::kSliverAspect) they keep over half of it, and
// nothing turns over beyond what foldLimit allows.
TEST(RealFaces, SongsAngerIsNotHeldBackByItsSlivers) {
  MIEN_REQUIRE_SHARED_DATA(path, "crystal-ttvs/Song/song.fdp");
  const FaceModel song = loadFaceModel(path.string());
  FaceDeformer deformer(song, offline::buildInfluence(song));
  const FapValues anger =
      faps({{6, -80},  {7, -80},   {12, -80},  {13, -80},  {19, -150}, {20, -150}, {21, 150},
            {22, 150}, {31, -200}, {32, -200}, {33, -150}, {34, -150}, {35, -60},  {36, -60},
            {37, 120}, {38, 120},  {53, -80},  {54, -80},  {59, -80},  {60, -80}});
  deformer.apply(anger);
  EXPECT_GE(deformer.lastFoldGuard().smallest_scale, 0.5f);  // was 0.14
  // The middle of the left brow (4.3, FAP 33 at -150 ENS) comes down by over half of what it asks.
  const float asked = 150 * deformer.fapu().ens;
  EXPECT_GT(song.fdpPosition({4, 3})->y - deformer.featurePoint({4, 3}).y, 0.5f * asked);
  EXPECT_EQ(test::flippedTriangles(song, deformer, anger), 0);
}

TEST(RealFaces, SongMouth) {
  MIEN_REQUIRE_SHARED_DATA(song, "crystal-ttvs/Song/song.fdp");
  checkMouth(loadFaceModel(song.string()));
}

TEST(RealFaces, FapFilesPlayWithoutNaN) {
  MIEN_REQUIRE_SHARED_DATA(root, "");
  MIEN_REQUIRE_SHARED_DATA(song, "crystal-ttvs/Song/song.fdp");
  bool finite = false;
  playAll(loadFaceModel("default"), root, &finite);
  EXPECT_TRUE(finite);
  playAll(loadFaceModel(song.string()), root, &finite);
  EXPECT_TRUE(finite);
}

// No flipped triangle, on either head, over every frame of every shared .fap file.
TEST(RealFaces, FapFilesPlayWithoutFlippedTriangles) {
  MIEN_REQUIRE_SHARED_DATA(root, "");
  MIEN_REQUIRE_SHARED_DATA(song, "crystal-ttvs/Song/song.fdp");
  bool finite = false;
  EXPECT_EQ(playAll(loadFaceModel("default"), root, &finite), 0);
  EXPECT_EQ(playAll(loadFaceModel(song.string()), root, &finite), 0);
}

}  // namespace
}  // namespace mien::face
