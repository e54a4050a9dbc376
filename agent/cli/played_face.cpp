#include "agent/cli/played_face.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>

#include "agent/cli/commands.h"
#include "config/error.h"
#include "face/high_level.h"

#include "face/offline/arkit_fit.h"
#include "face/offline/face_loader.h"
#include "face/offline/influence_builder.h"
#include "face/offline/morph_loader.h"
#include "face/offline/spring_fit.h"
#include "render/video.h"
#include "speech/speech_config.h"

namespace mien::agent::cli {
namespace {

// Temporal smoothing of the exported weights (ArkitSolveOptions::temporal): a baked animation
// is played back as it is, so it is smoothed once here.
constexpr float kExportTemporal = 0.05f;

}  // namespace

PlayedFace::PlayedFace(const std::string& spec, const SpringsChoice& springs) {
  std::vector<std::string> warnings;
  morph_ = face::offline::loadMorphFace(spec, &warnings);
  if (!morph_) {
    fdp_model_ = std::make_unique<face::FaceModel>(face::offline::loadFaceModel(spec, &warnings));
  }
  for (const std::string& warning : warnings) std::cerr << "warning: " << warning << "\n";
  map_.emplace(face::offline::loadArkitFapRows(face::offline::shippedArkitFapFile()));
  if (!morph_) {
    const face::InfluenceTable table = face::offline::buildInfluence(*fdp_model_);
    springs_file_ = springs.fileFor(*fdp_model_);
    deformer_ = springs_file_.empty()
                    ? std::make_unique<face::FaceDeformer>(*fdp_model_, table)
                    : std::make_unique<face::FaceDeformer>(*fdp_model_, table,
                                                           face::offline::loadSprings(springs_file_));
    return;
  }
  if (!springs.file.empty()) {
    throw InputError(errorText("agent::PlayedFace", "--springs " + springs.file + " for model " + spec,
                               "a face with feature points", "a morph-target face"));
  }
  poser_ = std::make_unique<face::MorphPoser>(morph_);
  face_weights_.assign(morph_->targetCount(), 0.0f);
  arkit_binding_ = face::offline::bindArkitBlendshapes(*morph_);
  oculus_binding_ = face::offline::bindOculusVisemes(*morph_);
  if (arkit_binding_.bound() == 0 && oculus_binding_.bound() > 0) {
    const auto targets = speech::loadVisemeConfig(speech::shippedSpeechDir() / "visemes.yaml").targets();
    oculus_fit_ = face::VisemeBlendFit(face::oculusVisemeWeights(*map_, targets));
  }
}

PlayedFace::~PlayedFace() = default;

const face::FaceModel& PlayedFace::model() const {
  return morph_ ? morph_->model() : *fdp_model_;
}

void PlayedFace::pose(const face::FapValues& faps, render::FaceRenderer& renderer) {
  if (!morph_) {
    deformer_->apply(faps);
    render::uploadPose(renderer, *deformer_, faps);
    return;
  }
  map_->fapsToWeights(faps, arkit_, solve_);
  uploadMorph(renderer);
}

void PlayedFace::poseArkit(std::span<const float, face::kArkitBlendshapeCount> weights,
                           render::FaceRenderer& renderer) {
  std::copy(weights.begin(), weights.end(), arkit_.begin());
  if (!morph_) {
    map_->weightsToFaps(weights, faps_);
    deformer_->apply(faps_);
    render::uploadPose(renderer, *deformer_, faps_);
    return;
  }
  uploadMorph(renderer);
}

void PlayedFace::uploadMorph(render::FaceRenderer& renderer) {
  if (arkit_binding_.bound() > 0) {
    arkit_binding_.scatter(arkit_, face_weights_);
  } else if (oculus_binding_.bound() > 0) {
    // The viseme weights whose ARKit weights come closest to these, warm-started from the last frame.
    oculus_fit_.solve(arkit_, oculus_);
    oculus_binding_.scatter(oculus_, face_weights_);
  }
  poser_->apply(face_weights_);
  for (std::size_t m = 0; m < poser_->meshCount(); ++m)
    renderer.upload(m, poser_->positions(m), poser_->normals(m));
}

nlohmann::ordered_json GltfExportStats::json(const std::string& file) const {
  nlohmann::ordered_json out;
  out["file"] = file;
  out["face"] = face;
  out["targets"] = targets;
  out["frames"] = frames;
  out["max_weight"] = max_weight;
  return out;
}

GltfExportStats exportMorphGltf(const std::string& model_spec, const face::FapSequence& sequence,
                                const std::filesystem::path& output) {
  std::vector<std::string> warnings;
  std::shared_ptr<const face::MorphFace> morph = face::offline::loadMorphFace(model_spec, &warnings);
  for (const std::string& warning : warnings) std::cerr << "warning: " << warning << "\n";
  const face::ArkitFapMap map(face::offline::loadArkitFapRows(face::offline::shippedArkitFapFile()),
                              {.temporal = kExportTemporal});
  GltfExportStats stats;
  if (!morph) {
    const face::FaceModel model = face::offline::loadFaceModel(model_spec);
    morph = std::make_shared<const face::MorphFace>(
        face::offline::poseArkitTargets(model, face::offline::buildInfluence(model), map.rows()));
  } else {
    stats.face = "morph";
  }
  const face::MorphBinding binding = face::offline::bindArkitBlendshapes(*morph);
  face::offline::MorphAnimation animation{.fps = sequence.fps};
  animation.weights.assign(std::max<std::size_t>(sequence.frames.size(), 1) * morph->targetCount(), 0.0f);
  face::ArkitSolveState state;
  face::ArkitWeights weights{};
  const face::HighLevelTables no_high_level{};
  for (std::size_t k = 0; k < sequence.frames.size(); ++k) {
    map.fapsToWeights(face::expandHighLevel(sequence.frames[k], no_high_level), weights, state);
    binding.scatter(weights,
                    std::span(animation.weights).subspan(k * morph->targetCount(), morph->targetCount()));
  }
  for (float w : animation.weights) stats.max_weight = std::max<double>(stats.max_weight, w);
  if (output.has_parent_path()) makeFolders(output.parent_path(), "the GLB to write");
  face::offline::writeMorphGltf(output, *morph, &animation);
  stats.targets = morph->targetCount();
  stats.frames = animation.weights.size() / std::max<std::size_t>(morph->targetCount(), 1);
  return stats;
}

std::optional<render::Camera> PlayedFace::framing(float aspect) const {
  if (!morph_) return std::nullopt;
  const face::FaceModel& model = morph_->model();
  glm::vec3 low(std::numeric_limits<float>::max()), high(std::numeric_limits<float>::lowest());
  glm::vec3 model_low = low, model_high = high;
  std::vector<float> largest(morph_->targetCount(), 0.0f);
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    for (const glm::vec3& p : model.meshes[m].positions) {
      model_low = glm::min(model_low, p);
      model_high = glm::max(model_high, p);
    }
    for (const face::MeshMorphTarget& target : morph_->meshTargets(m))
      for (const face::MorphDelta& delta : target.deltas)
        largest[target.target] = std::max(largest[target.target], glm::length(delta.offset));
  }
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    for (const face::MeshMorphTarget& target : morph_->meshTargets(m)) {
      for (const face::MorphDelta& delta : target.deltas) {
        if (!(glm::length(delta.offset) > 0.05f * largest[target.target])) continue;
        const glm::vec3& p = model.meshes[m].positions[delta.vertex];
        low = glm::min(low, p);
        high = glm::max(high, p);
      }
    }
  }
  if (!(low.x < high.x && low.y < high.y)) return std::nullopt;
  const float top = std::min(high.y + 0.45f * (high.y - low.y), model_high.y);
  return render::frameRegion(low, glm::vec3(high.x, top, high.z), 0.5f * (low.x + high.x), low.y, top,
                             aspect);
}

namespace {

// The options with the morph face's framing when they set none.
render::VideoOptions framedOptions(const PlayedFace& face, const render::VideoOptions& options) {
  render::VideoOptions framed = options;
  if (!framed.camera)
    framed.camera = face.framing(static_cast<float>(options.width) / static_cast<float>(options.height));
  return framed;
}

}  // namespace

render::VideoStats renderPlayedVideo(PlayedFace& face, const face::FapSequence& sequence,
                                     const std::filesystem::path& wav, const std::filesystem::path& output,
                                     const render::VideoOptions& options) {
  const face::HighLevelTables no_high_level{};
  const render::VideoJob job{.frame_count = sequence.frames.size(),
                             .fps = sequence.fps,
                             .wav = wav,
                             .output = output,
                             .pose = [&](std::size_t frame, render::FaceRenderer& renderer) {
                               face.pose(face::expandHighLevel(sequence.frames[frame], no_high_level),
                                         renderer);
                             }};
  return render::renderVideo(face.model(), job, framedOptions(face, options));
}

render::VideoStats renderArkitTrackVideo(PlayedFace& face, const face::offline::GltfWeightsTrack& track,
                                         double fps, const std::filesystem::path& wav,
                                         const std::filesystem::path& output,
                                         const render::VideoOptions& options) {
  std::vector<int> canonical;  // per track weight: its ARKit index, or -1
  std::vector<std::string> ignored;
  for (const std::string& name : track.names) {
    const auto b = face::findArkitBlendshape(name);
    canonical.push_back(b ? static_cast<int>(*b) : -1);
    if (!b) ignored.push_back(name.empty() ? "(unnamed)" : name);
  }
  if (!ignored.empty())
    std::cerr << "warning: weights of " << joinNames(ignored) << " are not ARKit blendshapes: ignored\n";
  std::vector<float> sample(track.names.size());
  face::ArkitWeights weights{};
  const auto frames = static_cast<std::size_t>(std::floor(track.times.back() * fps + 1e-6)) + 1;
  const render::VideoJob job{.frame_count = frames,
                             .fps = fps,
                             .wav = wav,
                             .output = output,
                             .pose = [&](std::size_t frame, render::FaceRenderer& renderer) {
                               track.sample(static_cast<double>(frame) / fps, sample);
                               weights.fill(0.0f);
                               for (std::size_t k = 0; k < sample.size(); ++k)
                                 if (canonical[k] >= 0)
                                   weights[static_cast<std::size_t>(canonical[k])] = sample[k];
                               face.poseArkit(weights, renderer);
                             }};
  return render::renderVideo(face.model(), job, framedOptions(face, options));
}

}  // namespace mien::agent::cli
