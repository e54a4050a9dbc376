// Agent benchmarks, each with a quality figure and a baseline measured in the same run:
//   * compact FAP stream: bytes per frame and kbps on speech-like data (Crystal TTVS demo speech
//     through the timeline, or a generated stand-in without MIEN_SHARED_DATA), against the ASCII
//     .fap bytes and raw float frames of the same data; encode time against formatFap's.
//   * behaviour + mix per frame, against mixLayers alone.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdlib>

#include "agent/fap_stream.h"
#include "agent/timeline.h"
#include "face/fap_file.h"
#include "tests/agent/speech_like.h"

namespace {

using Clock = std::chrono::steady_clock;

struct Data {
  mien::face::FapSequence frames;
  std::string source;
};

const Data& speechFrames() {
  static const Data data = [] {
    Data out;
    std::optional<mien::test::SpeechData> speech;
    if (const char* root = std::getenv("MIEN_SHARED_DATA")) {
      speech = mien::test::crystalSpeech(std::filesystem::path(root) / "crystal-ttvs", 10);
    }
    out.source = speech ? "crystal" : "synthetic";
    if (!speech) speech = mien::test::syntheticSpeech(40.0);
    mien::agent::FapSequenceSpeech track(speech->sequence, speech->audio.samples, speech->audio.sample_rate);
    mien::agent::Timeline timeline({.fps = 25});
    timeline.attachSpeech(&track);
    out.frames = timeline.run(static_cast<std::int64_t>(speech->sequence.frames.size()));
    return out;
  }();
  return data;
}

double seconds(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

void BM_FapStreamEncode(benchmark::State& state) {
  const Data& data = speechFrames();
  const mien::agent::FapStreamConfig config{.fap_quant = static_cast<int>(state.range(0))};
  const std::size_t frames = data.frames.frames.size();
  // Baseline: formatting the same frames as ASCII .fap text (best of 3).
  double ascii_seconds = 1e9;
  std::size_t ascii_bytes = 0;
  for (int i = 0; i < 3; ++i) {
    const auto start = Clock::now();
    const std::string text = mien::face::formatFap(data.frames);
    ascii_seconds = std::min(ascii_seconds, seconds(start));
    ascii_bytes = text.size();
  }
  std::size_t bytes = 0;
  double encode_seconds = 1e9;
  for (auto _ : state) {
    const auto start = Clock::now();
    mien::agent::FapStreamEncoder encoder(config);
    bytes = encoder.header().size();
    for (const auto& frame : data.frames.frames) bytes += encoder.encode(frame).size();
    encode_seconds = std::min(encode_seconds, seconds(start));
    benchmark::DoNotOptimize(bytes);
  }
  // Check: the stream decodes back within the quantiser.
  const auto stream = mien::agent::encodeFapStream(data.frames, config);
  const auto back = mien::agent::decodeFapStream(stream, "bench");
  for (std::size_t f = 0; f < frames; ++f) {
    for (int k = 3; k <= 68; ++k) {
      const auto i = static_cast<std::size_t>(k - 1);
      const float step = static_cast<float>(mien::face::fapInfo(k).quant_step * config.fap_quant);
      if (std::abs(back.frames[f].values[i] - data.frames.frames[f].values[i]) > step / 2 + 1e-3f) {
        state.SkipWithError("decoded values differ by more than half a quantiser step");
        return;
      }
    }
  }
  const double duration = static_cast<double>(frames) / 25.0;
  const double raw_bytes = static_cast<double>(frames) * (mien::face::kFapCount * 4 + 9);  // floats + mask
  state.SetLabel(data.source);
  state.counters["bytes_per_frame"] = static_cast<double>(bytes) / static_cast<double>(frames);
  state.counters["kbps"] = static_cast<double>(bytes) * 8.0 / duration / 1000.0;
  state.counters["x_ascii_size"] = static_cast<double>(bytes) / static_cast<double>(ascii_bytes);
  state.counters["x_raw_float_size"] = static_cast<double>(bytes) / raw_bytes;
  state.counters["ascii_kbps"] = static_cast<double>(ascii_bytes) * 8.0 / duration / 1000.0;
  state.counters["x_ascii_time"] = encode_seconds / ascii_seconds;
  state.counters["us_per_frame"] = encode_seconds / static_cast<double>(frames) * 1e6;
}
BENCHMARK(BM_FapStreamEncode)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

void BM_FapStreamDecode(benchmark::State& state) {
  const Data& data = speechFrames();
  const auto stream = mien::agent::encodeFapStream(data.frames);
  double decode_seconds = 1e9;
  // Baseline: parsing the same frames from ASCII .fap text.
  const std::string text = mien::face::formatFap(data.frames);
  auto start = Clock::now();
  const auto parsed = mien::face::parseFap(text, "bench.fap");
  const double parse_seconds = seconds(start);
  for (auto _ : state) {
    start = Clock::now();
    const auto back = mien::agent::decodeFapStream(stream, "bench");
    decode_seconds = std::min(decode_seconds, seconds(start));
    if (back.frames.size() != data.frames.frames.size() || parsed.frames.size() != back.frames.size()) {
      state.SkipWithError("frame count differs");
      return;
    }
  }
  state.SetLabel(data.source);
  state.counters["us_per_frame"] = decode_seconds / static_cast<double>(data.frames.frames.size()) * 1e6;
  state.counters["x_ascii_parse_time"] = decode_seconds / parse_seconds;
}
BENCHMARK(BM_FapStreamDecode)->Unit(benchmark::kMillisecond);

void BM_BehaviourAndMixPerFrame(benchmark::State& state) {
  mien::agent::BehaviourConfig config;
  config.liveliness.overall = 1.0;
  mien::agent::Behaviour behaviour(config);
  mien::agent::LayerStack stack;
  stack.clear();
  stack[mien::agent::Layer::kManual].weight = 0.0f;
  for (int k = 3; k <= 18; ++k) stack[mien::agent::Layer::kSpeech].set(k, 100.0f);
  for (int k = 31; k <= 38; ++k) stack[mien::agent::Layer::kExpression].set(k, 50.0f);
  mien::face::FapFrame out;
  mien::agent::BehaviourInput input;
  input.speaking = true;
  input.loudness = 0.7f;
  // Baseline: mixLayers alone, 10000 frames.
  const auto start = Clock::now();
  for (int i = 0; i < 10000; ++i) {
    mien::agent::mixLayers(stack, out);
    benchmark::DoNotOptimize(out);
  }
  const double mix_per_frame = seconds(start) / 10000;
  std::int64_t frames = 0;
  const auto loop_start = Clock::now();
  for (auto _ : state) {
    input.stress = frames % 10 == 0 ? 0.8f : 0.0f;
    behaviour.advance(0.04, input, stack);
    mien::agent::mixLayers(stack, out);
    benchmark::DoNotOptimize(out);
    ++frames;
  }
  const double per_frame = seconds(loop_start) / static_cast<double>(std::max<std::int64_t>(frames, 1));
  for (float value : out.values) {
    if (!std::isfinite(value)) {
      state.SkipWithError("non-finite FAP value");
      return;
    }
  }
  state.counters["blinks_per_min"] = static_cast<double>(behaviour.blinkCount()) / (behaviour.time() / 60.0);
  state.counters["x_mix_only"] = per_frame / mix_per_frame;
  state.counters["sessions_at_25fps_per_core"] = 1.0 / (per_frame * 25.0);
}
BENCHMARK(BM_BehaviourAndMixPerFrame)->Unit(benchmark::kNanosecond);

}  // namespace
