// Shared by the libFuzzer targets (tests/fuzz/, docs/fuzzing.md): the input as text, a scratch
// file for readers that take a path, and the rule that bad input may only ever be an InputError.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "config/error.h"

namespace mien::fuzz {

inline std::string_view text(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Writes the input to a per-process scratch file named `name` and returns its path.
inline std::filesystem::path scratchFile(std::string_view name, std::string_view bytes) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("mien-fuzz-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / name;
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

// Runs `parse`; an InputError is the expected answer to bad input, anything else escapes and is a
// finding (libFuzzer reports an uncaught exception as a crash).
template <class F>
void rejectsOrAccepts(F&& parse) {
  try {
    parse();
  } catch (const InputError&) {
  }
}

}  // namespace mien::fuzz
