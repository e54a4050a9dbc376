// Access to third-party test data (../shared/data) through MIEN_SHARED_DATA.
//
// A test that needs the data skips when it is absent, except when the environment variable CI is
// set: there a missing file fails the test, so that a CI run cannot pass by skipping.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>

namespace mien::test {

// $MIEN_SHARED_DATA/relative if the variable is set and the path exists.
inline std::optional<std::filesystem::path> sharedData(const std::filesystem::path& relative) {
  const char* root = std::getenv("MIEN_SHARED_DATA");
  if (!root || !*root) return std::nullopt;
  const std::filesystem::path path = std::filesystem::path(root) / relative;
  if (!std::filesystem::exists(path)) return std::nullopt;
  return path;
}

// True when the environment variable CI is set (.ci/run sets CI=true).
inline bool inContinuousIntegration() {
  return std::getenv("CI") != nullptr;
}

// mien's own test data, committed in tests/data.
inline std::filesystem::path testData(const std::filesystem::path& relative) {
  return std::filesystem::path(MIEN_TEST_DATA) / relative;
}

inline std::string readText(const std::filesystem::path& path) {
  std::ifstream stream(path, std::ios::binary);
  std::ostringstream buffer;
  buffer << stream.rdbuf();
  return buffer.str();
}

}  // namespace mien::test

// Declares `var` as the shared-data path `relative`, or skips the test with a message (fails it
// when CI is set).
#define MIEN_REQUIRE_SHARED_DATA(var, relative)                                   \
  const auto var##_optional = ::mien::test::sharedData(relative);                 \
  if (!var##_optional) {                                                          \
    if (::mien::test::inContinuousIntegration())                                  \
      FAIL() << "MIEN_SHARED_DATA lacks " << (relative) << ", which CI requires"; \
    GTEST_SKIP() << "MIEN_SHARED_DATA lacks " << (relative) << ": skipped";       \
  }                                                                               \
  const std::filesystem::path var = *var##_optional
