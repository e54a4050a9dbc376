# Tests: GoogleTest suites through CTest, one label per module (`ctest -L face`), and Google
# Benchmark programs under the `bench` label, which the default test presets leave out.
#
# Real third-party data (../shared/data) reaches the tests through one variable, MIEN_SHARED_DATA
# (CMake cache entry, passed on as the environment variable of the same name). Tests that need it
# skip with a message when it is absent.
find_package(GTest CONFIG REQUIRED)

add_library(mien_test_support INTERFACE)
target_link_libraries(mien_test_support INTERFACE mien_options GTest::gtest GTest::gmock GTest::gtest_main)
target_compile_definitions(mien_test_support INTERFACE
  MIEN_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data" MIEN_BINARY_DIR="${PROJECT_BINARY_DIR}")

set(mien_test_environment "MIEN_SHARED_DATA=${MIEN_SHARED_DATA}")

# mien_test(NAME LABEL SOURCES... LIBS ...): one GoogleTest executable, one CTest test per suite file.
function(mien_test name label)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  if(NOT MIEN_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mien_test_support ${ARG_LIBS})
  add_test(NAME ${name} COMMAND ${name} --gtest_brief=1)
  set_tests_properties(${name} PROPERTIES LABELS ${label} ENVIRONMENT "${mien_test_environment}")
endfunction()

# mien_benchmark(NAME LABEL SOURCES... LIBS ... [OWN_MAIN]): a Google Benchmark program. CTest runs
# each benchmark once (label bench) so that none can rot; run the binary itself for real figures.
# The program exits non-zero when a benchmark's check calls SkipWithError (tests/support/
# benchmark_main.h); OWN_MAIN programs call mien::test::runBenchmarks themselves.
if(MIEN_BUILD_BENCHMARKS)
  find_package(benchmark CONFIG REQUIRED)
  add_library(mien_benchmark_support STATIC support/benchmark_main.cpp)
  target_link_libraries(mien_benchmark_support PUBLIC mien_options benchmark::benchmark)
  add_library(mien_benchmark_main STATIC support/benchmark_main_default.cpp)
  target_link_libraries(mien_benchmark_main PUBLIC mien_benchmark_support)
endif()

function(mien_benchmark name label)
  cmake_parse_arguments(ARG "OWN_MAIN" "" "SOURCES;LIBS" ${ARGN})
  if(NOT MIEN_BUILD_BENCHMARKS)
    return()
  endif()
  # Google Benchmark's own main would take the place of the failing one without a word from the
  # linker (an object's main wins over the library's), and the benchmark's checks could not fail.
  foreach(source IN LISTS ARG_SOURCES)
    get_filename_component(path "${source}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    file(STRINGS "${path}" own_main REGEX "^[ \t]*BENCHMARK_MAIN[ \t]*\\(")
    if(own_main)
      message(FATAL_ERROR "${path}: BENCHMARK_MAIN, expected mien's failing main (tests/support/benchmark_main.h) "
                          "but got Google Benchmark's, which returns 0 after SkipWithError")
    endif()
  endforeach()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE mien_benchmark_support ${ARG_LIBS})
  if(NOT ARG_OWN_MAIN)
    target_link_libraries(${name} PRIVATE mien_benchmark_main)
  endif()
  target_compile_definitions(${name} PRIVATE MIEN_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data" MIEN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name} --benchmark_min_time=0.01)
  set_tests_properties(${name} PROPERTIES LABELS "bench;${label}" ENVIRONMENT "${mien_test_environment}")
endfunction()

# A benchmark whose check fails must fail its run: CTest passes this one only when it exits non-zero.
mien_benchmark(benchmark_must_fail support SOURCES support/benchmark_must_fail.cpp)
if(MIEN_BUILD_BENCHMARKS)
  set_tests_properties(benchmark_must_fail PROPERTIES LABELS "bench;support" WILL_FAIL TRUE)
endif()

# Each module's tests and benchmarks are declared in tests/<module>/CMakeLists.txt.
foreach(module config face emotion speech render agent hostile)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
