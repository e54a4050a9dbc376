// Morph-target faces in and out of glTF 2.0 (through tinygltf), and the FAP face posed into one.
//
// In: a .gltf/.glb head with no FDP sidecar beside it whose morph targets are named after ARKit's
// 52 blendshapes (face/arkit.h: "jawOpen", "mouthSmileLeft" ...) or Oculus's 15 visemes with the
// "viseme_" prefix ("viseme_aa"; Ready Player Me's "viseme_I", "viseme_O", "viseme_U" stand for
// Oculus's ih, oh, ou) loads as a MorphFace (face/morph_face.h): the model as readGltf reads it
// (face_loader.h), plus each primitive's morph target POSITION displacements (glTF 2.0 §3.7.2.2),
// turned by its node's transform. Names come from the primitive's extras.targetNames, else its
// mesh's (the convention of Blender, three.js and Ready Player Me). Targets without a name are
// skipped; so are NORMAL and TANGENT displacements (normals are recomputed from the posed mesh).
// Sparse accessors are read (§3.6.2.3). The mesh's default `weights` are not applied: the rest pose
// is the base mesh. Bad input is an InputError in readGltf's wording, naming the field
// (meshes[0].extras.targetNames, meshes[0].primitives[1].targets[3].POSITION ...).
//
// Warnings, one line each, once per load: the ARKit (or Oculus) names the face lacks, listed ("their
// weights do nothing"), the names that are neither, and unnamed targets.
//
// Out: writeMorphGltf writes a MorphFace as one GLB: a node and a mesh per sub-mesh, named after it
// (so the loader gives back the names, and the roles guessed from them); each sub-mesh that a
// target moves carries every target (sparse accessors where a target moves at most half its
// vertices) and extras.targetNames; when given, a weights animation: one LINEAR sampler of all the
// weights, key times in seconds, and a channel from it to each such node. Blender, three.js and
// Unity read it so. poseArkitTargets builds the MorphFace of an FDP face: ARKit shape b's target is
// the face posed by its FAP vector (ArkitFapMap::rows()[b]) through the influence deformer, minus rest.
#pragma once

#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "face/arkit.h"
#include "face/face_model.h"
#include "face/influence_table.h"
#include "face/morph_face.h"

namespace mien::face::offline {

// The morph targets readGltf found, beside its model's sub-meshes.
struct GltfMorphTargets {
  std::vector<std::string> names;                          // every named target, first seen first
  std::vector<std::vector<MeshMorphTarget>> mesh_targets;  // per sub-mesh of the model, same order
  std::size_t unnamed = 0;                                 // targets without a name, skipped
};

// readGltf (face_loader.h), and the morph targets of every primitive into `morphs`.
FaceModel readGltf(const std::filesystem::path& file, GltfMorphTargets& morphs);

// The glTF target name of Oculus viseme `index` (kOculusVisemeNames): "viseme_" + its name.
std::string oculusTargetName(std::size_t index);
// Oculus viseme bindings of `face`: by "viseme_" + name, or Ready Player Me's spellings.
MorphBinding bindOculusVisemes(const MorphFace& face);
MorphBinding bindArkitBlendshapes(const MorphFace& face);

// The morph-target face in `spec`, or nullptr when `spec` is not a .gltf/.glb file, has an FDP sidecar
// (<stem>.fdp.json beside it: then it is a FAP face, loadFaceModel), or has no named morph targets.
// Sub-mesh roles are guessed from names (guessRole), meshes checked and normals computed as
// loadFaceModel does. Throws InputError as readGltf does.
std::shared_ptr<const MorphFace> loadMorphFace(const std::string& spec,
                                               std::vector<std::string>* warnings = nullptr);

// A weights animation of a glTF file: the first animation channel whose target.path is "weights".
struct GltfWeightsTrack {
  enum class Interpolation { kLinear, kStep };
  std::vector<std::string> names;  // the animated mesh's morph targets ("" for one without a name)
  std::vector<double> times;       // key times, seconds, strictly increasing
  std::vector<float> weights;      // times.size() x names.size(), key by key
  // CUBICSPLINE keys are read as their values, linearly interpolated.
  Interpolation interpolation = Interpolation::kLinear;

  // The weights at `seconds` (held before the first key and after the last) into `out`
  // (names.size() of them; nothing written otherwise). No allocation.
  void sample(double seconds, std::span<float> out) const;
};

// Throws InputError (readGltf's wording) for a bad file, a channel to a node without a mesh, a
// sampler whose output is not keys x targets (x 3 for CUBICSPLINE) values, times that are not
// finite and increasing, a non-finite weight, and a file without such a channel.
GltfWeightsTrack readGltfWeightsAnimation(const std::filesystem::path& file);

// A weights animation to write: frames at `fps`, each with a weight per target of the face.
struct MorphAnimation {
  double fps = 25.0;
  std::vector<float> weights;  // frames x targetCount(), frame by frame
};

// Writes `face` (and `animation`, when not null) as a binary glTF (GLB). Throws InputError when
// the animation's size is not a whole number of frames of the face's targets or fps is not
// positive and finite, RuntimeError when the file cannot be written.
void writeMorphGltf(const std::filesystem::path& file, const MorphFace& face,
                    const MorphAnimation* animation);

// The ARKit-named morph-target face of an FDP face: target b = `model` posed by rows[b] (FAPU)
// through a FaceDeformer over `table` (fold guard on), minus its rest pose. Targets that move no
// vertex are kept (with no deltas), so the set is always the 52, in canonical order.
MorphFace poseArkitTargets(const FaceModel& model, const InfluenceTable& table, const ArkitFapRows& rows);

}  // namespace mien::face::offline
