// The offline influence builder: which vertices follow which feature point, with what weight.
//
// Algorithm: Garchery, Egges and Magnenat-Thalmann 2005 §2.2, as issue 3 §3 states it.
//   * Metric: the shortest path along mesh edges (geodesic.h), limited to a radius.
//   * Three passes, one per displacement axis; a pass uses only the FDPs that some FAP moves
//     along its axis (the paper's Figure 3), e.g. 2.4 is in the x pass (FAP 6) and the y pass
//     (FAP 12) but not the z pass.
//   * Influencing FDPs of a vertex P: from the candidates, take the closest F; drop every
//     candidate G beyond the plane through F perpendicular to P->F, i.e. (G - F)·(F - P) > 0;
//     take the next closest of those left; repeat until none remain.
//   * Balanced distance d = Σ dᵢ·cos θᵢ / Σ cos θᵢ; weight Wᵢ = sin(π/2 · (1 - dᵢ/d)), clamped to
//     [0, 1].
//
// The choices the paper leaves open, and what each is meant to give (tests/face/influence_test.cpp
// checks every one):
//   * Positions are seen from P in one metric: each candidate at its Euclidean direction from P but
//     at its path length (a geodesic polar map about P). The plane test reads "drop G when
//     d_G cos θ_GF > d_F"; with raw Euclidean positions it would disagree with the path lengths by
//     the detour factor of the mesh and cut regions where the distances say nothing.
//   * What θᵢ is measured against, and which dᵢ the balance uses: as in the method's origin
//     (Kshirsagar, Garchery and Magnenat-Thalmann 2001, "Feature point based mesh deformation
//     applied to MPEG-4 facial animation"), the weight of F_k at P balances F_k's fellows in the
//     set: d = Σ d_ki cos θ_ki / Σ cos θ_ki, with d_ki the path length from F_k to fellow F_i and
//     θ_ki the angle at F_k between P and F_i, over the fellows on P's side (cos θ_ki > 0); then
//     W_k = sin(π/2 · (1 - d_kP/d)). So d is how far F_k's region reaches in P's direction: the
//     weight is 1 at F_k, falls with distance and reaches 0 at the fellows (on the segment between
//     two FDPs the two weights are sin and cos of the same angle). Measuring θ at P against the
//     closest FDP instead (the other reading) makes the weight small right next to an FDP whose
//     fellows lie sideways, and we measured fields that rise away from their FDP.
//   * A vertex on an FDP's own vertex belongs to that FDP alone: weight 1 there, 0 for the others.
//     So a FAP moves its FDP exactly.
//   * A single candidate, or no fellow on P's side (P beyond the feature points' hull, under the
//     chin say): the balance has nothing to weigh, so d is F_k's reach, the path length to the
//     nearest other FDP of the pass. The region fades out beyond the hull instead of stopping
//     (a hull FDP moving alone would crease the skin).
//   * Overlapping regions add their displacements at run time (each FAP moves its FDP
//     independently, as MPEG-4 defines). So that regions of FDPs moving together never push a
//     vertex past them, the weights of a vertex in one pass are divided by their sum when it
//     exceeds 1 (FDP vertices excepted): the motion is then a convex combination of the FDPs'.
//   * Skin: sub-meshes with role kSkin get the regions of the FDPs placed on them, except the
//     tongue's group 6; the tongue mesh gets the regions of group 6 only. Regions never cross
//     sub-meshes (paths run along one mesh's edges). Every other part is rigid, except where it
//     lies on the skin (attach_es): eyelashes and the like then follow the skin under them.
//   * Radius limit: FDPs farther than `radius_es` eye separations (ES0) along the mesh do not
//     count as candidates; it bounds cost and keeps ears from reaching round the back of the head.
//     It is measured in FAPU, so it scales with the face, not with the mesh density.
// Then `smoothing_passes` umbrella passes (see InfluenceOptions). Weights under kMinWeight are dropped.
//
// Rigid parts (RigidParts in face/influence_table.h): eye centres are their meshes' bounding-box
// centres; the jaw pivot is the midpoint of 10.9 and 10.10 (where the ears meet the face, near the
// jaw joint) when both exist, else 2.1 + (0, 1, -1.2) * ES0; the neck pivot is 7.1, else the bottom
// centre of the skin's bounding box. A missing eye, lower teeth or tongue mesh (or FDP 2.1) adds one
// warning to InfluenceTable::warnings() and its FAPs do nothing.
//
// Overrides (influence_overrides.h) are applied last: reach scales Rᵢ and the dᵢ/d ratio of their
// FDP, then excluded vertices are removed and set weights replace the automatic ones.
#pragma once

#include "face/build/influence_overrides.h"
#include "face/face_model.h"
#include "face/influence_table.h"

namespace mien::face::build {

struct InfluenceOptions {
  static constexpr float kMinWeight = 1e-3f;
  float radius_es = 1.0f;           // candidate search radius, in ES0 (= 1024 ES) along edges
  // Umbrella passes over each region after the build: not in the paper. Its set selection is
  // discrete, so weights jump between some neighbouring vertices (Influence.MostlyContinuous...)
  // and large FAPs fold the skin there. 4 passes (inside each region, which never grows) cut the
  // flipped (triangle, frame) pairs of the shared .fap files from 185,055 to 63,686 on the default
  // head and from 35,428 to 26,329 on Song. 0 = the paper's weights.
  int smoothing_passes = 4;
  // Parts on the skin (face/build/skin_attachment.h): a connected piece of an `other` mesh lying
  // wholly within this many ES0 of the skin follows the skin under it. 0 = every `other` part rigid.
  float attach_es = 0.2f;
  InfluenceOverrides overrides;     // designer edits, applied after the automatic build
};

// Builds the influence table of `model`. Throws InputError when FAPU cannot be measured
// (computeFapu), or an override names an FDP the model lacks, an axis, mesh or vertex out of range.
InfluenceTable buildInfluence(const FaceModel& model, const InfluenceOptions& options = {});

// Statistics for `mien face influence` and the benchmarks.
struct InfluenceStats {
  std::size_t regions = 0, entries = 0;
  std::size_t influenced_vertices = 0;   // vertices in at least one region
  double influences_per_vertex = 0;      // mean (FDP, axis) regions per influenced vertex
  std::size_t max_influences = 0;        // most regions on one vertex
  double vertices_per_region = 0;        // mean entries per region
  std::size_t max_region = 0;            // largest region
};
InfluenceStats influenceStats(const InfluenceTable& table);

}  // namespace mien::face::build
