// FAP file parsing throughput, against a baseline measured in the same run: splitting the same
// text into whitespace tokens with std::from_chars (the least any reader must do).
#include <benchmark/benchmark.h>

#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "face/fap_file.h"

namespace {

mien::face::FapSequence speechLikeSequence(int frames) {
  mien::face::FapSequence sequence;
  sequence.frames.resize(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    auto& frame = sequence.frames[static_cast<std::size_t>(f)];
    for (int k = 3; k <= 60; ++k) {
      frame.mask.set(static_cast<std::size_t>(k - 1));
      frame.values[static_cast<std::size_t>(k - 1)] = std::round(300.0f * std::sin(0.1f * static_cast<float>(f * k)));
    }
  }
  return sequence;
}

double tokenizeBaseline(const std::string& text) {
  double sum = 0;
  const char* p = text.data();
  const char* end = p + text.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\n')) ++p;
    double value = 0;
    const auto result = std::from_chars(p, end, value);
    if (result.ptr == p) {
      ++p;
      continue;
    }
    sum += value;
    p = result.ptr;
  }
  return sum;
}

void BM_ParseFap(benchmark::State& state) {
  const auto sequence = speechLikeSequence(static_cast<int>(state.range(0)));
  const std::string text = mien::face::formatFap(sequence);
  // Baseline: best of 5 tokenizer passes over the same bytes.
  double baseline = 1e9;
  for (int i = 0; i < 5; ++i) {
    const auto start = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(tokenizeBaseline(text));
    baseline = std::min(baseline, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  double parse_seconds = 1e9;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const auto parsed = mien::face::parseFap(text, "bench.fap");
    parse_seconds = std::min(parse_seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    if (parsed.frames != sequence.frames) {
      state.SkipWithError("parsed frames differ from the written ones");
      return;
    }
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * text.size()));
  state.counters["frames"] = static_cast<double>(sequence.frames.size());
  state.counters["bytes_per_frame"] = static_cast<double>(text.size()) / static_cast<double>(sequence.frames.size());
  state.counters["x_tokenizer_baseline"] = parse_seconds / baseline;
}
BENCHMARK(BM_ParseFap)->Arg(250)->Arg(2500)->Unit(benchmark::kMicrosecond);

}  // namespace
