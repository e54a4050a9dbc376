// Loading Song and building the default head, against reading the same file's bytes.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "face/offline/procedural_head.h"
#include "face/offline/face_loader.h"
#include "tests/support/benchmark_main.h"

namespace {

std::filesystem::path song() {
  const char* root = std::getenv("MIEN_SHARED_DATA");
  return std::filesystem::path(root ? root : "") / "crystal-ttvs/Song/song.fdp";
}

// Baseline: the bytes of song.WRL and song.fdp, read into memory.
void BM_ReadSongBytes(benchmark::State& state) {
  if (!std::filesystem::exists(song())) return state.SkipWithError("MIEN_SHARED_DATA lacks crystal-ttvs/Song");
  std::size_t bytes = 0;
  for (auto _ : state) {
    bytes = 0;
    for (const char* name : {"song.WRL", "song.fdp"}) {
      std::ifstream stream(song().parent_path() / name, std::ios::binary);
      std::ostringstream buffer;
      buffer << stream.rdbuf();
      bytes += buffer.str().size();
    }
    benchmark::DoNotOptimize(bytes);
  }
  if (bytes != 838965 + 22548) state.SkipWithError("unexpected Song file sizes");
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_ReadSongBytes)->Unit(benchmark::kMillisecond);

void BM_LoadSong(benchmark::State& state) {
  if (!std::filesystem::exists(song())) return state.SkipWithError("MIEN_SHARED_DATA lacks crystal-ttvs/Song");
  std::size_t vertices = 0, fdps = 0;
  for (auto _ : state) {
    std::vector<std::string> warnings;
    const mien::face::FaceModel model = mien::face::offline::loadFaceModel(song().string(), &warnings);
    vertices = model.vertexCount();
    fdps = model.feature_points.size();
    benchmark::DoNotOptimize(vertices);
  }
  if (vertices != 6379 || fdps != 46) state.SkipWithError("Song loaded with the wrong counts");
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["fdps"] = static_cast<double>(fdps);
}
BENCHMARK(BM_LoadSong)->Unit(benchmark::kMillisecond);

void BM_BuildProceduralHead(benchmark::State& state) {
  std::size_t vertices = 0, fdps = 0;
  for (auto _ : state) {
    const mien::face::FaceModel model = mien::face::offline::makeProceduralHead();
    vertices = model.vertexCount();
    fdps = model.feature_points.size();
    benchmark::DoNotOptimize(vertices);
  }
  if (fdps != 84) state.SkipWithError("the procedural head lacks feature points");
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["fdps"] = static_cast<double>(fdps);
}
BENCHMARK(BM_BuildProceduralHead)->Unit(benchmark::kMillisecond);

// The default head from its shipped OBJ and sidecar (config/faces/ict_head.obj).
void BM_LoadDefaultHead(benchmark::State& state) {
  std::size_t vertices = 0, fdps = 0;
  for (auto _ : state) {
    const mien::face::FaceModel model = mien::face::offline::loadFaceModel("default");
    vertices = model.vertexCount();
    fdps = model.feature_points.size();
    benchmark::DoNotOptimize(vertices);
  }
  if (vertices != 24865 || fdps != 83) state.SkipWithError("the default head loaded with the wrong counts");
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["fdps"] = static_cast<double>(fdps);
}
BENCHMARK(BM_LoadDefaultHead)->Unit(benchmark::kMillisecond);

}  // namespace

// The ratio to the baseline is printed by tests/face/face_loader_bench's main below.
int main(int argc, char** argv) {
  struct Ratio : benchmark::ConsoleReporter {
    double baseline = 0, baseline_cpu = 0;
    void ReportRuns(const std::vector<Run>& runs) override {
      ConsoleReporter::ReportRuns(runs);
      for (const Run& run : runs) {
        const double t = run.GetAdjustedRealTime();
        const double cpu = run.GetAdjustedCPUTime();
        if (run.benchmark_name().find("ReadSongBytes") != std::string::npos) baseline = t, baseline_cpu = cpu;
        if (run.benchmark_name().find("LoadSong") != std::string::npos && baseline > 0) {
          GetOutputStream() << "  LoadSong / ReadSongBytes = " << t / baseline << "x wall, " << cpu / baseline_cpu
                            << "x CPU\n";
        }
      }
    }
  } reporter;
  return mien::test::runBenchmarks(argc, argv, &reporter);
}
