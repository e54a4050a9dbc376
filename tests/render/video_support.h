// Helpers for video tests and benchmarks: WAV files written by hand, ffprobe and ffmpeg decoding.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "tests/support/run_mien.h"

namespace mien::test {

// A 16-bit mono PCM WAV: silence, then a 440 Hz tone from `tone_start` seconds to the end.
inline void writeToneWav(const std::filesystem::path& file, double seconds, double tone_start, int rate = 22050) {
  const auto frames = static_cast<std::uint32_t>(std::lround(seconds * rate));
  std::vector<std::int16_t> samples(frames, 0);
  for (std::uint32_t i = static_cast<std::uint32_t>(std::lround(tone_start * rate)); i < frames; ++i)
    samples[i] = static_cast<std::int16_t>(12000.0 * std::sin(2.0 * 3.14159265358979 * 440.0 * i / rate));
  std::ofstream out(file, std::ios::binary);
  const auto u32 = [&](std::uint32_t v) { out.write(reinterpret_cast<const char*>(&v), 4); };
  const auto u16 = [&](std::uint16_t v) { out.write(reinterpret_cast<const char*>(&v), 2); };
  out.write("RIFF", 4);
  u32(36 + frames * 2);
  out.write("WAVEfmt ", 8);
  u32(16);
  u16(1);
  u16(1);
  u32(static_cast<std::uint32_t>(rate));
  u32(static_cast<std::uint32_t>(rate) * 2);
  u16(2);
  u16(16);
  out.write("data", 4);
  u32(frames * 2);
  out.write(reinterpret_cast<const char*>(samples.data()), static_cast<std::streamsize>(samples.size() * 2));
}

// stdout of a shell command (stderr dropped).
inline std::string capture(const std::string& command) {
  return runCommand(command + " 2>/dev/null").out;
}

// One value of `ffprobe -show_entries stream=ENTRY` for the first video (v) or audio (a) stream.
inline std::string probe(const std::filesystem::path& file, const char* stream, const char* entry) {
  std::string text = capture("ffprobe -v error -select_streams " + std::string(stream) + ":0 -count_frames -show_entries stream=" +
                             entry + " -of default=noprint_wrappers=1:nokey=1 '" + file.string() + "'");
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text;
}

// The audio of a media file decoded to mono 16-bit samples at `rate` Hz.
inline std::vector<std::int16_t> decodeAudio(const std::filesystem::path& file, int rate = 22050) {
  const std::string raw = capture("ffmpeg -v error -i '" + file.string() + "' -vn -f s16le -ac 1 -ar " +
                                  std::to_string(rate) + " -");
  std::vector<std::int16_t> samples(raw.size() / 2);
  std::copy_n(raw.data(), samples.size() * 2, reinterpret_cast<char*>(samples.data()));
  return samples;
}

}  // namespace mien::test
