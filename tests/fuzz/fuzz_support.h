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

// The per-process scratch directory, made at the first call and removed at exit: in /dev/shm
// (tmpfs) where there is one, since on ext4 a file rewritten after truncation is written back to
// disk when it is closed (its auto_da_alloc), for every input; else in the temporary directory.
inline const std::filesystem::path& scratchDir() {
  struct Scratch {
    std::filesystem::path dir;
    Scratch() {
      std::error_code error;
      const std::filesystem::path base = std::filesystem::is_directory("/dev/shm", error)
                                             ? std::filesystem::path("/dev/shm")
                                             : std::filesystem::temp_directory_path();
      dir = base / ("mien-fuzz-" + std::to_string(getpid()));
      std::filesystem::create_directories(dir);
    }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
    ~Scratch() {
      std::error_code error;
      std::filesystem::remove_all(dir, error);
    }
  };
  static const Scratch scratch;
  return scratch.dir;
}

// Writes the input to a scratch file named `name` (in scratchDir()) and returns its path.
inline std::filesystem::path scratchFile(std::string_view name, std::string_view bytes) {
  const std::filesystem::path path = scratchDir() / name;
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
