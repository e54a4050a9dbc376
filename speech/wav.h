// RIFF WAVE files: mono 16-bit PCM out; 16-bit PCM or 32-bit float, any channel count, in.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace mien::speech {

// The sample rates every reader accepts (Hz): telephone audio at 8 kHz down to 1 kHz, studio audio up
// to 384 kHz, all within libsamplerate's conversion ratios (1/256 to 256) to and from 16 kHz.
inline constexpr int kMinSampleRate = 1000;
inline constexpr int kMaxSampleRate = 384000;

struct Audio {
  int sample_rate = 0;            // Hz
  std::vector<std::int16_t> pcm;  // mono (channels are averaged on reading)
};

// Throws RuntimeError when the file cannot be written.
void writeWav(const std::filesystem::path& file, const Audio& audio);
// Throws InputError `FILE: speech::readWav(): ..., expected X but got Y`.
Audio readWav(const std::filesystem::path& file);
Audio parseWav(std::string_view bytes, std::string_view source);

}  // namespace mien::speech
