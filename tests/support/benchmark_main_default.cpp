// main() of every benchmark program that has no reporter of its own.
#include "tests/support/benchmark_main.h"

int main(int argc, char** argv) {
  return mien::test::runBenchmarks(argc, argv);
}
