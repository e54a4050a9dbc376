#include "render/video.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>
#include <vector>

#include "config/error.h"
#include "render/gl_context.h"
#include "render/offscreen.h"

namespace mien::render {
namespace {

std::uint32_t le32(const unsigned char* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}
std::uint16_t le16(const unsigned char* p) {
  return static_cast<std::uint16_t>(p[0] | p[1] << 8);
}

// Single quotes for /bin/sh: ' becomes '\''.
std::string shellQuote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

std::string readAll(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  std::ostringstream text;
  text << stream.rdbuf();
  std::string out = text.str();
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

}  // namespace

WavInfo readWavInfo(const std::filesystem::path& file) {
  const auto fail = [&](const std::string& what, const std::string& expected,
                        const std::string& got) -> WavInfo {
    throw InputError(errorText("render::readWavInfo", what + " of " + file.string(), expected, got));
  };
  std::ifstream stream(file, std::ios::binary);
  if (!stream) throw InputError(errorText("render::readWavInfo", "cannot open " + file.string()));
  unsigned char header[12];
  if (!stream.read(reinterpret_cast<char*>(header), 12)) return fail("header", "12 bytes", "a shorter file");
  if (std::memcmp(header, "RIFF", 4) != 0 || std::memcmp(header + 8, "WAVE", 4) != 0)
    return fail("header", "RIFF....WAVE",
                quote(std::string(reinterpret_cast<char*>(header), 4) + "...." +
                      std::string(reinterpret_cast<char*>(header) + 8, 4)));
  WavInfo info;
  bool have_format = false;
  const auto file_size = std::filesystem::file_size(file);
  while (true) {
    unsigned char chunk[8];
    if (!stream.read(reinterpret_cast<char*>(chunk), 8))
      return fail("chunks", "a \"data\" chunk", have_format ? "none" : "neither \"fmt \" nor \"data\"");
    const std::string id(reinterpret_cast<char*>(chunk), 4);
    std::uint64_t size = le32(chunk + 4);
    if (id == "fmt ") {
      if (size < 16) return fail("\"fmt \" chunk", "at least 16 bytes", std::to_string(size));
      std::vector<unsigned char> format(size);
      if (!stream.read(reinterpret_cast<char*>(format.data()), static_cast<std::streamsize>(size)))
        return fail("\"fmt \" chunk", std::to_string(size) + " bytes", "a shorter file");
      const int tag = le16(format.data());
      if (tag != 1 && tag != 3 && tag != 0xFFFE)
        return fail("audio format", "PCM (1), float (3) or extensible (65534)", std::to_string(tag));
      info.channels = le16(format.data() + 2);
      info.sample_rate = static_cast<int>(le32(format.data() + 4));
      info.bits_per_sample = le16(format.data() + 14);
      if (info.channels < 1 || info.sample_rate < 1 || info.bits_per_sample < 8 || info.bits_per_sample % 8)
        return fail("format", "channels >= 1, rate >= 1 Hz, whole bytes per sample",
                    std::to_string(info.channels) + " channels, " + std::to_string(info.sample_rate) +
                        " Hz, " + std::to_string(info.bits_per_sample) + " bits");
      have_format = true;
      if (size % 2) stream.ignore(1);
    } else if (id == "data") {
      if (!have_format) return fail("chunks", "\"fmt \" before \"data\"", "\"data\" first");
      const auto offset = static_cast<std::uint64_t>(stream.tellg());
      // Streaming writers leave 0xFFFFFFFF (or 0); the data then runs to the end of the file.
      if (size == 0xFFFFFFFFu || size == 0 || offset + size > file_size) size = file_size - offset;
      const std::uint64_t frame_bytes =
          static_cast<std::uint64_t>(info.channels) * (info.bits_per_sample / 8);
      info.frames = size / frame_bytes;
      return info;
    } else {
      stream.seekg(static_cast<std::streamoff>(size + (size % 2)), std::ios::cur);
    }
  }
}

VideoEncoder::VideoEncoder(const std::filesystem::path& output, int width, int height, double fps,
                           double duration, const std::filesystem::path& wav, const EncoderOptions& options) {
  if (width <= 0 || height <= 0 || width % 2 || height % 2)
    throw InputError(errorText("render::VideoEncoder", "frame size",
                               "positive even width and height (yuv420p)",
                               std::to_string(width) + "x" + std::to_string(height)));
  if (!(fps >= 1.0 && fps <= 240.0))
    throw InputError(errorText("render::VideoEncoder", "frame rate", "1..240 fps", numberText(fps)));
  frame_bytes_ = static_cast<std::size_t>(width) * height * 4;
  char name[] = "/tmp/mien-ffmpeg-XXXXXX";
  const int fd = mkstemp(name);
  if (fd < 0)
    throw RuntimeError(errorText("render::VideoEncoder", "cannot create a temporary log file in /tmp"));
  close(fd);
  log_ = name;

  char rate[32], length[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  std::snprintf(length, sizeof length, "%.6f", duration);
  std::string command =
      shellQuote(options.ffmpeg) + " -nostdin -y -hide_banner -loglevel error -f rawvideo -pix_fmt rgba -s " +
      std::to_string(width) + "x" + std::to_string(height) + " -framerate " + rate + " -i -";
  if (!wav.empty()) command += " -i " + shellQuote(wav.string());
  command += " -map 0:v";
  if (!wav.empty()) command += " -map 1:a -af apad -c:a aac -b:a " + std::to_string(options.audio_kbps) + "k";
  command += " -vf vflip -c:v libx264 -preset " + shellQuote(options.preset) + " -crf " +
             std::to_string(options.crf) + " -pix_fmt yuv420p -t " + length +
             " -movflags +faststart -f mp4 " + shellQuote(output.string()) + " 2>" +
             shellQuote(log_.string());
  // A dead ffmpeg must turn into a false from write(), not a SIGPIPE that kills us.
  std::signal(SIGPIPE, SIG_IGN);
  pipe_ = popen(command.c_str(), "w");
  if (!pipe_)
    throw RuntimeError(errorText("render::VideoEncoder", "cannot start " + options.ffmpeg,
                                 "a shell and ffmpeg", std::strerror(errno)));
  // A pipe that holds a whole frame lets the renderer run ahead while ffmpeg encodes (the default
  // 64 KB would make each write wait for ffmpeg). Best effort: the kernel may cap the size.
  fcntl(fileno(pipe_), F_SETPIPE_SZ, static_cast<int>(std::min<std::size_t>(frame_bytes_ * 2, 1 << 22)));
}

VideoEncoder::~VideoEncoder() {
  if (pipe_) pclose(pipe_);
  if (!log_.empty()) {
    std::error_code ignored;
    std::filesystem::remove(log_, ignored);
  }
}

bool VideoEncoder::write(std::span<const std::uint8_t> rgba) {
  if (!pipe_ || broken_ || rgba.size() != frame_bytes_) return false;
  if (std::fwrite(rgba.data(), 1, rgba.size(), pipe_) != rgba.size()) {
    broken_ = true;
    return false;
  }
  ++frames_;
  return true;
}

void VideoEncoder::finish() {
  if (!pipe_) return;
  const int status = pclose(pipe_);
  pipe_ = nullptr;
  const std::string log = readAll(log_);
  if (status != 0 || broken_) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    throw RuntimeError(errorText("render::VideoEncoder", "ffmpeg failed", "exit status 0",
                                 "status " + std::to_string(code) + (log.empty() ? "" : ": " + log)));
  }
}

VideoStats renderVideo(const face::FaceModel& model, const VideoJob& job, const VideoOptions& options) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  if (!(job.fps >= 1.0 && job.fps <= 240.0))
    throw InputError(errorText("render::renderVideo", "frame rate", "1..240 fps", numberText(job.fps)));
  if (job.output.empty() && options.png_dir.empty())
    throw InputError(
        errorText("render::renderVideo", "destination", "an output file or a PNG folder", "neither"));
  VideoStats stats;
  if (!job.wav.empty()) stats.audio_duration = readWavInfo(job.wav).duration();
  // Enough frames to cover the sound; the small epsilon keeps an exact fit from adding a frame.
  const auto audio_frames = static_cast<std::size_t>(std::ceil(stats.audio_duration * job.fps - 1e-6));
  stats.frames = std::max(job.frame_count, audio_frames);
  if (stats.frames == 0)
    throw InputError(errorText("render::renderVideo", "length of the video",
                               "at least one frame or some sound", "0 frames and no sound"));
  stats.duration = static_cast<double>(stats.frames) / job.fps;

  HeadlessContext context;
  FaceRenderer renderer(model, options.look);
  OffscreenTarget target(options.width, options.height, options.samples);
  const Camera camera = options.camera ? *options.camera
                                       : frameFace(model, static_cast<float>(options.width) /
                                                              static_cast<float>(options.height));
  std::optional<VideoEncoder> encoder;
  if (!job.output.empty())
    encoder.emplace(job.output, options.width, options.height, job.fps, stats.duration, job.wav,
                    options.encoder);
  if (!options.png_dir.empty()) {
    std::error_code error;
    std::filesystem::create_directories(options.png_dir, error);
    if (error) {
      throw InputError(errorText("render::renderVideo", "PNG folder \"" + options.png_dir.string() + "\"",
                                 "a folder that can be made", error.message()));
    }
  }

  // The render loop and the encoder overlap: frames go through a ring of kSlots buffers
  // (allocated here, once) to a writer thread that feeds ffmpeg's pipe and writes the PNGs, so
  // llvmpipe draws frame k + 1 while frame k is being piped and encoded.
  constexpr std::size_t kSlots = 3;
  std::vector<std::vector<std::uint8_t>> slots(kSlots, std::vector<std::uint8_t>(target.byteSize()));
  std::mutex mutex;
  std::condition_variable changed;
  std::size_t produced = 0, consumed = 0;    // frames handed over / written, guarded by `mutex`
  bool writer_failed = false, stop = false;  // guarded by `mutex`
  std::exception_ptr writer_error;
  std::thread writer([&] {
    RgbaImage image{options.width, options.height,
                    std::vector<std::uint8_t>(options.png_dir.empty() ? 0 : target.byteSize())};
    try {
      for (std::size_t frame = 0; frame < stats.frames; ++frame) {
        {
          std::unique_lock lock(mutex);
          changed.wait(lock, [&] { return produced > frame || stop; });
          if (produced <= frame) return;
        }
        const std::vector<std::uint8_t>& pixels = slots[frame % kSlots];
        bool ok = !encoder || encoder->write(pixels);  // false: finish() reports ffmpeg's reason
        if (ok && !options.png_dir.empty()) {
          const std::size_t row = static_cast<std::size_t>(options.width) * 4;
          for (int y = 0; y < options.height; ++y)
            std::memcpy(image.pixels.data() + static_cast<std::size_t>(y) * row,
                        pixels.data() + static_cast<std::size_t>(options.height - 1 - y) * row, row);
          char name[32];
          std::snprintf(name, sizeof name, "frame_%05zu.png", frame);
          writePng(options.png_dir / name, image);
        }
        std::lock_guard lock(mutex);
        consumed = frame + 1;
        if (!ok) writer_failed = true;
        changed.notify_all();
        if (!ok) return;
      }
    } catch (...) {
      std::lock_guard lock(mutex);
      writer_error = std::current_exception();
      writer_failed = true;
      changed.notify_all();
    }
  });

  // Stops and joins the writer on every way out of the loop, a throwing pose function included.
  struct JoinWriter {
    std::thread& thread;
    std::mutex& mutex;
    std::condition_variable& changed;
    bool& stop;
    void join() {
      {
        std::lock_guard lock(mutex);
        stop = true;
      }
      changed.notify_all();
      if (thread.joinable()) thread.join();
    }
    ~JoinWriter() { join(); }
  };
  JoinWriter join_writer{writer, mutex, changed, stop};

  double render_seconds = 0;
  for (std::size_t frame = 0; frame < stats.frames; ++frame) {
    {
      std::unique_lock lock(mutex);
      changed.wait(lock, [&] { return writer_failed || consumed + kSlots > frame; });
      if (writer_failed) break;
    }
    const auto frame_start = Clock::now();
    if (job.pose && frame < job.frame_count) job.pose(frame, renderer);
    target.bind();
    renderer.draw(camera, {options.width, options.height});
    target.readRgba(slots[frame % kSlots]);
    render_seconds += std::chrono::duration<double>(Clock::now() - frame_start).count();
    {
      std::lock_guard lock(mutex);
      produced = frame + 1;
    }
    changed.notify_all();
    if (options.progress) options.progress(frame + 1, stats.frames);
  }
  join_writer.join();  // waits for the last frames to reach ffmpeg
  if (writer_error) std::rethrow_exception(writer_error);
  if (encoder) encoder->finish();
  stats.render_seconds = render_seconds;
  stats.total_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return stats;
}

bool uploadPose(FaceRenderer& renderer, const face::FaceDeformer& deformer) {
  if (deformer.meshCount() != renderer.meshCount()) return false;
  renderer.setHeadPose(deformer.headRotation(), deformer.neckPivot());
  bool ok = true;
  for (std::size_t m = 0; m < deformer.meshCount(); ++m)
    ok = renderer.upload(m, deformer.positions(m), deformer.normals(m)) && ok;
  return ok;
}

bool uploadPose(FaceRenderer& renderer, const face::FaceDeformer& deformer, const face::FapValues& faps) {
  renderer.setPupilDilation(faps[29 - 1], faps[30 - 1]);
  return uploadPose(renderer, deformer);
}

VideoStats renderVideo(const face::FaceModel& model, const face::InfluenceTable& table,
                       const face::FapSequence& sequence, const std::filesystem::path& wav,
                       const std::filesystem::path& output, const VideoOptions& options,
                       const face::HighLevelTables& high_level) {
  face::FaceDeformer deformer(model, table);
  const VideoJob job{.frame_count = sequence.frames.size(),
                     .fps = sequence.fps,
                     .wav = wav,
                     .output = output,
                     .pose = [&](std::size_t frame, FaceRenderer& renderer) {
                       const face::FapValues faps = face::expandHighLevel(sequence.frames[frame], high_level);
                       deformer.apply(faps);
                       uploadPose(renderer, deformer, faps);
                     }};
  return renderVideo(model, job, options);
}

}  // namespace mien::render
