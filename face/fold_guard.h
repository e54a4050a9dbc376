// The deformer's fold guard (face/deformer.h; not in Garchery, Egges and Magnenat-Thalmann 2005).
//
// FAP values are unbounded and regions add up, so a frame can ask for more than the skin can
// give, e.g. both inner brows squeezed by 0.4 ES0 toward each other when they are 0.42 ES0 apart
// (Crystal TTVS interpolation_emot.fap). Such a frame would turn triangles over (inside out).
// After displacing, each moved triangle is checked against its rest normal n0: when
// dot(n, n0) < kFoldLimit * |n0|^2 (n, n0 unnormalized: the posed triangle's area projected on its
// rest plane fell under kFoldLimit of its rest area), the regions that push it there (those whose
// displacement lowers the dot, a derivative exact per axis; when none does, as where the lids are
// pushed off the eyeballs, all of the triangle's regions, halved, and only once it has turned
// over) are scaled down for this frame, just enough by the linearization to reach kFoldTarget,
// and the mesh is displaced again (by the difference); at most kFoldRounds rounds, then the
// regions still at fault are stopped. It guards the skin and the tongue; parts riding on the skin
// follow their own copies of its regions unguarded. Slivers have their own, looser limit
// (kSliverAspect, foldLimit()). FaceDeformer::lastFoldGuard() reports what it did.
//
// Cost: the test rides on the face normals that the vertex normals need anyway, so a frame that
// folds nothing costs one dot product per moved triangle more. A round moves only the regions it
// scaled (by the difference), recomputes only the lid vertices in them, and tests again only the
// triangles with a corner it moved: a triangle's test depends on its corners alone, so the result
// is the same, bit for bit, as testing every moved triangle each round. The vertex normals are
// summed once, from the final faces. influence_bench measures a guarded frame.
//
// The guard's passes are FaceDeformer's (fold_guard.cpp): limitFolds, foldRates, redisplace.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

namespace mien::face {

// What the fold guard did in the last FaceDeformer::apply().
struct FoldGuardReport {
  int rounds = 0;                     // re-displacements; 0 = the frame folded nothing
  std::uint32_t limited_regions = 0;  // (FDP, axis) regions scaled down
  float smallest_scale = 1;           // the most a region's displacement was scaled, in [0, 1]
};

struct FoldGuard {
  static constexpr float kFoldLimit = 0.05f;   // of the rest area, projected; below it: folding
  static constexpr float kFoldTarget = 0.08f;  // what a guard round aims for
  static constexpr int kFoldRounds = 6;
  // A sliver: a triangle whose rest height is under kSliverAspect of its longest edge L (Song has
  // two, at its outer eye corners, 3 %). Any motion across one turns it over: guarding it as any
  // other held whole expressions back (Song's anger brows to 0.14 of their motion). So a sliver
  // may turn over as far as it was thin: it folds once its posed area, projected on its rest
  // plane, is negative by more than that of a kSliverAspect triangle on L.
  static constexpr float kSliverAspect = 0.05f;
  // The fold limit on dot(n, n0) of a triangle with rest corners a, b, c (n, n0 the posed and
  // rest cross products (b - a) x (c - a), unnormalized): kFoldLimit |n0|^2, or for a sliver
  // -kSliverAspect L^2 |n0|; -infinity (never folds) when the rest area is 0. The guard keeps
  // dot(n, n0) above it; a triangle counts as turned over (tests) at dot(n, n0) <= min(0, limit).
  static float foldLimit(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c);
};

}  // namespace mien::face
