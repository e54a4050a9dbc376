#include "tests/support/benchmark_main.h"

#include <cstdlib>
#include <iostream>

namespace mien::test {

void ErrorCountingReporter::ReportRuns(const std::vector<Run>& runs) {
  const bool in_ci = std::getenv("CI") != nullptr;
  for (const Run& run : runs) {
    if (!run.error_occurred) continue;
    const bool missing_data = std::string_view(run.error_message).starts_with(kMissingSharedData);
    (missing_data && !in_ci ? skipped_ : failed_).push_back(run.benchmark_name() + ": " + run.error_message);
  }
  display_.ReportRuns(runs);
}

int runBenchmarks(int argc, char** argv, benchmark::BenchmarkReporter* display) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  // Google Benchmark owns the default reporter.
  if (!display) display = benchmark::CreateDefaultDisplayReporter();
  ErrorCountingReporter reporter(*display);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  for (const std::string& skipped : reporter.skipped()) std::cerr << "skipped " << skipped << "\n";
  for (const std::string& failed : reporter.failed()) std::cerr << "FAILED " << failed << "\n";
  std::cerr << reporter.failed().size() << " benchmark(s) failed, " << reporter.skipped().size()
            << " skipped for lack of shared data\n";
  return reporter.failed().empty() ? 0 : 1;
}

}  // namespace mien::test
