// The run-time face deformer: a frame of 68 FAP values in, posed positions and normals out.
//
// Feature-point influence deformation after Garchery, Egges and Magnenat-Thalmann 2005 §2.2: a
// low-level FAP k (ISO/IEC 14496-2 Annex C) with value v moves its FDP by v * FAPU(k) * sign along
// its axis (fap_table.h); every vertex of that FDP's region for that axis moves by weight * that
// displacement, and the displacements of overlapping regions add up (the builder has already
// scaled the weights so that they sum to at most 1 per vertex and axis: see
// face/offline/influence_builder.h).
//
// Rigid parts:
//   * eyeballs rotate about their centre: yaw (FAP 23 left, 24 right) about y, pitch (25, 26)
//     about x, R = Ry(yaw) * Rx(pitch); thrust (27, 28) moves them along z by v * ES;
//   * the lower teeth and the tongue follow the jaw: FAP 3 turns them about the jaw pivot (about
//     x) by the angle whose arc at FDP 2.1 equals 2.1's drop, FAP 14 (thrust, z) and FAP 15 (shift,
//     x) translate them like 2.1;
//   * tongue FAPs 43-46 move FDPs 6.1 and 6.2 of the tongue mesh through the tongue's own regions,
//     before the jaw motion; tongue_roll (47, an angle) lifts the tongue's sides 6.3 and 6.4 by
//     angle * half the tongue's width (|6.3.x - 6.4.x| / 2);
//   * the head turns about the neck pivot last: R = Ry(yaw 49) * Rx(pitch 48) * Rz(roll 50), the
//     low-level motion being in the head's own frame;
//   * upper teeth and "other" parts move with the head only.
// The jaw carries the lower lip: the builder gives 2.1's regions (moved by FAPs 3, 14, 15) weight
// 1 on the lower lip and chin (face/offline/influence_builder.h), so the lips part as the jaw opens,
// and the lower-lip FAPs move the lip relative to the jaw (mien's speech writes them so, and
// face/offline/fap_fit.h reads them so from a posed face). A stream authored for a jaw that does not
// carry the lip (Xface's .fap files: open_jaw 707 with raise_b_midlip -852) drops the lip twice.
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
// Fold guard: face/fold_guard.h (a frame asking for more than the skin can give is scaled back
// region by region until no triangle turns over).
//
// FDPs on one vertex (Song's inner and outer lip corners 2.4 and 8.3): the builder gives the
// point one set of regions, under the lowest id, and the FAPs of all of them move it by their mean
// over those that are non-zero. FAPs 12 and 59 at 330 move it 330, as each alone does; their sum
// would have moved it twice as far as either asks.
//
// Springs (optional, per face: face/spring_network.h): before deformation, each FDP's FAP-driven
// displacement is corrected to a 3-D one, d = u + G u, by one pass over the plan's spring terms
// (face/deform_plan.h); every FDP's region then moves by its corrected displacement, along the axes its
// FAPs lack too. The pass reads and writes the per-slot amounts only: its cost is one multiply-add per
// term, against the deformation's per vertex. The regions the springs add for the lost axes share their
// vertices and weights with the FDP's own region, and the displacement runs vertex by vertex over
// groups of such regions (face/deform_plan.h), so they add two lanes to an add the vertex does anyway,
// not a pass of their own (influence_bench: BM_DeformSprings*, x_plain). Motion kept (below) then asks
// for the corrected displacement, along the axes the springs add too.
//
// Pupil dilation (29, 30) changes no geometry (it belongs to the eye texture): it does nothing.
// A part the model lacks makes its FAPs do nothing; the builder warned about it once.
//
// Plan and job: everything that does not change per frame (rest pose, slots, regions, the guard's
// vertex -> region index, lid tables, chunk cuts) is a DeformPlan (face/deform_plan.h), immutable
// and shareable; a FaceDeformer is one user's frame loop over a plan: its posed buffers, the
// guard's scratch and its worker thread. Deformers sharing a plan give the same bits as deformers
// with plans of their own.
//
// Frame loop contract: the constructors allocate every buffer; apply() allocates nothing, throws
// nothing, and costs in proportion to the influenced vertices (plus a pass over every vertex when
// the head turns). A caller's bug (a mesh index out of range, a feature point the model lacks, a
// null plan) asserts; bad data (a non-finite FAP value) is treated as 0, counted
// (lastNonFiniteFaps()) and makes apply() return false. The kernels (face/deform_kernels.h) use
// SSE2 where the compiler offers it, with the same bits as their scalar twins.
//
// Two threads (setThreads(2)): every pass over a mesh of kSplitVertices or more runs in kChunks
// chunks, cut at vertices (the touched ones weighed by their entries) or by count of triangles;
// the caller's thread and the worker take chunks from one counter (face/chunk_runner.h). A chunk
// writes only what it owns: displacement sums each of its vertices' regions in the same order
// whichever thread runs it, it pushes its own lid vertices out once they are final, a face pass
// lists its folds after its first triangle (joined in triangle order after), and the guard's
// scales are a minimum per thread, merged. So the pose is the same, bit for bit, as on one thread
// (tests: TwoThreadsGiveTheSameBits*). The caller waits for the worker at the end of each pass
// (about eight in a guarded frame). Memory bandwidth, not arithmetic, bounds a big frame, so two
// threads gain less than twice (influence_bench measures both).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "face/chunk_runner.h"
#include "face/deform_plan.h"
#include "face/face_model.h"
#include "face/fap_table.h"
#include "face/fold_guard.h"
#include "face/influence_table.h"

namespace mien::face {

// Motion kept: the share of the requested feature-point motion that a posed frame delivers (1 when
// nothing is scaled down). Per FDP f of a deformable mesh (FDPs on one vertex count once, under the
// lowest id) the request r_f (model units, in the head's own frame) is, along each axis its own FAPs
// move it along, what its own regions and the jaw's (2.1's) ask of its vertex: sum of weight * (v *
// FAPU * sign) over them, i.e. its own FAPs (their mean for FDPs on one vertex) plus the jaw's motion
// where the jaw carries it (weight 1 on the lower lip and chin, 0 on the upper lip and the corners:
// influence_builder.h). Along those axes no other FDP's region reaches its vertex (the builder gives an
// FDP's vertex to that FDP alone in each pass it is in). The delivered motion d_f is its posed vertex
// minus its rest position, read before the head turns and the jaw turns the tongue (rigid motions that
// scale nothing down); kept_f = clamp(d_f . r_f / |r_f|, 0, |r_f|). share = sum kept_f / sum |r_f|
// over the FDPs with r_f != 0, 1 when nothing was asked. So it is 1 unless the fold guard scaled a
// region down or a lid was held off its eyeball short of its request. Rigid parts (eyeballs, teeth,
// head turn) do not count.
struct MotionKept {
  float share = 1;
  float worst_fdp_share = 1;  // the FDP with the least kept_f / |r_f|
  FdpId worst_fdp;            // invalid when nothing was asked
  std::uint32_t fdps = 0;     // FDPs with a request
  double requested = 0;       // sum of |r_f|, model units
};

class FaceDeformer {
 public:
  static constexpr float kFoldLimit = FoldGuard::kFoldLimit;
  static constexpr float kFoldTarget = FoldGuard::kFoldTarget;
  static constexpr int kFoldRounds = FoldGuard::kFoldRounds;
  static constexpr float kSliverAspect = FoldGuard::kSliverAspect;
  // FoldGuard::foldLimit (face/fold_guard.h).
  static float foldLimit(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    return FoldGuard::foldLimit(a, b, c);
  }

  // Builds a plan of its own (DeformPlan(model, table)) and allocates everything once. Throws
  // InputError when `table` was not built from `model` (checkTableMatches).
  FaceDeformer(const FaceModel& model, const InfluenceTable& table);
  // The same with the spring correction (Springs above). Throws InputError also as faceFrame does.
  FaceDeformer(const FaceModel& model, const InfluenceTable& table, const SpringNetwork& springs);
  // A deformer over a shared plan (many sessions, one face). Allocates everything once.
  // Precondition: plan is not null.
  explicit FaceDeformer(std::shared_ptr<const DeformPlan> plan);
  ~FaceDeformer();
  FaceDeformer(FaceDeformer&&) noexcept;
  FaceDeformer& operator=(FaceDeformer&&) noexcept;

  const std::shared_ptr<const DeformPlan>& plan() const { return plan_; }

  // Threads apply() uses: 1 (the default) or 2, the caller's and a worker this starts (it spins
  // briefly after each pass, then sleeps until the next frame). The passes over a mesh of at
  // least kSplitVertices run in kChunks chunks that the two threads take in turn; each chunk
  // owns its vertices (or triangles), so the output is the same, bit for bit. Worth it for big
  // meshes only (influence_bench: the 100k face). Throws InputError for another count; allocates
  // (the thread), so call it outside the frame loop.
  void setThreads(int count);
  int threads() const { return runner_.threads(); }
  static constexpr std::size_t kSplitVertices = DeformPlan::kSplitVertices;
  static constexpr std::uint32_t kChunks = DeformPlan::kChunks;  // per pass over such a mesh

  // The fold guard is on by default. Off, apply() poses the rig's regions as they are (for
  // measuring the rig itself: tests, `mien face pose --no-fold-guard`); lastFoldGuard() then
  // reports nothing.
  void setFoldGuard(bool on) { fold_guard_ = on; }
  bool foldGuard() const { return fold_guard_; }

  // Poses the face. `faps`: FAPU values (AU for angles), index k-1 = FAP k; slots 0 and 1 (the
  // high-level FAPs) are ignored here, expand them first (face/high_level.h). A non-finite value
  // of FAPs 3-68 is bad data: it counts as 0, lastNonFiniteFaps() counts it and apply() returns
  // false (the pose is made all the same). No heap allocation, no throw.
  bool apply(const FapValues& faps);

  std::size_t meshCount() const { return plan_->meshCount(); }
  // Deformed positions of sub-mesh `mesh`, in its original vertex order (model units).
  // Precondition: mesh < meshCount().
  std::span<const glm::vec3> positions(std::size_t mesh) const;
  // Unit normals of sub-mesh `mesh`, one per position. Precondition: mesh < meshCount().
  std::span<const glm::vec3> normals(std::size_t mesh) const;
  // The posed position of FDP `id`. Precondition: the model has it.
  glm::vec3 featurePoint(FdpId id) const;
  // The FAPU this deformer animates with (modelFapu of the model).
  const Fapu& fapu() const { return plan_->fapu(); }
  const FoldGuardReport& lastFoldGuard() const { return guard_; }
  // Motion kept by the last apply() (MotionKept above): the one definition, which `mien face pose`,
  // the benchmarks and the tests report.
  const MotionKept& lastMotionKept() const { return motion_kept_; }
  // Non-finite values among FAPs 3-68 of the last apply() (each treated as 0).
  std::uint32_t lastNonFiniteFaps() const { return non_finite_faps_; }
  // The head's turn in the last apply() (FAPs 48-50, identity when still) and its pivot, model
  // units: parts a renderer adds to the face (a mouth bowl) turn with it by p' = pivot + R (p - pivot).
  const glm::mat3& headRotation() const { return head_rotation_; }
  glm::vec3 neckPivot() const { return plan_->rigid().neck_pivot; }

 private:
  using Mesh = DeformPlan::Mesh;
  using Term = DeformPlan::Term;
  using RegionRef = DeformPlan::RegionRef;
  using LidVertex = DeformPlan::LidVertex;
  using LidEntry = DeformPlan::LidEntry;
  using VertexRegion = DeformPlan::VertexRegion;
  // A pass apply() runs chunk by chunk, on one thread or two (setThreads): its inputs are the job_
  // fields.
  enum class Pass : std::uint8_t { kDisplace, kFaces, kFoldRates, kRedisplace, kNormals, kHeadTurn };
  struct Fault {  // a region moving a folded triangle
    std::uint32_t region;
    float rate;        // d(dot)/d(scale): the sum over the triangle's corners in the region
    int first_corner;  // the first of them (0..2)
  };

  void poseRigid(const Mesh& mesh, const glm::mat3& rotation, const glm::vec3& centre,
                 const glm::vec3& shift);
  // Runs `pass` over `mesh` (the whole model for kHeadTurn, nullptr), every chunk once; two threads
  // take the chunks in turn when a worker runs and there is more than one.
  void run(Pass pass, const Mesh* mesh);
  static void runChunkOf(void* deformer, std::uint32_t chunk, int thread);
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
  // The fold guard (fold_guard.cpp). Part of limitFolds(): the scales the folded triangles in
  // folded_ ask for, into next_scale_ (thread 0) or next_scale_second_ (thread 1).
  void foldRates(const Mesh& mesh, std::uint32_t chunk, int thread);
  // Part of limitFolds(): the regions in region_step_ moved by it, their vertices marked dirty.
  void redisplace(const Mesh& mesh, std::uint32_t chunk);
  // One guard round over folded_: lowers region_scale_ of the regions at fault and moves them back
  // by the difference, marking the vertices it moves in vertex_dirty_. False when it changed nothing.
  bool limitFolds(const Mesh& mesh, bool last_round);
  void headTurn(std::uint32_t chunk);
  // Adds the mesh's FDPs to motion_kept_ and motion_delivered_ (lastMotionKept).
  void measureMotion(const Mesh& mesh);
  // Keeps the chunk's lid vertices outside their eyeballs; `only_dirty`: those in vertex_dirty_.
  void pushLidsOut(const Mesh& mesh, std::uint32_t chunk, bool only_dirty);

  std::shared_ptr<const DeformPlan> plan_;
  // Per frame.
  std::vector<float> amounts_;                  // per slot
  std::vector<glm::vec4> group_amounts_;        // per displacement group (DeformPlan): its 3-D displacement
  std::vector<float> driven_;                   // per slot: the amounts the FAPs ask for, before springs
  std::vector<std::uint8_t> movers_;            // per slot, this frame: its FAP terms that are non-zero
  std::vector<std::uint8_t> moved_last_frame_;  // per mesh
  std::vector<glm::vec4> faces_;  // per triangle around a moving vertex: cross(b - a, c - a), posed; w = 0
  std::vector<glm::vec3> local_positions_, local_normals_;  // in the head's frame (+ 1 padding vertex each)
  std::vector<glm::vec3> posed_positions_, posed_normals_;  // after head rotation
  bool head_turned_ = false;
  glm::mat3 head_rotation_{1.0f};
  bool fold_guard_ = true;
  FoldGuardReport guard_;
  std::uint32_t non_finite_faps_ = 0;
  MotionKept motion_kept_;
  double motion_delivered_ = 0;  // sum of kept_f, model units (MotionKept)
  // The fold guard's scratch.
  std::vector<float> region_scale_;                    // per region, this frame's guard scale
  std::vector<glm::vec3> lid_sums_;                    // per lid sum slot (DeformPlan)
  std::vector<std::uint32_t> folded_;                  // moving triangles folded this round (sized for all)
  std::uint32_t folded_count_ = 0;                     // how many of folded_ are this round's
  std::vector<std::uint8_t> fold_state_;               // per moving triangle: folded at its last test
  std::vector<std::uint8_t> vertex_dirty_;             // per flat vertex: moved by the last guard round
  std::vector<Fault> faults_;                          // per thread, sized for three vertices' regions
  std::vector<float> next_scale_, next_scale_second_;  // per region (per thread)
  std::vector<float> region_step_;                     // per region: amount of a guard round
  std::vector<std::uint8_t> region_stepped_;           // per region: moved by a guard round
  std::vector<std::uint32_t> chunk_found_;             // folds each chunk of a face pass found
  // The pass being run (run()), read by both threads.
  std::uint32_t job_chunks_ = 1;
  Pass job_pass_ = Pass::kDisplace;
  const Mesh* job_mesh_ = nullptr;
  bool job_test_ = false, job_incremental_ = false, job_from_rest_copy_ = false, job_last_round_ = false;
  ChunkRunner runner_;
};

}  // namespace mien::face
