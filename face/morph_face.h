// Morph-target faces: a neutral FaceModel plus named morph targets (blendshapes), posed by weights
// instead of by FAPs. This is how most avatars are rigged (glTF 2.0 §3.7.2.2 "Morph Targets": ARKit's
// 52 blendshapes, Oculus's 15 visemes): the posed position of vertex i is
//
//   p_i = rest_i + sum over targets t of w_t * delta_{t,i}
//
// with w_t the target's weight (ARKit and Oculus weights lie in [0, 1]; other values extrapolate,
// as glTF allows) and delta_{t,i} the target's displacement of that vertex, model units.
//
// Plan and job, as for the influence deformer (face/deformer.h): a MorphFace is immutable and
// shareable (the rest pose, every target's sparse deltas, the target names); a MorphPoser is one
// user's frame loop over it, with its posed buffers; a MorphJob is the per-mesh kernel over spans.
// The loaders (face/offline/morph_loader.h) build a MorphFace from a glTF file, or from a FAP face
// posed through its deformer.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "face/face_model.h"

namespace mien::face {

// One vertex a morph target moves, and by how much (model units).
struct MorphDelta {
  std::uint32_t vertex = 0;
  glm::vec3 offset{0.0f};
};

// What one morph target does to one sub-mesh: its non-zero deltas, vertices strictly ascending.
struct MeshMorphTarget {
  std::uint32_t target = 0;  // index into MorphFace::targetNames()
  std::vector<MorphDelta> deltas;
};

// One sub-mesh's pose from weights: positions = rest + sum of weights[t.target] * t.deltas.
// A job owns no memory; build it on the stack.
struct MorphJob {
  std::span<const glm::vec3> rest;           // the sub-mesh's neutral positions
  std::span<const MeshMorphTarget> targets;  // its targets (MorphFace::meshTargets)
  std::span<const float> weights;            // one per target of the face, finite
  std::span<glm::vec3> positions;            // written, rest.size() of them

  // O(targets): positions and rest of one size, every target index below weights.size() and its
  // last (largest) vertex inside rest.
  bool validate() const;
  // validate(), then the pose; false (and nothing written) when invalid. No allocation.
  bool run() const;
};

class MorphFace {
 public:
  // `mesh_targets[m]`: the targets of model.meshes[m], each naming an index into `target_names`.
  // Deltas of zero are dropped and the rest sorted by vertex. Throws InputError (`source` names
  // the face) when the counts differ from the model's, a name is empty or repeated, a target index
  // or vertex is out of range, a vertex is repeated within a target, or an offset is not finite.
  MorphFace(FaceModel model, std::vector<std::string> target_names,
            std::vector<std::vector<MeshMorphTarget>> mesh_targets, std::string_view source);

  const FaceModel& model() const { return model_; }
  std::span<const std::string> targetNames() const { return names_; }
  std::size_t targetCount() const { return names_.size(); }
  // The index of the target named `name` (exact, case-sensitive, as glTF names are), or -1.
  int findTarget(std::string_view name) const;
  std::span<const MeshMorphTarget> meshTargets(std::size_t mesh) const { return targets_[mesh]; }

 private:
  FaceModel model_;
  std::vector<std::string> names_;
  std::vector<std::vector<MeshMorphTarget>> targets_;  // per sub-mesh
};

// Weights given in one canonical order (ARKit's 52, Oculus's 15 ...) onto a face's own targets, by
// name. Names the face lacks are listed in missing() and their weights dropped.
class MorphBinding {
 public:
  MorphBinding() = default;
  template <typename Names>
  MorphBinding(const MorphFace& face, const Names& names) {
    for (const auto& name : names) add(face, std::string_view(name));
  }
  std::size_t size() const { return slots_.size(); }
  std::size_t bound() const;
  // The canonical names the face has no target for, in canonical order.
  const std::vector<std::string>& missing() const { return missing_; }
  // face_weights[slot of k] = weights[k] for every bound k; other face weights are left as they
  // are. Precondition: weights.size() == size(); face_weights.size() == the face's targetCount().
  // No allocation.
  void scatter(std::span<const float> weights, std::span<float> face_weights) const;

 private:
  void add(const MorphFace& face, std::string_view name);
  std::vector<int> slots_;  // per canonical name: the face's target, or -1
  std::vector<std::string> missing_;
};

class MorphPoser {
 public:
  // Allocates every buffer. Precondition: face is not null.
  explicit MorphPoser(std::shared_ptr<const MorphFace> face);

  const MorphFace& face() const { return *face_; }
  // Poses every sub-mesh from `weights`, one per target of the face. A non-finite weight counts
  // as 0, is counted (lastNonFiniteWeights()) and makes apply() return false, as does a span of
  // another size (then the pose is left as it was). Normals are recomputed only for the sub-meshes
  // whose pose changed. No heap allocation, no throw.
  bool apply(std::span<const float> weights);

  std::size_t meshCount() const { return positions_.size(); }
  // Precondition: mesh < meshCount().
  std::span<const glm::vec3> positions(std::size_t mesh) const { return positions_[mesh]; }
  std::span<const glm::vec3> normals(std::size_t mesh) const { return normals_[mesh]; }
  std::uint32_t lastNonFiniteWeights() const { return non_finite_; }

 private:
  std::shared_ptr<const MorphFace> face_;
  std::vector<float> weights_;       // this frame's, made finite
  std::vector<std::uint8_t> moved_;  // per sub-mesh: some target non-zero last frame
  std::vector<std::vector<glm::vec3>> positions_, normals_;
  std::uint32_t non_finite_ = 0;
};

}  // namespace mien::face
