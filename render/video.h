// Headless video: frames rendered offscreen (EGL, no X server) and piped as raw RGBA into ffmpeg,
// which encodes H.264 and muxes the WAV as AAC into an MP4 (docs/platform.md §3). Rendering and
// encoding overlap: a writer thread feeds ffmpeg from a small ring of frame buffers.
//
// Audio alignment. Frame k is shown over [k / fps, (k + 1) / fps) seconds and the WAV starts at 0.
// The video gets ceil(audio seconds * fps) frames at least (the last pose is held past the end of
// the animation), and ffmpeg pads the audio with silence and cuts both streams at exactly
// frames / fps seconds (`-af apad -t`), instead of `-shortest`, which cuts at a packet boundary of
// whichever stream ends first and may drop the tail of the speech or leave frames without sound.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "face/deformer.h"
#include "face/face_model.h"
#include "face/fap_file.h"
#include "face/high_level.h"
#include "face/influence_table.h"
#include "render/face_renderer.h"

namespace mien::render {

// The header of a PCM WAV file.
struct WavInfo {
  int sample_rate = 0;  // Hz
  int channels = 0;
  int bits_per_sample = 0;
  std::uint64_t frames = 0;  // samples per channel
  double duration() const { return sample_rate > 0 ? static_cast<double>(frames) / sample_rate : 0.0; }
};

// Reads the RIFF header of a PCM WAV. Throws InputError naming the file and what is wrong.
WavInfo readWavInfo(const std::filesystem::path& file);

struct EncoderOptions {
  std::string ffmpeg = "ffmpeg";    // the program, found on PATH
  std::string preset = "veryfast";  // x264 preset
  int crf = 20;                     // x264 constant rate factor, 0..51 (lower is better)
  int audio_kbps = 128;             // AAC bit rate, kbit/s
};

// A running ffmpeg that turns raw bottom-up RGBA frames (and an optional WAV) into an MP4.
class VideoEncoder {
 public:
  // Starts ffmpeg. `duration` (seconds) is the length both streams are cut to; pass
  // frame_count / fps. An empty `wav` gives a video without sound. Throws RuntimeError when ffmpeg
  // cannot be started, InputError for a bad size or rate.
  VideoEncoder(const std::filesystem::path& output, int width, int height, double fps, double duration,
               const std::filesystem::path& wav, const EncoderOptions& options = {});
  ~VideoEncoder();  // closes the pipe if finish() was not called; ignores ffmpeg's status
  VideoEncoder(const VideoEncoder&) = delete;
  VideoEncoder& operator=(const VideoEncoder&) = delete;

  // Sends one frame of width * height * 4 bytes, bottom row first. Returns false when the size is
  // wrong or ffmpeg has gone away (finish() then reports why). Does not allocate.
  bool write(std::span<const std::uint8_t> rgba);
  // Closes the pipe and waits for ffmpeg. Throws RuntimeError with ffmpeg's own messages when it failed.
  void finish();
  std::size_t framesWritten() const { return frames_; }

 private:
  FILE* pipe_ = nullptr;
  std::filesystem::path log_;
  std::size_t frame_bytes_ = 0, frames_ = 0;
  bool broken_ = false;
};

struct VideoOptions {
  int width = 512;   // pixels
  int height = 512;  // pixels
  int samples = 0;   // MSAA samples, 0 for none (max 4 on llvmpipe; its cost: docs/performance.md)
  Look look;
  EncoderOptions encoder;
  std::filesystem::path png_dir;  // when set, each frame is also written as png_dir/frame_00000.png ...
  std::optional<Camera> camera;   // the framing; frameFace(model, width / height) when empty
  // Called after each frame with (frames done, total), e.g. for a progress bar.
  std::function<void(std::size_t, std::size_t)> progress;
};

// Poses the face for frame `index`: upload the deformed sub-meshes into `renderer`.
using PoseFunction = std::function<void(std::size_t index, FaceRenderer& renderer)>;

struct VideoJob {
  std::size_t frame_count = 0;   // animation frames; more are rendered (last pose held) to cover the WAV
  double fps = 25.0;             // frames per second
  std::filesystem::path wav;     // the sound; empty for none
  std::filesystem::path output;  // the .mp4; empty to write only PNG frames
  PoseFunction pose;             // may be empty: the neutral face
};

struct VideoStats {
  std::size_t frames = 0;     // frames rendered and encoded
  double duration = 0;        // seconds of video (frames / fps)
  double audio_duration = 0;  // seconds of the WAV, 0 without one
  double render_seconds = 0;  // wall time spent rendering and reading back
  double total_seconds = 0;   // wall time from start to the finished file
};

// Renders `job` headlessly: makes an EGL context, a FaceRenderer framed by frameFace() and an
// offscreen target, poses and draws each frame, and feeds ffmpeg. Throws InputError for a bad job
// (no frames and no sound, fps out of 1..240, a bad WAV) and RuntimeError when EGL or ffmpeg fail.
VideoStats renderVideo(const face::FaceModel& model, const VideoJob& job, const VideoOptions& options = {});

// Uploads every sub-mesh of the deformer's current pose, and turns the renderer's mouth bowl with
// the head (FaceRenderer::setHeadPose). Returns false when the deformer was built
// for another model than the renderer's (mesh count or a vertex count differs). Allocates nothing.
bool uploadPose(FaceRenderer& renderer, const face::FaceDeformer& deformer);
// The same, and the pupils from FAPs 29/30 of `faps` (the frame the deformer was applied with).
bool uploadPose(FaceRenderer& renderer, const face::FaceDeformer& deformer, const face::FapValues& faps);

// The usual job: `sequence` played on `model` through the influence deformer (face/deformer.h),
// frame k posed from sequence.frames[k] with its high-level FAPs 1 and 2 expanded through
// `high_level` (all-zero tables: only the low-level FAPs move the face), into `output` with `wav`
// (may be empty). The deformer is built once; each frame costs one apply() and one upload.
// Throws as renderVideo() does, and InputError when `table` was not built from `model`.
VideoStats renderVideo(const face::FaceModel& model, const face::InfluenceTable& table,
                       const face::FapSequence& sequence, const std::filesystem::path& wav,
                       const std::filesystem::path& output, const VideoOptions& options = {},
                       const face::HighLevelTables& high_level = {});

}  // namespace mien::render
