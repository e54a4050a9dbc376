// What the run-time deformer (face/deformer.h) needs of a face and its influence table, worked
// out once: the rest pose, the amount slots and the FAP terms that feed them, the regions per
// sub-mesh, the vertex -> region index, the moving triangles, the normal tables, the lid tables
// and the chunk cuts that let two threads split a pass.
//
// Immutable after construction and holding no per-frame state: one plan serves any number of
// FaceDeformer (one per session) on any threads, e.g. through std::shared_ptr<const DeformPlan>.
// It copies what it reads of the model and the table, which may then go.
//
// Slots: one per (FDP, axis) that has regions. A low-level FAP k (ISO/IEC 14496-2 Annex C)
// feeds the slot of its FDP and axis with v * FAPU(k) * sign (fap_table.h); tongue_roll (47) feeds
// the slots of 6.3 and 6.4 along y with angle * half the tongue's width. An FDP on the vertex of
// another (Song's 8.3 on 2.4) feeds that one's slot, which is then a shared slot (the deformer
// takes the mean of its non-zero terms).
//
// Springs (face/spring_network.h), when the face has them: a spring (from, axis, to, gain) feeds the
// slots of `to` along each model axis b with gain_b (turned from the face's frame into the model's
// axes) times the FAP-driven amount of (from, axis), read before any spring adds to it: one pass over
// the spring terms per frame, d = u + G u. A component below kMinSpringGain is left out. Where `to`
// has no region along b, its largest region on each sub-mesh it has regions on is taken along b too
// (the same vertices and weights), so its region moves by the corrected 3-D displacement. A spring
// whose `from` slot no FAP feeds or whose `to` has no regions does nothing (springsUnused()).
//
// Displacement groups: an FDP's regions on one sub-mesh over the same entries (a region and the copies
// the springs take of it along the lost axes) form one group, whose per-frame displacement is a 3-D
// vector (each axis its own region's amount). The deformer displaces vertex by vertex: each touched
// vertex sums weight * displacement over its groups (kernels::displaceVertices), so the axes the
// springs add cost nothing per vertex but two more lanes of the same add, and each vertex is written
// once. Each axis of a vertex still sums its regions in region order (an FDP has one region per axis
// on a sub-mesh, and a group starts at its first region), so the pose has the bits that displacing
// region by region, entry by entry, would give.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "face/deform_kernels.h"
#include "face/face_model.h"
#include "face/fap_table.h"
#include "face/influence_table.h"
#include "face/spring_network.h"

namespace mien::face {

class DeformPlan {
 public:
  // Passes over a sub-mesh of at least kSplitVertices vertices run in kChunks chunks (the two
  // threads of FaceDeformer::setThreads take them in turn); smaller ones in one.
  static constexpr std::size_t kSplitVertices = 16384;
  static constexpr std::uint32_t kChunks = 16;

  // Throws InputError when `table` was not built from `model` (checkTableMatches). Allocates.
  DeformPlan(const FaceModel& model, const InfluenceTable& table);
  // The same, with the spring correction (header). Throws InputError as faceFrame does, unless
  // `springs` is empty.
  DeformPlan(const FaceModel& model, const InfluenceTable& table, const SpringNetwork& springs);

  static constexpr float kMinSpringGain = 1e-3f;  // |gain component| kept, dimensionless

  std::size_t meshCount() const { return meshes_.size(); }
  std::size_t vertexCount() const { return rest_positions_.size(); }
  // The FAPU the plan scales FAPs with (modelFapu of the model).
  const Fapu& fapu() const { return fapu_; }
  const RigidParts& rigid() const { return rigid_; }
  // The model's feature point `id`, or nullptr when it has none.
  const FeaturePoint* find(FdpId id) const;
  // Spring terms applied per frame, and springs that do nothing on this face (header).
  std::size_t springTerms() const { return spring_terms_.size(); }
  std::size_t springsUnused() const { return springs_unused_; }

 private:
  friend class FaceDeformer;

  struct Mesh {
    PartRole role = PartRole::kSkin;
    std::size_t offset = 0, size = 0;  // into the flat buffers
    bool deformable = false;           // skin or tongue: has regions
    std::uint32_t region_begin = 0, region_end = 0;
    std::uint32_t group_begin = 0, group_end = 0;      // into displace_groups_
    std::uint32_t touched_begin = 0, touched_end = 0;  // vertices some region may move
    std::uint32_t normal_vertex_begin = 0, normal_vertex_end = 0;
    std::uint32_t moving_tri_begin = 0, moving_tri_end = 0;  // into moving_tris_
    std::uint32_t face_begin = 0;  // into rest_faces_: the moving triangles first, then the still ones
    std::uint32_t lid_begin = 0, lid_end = 0;      // into lid_vertices_
    std::uint32_t probe_begin = 0, probe_end = 0;  // into motion_probes_
    // Its passes run in `chunks` chunks (kChunks for a mesh of kSplitVertices or more, else 1):
    // chunk c owns mesh-local vertices [vertex_cuts_[cut_begin + c], vertex_cuts_[cut_begin + c + 1]),
    // and likewise touched_ (touched_cuts_), moving_tris_ (tri_cuts_), normal_vertices_
    // (normal_cuts_), lid_vertices_ (lid_cuts_) and lid sums (lid_sum_cuts_).
    std::uint32_t chunks = 1, cut_begin = 0;
  };
  struct Term {  // amount[slot] += faps[fap_index] * scale
    std::uint32_t fap_index, slot;
    float scale;
  };
  struct SpringTerm {  // amount[target] += driven[source] * gain (driven: the amounts before springs)
    std::uint32_t target, source;
    float gain;
  };
  struct RegionRef {
    std::uint32_t slot;
    std::uint8_t axis;
    std::uint32_t begin, end;  // into entries_
    FdpId fdp;
  };
  static constexpr std::uint32_t kNoRegion = 0xffffffffu;
  struct DisplaceGroup {      // one FDP's regions on a sub-mesh over the same entries (header)
    std::uint32_t region[3];  // per axis, the region moving it, or kNoRegion
  };
  struct MotionProbe {     // an FDP's vertex (FaceDeformer::lastMotionKept)
    std::uint32_t vertex;  // flat index
    FdpId fdp;             // the lowest id on that vertex
  };
  struct LidVertex {       // a skin vertex that the eyelid FAPs move, kept outside its eyeball
    std::uint32_t vertex;  // flat index
    std::uint8_t eye;      // 0 left, 1 right
    float min_distance;    // from the eye's centre, model units
  };
  struct LidEntry {     // a region's entry on a lid vertex
    std::uint32_t sum;  // the lid vertex's lid sum slot
    float weight;
  };
  struct VertexRegion {  // vertex v is in region `region` with `weight`
    std::uint32_t region;
    float weight;
    std::uint32_t slot;  // the region's (copied: the guard reads them per corner)
    std::uint8_t axis;
  };

  using SlotMap = std::map<std::pair<FdpId, int>, std::uint32_t>;
  // The constructor's steps, in order. `regions`: the table's, with the springs' (sorted alike).
  void build(const FaceModel& model, const InfluenceTable& table, const SpringNetwork* springs);
  void addRestPose(const FaceModel& model);
  SlotMap addSlots(const FaceModel& model, const std::vector<InfluenceRegion>& regions);
  // The regions the springs add, into `regions`; their terms once the slots are known (addSpringTerms).
  void addSpringRegions(const FaceModel& model, const SpringNetwork& springs,
                        std::vector<InfluenceRegion>& regions) const;
  void addSpringTerms(const FaceModel& model, const SpringNetwork& springs, const SlotMap& slots);
  // The regions per sub-mesh, the vertices they touch, the moving triangles and the normal tables.
  void addRegions(const FaceModel& model, const std::vector<InfluenceRegion>& regions, const SlotMap& slots);
  // The displacement groups, and per touched vertex its shares of them.
  void addDisplaceGroups();
  void addVertexRegions();
  void addChunkCuts();
  void addLids(const FaceModel& model);

  std::vector<FeaturePoint> feature_points_;  // sorted by id
  std::vector<InfluenceEntry> entries_;
  RigidParts rigid_;
  Fapu fapu_;
  float jaw_radius_ = 0;  // |2.1 - jaw pivot| in the yz plane
  float tongue_half_width_ = 0;
  std::vector<Mesh> meshes_;
  std::uint32_t slot_count_ = 0;
  std::vector<Term> terms_;
  std::vector<std::uint32_t> shared_slots_;  // slots moved by several FDPs on one vertex
  std::vector<SpringTerm> spring_terms_;
  std::size_t springs_unused_ = 0;
  std::vector<RegionRef> regions_;
  std::vector<DisplaceGroup> displace_groups_;  // per mesh, in the order of their first regions
  std::vector<MotionProbe> motion_probes_;      // per deformable mesh, one per FDP vertex with regions
  std::vector<std::uint32_t> touched_;          // per deformable mesh, ascending mesh-local vertices
  std::vector<std::uint32_t> share_offsets_;    // per touched_ entry + 1: into shares_
  std::vector<VertexShare> shares_;             // per touched vertex, its groups ascending
  std::vector<std::uint32_t> normal_vertices_;  // per deformable mesh, the vertices whose normal moves
  std::vector<MovingTri> moving_tris_;
  // Per triangle around a moving vertex: cross(b - a, c - a) at rest, w = 0 (the deformer
  // redoes the moving ones per frame).
  std::vector<glm::vec4> rest_faces_;
  std::vector<std::uint32_t> normal_face_offsets_;  // per normal_vertices_ entry + 1: into normal_faces_
  std::vector<std::uint32_t> normal_faces_;         // rest_faces_ indices, in triangle order per vertex
  std::vector<glm::vec3> rest_positions_, rest_normals_;
  // The fold guard's index: per flat vertex, the regions it is in (CSR, regions ascending).
  std::vector<std::uint32_t> vertex_region_offsets_;  // per flat vertex + 1: into vertex_regions_
  std::vector<VertexRegion> vertex_regions_;
  std::size_t faults_per_thread_ = 0;  // 3 * the most regions of one vertex
  // Lids: per mesh its lid vertices in one run; the guard recomputes them region by region into
  // one sum per lid vertex.
  std::vector<LidVertex> lid_vertices_;
  std::vector<std::uint32_t> lid_entry_cuts_;  // per region, kChunks + 1: chunk c's lid entries
  std::vector<LidEntry> lid_entries_;          // the regions' entries on lid vertices
  std::vector<std::uint32_t> lid_sum_of_;      // per lid_vertices_ entry: its lid sum slot
  std::vector<std::uint32_t> lid_sum_vertex_;  // per lid sum slot: the flat vertex
  // Chunk cuts (see Mesh::chunks).
  std::vector<std::uint32_t> vertex_cuts_, touched_cuts_, tri_cuts_, normal_cuts_, lid_cuts_, lid_sum_cuts_;
  std::vector<std::uint32_t> region_cuts_;  // per region, kChunks + 1: chunk c's entries of it
  std::vector<std::uint32_t> head_cuts_;    // the head turn's chunks of the flat vertices
};

}  // namespace mien::face
