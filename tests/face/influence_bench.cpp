// Influence build and per-frame deformation, against baselines measured in the same run.
//
//   BM_BuildInfluence/N: the offline build (paper §2.2) on the procedural face at the paper's
//     Figure 4 sizes (431, 2020, 5781 vertices: 0.23 s, 1.47 s and 3.34 s on a 3 GHz Pentium 4)
//     and at 100,000 vertices. Counters: vertices, ms, x_paper (paper's time / ours, interpolated
//     linearly in the vertex count past the paper's largest size), us_per_vertex (how time grows),
//     influences_per_vertex (quality). Goals: <= 20 ms at 5781, <= 0.5 s at 100k, one core.
//   BM_Deform/...: one frame with every low-level FAP set (head turned too: the worst case) on
//     Song's head, the default head, the procedural head and the 100k procedural face. Counters: ms per
//     frame, x_memcpy (our time / a plain memcpy of the posed positions' bytes, timed in the same run),
//     moved_share (quality: share of vertices the frame moves), guard_rounds (the fold guard's
//     re-displacements: at 150 FAPU on every FAP each head folds somewhere), flipped (skin triangles
//     turned over after the guard: must be 0). Goals: <= 0.3 ms for Song, <= 2 ms for 100k.
//     BM_DeformProcedural100kNoFold: the same at 15 FAPU, a frame the guard leaves alone. The 100k
//     benchmarks run on 1 and on 2 threads (FaceDeformer::setThreads, the argument); on 2 they
//     also time a 1-thread deformer on the same frame, 8 frames after every 32 of ours (so both
//     see the same machine; x_one_thread: its time / ours), check that both give the same bits,
//     and time a frame after a 2 ms pause, when the worker has gone to sleep (after_pause_ms: a
//     frame at 25 fps pays this wake-up; the steady figure is ms).
//   BM_DeformSpringsDefaultHead/amplitude: the spring correction (face/spring_network.h) the default head
//     ships with (config/faces/ict_head.springs.yaml, fitted by `mien face fit-springs`), at 15 FAPU (a
//     frame the guard leaves alone) and 150, timed frame for frame against the plain deformer in the same
//     run. BM_DeformSpringsDenseDefaultHead: the same with a denser network (every skin FDP a FAP moves
//     pulled by itself and its 4 nearest such FDPs along each of their FAP axes, into all three axes).
//     Counters: ms (with springs), plain_ms, x_plain (ms / plain_ms; goal <= 1.10), spring_terms,
//     motion_kept, flipped (0). Checks: the springs move 4.3 out of the face where the plain rig does
//     not, and no skin triangle turns over.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <thread>
#include <utility>
#include <vector>

#include "face/deformer.h"
#include "face/offline/face_loader.h"
#include "face/offline/ict_head.h"
#include "face/offline/influence_builder.h"
#include "face/offline/procedural_face.h"
#include "face/offline/spring_fit.h"
#include "face/spring_network.h"
#include "tests/face/face_fixtures.h"

namespace {

using namespace mien::face;
using namespace mien::face::offline;

// The odd column count whose procedural skin is nearest `vertices`.
int columnsFor(std::size_t vertices) {
  int best = 9;
  for (int c = 9; c < 400; c += 2) {
    const auto diff = [&](int cols) {
      return std::abs(static_cast<double>(offline::proceduralSkinVertices(cols)) -
                      static_cast<double>(vertices));
    };
    if (diff(c) < diff(best)) best = c;
  }
  return best;
}

double paperSeconds(std::size_t vertices) {
  // Figure 4: (431, 0.23 s), (2020, 1.47 s), (5781, 3.34 s); linear between and beyond.
  const double x = static_cast<double>(vertices);
  if (x <= 2020) return 0.23 + (x - 431) * (1.47 - 0.23) / (2020 - 431);
  return 1.47 + (x - 2020) * (3.34 - 1.47) / (5781 - 2020);
}

bool checkTable(const FaceModel& face, const InfluenceTable& table) {
  if (table.regions().empty()) return false;
  for (const InfluenceRegion& region : table.regions()) {
    const FeaturePoint* point = face.find(region.fdp);
    bool own = false;
    for (const InfluenceEntry& e : table.entries(region)) {
      if (!(e.weight > 0 && e.weight <= 1)) return false;
      own = own || (e.vertex == point->vertex && e.weight == 1.0f);
    }
    if (!own) return false;
  }
  return true;
}

void BM_BuildInfluence(benchmark::State& state) {
  const FaceModel face =
      offline::proceduralFace({.columns = columnsFor(static_cast<std::size_t>(state.range(0))),
                               .eyes = false,
                               .teeth = false,
                               .tongue = false});
  const std::size_t vertices = face.vertexCount();
  double best = 1e9;
  InfluenceTable table;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    table = offline::buildInfluence(face);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    benchmark::DoNotOptimize(table);
  }
  if (!checkTable(face, table)) {
    state.SkipWithError("influence table fails its invariants");
    return;
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["ms"] = best * 1e3;
  state.counters["x_paper"] = paperSeconds(vertices) / best;
  state.counters["us_per_vertex"] = best * 1e6 / static_cast<double>(vertices);
  state.counters["influences_per_vertex"] = offline::influenceStats(table).influences_per_vertex;
}
BENCHMARK(BM_BuildInfluence)
    ->Arg(431)
    ->Arg(2020)
    ->Arg(5781)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(0.2);

// Every low-level FAP set, at `amplitude` FAPU: 150 folds the skin somewhere on every head (the
// fold guard acts: its rounds are a counter); 15 is an ordinary frame that folds nothing.
FapValues everyFap(float amplitude = 150.0f) {
  FapValues values{};
  for (int k = 3; k <= kFapCount; ++k)
    values[static_cast<std::size_t>(k - 1)] = amplitude * std::sin(0.7f * static_cast<float>(k));
  for (int k : {23, 24, 25, 26, 48, 49, 50}) values[static_cast<std::size_t>(k - 1)] = 8000.0f;  // angles, AU
  return values;
}

// Best-of time of `deformer.apply(values)` over `frames` frames, seconds.
double bestFrame(FaceDeformer& deformer, const FapValues& values, int frames) {
  double best = 1e9;
  for (int i = 0; i < frames; ++i) {
    const auto start = std::chrono::steady_clock::now();
    deformer.apply(values);
    benchmark::ClobberMemory();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

// A face and its influence table, built once per program: Google Benchmark calls a benchmark
// several times while it settles the iteration count.
struct Rig {
  FaceModel face;
  InfluenceTable table;
};
Rig rigOf(FaceModel face) {
  InfluenceTable table = offline::buildInfluence(face);
  return Rig{std::move(face), std::move(table)};
}
const Rig& procedural100k() {
  static const Rig rig = rigOf(offline::proceduralFace({.columns = columnsFor(100000)}));
  return rig;
}

void deformBenchmark(benchmark::State& state, const Rig& rig, float amplitude = 150.0f, int threads = 1) {
  const FaceModel& face = rig.face;
  const InfluenceTable& table = rig.table;
  FaceDeformer deformer(face, table);
  deformer.setThreads(threads);
  const FapValues values = everyFap(amplitude);
  // Baseline: memcpy of every posed position's bytes, best of 50.
  std::size_t vertices = face.vertexCount();
  std::vector<glm::vec3> source(vertices, glm::vec3(1)), target(vertices);
  double copy = 1e9;
  for (int i = 0; i < 50; ++i) {
    const auto start = std::chrono::steady_clock::now();
    std::memcpy(target.data(), source.data(), vertices * sizeof(glm::vec3));
    benchmark::ClobberMemory();
    copy = std::min(copy, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  std::unique_ptr<FaceDeformer> one = threads > 1 ? std::make_unique<FaceDeformer>(face, table) : nullptr;
  double best = 1e9, one_thread = 1e9;
  int frames = 0;
  for (auto _ : state) {
    best = std::min(best, bestFrame(deformer, values, 1));
    if (one && ++frames % 32 == 0) one_thread = std::min(one_thread, bestFrame(*one, values, 8));
  }
  double after_pause = 1e9;
  if (one) {
    if (frames < 32) one_thread = bestFrame(*one, values, 8);  // a short run (Google Benchmark's first)
    for (int i = 0; i < 20; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      after_pause = std::min(after_pause, bestFrame(deformer, values, 1));
    }
  }
  // Check: the head turned, so the nose tip is where the rigid turn of its FAP-moved position puts it;
  // here we check the cheaper invariant that it moved and stayed finite.
  std::size_t moved = 0;
  for (std::size_t m = 0; m < face.meshes.size(); ++m) {
    for (std::size_t v = 0; v < face.meshes[m].positions.size(); ++v) {
      const glm::vec3 p = deformer.positions(m)[v];
      if (!std::isfinite(p.x + p.y + p.z)) {
        state.SkipWithError("non-finite position");
        return;
      }
      moved += p != face.meshes[m].positions[v];
    }
  }
  if (moved == 0) {
    state.SkipWithError("nothing moved");
    return;
  }
  // The fold guard's promise (deformer.h): whatever it had to scale down, no skin triangle turned over.
  const int flipped = test::flippedTriangles(face, deformer, values);
  if (flipped > 0) {
    state.SkipWithError("the guarded frame flips skin triangles");
    return;
  }
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["ms"] = best * 1e3;
  state.counters["x_memcpy"] = best / copy;
  state.counters["memcpy_us"] = copy * 1e6;
  state.counters["moved_share"] = static_cast<double>(moved) / static_cast<double>(vertices);
  // The fold guard's re-displacements in this frame (0: the frame folds nothing; see deformer.h).
  state.counters["guard_rounds"] = deformer.lastFoldGuard().rounds;
  // The share of the requested FDP motion the frame delivers (FaceDeformer::lastMotionKept).
  state.counters["motion_kept"] = deformer.lastMotionKept().share;
  state.counters["flipped"] = flipped;  // skin triangles turned over (test::flippedTriangles): 0
  state.counters["threads"] = threads;
  if (one) {  // and the same bits
    for (std::size_t m = 0; m < face.meshes.size(); ++m) {
      if (std::memcmp(one->positions(m).data(), deformer.positions(m).data(),
                      one->positions(m).size_bytes()) != 0 ||
          std::memcmp(one->normals(m).data(), deformer.normals(m).data(), one->normals(m).size_bytes()) !=
              0) {
        state.SkipWithError("two threads and one give different poses");
        return;
      }
    }
    state.counters["x_one_thread"] = one_thread / best;
    state.counters["one_thread_ms"] = one_thread * 1e3;
    state.counters["after_pause_ms"] = after_pause * 1e3;
  }
}

void BM_DeformSong(benchmark::State& state) {
  const char* root = std::getenv("MIEN_SHARED_DATA");
  const std::filesystem::path song = std::filesystem::path(root ? root : "") / "crystal-ttvs/Song/song.fdp";
  if (!root || !std::filesystem::exists(song)) {
    state.SkipWithError("MIEN_SHARED_DATA lacks crystal-ttvs/Song/song.fdp");
    return;
  }
  static const Rig rig = rigOf(loadFaceModel(song.string()));
  deformBenchmark(state, rig);
}
// The best of a frame wants a few hundred frames, whatever --benchmark_min_time CTest passes.
constexpr double kDeformSeconds = 0.3;
BENCHMARK(BM_DeformSong)->Unit(benchmark::kMicrosecond)->MinTime(kDeformSeconds);

void BM_DeformDefaultHead(benchmark::State& state) {
  static const Rig rig = rigOf(loadFaceModel("default"));
  deformBenchmark(state, rig);
}
BENCHMARK(BM_DeformDefaultHead)->Unit(benchmark::kMicrosecond)->MinTime(kDeformSeconds);

void BM_DeformProceduralHead(benchmark::State& state) {
  static const Rig rig = rigOf(loadFaceModel("procedural"));
  deformBenchmark(state, rig);
}
BENCHMARK(BM_DeformProceduralHead)->Unit(benchmark::kMicrosecond)->MinTime(kDeformSeconds);

void BM_DeformProcedural100k(benchmark::State& state) {
  deformBenchmark(state, procedural100k(), 150.0f, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_DeformProcedural100k)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(kDeformSeconds);

void BM_DeformProcedural100kNoFold(benchmark::State& state) {
  deformBenchmark(state, procedural100k(), 15.0f, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_DeformProcedural100kNoFold)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(kDeformSeconds);

// Every skin FDP a translation FAP moves, pulled by itself and its 4 nearest such FDPs along each of
// their FAP axes, with a gain of 0.05 into each of the three axes.
SpringNetwork denseSprings(const FaceModel& face) {
  std::vector<std::pair<FdpId, int>> driven;
  std::vector<FdpId> moved;
  for (const FapInfo& fap : fapTable()) {
    const FeaturePoint* point = fap.motion == Motion::kTranslate ? face.find(fap.fdp) : nullptr;
    if (!point || face.meshes[point->mesh].role != PartRole::kSkin) continue;
    driven.push_back({fap.fdp, fap.axis});
    if (std::find(moved.begin(), moved.end(), fap.fdp) == moved.end()) moved.push_back(fap.fdp);
  }
  SpringNetwork network;
  for (FdpId to : moved) {
    std::vector<std::pair<float, FdpId>> near;
    for (FdpId other : moved)
      near.push_back({glm::distance(*face.fdpPosition(other), *face.fdpPosition(to)), other});
    std::sort(near.begin(), near.end());
    for (std::size_t i = 0; i < near.size() && i < 5; ++i) {
      for (const auto& [from, axis] : driven) {
        if (from == near[i].second)
          network.springs.push_back(
              {.from = from, .axis = static_cast<std::uint8_t>(axis), .to = to, .gain = glm::vec3(0.05f)});
      }
    }
  }
  return network;
}

// The springs' frame against the plain deformer's, frame for frame in the same run (both best of).
void springsBenchmark(benchmark::State& state, const Rig& rig, const SpringNetwork& springs) {
  FaceDeformer plain(rig.face, rig.table), sprung(rig.face, rig.table, springs);
  const FapValues values = everyFap(static_cast<float>(state.range(0)));
  double best = 1e9, best_plain = 1e9;
  for (auto _ : state) {
    best_plain = std::min(best_plain, bestFrame(plain, values, 1));
    best = std::min(best, bestFrame(sprung, values, 1));
  }
  // Check: the springs reach an axis the FAPs lack (4.3, the left brow's top, moves in z), the rig
  // alone does not, and the guarded frame turns no skin triangle over.
  FapValues brow{};
  brow[32] = 100;  // FAP 33, raise_l_m_eyebrow
  plain.apply(brow);
  sprung.apply(brow);
  const float rest_z = rig.face.fdpPosition({4, 3})->z;
  if (plain.featurePoint({4, 3}).z != rest_z || !(std::abs(sprung.featurePoint({4, 3}).z - rest_z) > 0)) {
    state.SkipWithError("the springs do not move 4.3 along z");
    return;
  }
  sprung.apply(values);
  const int flipped = test::flippedTriangles(rig.face, sprung, values);
  if (flipped > 0) {
    state.SkipWithError("the guarded frame with springs flips skin triangles");
    return;
  }
  state.counters["ms"] = best * 1e3;
  state.counters["plain_ms"] = best_plain * 1e3;
  state.counters["x_plain"] = best / best_plain;
  state.counters["spring_terms"] = static_cast<double>(sprung.plan()->springTerms());
  state.counters["motion_kept"] = sprung.lastMotionKept().share;
  state.counters["flipped"] = flipped;
}

const Rig& defaultHead() {
  static const Rig rig = rigOf(loadFaceModel("default"));
  return rig;
}

void BM_DeformSpringsDefaultHead(benchmark::State& state) {
  static const SpringNetwork springs = loadSprings(defaultHeadFile().parent_path() / "ict_head.springs.yaml");
  springsBenchmark(state, defaultHead(), springs);
}
BENCHMARK(BM_DeformSpringsDefaultHead)
    ->ArgName("amplitude")
    ->Arg(15)
    ->Arg(150)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(kDeformSeconds);

void BM_DeformSpringsDenseDefaultHead(benchmark::State& state) {
  static const SpringNetwork springs = denseSprings(defaultHead().face);
  springsBenchmark(state, defaultHead(), springs);
}
BENCHMARK(BM_DeformSpringsDenseDefaultHead)
    ->ArgName("amplitude")
    ->Arg(15)
    ->Arg(150)
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(kDeformSeconds);

}  // namespace
