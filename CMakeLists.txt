# mien: a C++20 runtime that gives a conversational agent a living face.
#
# Modules and the one direction their dependencies run in:
#
#   config (strict YAML records, errors)  <- every module may use it
#   face   (runtime: GLM only)            <- face_offline (loaders, influence builder)
#   emotion                               (no other mien module)
#   speech -> face                        (espeak-ng lives only here)
#   render -> face                        (GL, EGL and GLFW live only here)
#   agent  -> all of the above            (timeline, protocol, the `mien` CLI)
#   web    -> face (+ agent/fap_stream)    (WebAssembly glue, its packer and browser tests)
cmake_minimum_required(VERSION 3.25)
project(mien VERSION 0.1.0 DESCRIPTION "A living face for conversational agents" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MIEN_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(MIEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MIEN_BUILD_TESTS "Build the GoogleTest suites" ON)
option(MIEN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MIEN_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; docs/fuzzing.md)" OFF)
set(MIEN_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Third-party test data (crystal-ttvs, xface, candide3 ...); tests that need it skip when it is absent")

message(STATUS "mien ${PROJECT_VERSION}: ${CMAKE_BUILD_TYPE}, werror=${MIEN_WERROR}, sanitize=${MIEN_SANITIZE}, "
               "tests=${MIEN_BUILD_TESTS}, benchmarks=${MIEN_BUILD_BENCHMARKS}")

# Every mien target links this for its warnings and sanitizer flags.
add_library(mien_options INTERFACE)
target_compile_options(mien_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow $<$<BOOL:${MIEN_WERROR}>:-Werror>
  # GCC 12 reports -Wrestrict falsely inside std::string's operator+ at -O2 (GCC bug 105651).
  # Designated initializers leave the other members at their defaults on purpose.
  -Wno-missing-field-initializers
  $<$<AND:$<CXX_COMPILER_ID:GNU>,$<VERSION_LESS:$<CXX_COMPILER_VERSION>,13>>:-Wno-restrict>)
target_include_directories(mien_options INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_definitions(mien_options INTERFACE
  MIEN_VERSION="${PROJECT_VERSION}" MIEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GLM_ENABLE_EXPERIMENTAL)
if(MIEN_SANITIZE)
  target_compile_options(mien_options INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                -fno-sanitize-recover=undefined)
  target_link_options(mien_options INTERFACE -fsanitize=address,undefined)
endif()
if(MIEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MIEN_FUZZ needs clang (libFuzzer): use the fuzz preset")
  endif()
  # Coverage for libFuzzer in every library; the targets link -fsanitize=fuzzer themselves.
  target_compile_options(mien_options INTERFACE -fsanitize=fuzzer-no-link)
endif()

# mien_module(NAME SOURCES... [LIBS ...]): one static library per module, aliased mien::NAME.
function(mien_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(mien_${name} STATIC ${ARG_SOURCES})
  add_library(mien::${name} ALIAS mien_${name})
  target_link_libraries(mien_${name} PUBLIC mien_options ${ARG_LIBS})
endfunction()

add_subdirectory(config)
if(EMSCRIPTEN)
  # The WebAssembly build (the wasm preset): the face runtime (its sources as face/CMakeLists.txt
  # lists them), the FAP stream decoder and the web glue; nothing that needs the host's libraries.
  include(web/emscripten.cmake)
  add_subdirectory(face)
  add_subdirectory(web)
  return()
endif()
add_subdirectory(face)
foreach(module emotion speech render)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(agent)

if(MIEN_BUILD_TESTS OR MIEN_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()
# After enable_testing(): web/ registers its browser test.
add_subdirectory(web)
if(MIEN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
