// The offline influence builder: which vertices follow which feature point, with what weight.
//
// Algorithm: Garchery, Egges and Magnenat-Thalmann 2005 §2.2.
//   * Metric: the shortest path along mesh edges (geodesic.h), limited to a radius.
//   * Three passes, one per displacement axis; a pass uses only the FDPs that some FAP moves
//     along its axis (the paper's Figure 3), e.g. 2.4 is in the x pass (FAP 6) and the y pass
//     (FAP 12) but not the z pass. Added (not in the paper): anchors, FDPs that no FAP moves
//     along the axis but that bound its regions as fellows that stay still (their share of a
//     vertex's weight moves nothing, their own vertex stays put): in the y pass the eye corners
//     3.7, 3.8, 3.11, 3.12 and the hairline 11.1-11.3, in the x pass the eye corners and the
//     middle and outer brows 4.3-4.6, in the z pass the inner and outer lip corners 2.4, 2.5, 8.3,
//     8.4. Without them a closing lid dragged the eye's corners down (folding the lower lid there),
//     raised brows dragged the whole forehead up to the scalp in ripples, squeezed brows (FAPs 37,
//     38 move 4.1, 4.2 along x, the only x FDPs up there) dragged the outer eye corners along, and
//     the lips pushed forward (FAPs 16, 17 move 2.3, 2.2 along z, the only z FDPs of the mouth)
//     reached round the corners into the mouth, each lip's region from its own side, so the two
//     met unequal across the corner's crease: on the ICT head its sub-millimetre triangles folded in
//     most frames of speech and the fold guard held the whole mouth back.
//   * Influencing FDPs of a vertex P: from the candidates, take the closest F; drop every
//     candidate G beyond the plane through F perpendicular to P->F, i.e. (G - F)·(F - P) > 0;
//     take the next closest of those left; repeat until none remain.
//   * Balanced distance d = Σ dᵢ·cos θᵢ / Σ cos θᵢ; weight Wᵢ = sin(π/2 · (1 - dᵢ/d)), clamped to
//     [0, 1]. This is InfluenceOptions::Weights::kPaper. The default, kNearestFellow, keeps the
//     sine but bounds each reach by the nearest fellow instead of the cosine-weighted mean and
//     shares a vertex by W² (below): with the mean, the weights of FDPs that move together do not
//     sum to 1 near each of them, so a vertex next to one FDP followed it only partly and large
//     FAPs folded the skin there.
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
//   * The reach d (kNearestFellow, the default): over the same fellows, d = min d_ki / cos θ_ki,
//     where P's direction from F_k meets the plane through fellow F_i normal to F_k -> F_i. So W_k
//     is exactly 0 at every fellow (the mean reached past them: next to the default head's mouth
//     corner 2.4, the region of 2.6, 14.5 mm away, still had W = 0.83 and took half the vertex),
//     falls with distance, and on the segment between two FDPs the shares are sin² and cos² of one
//     angle, which sum to 1 (the paper's divided sin and cos do not: 0.5 each at the midpoint,
//     but 0.71 / 0.29 at a quarter against sin² 0.85 / 0.15). With no fellow on P's side the
//     outward reach below applies, and d changes continuously as a fellow turns sideways (d_ki /
//     cos θ grows without bound).
//   * Shares (kNearestFellow): a vertex's total share is min(1, Σ W_k), split in proportion to W_k²
//     (kPaper: each W_k divided by Σ W_k when that passes 1). The nearest FDP, whose W is near 1,
//     keeps its vertex; the total, and so the motion when all move together, is unchanged.
//   * The brows in the x pass (kNearestFellow): where every influencing FDP of a vertex is a brow
//     (4.1, 4.2 moved by FAPs 37, 38; 4.3-4.6 anchors), the same total is split in proportion to
//     R(1 - d_k / reach_k) instead, R a ramp of slope 1 / 0.95 with ends rounded over 0.05 (C1, R(h) +
//     R(1 - h) = 1): between the inner brows the shares are then nearly linear along the segment, so
//     a squeeze (FAPs 37, 38 move them towards each other) compresses the skin between them evenly,
//     to 1 - c / 0.95 of its width when they close c of their gap: over the fold guard's limit (0.05)
//     up to c = 0.9. sin² shares rise up to pi / 2 times as steeply (the limit at c = 0.6): on
//     `default` mien's anger (120 ES each, a third of the gap) folded the skin between the brows in
//     every frame. The rest keeps sin²: the ramp's
//     longer tails, applied to every x FDP, let the far mouth corner's share reach into the near
//     corner's crease (the corners' squeeze in anger, the ICT kit's jawLeft and mouthLeft then needed
//     the guard) and tipped the ICT kit's mouthClose, which asks the lips to cross, into a frame the
//     guard stops (motion kept 0.67 to 0.36); docs/performance.md ("Motion kept") has the figures.
//   * FDPs on one vertex that play the same part in every pass (Song's 2.4 and 8.3, 2.5 and 8.4)
//     are one point: the lowest id gets the regions, and an override of another edits them too.
//     The deformer moves that point by the mean of the non-zero FAPs on it (face/deformer.h). Two
//     regions on one vertex would each have taken half of every vertex round it (a cusp) and moved
//     it twice as far when both FAPs act, as an expression sets them.
//   * A vertex on an FDP's own vertex belongs to that FDP alone: weight 1 there, 0 for the others.
//     So a FAP moves its FDP exactly.
//   * A single candidate, or no fellow on P's side (P beyond the feature points' hull, under the
//     chin say): the balance has nothing to weigh, so d is the outward reach R_out, the search
//     radius (or the path to the nearest other FDP of the pass when that is longer). The region
//     fades out beyond the hull instead of stopping, and slowly: with the nearest FDP's distance
//     (our first choice) a brow raised by 600 ENS or a jaw opened by 700 MNS folded the skin above
//     the brow and under the chin. Fellows only partly on P's side (Σ cos θ_ki < 1, P near the
//     edge of the hull) hand the rest of the balance to R_out: d = Σ d_ki cos θ_ki + R_out (1 - Σ
//     cos θ_ki), so d does not jump where the last fellow turns sideways.
//   * The jaw (not in the paper: MPEG-4 leaves opening the lips to the lip FAPs, but a lower lip
//     that stays while the chin drops stretches the skin between them until it folds, and the lips
//     would not part): 2.1's regions (moved by open_jaw 3, thrust_jaw 14, shift_jaw 15 only) are
//     replaced by the jaw's field, the share of the jaw FDPs (2.1, 2.3, 2.8, 2.9, 2.10, 8.2, 8.7,
//     8.8) in P's y-pass weights, faded beyond the hull: w = S_jaw / S_all * min(1, 1.5 S_all).
//     It is 1 on the lower lip and the chin, 0 on the upper lip and at the lip corners, so the
//     lips part when the jaw opens and the lip FAPs move the lower lip relative to the jaw. (Adding
//     the jaw's motion to each lower-lip FDP instead folded the skin at each one: the paper's
//     weights of FDPs moving together sum to less than 1 between them, 0.76 under 8.2.)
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
// Then the umbrella smoothing (smoothing_es, see InfluenceOptions); with kNearestFellow it fades
// out towards the FDPs of the pass (smoothstep of the path to the nearest, over the smoothing
// length), where the built weights are smooth already and the pinned FDP vertex turned smoothing
// into a cusp, and each region is smoothed over the whole support of its pass on its side of the
// mouth (the jaw's field positive for the FDPs the jaw carries, 0 for the others), not only where
// its own weight is positive: weight flows across the seams between neighbouring regions and each
// vertex keeps the sum of the pass, so between FDPs that move together (the inner and outer lip
// corners 2.4 and 8.3, a few mm apart on the default head) the skin follows them whole instead of
// lagging behind both and folding (FaceDeformer::lastMotionKept measures what the fold guard then
// still takes back). Then (kNearestFellow) the jaw's field is cut to partition unity with the regions
// of the FDPs it does not carry: w_jaw <= 1 - their y weights' sum at every vertex (the jaw stands for
// the carried FDPs' share; smoothed four times as far as the lip regions it passed 1 with the corners
// beside them, and where corner and jaw drop together, the ICT head's inner mouth corners folded).
// Then (kNearestFellow) the jaw's field is kept from rising upward along the skin faster than 0.9 /
// (1500 MNS) per model unit: FAP 3 moves the skin straight down by J w, which leaves a triangle whose
// field rises upward by s (its in-plane gradient along +y) 1 - J s of its area, so a field rising
// towards the lips' line turned the lower lip's inner side over beside each inner corner (2.4, 2.5:
// the corner's share, 1 - the jaw's there, reaches farther down into the mouth than along the lip
// line). Where a triangle rises faster, its upper corners' jaw weights are lowered, sweep after sweep;
// open_jaw up to 1500 MNS alone then folds nothing (the ICT kit's jawOpen asks 1391).
// Weights under kMinWeight are dropped.
//
// kNearestFellow against kPaper, on the default head and Song: the six Ekman expressions at full
// weight leave the fold guard less to do (a larger smallest region scale), and fewer frames of the
// shared .fap files turn a triangle over with the guard off; where a frame asks more than any face
// can follow, the sharper regions turn more triangles at once. The figures are in
// docs/performance.md ("Influence weights"), with how to reproduce them.
//
// Rigid parts (RigidParts in face/influence_table.h): eye centres are their meshes' pivots
// (SubMesh::pivot) where the source gives them, else their bounding-box centres; the jaw pivot is the
// midpoint of 10.9 and 10.10 (where the ears meet the face, near the jaw joint) when both exist, else 2.1 +
// (0, 1, -1.2) * ES0; the neck pivot is 7.1, else the bottom centre of the skin's bounding box. A missing
// eye, lower teeth or tongue mesh (or FDP 2.1) adds one warning to InfluenceTable::warnings() and its FAPs do
// nothing.
//
// Overrides (influence_overrides.h) are applied last: reach scales Rᵢ and the dᵢ/d ratio of their
// FDP, then excluded vertices are removed and set weights replace the automatic ones.
#pragma once

#include <optional>

#include <glm/vec3.hpp>

#include "face/face_model.h"
#include "face/influence_table.h"
#include "face/offline/influence_overrides.h"

namespace mien::face::offline {

struct InfluenceOptions {
  static constexpr float kMinWeight = 1e-3f;
  // How far a region reaches and how overlapping weights share a vertex (see the header).
  //   kPaper: the paper's balanced distance, shares divided by their sum past 1, plain smoothing.
  //   kNearestFellow (default): the nearest fellow's plane bounds the reach, shares split by W²,
  //   smoothing faded near the FDPs. It folds far less (numbers in the header).
  enum class Weights { kPaper, kNearestFellow };
  Weights weights = Weights::kNearestFellow;
  float radius_es = 1.0f;  // candidate search radius, in ES0 (= 1024 ES) along edges
  // Umbrella smoothing of each region after the build: not in the paper. Its set selection is
  // discrete, so weights jump between some neighbouring vertices (Influence.MostlyContinuous...)
  // and large FAPs fold the skin there. The umbrella operator diffuses over about
  // edge * sqrt(passes), so the number of passes follows the mesh: passes = round((L / e)^2) with
  // L = smoothing_es * ES0 and e the mesh's mean edge length, at most kMaxSmoothingPasses (a fixed
  // count made a mesh twice as dense smooth half as far: p95 of the density test 12.5 % against
  // 7.7 %). The default L gives 4 passes on the procedural face at 41 columns, 13 on the default
  // head, 3 on Song. 0 = the paper's weights.
  static constexpr int kMaxSmoothingPasses = 24;  // bounds the build's cost on dense meshes
  float smoothing_es = 0.19f;
  // Parts on the skin (face/offline/skin_attachment.h): a connected piece of an `other` mesh lying
  // wholly within this many ES0 of the skin follows the skin under it. 0 = every `other` part rigid.
  float attach_es = 0.2f;
  InfluenceOverrides overrides;  // designer edits, applied after the automatic build
};

// The FDPs the jaw carries: 2.1 itself, the lower lip (2.3, 2.8, 2.9, 8.2, 8.7, 8.8) and 2.10. Their
// vertices have weight 1 in the jaw's regions, so FAPs 3, 14 and 15 move them as they move 2.1 and
// their own FAPs move them relative to the jaw (see the header).
bool jawCarries(FdpId id);

// The jaw's pivot (RigidParts::jaw_pivot, about which FAP 3 turns the lower teeth and the tongue):
// the midpoint of 10.9 and 10.10 (where the ears meet the face, near the jaw joint) when both exist,
// else 2.1 + (0, 1, -1.2) * es0 (es0: ES0 in model units); nullopt when the model lacks 2.1.
std::optional<glm::vec3> jawPivot(const FaceModel& model, float es0);

// Builds the influence table of `model`. Throws InputError when FAPU cannot be measured
// (computeFapu), or an override names an FDP the model lacks, an axis, mesh or vertex out of range.
InfluenceTable buildInfluence(const FaceModel& model, const InfluenceOptions& options = {});

// Statistics for `mien face influence` and the benchmarks.
struct InfluenceStats {
  std::size_t regions = 0, entries = 0;
  std::size_t influenced_vertices = 0;  // vertices in at least one region
  double influences_per_vertex = 0;     // mean (FDP, axis) regions per influenced vertex
  std::size_t max_influences = 0;       // most regions on one vertex
  double vertices_per_region = 0;       // mean entries per region
  std::size_t max_region = 0;           // largest region
};
InfluenceStats influenceStats(const InfluenceTable& table);

}  // namespace mien::face::offline
