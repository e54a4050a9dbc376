// Posing a morph-target face (face/morph_face.h) against the influence deformer in the same run:
// the default head baked into ARKit's 52 targets (poseArkitTargets), every frame with all 52
// weights non-zero (the worst case), against FaceDeformer::apply of the same frame's FAPs
// (ArkitFapMap::weightsToFaps) on the FDP head. Quality, enforced: target b at weight 1 is the
// deformer's pose of row b within 1e-5 of the largest motion (a failed check fails the run).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>

#include "face/arkit.h"
#include "face/deformer.h"
#include "face/morph_face.h"
#include "face/offline/arkit_fit.h"
#include "face/offline/face_loader.h"
#include "face/offline/influence_builder.h"
#include "face/offline/morph_loader.h"

namespace {

using namespace mien::face;

void BM_MorphPoseDefaultHead(benchmark::State& state) {
  const FaceModel model = offline::loadFaceModel("default");
  const InfluenceTable table = offline::buildInfluence(model);
  const ArkitFapRows rows = offline::loadArkitFapRows(offline::shippedArkitFapFile());
  const ArkitFapMap map(rows);
  auto face = std::make_shared<const MorphFace>(offline::poseArkitTargets(model, table, rows));
  FaceDeformer deformer(model, table);
  MorphPoser poser(face);

  // Quality: each target alone against the deformer's pose of its row.
  double worst_share = 0;
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    std::vector<float> one(kArkitBlendshapeCount, 0.0f);
    one[b] = 1.0f;
    poser.apply(one);
    deformer.apply(rows[b]);
    float worst = 0, moved = 0;
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
      for (std::size_t v = 0; v < model.meshes[m].positions.size(); ++v) {
        worst = std::max(worst, glm::distance(poser.positions(m)[v], deformer.positions(m)[v]));
        moved = std::max(moved, glm::distance(poser.positions(m)[v], model.meshes[m].positions[v]));
      }
    }
    if (moved > 0) worst_share = std::max(worst_share, static_cast<double>(worst / moved));
  }
  if (!(worst_share < 1e-5)) {
    state.SkipWithError("a morph target differs from the deformer's pose of its row");
    return;
  }

  constexpr int kFrames = 50;
  std::vector<std::vector<float>> weights(kFrames, std::vector<float>(kArkitBlendshapeCount));
  std::vector<FapValues> faps(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b)
      weights[f][b] = 0.25f + 0.2f * std::sin(0.3f * static_cast<float>(f) + static_cast<float>(b));
    map.weightsToFaps(weights[f], faps[f]);
  }
  // Baseline: the deformer on the same frames, best of 3 passes.
  double deformer_seconds = 1e9;
  for (int pass = 0; pass < 3; ++pass) {
    const auto start = std::chrono::steady_clock::now();
    for (int f = 0; f < kFrames; ++f) deformer.apply(faps[f]);
    deformer_seconds = std::min(
        deformer_seconds, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  double morph_seconds = 1e9;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for (int f = 0; f < kFrames; ++f) poser.apply(weights[f]);
    morph_seconds = std::min(morph_seconds,
                             std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    benchmark::DoNotOptimize(poser.positions(0).data());
  }
  std::size_t deltas = 0;
  for (std::size_t m = 0; m < model.meshes.size(); ++m)
    for (const MeshMorphTarget& t : face->meshTargets(m)) deltas += t.deltas.size();
  state.counters["vertices"] = static_cast<double>(model.vertexCount());
  state.counters["deltas"] = static_cast<double>(deltas);
  state.counters["target_vs_deformer"] = worst_share;
  state.counters["ms_per_frame"] = morph_seconds / kFrames * 1e3;
  state.counters["x_deformer_baseline"] = morph_seconds / deformer_seconds;
}
BENCHMARK(BM_MorphPoseDefaultHead)->Unit(benchmark::kMillisecond)->Iterations(5);

}  // namespace
