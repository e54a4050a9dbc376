// FAPs -> ARKit weights (ArkitFapMap::fapsToWeights) per frame on the shipped map, against a
// baseline measured in the same run: the forward product weightsToFaps of the same frames.
//
// Quality: frames of random sparse weights (4 shapes at random weights) solved back. Each solve is
// checked against the KKT conditions of its stages (face/arkit.h), computed here from the rows
// alone: per stage, the gradient g_b = sum_k row_b[k] (A_S w_S - t)_k over the stage's FAPs plus
// ridge d w_b (t: what the earlier stage leaves) must be 0 for a weight inside (0, 1), >= 0 at 0
// and <= 0 at 1. The largest violation,
// relative to d (the mean diagonal of A^T A, a gradient's scale at weight 1), is printed; over 1e-5
// fails the run, as does a FAP residual over 10 %. The mean weight error and the FAP residual are
// printed for both solves (jawOpen first, the default, and the one joint solve).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "face/arkit.h"
#include "face/offline/arkit_fit.h"

namespace {

using namespace mien::face;

constexpr std::size_t kJawOpen = 17;
constexpr std::size_t kOpenJaw = 2;  // FAP 3's index

// The largest KKT violation of `w` for frame `f`, relative to d, stage by stage as the map's options
// say (face/arkit.h).
double kktViolation(const ArkitFapMap& map, const ArkitWeights& w, const FapValues& f) {
  const ArkitFapRows& rows = map.rows();
  double d = 0;
  for (const FapValues& row : rows)
    for (std::size_t k = 2; k < kFapCount; ++k) d += static_cast<double>(row[k]) * row[k];
  d /= kArkitBlendshapeCount;
  std::array<double, kFapCount> residual{};
  for (std::size_t k = 2; k < kFapCount; ++k) {
    double v = -f[k];
    for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) v += static_cast<double>(w[b]) * rows[b][k];
    residual[k] = v;
  }
  const bool first = map.options().jaw_open_first;
  double worst = 0;
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    // jawOpen's stage (jawOpen first) comes first: open_jaw and jawOpen alone. The other stage sees
    // every other FAP, jawOpen held.
    double g = map.options().ridge * d * w[b];
    if (first && b == kJawOpen) {
      g += static_cast<double>(rows[b][kOpenJaw]) *
           (static_cast<double>(w[b]) * rows[b][kOpenJaw] - f[kOpenJaw]);
    } else {
      for (std::size_t k = 2; k < kFapCount; ++k)
        if (!first || k != kOpenJaw) g += static_cast<double>(rows[b][k]) * residual[k];
    }
    const double violation = w[b] <= 0 ? std::max(0.0, -g) : w[b] >= 1 ? std::max(0.0, g) : std::abs(g);
    worst = std::max(worst, violation / d);
  }
  return worst;
}

void BM_FapsToWeights(benchmark::State& state) {
  const bool jaw_open_first = state.range(0) != 0;
  const ArkitFapMap map(offline::loadArkitFapRows(offline::shippedArkitFapFile()),
                        {.jaw_open_first = jaw_open_first});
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
  bool converged = true;
  double seconds = 1e9;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t f = 0; f < kFrames; ++f) {
      ArkitSolveState solve;  // each frame on its own: no temporal pull, a cold start
      map.fapsToWeights(faps[f], solved[f], solve);
      converged = converged && solve.converged;
    }
    benchmark::DoNotOptimize(solved.data());
    seconds =
        std::min(seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  double weight_error = 0, residual = 0, norm = 0, kkt = 0;
  for (std::size_t f = 0; f < kFrames; ++f) {
    for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b)
      weight_error += std::abs(solved[f][b] - truth[f][b]);
    map.weightsToFaps(solved[f], scratch);
    for (std::size_t k = 0; k < kFapCount; ++k) {
      residual += (scratch[k] - faps[f][k]) * (scratch[k] - faps[f][k]);
      norm += faps[f][k] * faps[f][k];
    }
    kkt = std::max(kkt, kktViolation(map, solved[f], faps[f]));
  }
  const double relative = std::sqrt(residual / norm);
  state.SetLabel(jaw_open_first ? "jawOpen first" : "joint");
  state.counters["frames"] = kFrames;
  state.counters["us_per_frame"] = 1e6 * seconds / kFrames;
  state.counters["x_forward_baseline"] = seconds / baseline;
  state.counters["mean_weight_error"] = weight_error / (kFrames * 4.0);  // per shape set in the frame
  state.counters["fap_residual"] = relative;
  state.counters["kkt_violation"] = kkt;
  if (!converged) state.SkipWithError("a solve did not reach its optimum");
  if (!(kkt < 1e-5))
    state.SkipWithError(("a solve misses the KKT conditions by " + std::to_string(kkt)).c_str());
  if (!(relative < 0.1)) state.SkipWithError("the solved weights miss the frames' FAPs by over 10 %");
}
BENCHMARK(BM_FapsToWeights)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
