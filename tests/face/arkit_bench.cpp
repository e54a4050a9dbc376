// FAPs -> ARKit weights (ArkitFapMap::fapsToWeights) per frame on the shipped map, against a
// baseline measured in the same run: the forward product weightsToFaps of the same frames. Quality:
// frames of random sparse weights (4 shapes at random weights) solved back; the mean weight error
// and the FAP residual are printed, and a residual over 10 % fails the run.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "face/arkit.h"
#include "face/offline/arkit_fit.h"

namespace {

using namespace mien::face;

void BM_FapsToWeights(benchmark::State& state) {
  const ArkitFapMap map(offline::loadArkitFapRows(offline::shippedArkitFapFile()));
  std::mt19937 random(3);
  std::uniform_int_distribution<std::size_t> pick(0, kArkitBlendshapeCount - 2);  // tongueOut has no scan
  std::uniform_real_distribution<float> amount(0.2f, 1.0f);
  constexpr std::size_t kFrames = 64;
  std::vector<ArkitWeights> truth(kFrames);
  std::vector<FapValues> faps(kFrames);
  for (std::size_t f = 0; f < kFrames; ++f) {
    truth[f] = {};
    for (int s = 0; s < 4; ++s) truth[f][pick(random)] = amount(random);
    map.weightsToFaps(truth[f], faps[f]);
  }
  double baseline = 1e9;
  FapValues scratch{};
  for (int i = 0; i < 5; ++i) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t f = 0; f < kFrames; ++f) map.weightsToFaps(truth[f], scratch);
    benchmark::DoNotOptimize(scratch);
    baseline =
        std::min(baseline, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::vector<ArkitWeights> solved(kFrames);
  double seconds = 1e9;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t f = 0; f < kFrames; ++f) {
      ArkitSolveState solve;  // each frame on its own: no temporal pull
      map.fapsToWeights(faps[f], solved[f], solve);
    }
    benchmark::DoNotOptimize(solved.data());
    seconds =
        std::min(seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  double weight_error = 0, residual = 0, norm = 0;
  for (std::size_t f = 0; f < kFrames; ++f) {
    for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b)
      weight_error += std::abs(solved[f][b] - truth[f][b]);
    map.weightsToFaps(solved[f], scratch);
    for (std::size_t k = 0; k < kFapCount; ++k) {
      residual += (scratch[k] - faps[f][k]) * (scratch[k] - faps[f][k]);
      norm += faps[f][k] * faps[f][k];
    }
  }
  const double relative = std::sqrt(residual / norm);
  state.counters["frames"] = kFrames;
  state.counters["us_per_frame"] = 1e6 * seconds / kFrames;
  state.counters["x_forward_baseline"] = seconds / baseline;
  state.counters["mean_weight_error"] = weight_error / (kFrames * 4.0);  // per shape set in the frame
  state.counters["fap_residual"] = relative;
  if (!(relative < 0.1)) state.SkipWithError("the solved weights miss the frames' FAPs by over 10 %");
}
BENCHMARK(BM_FapsToWeights)->Unit(benchmark::kMillisecond);

}  // namespace
