// `mien capture import`: performances captured elsewhere as MPEG-4 FAP files: ARKit weights from a
// Live Link Face CSV (face/offline/live_link.h) or from the weights animation of a glTF whose morph
// targets are ARKit-named (face/offline/morph_loader.h), or optical marker trajectories (TRC or CSV)
// mapped to a model's feature points (face/offline/marker_capture.h).
#include <bitset>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>

#include <nlohmann/json.hpp>

#include "agent/cli/commands.h"
#include "agent/cli/config_kinds.h"
#include "config/error.h"
#include "config/paths.h"
#include "face/arkit.h"
#include "face/fap_file.h"
#include "face/offline/arkit_fit.h"
#include "face/offline/face_loader.h"
#include "face/offline/live_link.h"
#include "face/offline/marker_capture.h"
#include "face/offline/morph_loader.h"

namespace mien::agent::cli {
namespace {

bool isGltf(const std::filesystem::path& file) {
  const std::string extension = file.extension().string();
  return extension == ".glb" || extension == ".gltf";
}

// The weights animation of a glTF as FAPs: the track sampled at frame k / fps for k = 0 .. the
// last key's frame (floor(last key time * fps) + 1 frames), each frame's ARKit weights (targets
// named otherwise are ignored, and listed) through the map. Every FAP that the row of a blendshape
// in the track moves is masked in every frame, as liveLinkToFaps does.
face::FapSequence gltfWeightsToFaps(const face::offline::GltfWeightsTrack& track,
                                    const face::ArkitFapMap& map, double fps,
                                    std::vector<std::string>& ignored) {
  std::vector<int> canonical;  // per track weight: its ARKit index, or -1
  std::bitset<face::kFapCount> mask;
  for (const std::string& name : track.names) {
    const auto b = face::findArkitBlendshape(name);
    canonical.push_back(b ? static_cast<int>(*b) : -1);
    if (!b) {
      ignored.push_back(name.empty() ? "(unnamed)" : name);
      continue;
    }
    for (std::size_t i = 2; i < face::kFapCount; ++i)
      if (map.rows()[*b][i] != 0) mask.set(i);
  }
  face::FapSequence sequence;
  sequence.fps = fps;
  const auto frames = static_cast<std::size_t>(std::floor(track.times.back() * fps + 1e-6)) + 1;
  std::vector<float> sample(track.names.size());
  face::ArkitWeights weights{};
  face::FapValues faps{};
  sequence.frames.resize(frames);
  for (std::size_t k = 0; k < frames; ++k) {
    track.sample(static_cast<double>(k) / fps, sample);
    weights.fill(0.0f);
    for (std::size_t i = 0; i < sample.size(); ++i)
      if (canonical[i] >= 0) weights[static_cast<std::size_t>(canonical[i])] = sample[i];
    map.weightsToFaps(weights, faps);
    face::FapFrame& frame = sequence.frames[k];
    frame.mask = mask;
    for (std::size_t i = 0; i < face::kFapCount; ++i) frame.values[i] = mask[i] ? faps[i] : 0.0f;
  }
  return sequence;
}

// What `mien capture import` was given.
struct CaptureImportOptions {
  std::string input, output, map, model, sidecar, markers;
  double fps = 60;
  std::size_t neutral_frame = 0;
};

// The summary every import prints first: the input, its format, the frames written and their rate.
nlohmann::ordered_json importSummary(const CaptureImportOptions& options, const char* format,
                                     const face::FapSequence& sequence) {
  nlohmann::ordered_json out;
  out["input"] = options.input;
  out["format"] = format;
  out["frames"] = sequence.frames.size();
  out["fps"] = sequence.fps;
  return out;
}

void importMarkerTake(const CaptureImportOptions& options) {
  if (options.model.empty()) {
    throw InputError(errorText("agent::capture import", "--markers", "--model MODEL too", "no --model"));
  }
  const face::offline::MarkerMap map = face::offline::loadMarkerMap(options.markers);
  face::offline::FaceLoadOptions load;
  load.fdp_sidecar = options.sidecar;
  const face::FaceModel model = face::offline::loadFaceModel(options.model, load, nullptr);
  const face::offline::MarkerTake take = face::offline::readMarkerFile(options.input);
  face::offline::MarkerImport result = face::offline::importMarkers(take, map, model, options.neutral_frame);
  result.faps.name = std::filesystem::path(options.input).stem().string();
  face::writeFapFile(options.output, result.faps);
  nlohmann::ordered_json out = importSummary(options, "markers", result.faps);
  out["faps"] = result.faps.fapsUsed();
  out["stable_fit_rms_mm"] = result.fit_rms_mm;
  nlohmann::ordered_json filled = nlohmann::ordered_json::object();
  for (const auto& [name, count] : result.filled) filled[name] = count;
  out["gaps_filled"] = filled;
  out["unmapped"] = result.unmapped;
  out["fap_file"] = options.output;
  std::cout << out.dump() << "\n";
}

void importArkitWeights(const CaptureImportOptions& options) {
  const face::ArkitFapMap map(face::offline::loadArkitFapRows(
      options.map.empty() ? face::offline::shippedArkitFapFile() : std::filesystem::path(options.map)));
  face::FapSequence sequence;
  nlohmann::ordered_json specific;
  const char* format = "live-link-face";
  if (isGltf(options.input)) {
    const face::offline::GltfWeightsTrack track = face::offline::readGltfWeightsAnimation(options.input);
    std::vector<std::string> ignored;
    sequence = gltfWeightsToFaps(track, map, options.fps, ignored);
    format = "gltf-weights";
    specific["targets"] = track.names.size();
    specific["ignored"] = ignored;
  } else {
    const face::offline::LiveLinkTake take = face::offline::readLiveLinkCsv(options.input);
    sequence = face::offline::liveLinkToFaps(take, map, options.fps);
    specific["head"] = take.has_head;
    specific["eyes"] = take.has_eyes;
  }
  sequence.name = std::filesystem::path(options.input).stem().string();
  face::writeFapFile(options.output, sequence);
  nlohmann::ordered_json out = importSummary(options, format, sequence);
  for (const auto& [key, value] : specific.items()) out[key] = value;
  out["faps"] = sequence.fapsUsed();
  out["fap_file"] = options.output;
  std::cout << out.dump() << "\n";
}

}  // namespace

void addCaptureCommands(CLI::App& app) {
  auto* capture = app.add_subcommand("capture", "Import captured performances as MPEG-4 FAP files");
  capture->require_subcommand(1);
  auto options = std::make_shared<CaptureImportOptions>();
  auto* import_command = capture->add_subcommand(
      "import",
      "A Live Link Face CSV or a glTF's weights animation (ARKit weights), or marker trajectories with "
      "--markers, as a .fap file");
  import_command
      ->add_option("INPUT", options->input,
                   "A Live Link Face CSV (face/offline/live_link.h), a .glb/.gltf with an ARKit-named "
                   "weights animation, "
                   "or with --markers a .trc or .csv of markers")
      ->required();
  import_command->add_option("-o,--output", options->output, "The .fap file to write")
      ->required()
      ->check(outputFile());
  import_command->add_option("--arkit-map", options->map,
                             "The ARKit -> FAP map (default: config/faces/arkit_faps.yaml)");
  import_command
      ->add_option(
          "--fps", options->fps,
          "Frame rate of the take (Live Link Face records at 60); a glTF animation is resampled at it")
      ->check(finiteNumber(1.0, 1000.0))
      ->capture_default_str();
  import_command->add_option(
      "--markers", options->markers,
      "MAP.yaml: marker -> FDP and the stable markers (config/examples/capture/markers-27.yaml)");
  import_command->add_option("--model", options->model,
                             "With --markers: the model whose FDPs and FAPU the FAPs are in");
  import_command->add_option("--fdp-sidecar", options->sidecar, "FDP sidecar JSON of the model");
  import_command
      ->add_option("--neutral-frame", options->neutral_frame, "With --markers: the frame of the neutral face")
      ->check(wholeNumber(0, std::numeric_limits<std::int32_t>::max()))
      ->capture_default_str();
  import_command->footer(
      "Weights become FAPs through the map measured on the ICT FaceKit (face/arkit.h); HeadYaw/Pitch/Roll\n"
      "become FAPs 49, 48, 50 and the eye angles FAPs 23-26. A glTF animation is sampled at --fps from 0 to\n"
      "its last key. Markers: the head's rigid motion (Kabsch on the stable markers) becomes FAPs 48-50,\n"
      "the rest the FAPs of each marker's FDP in the model's FAPU.\n"
      "Prints frames, FAPs used, gaps filled and markers left out as JSON.");
  import_command->callback([options] {
    if (!options->markers.empty()) {
      importMarkerTake(*options);
    } else {
      importArkitWeights(*options);
    }
  });
}

void addCaptureConfigKinds(ConfigKinds& kinds) {
  kinds.add(
      {"capture-markers", "marker -> FDP map of an optical capture (mien capture import --markers)",
       [] {
         // An empty map is not a valid one (3 stable markers at least): the dump is the example.
         return config::dump(
             face::offline::loadMarkerMap(config::shippedConfigDir() / "examples" / "capture" /
                                          "markers-27.yaml"),
             "mien capture markers: which FDP each marker sits on, which move with the head.\n"
             "This is config/examples/capture/markers-27.yaml; rename the markers to your take's labels.");
       },
       [](const std::filesystem::path& file) { face::offline::loadMarkerMap(file); }});
}

}  // namespace mien::agent::cli
