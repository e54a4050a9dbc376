// The last step of `mien say` and `mien script run`: a FAP sequence and its WAV, played on a face
// model and written to an MP4 (H.264 + AAC) by render/ (agent/cli/say.cpp).
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "agent/cli/played_face.h"
#include "face/fap_file.h"
#include "render/video.h"

namespace mien::agent::cli {

struct FaceVideoRequest {
  std::string model = "default";  // "default" or a face model file (face::offline::loadFaceModel)
  int size = 512;                 // frame width and height, pixels
  bool progress = false;          // a progress bar on stderr (also when stderr is a terminal)
  std::string_view label = "mien";
  SpringsChoice springs;  // an FDP face's spring correction: its own unless told otherwise
};

// Builds the model's influence regions, then renders `sequence` with `wav` into `video`. Warnings
// of the loader go to stderr. Throws what loadFaceModel and renderVideo throw.
render::VideoStats renderFaceVideo(const FaceVideoRequest& request, const face::FapSequence& sequence,
                                   const std::filesystem::path& wav, const std::filesystem::path& video);

// `video` with its extension replaced: OUT.mp4 -> OUT.fap.
std::filesystem::path besideVideo(const std::filesystem::path& video, std::string_view extension);

}  // namespace mien::agent::cli
