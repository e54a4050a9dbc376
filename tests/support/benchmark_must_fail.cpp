// A benchmark whose check fails: CTest runs it with WILL_FAIL, so the suite passes only if
// tests/support/benchmark_main.cpp turns the error into a non-zero exit status.
#include <benchmark/benchmark.h>

namespace {

void BM_CheckFails(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(state.iterations());
  state.SkipWithError("the result check failed on purpose");
}
BENCHMARK(BM_CheckFails);

}  // namespace
