// `mien render`: a FAP file (plus its WAV) to an MP4 of the face, headless (EGL, no X server).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "agent/cli/commands.h"
#include "agent/cli/played_face.h"
#include "config/error.h"
#include "face/fap_file.h"
#include "face/offline/morph_loader.h"
#include "render/video.h"

namespace mien::agent::cli {
namespace {

// A one-line progress bar on stderr, redrawn in place: [#####.....] 120/250 frames, 2.1 s
class ProgressBar {
 public:
  explicit ProgressBar(bool enabled) : enabled_(enabled), start_(std::chrono::steady_clock::now()) {}
  void operator()(std::size_t done, std::size_t total) {
    if (!enabled_ || total == 0) return;
    constexpr std::size_t kWidth = 30;
    const std::size_t filled = done * kWidth / total;
    // Redraw at most every 2% (and at the end) so a fast render is not slowed by the terminal.
    if (done != total && filled == last_ && done - last_done_ < total / 50 + 1) return;
    last_ = filled;
    last_done_ = done;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fprintf(stderr, "\r[%s%s] %zu/%zu frames, %.1f s", std::string(filled, '#').c_str(),
                 std::string(kWidth - filled, '.').c_str(), done, total, seconds);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
  std::size_t last_ = static_cast<std::size_t>(-1), last_done_ = 0;
};

void addRender(CLI::App& app) {
  struct Options {
    std::string fap, wav, output, model = "default", png_dir, progress = "auto";
    int width = 512, height = 512, msaa = 0, crf = 20, fps = 30;
  };
  auto options = std::make_shared<Options>();
  auto* render = app.add_subcommand("render", "Render a FAP file (and its WAV) to an MP4 of the face, headless");
  render
      ->add_option(
          "FAP", options->fap,
          "MPEG-4 .fap file that animates the face, or a .glb/.gltf whose weights animation (ARKit-named "
          "morph targets) does")
      ->required();
  render->add_option("--wav", options->wav,
                     "Sound to mux as AAC, aligned with frame 0 (the video covers all of it)");
  render->add_option("-o,--output", options->output, "MP4 to write (H.264 + AAC)")->check(outputFile());
  render
      ->add_option(
          "--model", options->model,
          "\"default\" (the shipped scanned head), \"procedural\" or a .gltf, .glb, .obj, .fdp or .wrl file; a glTF "
          "with ARKit or Oculus morph targets and no FDP sidecar plays by weights")
      ->capture_default_str();
  render
      ->add_option("--fps", options->fps,
                   "Frames per second of a weights animation (FAP files give their own)")
      ->capture_default_str()
      ->check(CLI::Range(1, 240));
  render->add_option("--width", options->width, "Frame width in pixels (even)")->capture_default_str()->check(CLI::Range(2, 4096));
  render->add_option("--height", options->height, "Frame height in pixels (even)")->capture_default_str()->check(CLI::Range(2, 4096));
  render->add_option("--msaa", options->msaa, "Multisampling: 0 (off) or up to 4 (about 3x slower on llvmpipe)")
      ->capture_default_str()
      ->check(CLI::Range(0, 4));
  render->add_option("--crf", options->crf, "x264 quality, 0..51, lower is better")
      ->capture_default_str()
      ->check(CLI::Range(0, 51));
  render->add_option("--png-dir", options->png_dir, "Also write every frame as DIR/frame_00000.png ...")
      ->check(outputFolder());
  render
      ->add_option("--progress", options->progress,
                   "Progress bar on stderr: auto (when it is a terminal), always, never")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "always", "never"}));
  render->footer("Prints a JSON summary on stdout. Needs ffmpeg on PATH for MP4 output.");
  render->callback([options] {
    if (options->output.empty() && options->png_dir.empty())
      throw InputError(errorText("agent::render", "destination", "-o OUT.mp4 or --png-dir DIR", "neither"));
    PlayedFace played(options->model);
    const std::string extension = std::filesystem::path(options->fap).extension().string();
    const bool weights =
        extension == ".glb" || extension == ".gltf" || extension == ".GLB" || extension == ".GLTF";
    face::FapSequence sequence;
    face::offline::GltfWeightsTrack track;
    if (weights)
      track = face::offline::readGltfWeightsAnimation(options->fap);
    else
      sequence = readFapFileWarning(options->fap);

    render::VideoOptions video;
    video.width = options->width;
    video.height = options->height;
    video.samples = options->msaa;
    video.encoder.crf = options->crf;
    video.png_dir = options->png_dir;
    const bool show = options->progress == "always" || (options->progress == "auto" && isatty(STDERR_FILENO));
    video.progress = ProgressBar(show);
    const render::VideoStats stats =
        weights ? renderArkitTrackVideo(played, track, options->fps, options->wav, options->output, video)
                : renderPlayedVideo(played, sequence, options->wav, options->output, video);

    nlohmann::ordered_json out;
    out["output"] = options->output;
    out["frames"] = stats.frames;
    out["fps"] = weights ? static_cast<double>(options->fps) : sequence.fps;
    out["face"] = played.morphFace() ? "morph" : "fdp";
    out["duration"] = stats.duration;
    out["audio_duration"] = stats.audio_duration;
    out["seconds"] = stats.total_seconds;
    std::cout << out.dump() << "\n";
  });
}

}  // namespace

void addRenderCommands(CLI::App& app) { addRender(app); }

}  // namespace mien::agent::cli
