// The face a command plays its FAP frames on: an FDP face, posed by the influence deformer
// (face/deformer.h), or a morph-target face (face/offline/morph_loader.h: a glTF head with ARKit- or
// Oculus-named morph targets and no FDP sidecar), posed by weights (face/morph_face.h).
//
// On a morph-target face a frame of FAPs becomes ARKit weights by the shipped ARKit <-> FAP map's
// bounded least-squares solve (face/arkit.h, warm-started from the previous frame), and those
// weights pose the face's targets by name. A face with no ARKit target but Oculus visemes
// gets the viseme weights the ARKit weights are closest to (each Oculus viseme's ARKit weights,
// oculusVisemeWeights of the viseme targets of speech's default viseme model, fitted by the same
// kind of bounded solve). ARKit weights can also drive either kind of face directly (poseArkit):
// a morph face by name, an FDP face through the map's weightsToFaps.
//
// Either way the renderer gets positions and normals per sub-mesh (FaceRenderer::upload).
#pragma once

#include <memory>

#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>

#include "face/arkit.h"
#include "face/deformer.h"
#include "face/face_model.h"
#include "face/fap_file.h"
#include "face/fap_table.h"
#include "face/morph_face.h"
#include "face/offline/morph_loader.h"
#include "render/camera.h"
#include "render/face_renderer.h"
#include "render/video.h"

namespace mien::agent::cli {

// Which spring correction an FDP face's deformer applies (face/spring_network.h): the face's own
// (FaceModel::springs_file, named by its sidecar) unless `file` (--springs FILE) names another or `off`
// (--no-springs) turns them off.
struct SpringsChoice {
  std::string file;
  bool off = false;
  // The springs file that applies to `model`; empty for none.
  std::string fileFor(const face::FaceModel& model) const {
    return off ? std::string() : !file.empty() ? file : model.springs_file;
  }
};

class PlayedFace {
 public:
  // Loads `spec` ("default" or a model file): a morph-target face when loadMorphFace finds one,
  // else loadFaceModel with its influence regions built. The loaders' warnings go to stderr, one
  // line each ("warning: ..."). Throws what the loaders throw, and InputError when the shipped map
  // cannot be read. `springs`: which springs file (face/offline/spring_fit.h) the FDP face's deformer
  // applies (SpringsChoice); InputError for --springs FILE on a morph-target face, which has no FDPs.
  explicit PlayedFace(const std::string& spec, const SpringsChoice& springs = {});
  ~PlayedFace();

  const face::FaceModel& model() const;
  // The springs file the FDP face's deformer applies (SpringsChoice::fileFor); empty for none.
  const std::string& springsFile() const { return springs_file_; }
  // The morph-target face, or nullptr for an FDP face.
  const face::MorphFace* morphFace() const { return morph_.get(); }

  // Poses `renderer` (built on model()) from one frame of low-level FAPs (FAPU; slots 0 and 1
  // ignored). No allocation.
  void pose(const face::FapValues& faps, render::FaceRenderer& renderer);
  // Poses `renderer` from ARKit weights in kArkitBlendshapeNames order. No allocation.
  void poseArkit(std::span<const float, face::kArkitBlendshapeCount> weights, render::FaceRenderer& renderer);
  // The ARKit weights of the last pose (solved from FAPs, or as given).
  const face::ArkitWeights& lastArkitWeights() const { return arkit_; }
  // The portrait of a morph-target face, which has no feature points: the box of the vertices its
  // targets move (more than a twentieth of each target's largest offset), from the chin up to the
  // brows, raised by 45 % of that height for the skull (within the model's bounds). nullopt for an
  // FDP face (the renderer frames it by its FDPs) or a face whose targets move nothing.
  std::optional<render::Camera> framing(float aspect) const;
  // Restarts the temporal smoothing (between unrelated sequences).
  void reset() { solve_.reset(); }

 private:
  void uploadMorph(render::FaceRenderer& renderer);

  std::string springs_file_;
  std::unique_ptr<face::FaceModel> fdp_model_;
  std::unique_ptr<face::FaceDeformer> deformer_;
  std::shared_ptr<const face::MorphFace> morph_;
  std::unique_ptr<face::MorphPoser> poser_;
  std::optional<face::ArkitFapMap> map_;
  face::ArkitSolveState solve_;
  face::ArkitWeights arkit_{};
  face::MorphBinding arkit_binding_, oculus_binding_;
  // Oculus-only faces: per viseme, its ARKit weights; and the normal equations of fitting them.
  face::VisemeBlendFit oculus_fit_;  // over the visemes' ARKit weights
  std::array<float, face::kOculusVisemeCount> oculus_{};
  std::vector<float> face_weights_;
  face::FapValues faps_{};
};

// `sequence` played on `face` into `output` with `wav` (render::renderVideo's job): each frame's
// low-level FAPs (high-level FAPs 1 and 2 ignored) posed by PlayedFace::pose.
render::VideoStats renderPlayedVideo(PlayedFace& face, const face::FapSequence& sequence,
                                     const std::filesystem::path& wav, const std::filesystem::path& output,
                                     const render::VideoOptions& options);

// A glTF weights animation (readGltfWeightsAnimation) sampled at `fps` from 0 to its last key,
// ARKit-named weights (findArkitBlendshape) posed by PlayedFace::poseArkit. Names that are not
// ARKit's are listed on stderr, once, and ignored.
render::VideoStats renderArkitTrackVideo(PlayedFace& face, const face::offline::GltfWeightsTrack& track,
                                         double fps, const std::filesystem::path& wav,
                                         const std::filesystem::path& output,
                                         const render::VideoOptions& options);

struct GltfExportStats {
  std::size_t targets = 0;   // morph targets written
  std::size_t frames = 0;    // animation keys
  double max_weight = 0;     // the largest weight of the animation
  std::string face = "fdp";  // "fdp": ARKit targets posed on an FDP face; "morph": the face's own
  nlohmann::ordered_json json(const std::string& file) const;
};

// `mien say --gltf` and `mien fap export-gltf`: `sequence` played on `model_spec` written as a GLB
// (face/offline/morph_loader.h writeMorphGltf). An FDP face gets ARKit's 52 targets, each the face
// posed by that blendshape's row of the shipped map (poseArkitTargets); a morph-target face keeps
// its own targets. Each frame's weights are the map's bounded least-squares solve of its FAPs
// (temporal smoothing on), scattered onto the targets by name.
GltfExportStats exportMorphGltf(const std::string& model_spec, const face::FapSequence& sequence,
                                const std::filesystem::path& output);

}  // namespace mien::agent::cli
