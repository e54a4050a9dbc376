// A Google Benchmark main whose exit status can fail a run.
//
// Google Benchmark 1.7 (Debian 12) returns 0 from BENCHMARK_MAIN even after a benchmark called
// State::SkipWithError, so a benchmark's own correctness check (no flipped triangles, closed lips,
// sessions at 25 fps) could not fail CI. Every mien benchmark program links tests/support's
// benchmark_main.cpp instead, which runs the benchmarks through an ErrorCountingReporter and exits
// 1 when any of them reported an error.
//
// A benchmark that cannot run because third-party data is missing says so with an error whose
// message starts with kMissingSharedData; that counts as skipped, not failed, unless the
// environment variable CI is set (tests/support/shared_data.h has the same rule for tests).
#pragma once

#include <benchmark/benchmark.h>

#include <string>
#include <string_view>
#include <vector>

namespace mien::test {

inline constexpr std::string_view kMissingSharedData = "MIEN_SHARED_DATA lacks";

// Passes every call on to `display` (which prints), and counts the runs that reported an error.
class ErrorCountingReporter : public benchmark::BenchmarkReporter {
 public:
  explicit ErrorCountingReporter(benchmark::BenchmarkReporter& display) : display_(display) {}

  bool ReportContext(const Context& context) override { return display_.ReportContext(context); }
  void ReportRuns(const std::vector<Run>& runs) override;
  void Finalize() override { display_.Finalize(); }

  // Benchmarks whose error makes the run fail, and those skipped for lack of shared data.
  const std::vector<std::string>& failed() const { return failed_; }
  const std::vector<std::string>& skipped() const { return skipped_; }

 private:
  benchmark::BenchmarkReporter& display_;
  std::vector<std::string> failed_;
  std::vector<std::string> skipped_;
};

// Initializes Google Benchmark from the command line, runs the selected benchmarks printing
// through `display` (the --benchmark_format reporter when null) and returns the exit status:
// 0 when no benchmark failed, 1 when one did, 2 for an unrecognised argument. Prints one line
// naming the failed and skipped benchmarks.
int runBenchmarks(int argc, char** argv, benchmark::BenchmarkReporter* display = nullptr);

}  // namespace mien::test
