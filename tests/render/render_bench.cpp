// Benchmarks of the headless renderer and the video path.
//
//   BM_HeadlessFrame/<samples>/<per_pixel_skin>: one 512x512 frame of the head (deformer apply,
//     upload of every sub-mesh's positions and normals, draw, MSAA resolve, glReadPixels), the first
//     frame's shader JIT excluded. Goal: >= 150 fps on llvmpipe. Baseline in the same run: glClear +
//     readback of the same target. Quality figures: the share of the image the face covers (it must
//     be drawn, not just cleared) and diff_per_pixel, the mean |fast - reference| in 8-bit levels
//     of the last frame against the same pose with per-pixel skin lighting (Look::per_pixel_skin);
//     with per-vertex skin, golden_mean_diff and golden_share_over32: the neutral pose at 4x MSAA
//     against tests/render/golden/default_head_neutral.png, within render_test's tolerance (mean
//     under 1 level, under 0.1 % of the pixels over 32 levels). vertex_shader_runs and
//     fragment_shader_runs: what the last pose's draw cost llvmpipe's shader stages (its pipeline
//     statistics; fragments in whole 4x4 blocks, hidden ones included).
//     fps is wall time and suffers when other jobs share the 2 cores; cpu_ms (all threads) and
//     main_ms (the serial part) do not.
//   BM_HeadlessFrameIct/<samples>: the same frame of the ICT-FaceKit neutral head (26,719 vertices,
//     shared data: ict-facekit/generic_neutral_mesh.obj), its rest pose uploaded every frame (no
//     deformer: the renderer's cost on a scanned head's vertex count). Goal: >= 150 fps. Same
//     baseline and fps, cpu_ms and main_ms figures; quality figure: the face's share of the image.
//   BM_UtteranceToMp4/<fps>: 10 s of sound and a moving jaw to an H.264 + AAC MP4, wall time.
//     Goal: <= 4 s. Baseline in the same run: ffmpeg encoding the same number of blank frames with the
//     same WAV. Quality figure: mean |decoded - rendered| of one frame, in 8-bit levels.
//
//   BM_SayToMp4: the main job end to end, `mien say` of a ~10 s English utterance (espeak-ng,
//     emotion, timeline, influence build, deformer, render, ffmpeg), wall time of the process.
//     Goal: <= 4 s per 10 s of speech (wall_per_10s). Baseline in the same run: `mien speech say`
//     of the same text (TTS and lip-sync only). Checks: the MP4 holds ceil(audio * 25) frames and
//     all of the audio. Quality figure: seconds of speech.
//
// The head is the default head (config/faces/ict_head.obj, face/offline/ict_head.h), posed by the
// influence deformer with a talking jaw (open_jaw at 4 Hz, about a syllable rate) and lip corners.
#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "face/deformer.h"
#include "face/offline/face_loader.h"
#include "face/offline/influence_builder.h"
#include "render/face_renderer.h"
#include "render/gl_context.h"
#include "render/image.h"
#include "render/offscreen.h"
#include "render/video.h"
#include "tests/render/video_support.h"
#include "tests/support/benchmark_main.h"
#include "tests/support/shared_data.h"

namespace {

using namespace mien::render;
using Clock = std::chrono::steady_clock;

// CPU seconds of every thread of this process (llvmpipe rasterises on its own threads), which
// stays meaningful when other jobs share the cores.
double cpuSeconds(clockid_t clock) {
  timespec now{};
  clock_gettime(clock, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}
double processCpuSeconds() {
  return cpuSeconds(CLOCK_PROCESS_CPUTIME_ID);
}
// The calling thread only: the serial part (vertex processing and binning run here in llvmpipe).
double threadCpuSeconds() {
  return cpuSeconds(CLOCK_THREAD_CPUTIME_ID);
}

std::filesystem::path outputDir() {
  const auto dir = std::filesystem::path(MIEN_BINARY_DIR) / "tests/render/out";
  std::filesystem::create_directories(dir);
  return dir;
}

struct Head {
  mien::face::FaceModel model = mien::face::offline::loadFaceModel("default");
  mien::face::InfluenceTable table = mien::face::offline::buildInfluence(model);
};
const Head& head() {
  static const Head instance;
  return instance;
}

// Frame k of a talking face at `fps`: the jaw opens and closes at 4 Hz, the lip corners follow.
mien::face::FapValues talkingFrame(std::size_t k, double fps) {
  mien::face::FapValues values{};
  const double t = static_cast<double>(k) / fps;
  const auto open = static_cast<float>(0.5 - 0.5 * std::cos(2.0 * 3.14159265358979 * 4.0 * t));
  values[3 - 1] = 700.0f * open;                   // open_jaw, MNS
  values[6 - 1] = values[7 - 1] = 60.0f * open;    // stretch_l/r_cornerlip, MW
  values[12 - 1] = values[13 - 1] = 40.0f * open;  // raise_l/r_cornerlip, MNS
  return values;
}

double coverage(std::span<const std::uint8_t> rgba, std::span<const std::uint8_t> background) {
  std::size_t face = 0;
  for (std::size_t i = 0; i < rgba.size(); i += 4)
    if (rgba[i] != background[0] || rgba[i + 1] != background[1] || rgba[i + 2] != background[2]) ++face;
  return static_cast<double>(face) / static_cast<double>(rgba.size() / 4);
}

// What one draw() costs llvmpipe's shader stages, from its pipeline statistics: vertex shader
// runs, and fragment shader runs (llvmpipe counts whole 4x4 blocks, hidden ones included).
struct ShaderRuns {
  GLuint64 vertex = 0, fragment = 0;
};
ShaderRuns shaderRuns(const FaceRenderer& renderer, const Camera& camera, const OffscreenTarget& target) {
  GLuint queries[2] = {0, 0};
  glGenQueries(2, queries);
  target.bind();
  glBeginQuery(GL_VERTEX_SHADER_INVOCATIONS_ARB, queries[0]);
  glBeginQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB, queries[1]);
  renderer.draw(camera, {target.width(), target.height()});
  glEndQuery(GL_FRAGMENT_SHADER_INVOCATIONS_ARB);
  glEndQuery(GL_VERTEX_SHADER_INVOCATIONS_ARB);
  ShaderRuns runs;
  glGetQueryObjectui64v(queries[0], GL_QUERY_RESULT, &runs.vertex);
  glGetQueryObjectui64v(queries[1], GL_QUERY_RESULT, &runs.fragment);
  glDeleteQueries(2, queries);
  return runs;
}

void BM_HeadlessFrame(benchmark::State& state) {
  const int samples = static_cast<int>(state.range(0));
  const mien::face::FaceModel& model = head().model;
  mien::face::FaceDeformer deformer(model, head().table);
  HeadlessContext context;
  FaceRenderer renderer(model, Look{.per_pixel_skin = state.range(1) != 0});
  FaceRenderer reference(model, Look{.per_pixel_skin = true});
  OffscreenTarget target(512, 512, samples);
  std::vector<std::uint8_t> pixels(target.byteSize());
  const Camera camera = renderer.defaultCamera();
  std::size_t k = 0;
  const auto frame = [&] {
    deformer.apply(talkingFrame(k++, 25.0));
    uploadPose(renderer, deformer);
    target.bind();
    renderer.draw(camera, {512, 512});
    target.readRgba(pixels);
  };
  frame();  // shader JIT

  // Baseline: clear and read back the same target.
  const auto baseline_start = Clock::now();
  constexpr int kBaselineFrames = 30;
  for (int i = 0; i < kBaselineFrames; ++i) {
    target.bind();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    target.readRgba(pixels);
  }
  const double baseline =
      std::chrono::duration<double>(Clock::now() - baseline_start).count() / kBaselineFrames;

  const auto start = Clock::now();
  const double cpu_start = processCpuSeconds();
  const double thread_start = threadCpuSeconds();
  for (auto _ : state) {
    frame();
    benchmark::DoNotOptimize(pixels.data());
  }
  const double per_frame = std::chrono::duration<double>(Clock::now() - start).count() / state.iterations();
  const double cpu_per_frame = (processCpuSeconds() - cpu_start) / state.iterations();
  const double serial_per_frame = (threadCpuSeconds() - thread_start) / state.iterations();
  const std::uint8_t background[3] = {pixels[0], pixels[1], pixels[2]};  // corner pixel: the backdrop
  const double face_share = coverage(pixels, background);
  if (face_share < 0.2 || face_share > 0.8) state.SkipWithError("the face is not in the picture");
  const ShaderRuns runs = shaderRuns(renderer, camera, target);
  state.counters["vertex_shader_runs"] = static_cast<double>(runs.vertex);
  state.counters["fragment_shader_runs"] = static_cast<double>(runs.fragment);
  // The same (last) pose with per-pixel lighting.
  const RgbaImage fast = target.readImage();
  uploadPose(reference, deformer);
  target.bind();
  reference.draw(camera, {512, 512});
  const ImageDiff diff = compareImages(fast, target.readImage(), 32);
  if (diff.mean_abs > 1.5) state.SkipWithError("the fast shading strays from per-pixel lighting");
  state.counters["diff_per_pixel"] = diff.mean_abs;
  if (state.range(1) == 0) {
    // The neutral pose as render_test draws its golden frame (4x MSAA), within render_test's tolerance.
    deformer.apply(mien::face::FapValues{});
    uploadPose(renderer, deformer);
    OffscreenTarget golden_target(512, 512, 4);
    golden_target.bind();
    renderer.draw(camera, {512, 512});
    const ImageDiff golden =
        compareImages(golden_target.readImage(),
                      readPng(std::filesystem::path(MIEN_GOLDEN_DIR) / "default_head_neutral.png"), 32);
    if (golden.mean_abs >= 1.0 || golden.fraction_over >= 0.001)
      state.SkipWithError("the neutral frame strays from tests/render/golden/default_head_neutral.png");
    state.counters["golden_mean_diff"] = golden.mean_abs;
    state.counters["golden_share_over32"] = golden.fraction_over;
  }
  state.counters["fps"] = 1.0 / per_frame;
  state.counters["cpu_ms"] = 1e3 * cpu_per_frame;
  state.counters["main_ms"] = 1e3 * serial_per_frame;
  state.counters["face_share"] = face_share;
  state.counters["triangles"] = static_cast<double>(renderer.triangleCount());
  state.counters["x_clear_readback"] = per_frame / baseline;
  state.counters["meets_150fps"] = per_frame <= 1.0 / 150.0 ? 1 : 0;
}
BENCHMARK(BM_HeadlessFrame)
    ->ArgNames({"msaa", "per_pixel_skin"})
    ->Args({0, 0})
    ->Args({0, 1})
    ->Args({4, 0})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(1.0);

void BM_HeadlessFrameIct(benchmark::State& state) {
  const auto obj = mien::test::sharedData("ict-facekit/generic_neutral_mesh.obj");
  if (!obj) {
    // Skipped without the shared data; under CI that fails the run (tests/support's main).
    state.SkipWithError(
        (std::string(mien::test::kMissingSharedData) + " ict-facekit/generic_neutral_mesh.obj").c_str());
    return;
  }
  static const mien::face::FaceModel model = mien::face::offline::loadFaceModel(obj->string());
  HeadlessContext context;
  FaceRenderer renderer(model);
  OffscreenTarget target(512, 512, static_cast<int>(state.range(0)));
  std::vector<std::uint8_t> pixels(target.byteSize());
  const Camera camera = renderer.defaultCamera();
  std::size_t vertices = 0;
  for (const auto& mesh : model.meshes) vertices += mesh.positions.size();
  const auto frame = [&] {
    for (std::size_t m = 0; m < model.meshes.size(); ++m)
      renderer.upload(m, model.meshes[m].positions, model.meshes[m].normals);
    target.bind();
    renderer.draw(camera, {512, 512});
    target.readRgba(pixels);
  };
  frame();  // shader JIT
  const auto baseline_start = Clock::now();
  constexpr int kBaselineFrames = 30;
  for (int i = 0; i < kBaselineFrames; ++i) {
    target.bind();
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    target.readRgba(pixels);
  }
  const double baseline =
      std::chrono::duration<double>(Clock::now() - baseline_start).count() / kBaselineFrames;
  const auto start = Clock::now();
  const double cpu_start = processCpuSeconds();
  const double thread_start = threadCpuSeconds();
  for (auto _ : state) {
    frame();
    benchmark::DoNotOptimize(pixels.data());
  }
  const double per_frame = std::chrono::duration<double>(Clock::now() - start).count() / state.iterations();
  const std::uint8_t background[3] = {pixels[0], pixels[1], pixels[2]};
  const double face_share = coverage(pixels, background);
  if (face_share < 0.2 || face_share > 0.9) state.SkipWithError("the face is not in the picture");
  state.counters["fps"] = 1.0 / per_frame;
  state.counters["cpu_ms"] = 1e3 * (processCpuSeconds() - cpu_start) / state.iterations();
  state.counters["main_ms"] = 1e3 * (threadCpuSeconds() - thread_start) / state.iterations();
  state.counters["face_share"] = face_share;
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["triangles"] = static_cast<double>(renderer.triangleCount());
  state.counters["x_clear_readback"] = per_frame / baseline;
  state.counters["meets_150fps"] = per_frame <= 1.0 / 150.0 ? 1 : 0;
}
BENCHMARK(BM_HeadlessFrameIct)->ArgNames({"msaa"})->Arg(0)->Unit(benchmark::kMillisecond)->MinTime(1.0);

void BM_UtteranceToMp4(benchmark::State& state) {
  const double fps = static_cast<double>(state.range(0));
  const mien::face::FaceModel& model = head().model;
  const auto wav = outputDir() / "bench_10s.wav";
  mien::test::writeToneWav(wav, 10.0, 0.25);
  const auto mp4 = outputDir() / "bench_10s.mp4";
  const auto frames = static_cast<std::size_t>(10.0 * fps);
  mien::face::FapSequence sequence;
  sequence.fps = fps;
  sequence.frames.resize(frames);
  for (std::size_t k = 0; k < frames; ++k) {
    sequence.frames[k].values = talkingFrame(k, fps);
    for (const int fap : {3, 6, 7, 12, 13}) sequence.frames[k].mask.set(static_cast<std::size_t>(fap - 1));
  }

  // Baseline: ffmpeg alone, the same frame count of a blank picture and the same WAV.
  const auto baseline_start = Clock::now();
  {
    std::vector<std::uint8_t> blank(512 * 512 * 4, 80);
    VideoEncoder encoder(outputDir() / "bench_blank.mp4", 512, 512, fps, static_cast<double>(frames) / fps,
                         wav);
    for (std::size_t i = 0; i < frames; ++i) encoder.write(blank);
    encoder.finish();
  }
  const double baseline = std::chrono::duration<double>(Clock::now() - baseline_start).count();

  VideoStats stats;
  for (auto _ : state) stats = renderVideo(model, head().table, sequence, wav, mp4);
  const std::string counted = mien::test::probe(mp4, "v", "nb_read_frames");
  const double audio = std::atof(mien::test::probe(mp4, "a", "duration").c_str());
  if (counted != std::to_string(frames) || std::abs(audio - 10.0) > 0.05)
    state.SkipWithError(
        ("wrong video: " + counted + " frames, audio " + std::to_string(audio) + " s").c_str());

  // Quality: frame 3 decoded against the renderer's own picture of that pose.
  const auto png = outputDir() / "bench_frame3.png";
  std::filesystem::remove(png);
  mien::test::capture("ffmpeg -v error -i '" + mp4.string() + "' -vf \"select=eq(n\\,3)\" -frames:v 1 -y '" +
                      png.string() + "'");
  double error = -1;
  {
    HeadlessContext context;
    mien::face::FaceDeformer deformer(model, head().table);
    deformer.apply(sequence.frames[3].values);
    FaceRenderer renderer(model);
    uploadPose(renderer, deformer);
    OffscreenTarget target(512, 512, 0);
    target.bind();
    renderer.draw(frameFace(model, 1.0f), {512, 512});
    if (std::filesystem::exists(png)) error = compareImages(readPng(png), target.readImage(), 32).mean_abs;
  }
  if (error < 0 || error > 4.0) state.SkipWithError("decoded frame differs from the rendering");
  state.counters["wall_s"] = stats.total_seconds;
  state.counters["render_s"] = stats.render_seconds;
  state.counters["frames"] = static_cast<double>(stats.frames);
  state.counters["x_realtime"] = 10.0 / stats.total_seconds;
  state.counters["x_blank_encode"] = stats.total_seconds / baseline;
  state.counters["mean_abs_err"] = error;
  state.counters["meets_4s"] = stats.total_seconds <= 4.0 ? 1 : 0;
}
BENCHMARK(BM_UtteranceToMp4)->Arg(25)->Arg(30)->Unit(benchmark::kSecond)->Iterations(1);

double runSeconds(const std::string& command, int& status) {
  const auto start = Clock::now();
  status = std::system((command + " >/dev/null 2>&1").c_str());
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void BM_SayToMp4(benchmark::State& state) {
  const std::string text =
      "The quick brown fox jumps over the lazy dog. I am mien, a face for your agent, and I can talk and "
      "feel "
      "at the same time. Let us see how fast it all runs.";
  const std::string mien = std::string(MIEN_BINARY_DIR) + "/mien";
  const auto dir = outputDir();
  int status = 0;
  const double baseline =
      runSeconds("'" + mien + "' speech say '" + text + "' --fap '" + (dir / "say_tts.fap").string() +
                     "' --wav '" + (dir / "say_tts.wav").string() + "'",
                 status);
  if (status != 0) state.SkipWithError("mien speech say failed");
  const auto mp4 = dir / "say_10s.mp4";
  double wall = 0;
  for (auto _ : state) {
    wall =
        runSeconds("'" + mien + "' say '" + text + "' --emotion joy=0.6 -o '" + mp4.string() + "'", status);
    if (status != 0) state.SkipWithError("mien say failed");
  }
  const double audio = readWavInfo(dir / "say_10s.wav").duration();
  const std::string counted = mien::test::probe(mp4, "v", "nb_read_frames");
  const double muxed_audio = std::atof(mien::test::probe(mp4, "a", "duration").c_str());
  const auto expected_frames = static_cast<long>(std::ceil(audio * 25.0 - 1e-6));
  if (std::atol(counted.c_str()) != expected_frames || std::abs(muxed_audio - audio) > 0.05 || audio < 8.0)
    state.SkipWithError(("wrong video: " + counted + " frames, audio " + std::to_string(muxed_audio) +
                         " of " + std::to_string(audio) + " s")
                            .c_str());
  state.counters["wall_s"] = wall;
  state.counters["speech_s"] = audio;
  state.counters["wall_per_10s"] = wall * 10.0 / audio;
  state.counters["x_tts_only"] = wall / baseline;
  state.counters["meets_4s_per_10s"] = wall * 10.0 / audio <= 4.0 ? 1 : 0;
}
BENCHMARK(BM_SayToMp4)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
