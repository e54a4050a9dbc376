// What a client of `say_audio` (agent/docs/protocol.md "Live audio") needs in the serve tests and
// benchmarks: espeak-ng speech read back from the WAV `mien speech say --wav` writes, and the
// binary audio chunks. C++17 like its users (websocketpp 0.8.2 is not C++20).
#pragma once

#include <cstdint>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace mien::test {

inline std::uint32_t readLe32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (int b = 3; b >= 0; --b)
    value = (value << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(b)]);
  return value;
}

// The samples and rate of a mono 16-bit PCM WAV file (its "fmt " and "data" chunks).
struct Wav16 {
  std::uint32_t rate = 0;
  std::vector<std::int16_t> pcm;
};

inline Wav16 readWav16(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Wav16 wav;
  for (std::size_t at = 12; at + 8 <= bytes.size();) {
    const std::string id = bytes.substr(at, 4);
    const std::uint32_t size = readLe32(bytes, at + 4);
    if (id == "fmt " && at + 16 <= bytes.size()) wav.rate = readLe32(bytes, at + 12);
    if (id == "data") {
      for (std::size_t i = at + 8; i + 1 < at + 8 + size && i + 1 < bytes.size(); i += 2)
        wav.pcm.push_back(static_cast<std::int16_t>(static_cast<unsigned char>(bytes[i]) |
                                                    (static_cast<unsigned char>(bytes[i + 1]) << 8)));
    }
    at += 8 + size + (size & 1);
  }
  return wav;
}

// A binary say_audio chunk: `magic` ("\xFFMAI"), utterance, first sample, rate (u32 LE), s16le samples.
inline std::string liveAudioChunk(std::uint32_t utterance, std::uint32_t first, std::uint32_t rate,
                                  const std::int16_t* samples, std::size_t count,
                                  const char* magic = "\xFFMAI") {
  std::string out(magic, 4);
  for (const std::uint32_t value : {utterance, first, rate})
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<char>((value >> (8 * b)) & 0xFF));
  for (std::size_t i = 0; i < count; ++i) {
    const auto sample = static_cast<std::uint16_t>(samples[i]);
    out.push_back(static_cast<char>(sample & 0xFF));
    out.push_back(static_cast<char>(sample >> 8));
  }
  return out;
}

}  // namespace mien::test
