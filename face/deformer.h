// The run-time face deformer: a frame of 68 FAP values in, posed positions and normals out.
//
// Feature-point influence deformation after Garchery, Egges and Magnenat-Thalmann 2005 §2.2: a
// low-level FAP k with value v moves its FDP by v * FAPU(k) * sign along its axis (fap_table.h);
// every vertex of that FDP's region for that axis moves by weight * that displacement, and the
// displacements of overlapping regions add up (the builder has already scaled the weights so
// that they sum to at most 1 per vertex and axis: see face/offline/influence_builder.h).
//
// Rigid parts (issue 3 §3):
//   * eyeballs rotate about their centre: yaw (FAP 23 left, 24 right) about y, pitch (25, 26)
//     about x, R = Ry(yaw) * Rx(pitch); thrust (27, 28) moves them along z by v * ES;
//   * the lower teeth and the tongue follow the jaw: FAP 3 turns them about the jaw pivot (about
//     x) by the angle whose arc at FDP 2.1 equals 2.1's drop, FAP 14 (thrust, z) and FAP 15 (shift,
//     x) translate them like 2.1;
//   * tongue FAPs 43-46 move FDPs 6.1 and 6.2 of the tongue mesh through the tongue's own regions,
//     before the jaw motion; tongue_roll (47, an angle) lifts the tongue's sides 6.3 and 6.4 by
//     angle * half the tongue's width (|6.3.x - 6.4.x| / 2);
//   * the head turns about the neck pivot last: R = Ry(yaw 49) * Rx(pitch 48) * Rz(roll 50),
//     low-level motion being in the head's own frame (mpeg4-fba.md §3);
//   * upper teeth and "other" parts move with the head only.
// The jaw carries the lower lip: the builder gives 2.1's regions (moved by FAPs 3, 14, 15) weight
// 1 on the lower lip and chin (face/offline/influence_builder.h), so the lips part as the jaw opens.
//
// The lids slide on the eyeballs (not in the paper): FAPs 19-22 move the lids straight down or up,
// which takes them through the front of a round eyeball, out of sight. A skin vertex in a lid
// region (3.1-3.4, any axis) is kept at least min(rest distance, 1.05 r) from its eye's centre
// (r: the eyeball's radius), pushed out along the radius when a frame takes it closer; so is a
// vertex of a part riding on the lids (eyelashes, face/offline/skin_attachment.h).
//
// FAPU: the model's declared FAPU when its source states them (modelFapu: an Xface .fdp's <fapu>),
// else the FDP measurement (computeFapu). FAP streams made for a face package were authored against
// its stated units: Song's MNS0 is 13.9 there, 8.9 by the standard's formula, and its mouth FAPs
// move 1.57 times as far with the stated one, as its authors saw them move.
//
// Fold guard (not in the paper): FAP values are unbounded and regions add up, so a frame can ask
// for more than the skin can give, e.g. both inner brows squeezed by 0.4 ES0 toward each other
// when they are 0.42 ES0 apart (Crystal TTVS interpolation_emot.fap). Such a frame would turn
// triangles over (inside out). After displacing, each moved triangle is checked against its rest
// normal n0: when dot(n, n0) < kFoldLimit * |n0|^2 (n, n0 unnormalized: the posed triangle's area
// projected on its rest plane fell under kFoldLimit of its rest area), the regions that push it
// there (those whose displacement lowers the dot, a derivative exact per axis; when none does, as
// where the lids are pushed off the eyeballs, all of the triangle's regions, halved, and only
// once it has turned over) are scaled down
// for this frame, just enough by the linearization to reach kFoldTarget, and the mesh is displaced
// again (by the difference); at most kFoldRounds rounds, then the regions still at fault are
// stopped. It guards the skin and the tongue; parts riding on the skin follow their own copies of
// its regions unguarded. Slivers have their own, looser limit (kSliverAspect, foldLimit()).
// lastFoldGuard() reports what it did.
// Cost: the test rides on the face normals that the vertex normals need anyway, so a frame that
// folds nothing costs one dot product per moved triangle more. A round moves only the regions it
// scaled (by the difference), recomputes only the lid vertices in them, and tests again only the
// triangles with a corner it moved: a triangle's test depends on its corners alone, so the result
// is the same, bit for bit, as testing every moved triangle each round. The vertex normals are
// summed once, from the final faces. At 100k vertices (procedural face, every FAP at 150 FAPU,
// influence_bench) a round costs about as much as the frame's first displacement and face pass
// (its regions cover most of the skin); see the benchmark for figures.
//
// FDPs on one vertex (Song's inner and outer lip corners 2.4 and 8.3): the builder gives the
// point one set of regions, under the lowest id, and the FAPs of all of them move it by their mean
// over those that are non-zero. FAPs 12 and 59 at 330 move it 330, as each alone does; their sum
// would have moved it twice as far as either asks.
//
// Pupil dilation (29, 30) changes no geometry (it belongs to the eye texture): it does nothing.
// A part the model lacks makes its FAPs do nothing; the builder warned about it once.
//
// Frame loop contract (style-anchors habits 3-4): the constructor allocates every buffer; apply()
// allocates nothing, throws nothing, and costs in proportion to the influenced vertices (plus a
// pass over every vertex when the head turns). The face and normal kernels use SSE2 where the
// compiler offers it, computing glm's expressions lane by lane in glm's order (the same bits as
// the scalar code beside them).
//
// Two threads (setThreads(2)): every pass over a mesh of kSplitVertices or more runs in kChunks
// chunks, cut at vertices (the touched ones weighed by their entries) or by count of triangles;
// the caller's thread and the worker take chunks from one counter until none is left, so a slow
// core (a busy host) takes fewer. A chunk writes only what it owns: displacement sums each of its
// vertices' regions in the same order whichever thread runs it, it pushes its own lid vertices
// out once they are final, a face pass lists its folds after its first triangle (joined in
// triangle order after), and the guard's scales are a minimum per thread, merged. So the pose is
// the same, bit for bit, as on one thread (tests: TwoThreadsGiveTheSameBits*). The caller waits
// for the worker at the end of each pass (about eight in a guarded frame); the worker spins for
// 0.5 ms after a pass, then sleeps until the next frame wakes it.
// Measured on this project's 2-core VM (influence_bench, the 100k worst frame): about 1.1-1.7 ms on
// two threads against 2.0-2.3 ms on one; memory bandwidth, not arithmetic, bounds it (two threads
// copy memory only 1.5 times as fast as one there).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "face/face_model.h"
#include "face/fap_table.h"
#include "face/influence_table.h"

namespace mien::face {

// One region's share of a frame: positions[e.vertex][axis] += e.weight * amount for each entry.
// A job owns no memory; build it on the stack.
struct DisplaceJob {
  std::span<const InfluenceEntry> entries;  // vertices strictly ascending (InfluenceTable guarantees it)
  int axis = 0;                             // 0 = x, 1 = y, 2 = z
  float amount = 0;                         // the FDP's displacement along axis, model units
  std::span<glm::vec3> positions;           // the sub-mesh, read and written

  // O(1): axis in 0..2 and the last (largest) vertex inside positions.
  bool validate() const;
  // validate(), then the displacement; false (and nothing written) when invalid.
  bool run() const;
};

// What the fold guard did in the last apply() (see above).
struct FoldGuardReport {
  int rounds = 0;                    // re-displacements; 0 = the frame folded nothing
  std::uint32_t limited_regions = 0; // (FDP, axis) regions scaled down
  float smallest_scale = 1;          // the most a region's displacement was scaled, in [0, 1]
};

class FaceDeformer {
 public:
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

  // Allocates everything once. `model` must outlive the deformer (its triangles are read per
  // frame). Throws InputError when `table` was not built from `model` (checkTableMatches).
  FaceDeformer(const FaceModel& model, const InfluenceTable& table);
  ~FaceDeformer();
  FaceDeformer(FaceDeformer&&) noexcept;
  FaceDeformer& operator=(FaceDeformer&&) noexcept;

  // Threads apply() uses: 1 (the default) or 2, the caller's and a worker this starts (it spins
  // briefly after each pass, then sleeps until the next frame). The passes over a mesh of at
  // least kSplitVertices run in kChunks chunks that the two threads take in turn; each chunk
  // owns its vertices (or triangles), so the output is the same, bit for bit. Worth it for big
  // meshes only (influence_bench: the 100k face). Throws InputError for another count; allocates
  // (the thread), so call it outside the frame loop.
  void setThreads(int count);
  int threads() const { return worker_ ? 2 : 1; }
  static constexpr std::size_t kSplitVertices = 16384;
  static constexpr std::uint32_t kChunks = 16;  // per pass over such a mesh: the threads take them in turn

  // The fold guard is on by default. Off, apply() poses the rig's regions as they are (for
  // measuring the rig itself: tests, `mien face pose --no-fold-guard`); lastFoldGuard() then
  // reports nothing.
  void setFoldGuard(bool on) { fold_guard_ = on; }
  bool foldGuard() const { return fold_guard_; }

  // Poses the face. `faps`: FAPU values (AU for angles), index k-1 = FAP k; slots 0 and 1 (the
  // high-level FAPs) are ignored here, expand them first (face/high_level.h). Non-finite values
  // are treated as 0. No heap allocation, no throw.
  void apply(const FapValues& faps);

  std::size_t meshCount() const { return meshes_.size(); }
  // Deformed positions of sub-mesh `mesh`, in its original vertex order (model units).
  std::span<const glm::vec3> positions(std::size_t mesh) const;
  // Unit normals of sub-mesh `mesh`, one per position.
  std::span<const glm::vec3> normals(std::size_t mesh) const;
  // The posed position of FDP `id`. Precondition: the model has it.
  glm::vec3 featurePoint(FdpId id) const;
  // The FAPU this deformer animates with (modelFapu of the model).
  const Fapu& fapu() const { return fapu_; }
  const FoldGuardReport& lastFoldGuard() const { return guard_; }
  // The head's turn in the last apply() (FAPs 48-50, identity when still) and its pivot, model
  // units: parts a renderer adds to the face (a mouth bowl) turn with it by p' = pivot + R (p - pivot).
  const glm::mat3& headRotation() const { return head_rotation_; }
  glm::vec3 neckPivot() const { return rigid_.neck_pivot; }

 private:
  struct Mesh {
    PartRole role = PartRole::kSkin;
    std::size_t offset = 0, size = 0;  // into the flat buffers
    bool deformable = false;            // skin or tongue: has regions
    std::uint32_t region_begin = 0, region_end = 0;
    std::uint32_t touched_begin = 0, touched_end = 0;  // vertices some region may move
    std::uint32_t normal_vertex_begin = 0, normal_vertex_end = 0;
    std::uint32_t moving_tri_begin = 0, moving_tri_end = 0;  // into moving_tris_
    std::uint32_t face_begin = 0;              // into faces_: the moving triangles first, then the still ones
    std::uint32_t lid_begin = 0, lid_end = 0;  // into lid_vertices_
    bool moved_last_frame = false;
    // Its passes run in `chunks` chunks (kChunks for a mesh of kSplitVertices or more, else 1):
    // chunk c owns mesh-local vertices [vertex_cuts_[cut_begin + c], vertex_cuts_[cut_begin + c + 1]),
    // and likewise touched_ (touched_cuts_), moving_tris_ (tri_cuts_), normal_vertices_
    // (normal_cuts_), lid_vertices_ (lid_cuts_) and lid_sums_ (lid_sum_cuts_).
    std::uint32_t chunks = 1, cut_begin = 0;
  };
  // A pass apply() runs chunk by chunk, on one thread or two (setThreads): its inputs are the job_
  // fields.
  enum class Pass : std::uint8_t { kDisplace, kFaces, kFoldRates, kRedisplace, kNormals, kHeadTurn };
  struct Worker;
  struct Term {  // amount[slot] += faps[fap_index] * scale
    std::uint32_t fap_index, slot;
    float scale;
  };
  struct RegionRef {
    std::uint32_t slot;
    std::uint8_t axis;
    std::uint32_t begin, end;  // into table entries
    FdpId fdp;
  };
  struct MovingTri {        // a triangle with a corner in some region
    std::uint32_t a, b, c;  // mesh-local vertex indices
    glm::vec3 rest_normal;  // n0 = cross(b - a, c - a) at rest, unnormalized
    float limit;            // foldLimit() of its rest corners: folded when dot(n, n0) < limit
  };                        // (rest_normal and limit adjacent: the face kernel loads them as 16 bytes)
  struct LidVertex {         // a skin vertex that the eyelid FAPs move, kept outside its eyeball
    std::uint32_t vertex;    // flat index
    std::uint8_t eye;        // 0 left, 1 right
    float min_distance;      // from the eye's centre, model units
  };
  struct VertexRegion {     // vertex v is in region `region` with `weight`
    std::uint32_t region;
    float weight;
    std::uint32_t slot;  // the region's (copied: the guard reads them per corner)
    std::uint8_t axis;
  };

  void poseRigid(const Mesh& mesh, const glm::mat3& rotation, const glm::vec3& centre, const glm::vec3& shift);
  // Runs `pass` over `mesh` (the whole model for kHeadTurn, nullptr), every chunk once; two threads
  // take the chunks in turn when a worker runs and there is more than one.
  void run(Pass pass, const Mesh* mesh);
  // Takes chunks of the pass in job_pass_ until none is left; `thread` 0 is the caller's, 1 the worker's.
  void drain(int thread);
  void runChunk(std::uint32_t chunk, int thread);
  void displace(const Mesh& mesh, bool from_rest_copy);
  void displaceChunk(const Mesh& mesh, std::uint32_t chunk);
  // The face normals of the mesh's moving triangles into faces_, and with `test` the fold test,
  // filling folded_ (returns its size). `incremental`: only the triangles with a corner in
  // vertex_dirty_ are redone, the others keep their face and state (their corners did not move).
  std::uint32_t updateFaces(const Mesh& mesh, bool test, bool incremental);
  template <bool kTest, bool kIncremental>
  void updateFacesOf(const Mesh& mesh, std::uint32_t chunk);
  // Unit normals of the vertices whose normal the regions change: the sum of their faces_.
  void recomputeNormals(const Mesh& mesh, std::uint32_t chunk);
  // Part of limitFolds(): the scales the folded triangles in folded_ ask for, into next_scale_
  // (thread 0) or next_scale_second_ (thread 1).
  void foldRates(const Mesh& mesh, std::uint32_t chunk, int thread);
  // Part of limitFolds(): the regions in region_step_ moved by it, their vertices marked dirty.
  void redisplace(const Mesh& mesh, std::uint32_t chunk);
  void headTurn(std::uint32_t chunk);
  // One guard round over folded_: lowers region_scale_ of the regions at fault and moves them back
  // by the difference, marking the vertices it moves in vertex_dirty_. False when it changed nothing.
  bool limitFolds(const Mesh& mesh, bool last_round);
  // Keeps the chunk's lid vertices outside their eyeballs; `only_dirty`: those in vertex_dirty_.
  void pushLidsOut(const Mesh& mesh, std::uint32_t chunk, bool only_dirty);

  const FaceModel* model_;
  std::vector<InfluenceEntry> entries_;
  RigidParts rigid_;
  std::vector<Mesh> meshes_;
  std::vector<Term> terms_;
  std::vector<float> amounts_;
  std::vector<std::uint32_t> shared_slots_;  // slots moved by several FDPs on one vertex
  std::vector<std::uint8_t> movers_;         // per slot, this frame: its FAP terms that are non-zero
  std::vector<LidVertex> lid_vertices_;
  // The guard recomputes the lid vertices region by region, into lid_sums_ (one per lid vertex).
  struct LidEntry {
    std::uint32_t sum;  // into lid_sums_
    float weight;
  };
  std::vector<std::uint32_t> lid_entry_cuts_;             // per region, kChunks + 1: chunk c's lid entries
  std::vector<LidEntry> lid_entries_;                     // the region's lid vertices
  std::vector<std::uint32_t> lid_sum_of_;                 // per lid_vertices_ entry: its lid_sums_ slot
  std::vector<std::uint32_t> lid_sum_vertex_;             // per lid_sums_ slot: the flat vertex
  std::vector<glm::vec3> lid_sums_;                       // scratch
  std::vector<float> region_scale_;                       // per region, this frame's guard scale
  std::vector<std::uint32_t> vertex_region_offsets_;      // per flat vertex + 1: into vertex_regions_
  std::vector<VertexRegion> vertex_regions_;
  std::vector<std::uint32_t> folded_;       // moving_tris_ indices folded this round (sized for all)
  std::uint32_t folded_count_ = 0;          // how many of folded_ are this round's
  std::vector<std::uint8_t> fold_state_;    // per moving_tris_: folded at its last test
  std::vector<std::uint8_t> vertex_dirty_;  // per flat vertex: moved by the last guard round
  struct Fault {                            // a region moving a folded triangle
    std::uint32_t region;
    float rate;        // d(dot)/d(scale): the sum over the triangle's corners in the region
    int first_corner;  // the first of them (0..2)
  };
  std::vector<Fault> faults_;                              // scratch, sized for three vertices' regions
  std::vector<float> next_scale_, next_scale_second_;      // per region, scratch (per thread)
  std::vector<float> region_step_;                         // per region, scratch: amount of a guard round
  std::vector<std::uint8_t> region_stepped_;               // per region, scratch: moved by a guard round
  std::vector<std::uint32_t> chunk_found_;                 // folds each chunk of a face pass found
  std::size_t faults_per_thread_ = 0;
  std::vector<std::uint32_t> vertex_cuts_, touched_cuts_, tri_cuts_, normal_cuts_, lid_cuts_, lid_sum_cuts_;
  std::vector<std::uint32_t> region_cuts_;  // per region, kChunks + 1: chunk c's entries of it
  std::vector<std::uint32_t> head_cuts_;    // the head turn's chunks of the flat vertices
  std::uint32_t job_chunks_ = 1;
  // The pass being run (run()), read by both threads.
  Pass job_pass_ = Pass::kDisplace;
  const Mesh* job_mesh_ = nullptr;
  bool job_test_ = false, job_incremental_ = false, job_from_rest_copy_ = false, job_last_round_ = false;
  std::unique_ptr<Worker> worker_;
  FoldGuardReport guard_;
  std::vector<RegionRef> regions_;
  std::vector<std::uint32_t> touched_;
  std::vector<std::uint32_t> normal_vertices_;
  std::vector<MovingTri> moving_tris_;
  std::vector<glm::vec4> faces_;  // per triangle around a moving vertex: cross(b - a, c - a), posed; w = 0
  std::vector<std::uint32_t> normal_face_offsets_;  // per normal_vertices_ entry + 1: into normal_faces_
  std::vector<std::uint32_t> normal_faces_;         // faces_ indices, in triangle order per vertex
  std::vector<glm::vec3> rest_positions_, rest_normals_;
  std::vector<glm::vec3> local_positions_, local_normals_;  // in the head's frame (+ 1 padding vertex each)
  std::vector<glm::vec3> posed_positions_, posed_normals_;  // after head rotation
  bool head_turned_ = false;
  glm::mat3 head_rotation_{1.0f};
  bool fold_guard_ = true;
  float jaw_radius_ = 0;  // |2.1 - jaw pivot| in the yz plane
  float tongue_half_width_ = 0;
  Fapu fapu_;
};

}  // namespace mien::face
