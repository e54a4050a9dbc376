#include "speech/wav.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "config/error.h"
#include "config/schema.h"

namespace mien::speech {
namespace {

void put16(std::string& out, std::uint16_t v) {
  out += static_cast<char>(v & 0xFF);
  out += static_cast<char>(v >> 8);
}
void put32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xFF);
}
std::uint32_t get32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(i)]);
  return v;
}
std::uint16_t get16(std::string_view b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) |
                                    (static_cast<unsigned char>(b[at + 1]) << 8));
}

}  // namespace

void writeWav(const std::filesystem::path& file, const Audio& audio) {
  std::string out;
  const auto data_bytes = static_cast<std::uint32_t>(audio.pcm.size() * 2);
  out += "RIFF";
  put32(out, 36 + data_bytes);
  out += "WAVEfmt ";
  put32(out, 16);
  put16(out, 1);  // PCM
  put16(out, 1);  // mono
  put32(out, static_cast<std::uint32_t>(audio.sample_rate));
  put32(out, static_cast<std::uint32_t>(audio.sample_rate) * 2);
  put16(out, 2);
  put16(out, 16);
  out += "data";
  put32(out, data_bytes);
  for (std::int16_t s : audio.pcm) put16(out, static_cast<std::uint16_t>(s));
  std::ofstream stream(file, std::ios::binary);
  stream.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!stream) {
    throw RuntimeError(errorText("speech::writeWav", "cannot write file " + file.string(), "a writable path",
                                 std::strerror(errno)));
  }
}

Audio parseWav(std::string_view b, std::string_view source) {
  const auto fail = [&](std::string_view what, std::string_view expected, std::string_view got) {
    return InputError(std::string(source) + ": " + errorText("speech::readWav", what, expected, got));
  };
  if (b.size() < 12 || b.substr(0, 4) != "RIFF" || b.substr(8, 4) != "WAVE") {
    throw fail("header", "a RIFF WAVE file",
               b.size() < 12 ? std::to_string(b.size()) + " bytes" : quote(b.substr(0, 4)));
  }
  std::size_t at = 12;
  int format = 0, channels = 0, bits = 0, rate = 0;
  bool have_format = false;
  while (at + 8 <= b.size()) {
    const std::string_view id = b.substr(at, 4);
    const std::uint32_t size = get32(b, at + 4);
    const std::size_t body = at + 8;
    if (body + size > b.size() && id != "data")
      throw fail("chunk " + quote(id), std::to_string(size) + " bytes", "fewer");
    if (id == "fmt ") {
      if (size < 16) throw fail("fmt chunk", "16 bytes or more", std::to_string(size));
      format = get16(b, body);
      channels = get16(b, body + 2);
      rate = static_cast<int>(get32(b, body + 4));
      bits = get16(b, body + 14);
      if (format == 0xFFFE && size >= 26) format = get16(b, body + 24);  // WAVE_FORMAT_EXTENSIBLE
      have_format = true;
    } else if (id == "data") {
      if (!have_format) throw fail("chunks", "fmt before data", "data first");
      const bool pcm16 = format == 1 && bits == 16;
      const bool float32 = format == 3 && bits == 32;
      if (!pcm16 && !float32) {
        throw fail("sample format", "16-bit PCM or 32-bit float",
                   "format " + std::to_string(format) + " with " + std::to_string(bits) + " bits");
      }
      if (channels < 1 || rate < kMinSampleRate || rate > kMaxSampleRate) {
        throw fail("fmt chunk",
                   "at least one channel and a sample rate of " + std::to_string(kMinSampleRate) + " to " +
                       std::to_string(kMaxSampleRate) + " Hz",
                   std::to_string(channels) + " channels at " + std::to_string(rate) + " Hz");
      }
      const std::size_t available = std::min<std::size_t>(size, b.size() - body);
      const std::size_t frame_bytes = static_cast<std::size_t>(channels) * (bits / 8);
      Audio audio;
      audio.sample_rate = rate;
      audio.pcm.reserve(available / frame_bytes);
      for (std::size_t f = body; f + frame_bytes <= body + available; f += frame_bytes) {
        double sum = 0;
        for (int c = 0; c < channels; ++c) {
          const std::size_t p = f + static_cast<std::size_t>(c) * (bits / 8);
          if (pcm16) {
            sum += static_cast<std::int16_t>(get16(b, p));
          } else {
            float v = 0;
            const std::uint32_t raw = get32(b, p);
            std::memcpy(&v, &raw, 4);
            if (!std::isfinite(v)) {
              throw fail("sample of frame " + std::to_string((f - body) / frame_bytes), "a finite value",
                         std::isnan(v) ? "NaN" : "infinity");
            }
            sum += std::clamp(static_cast<double>(v), -1.0, 1.0) * 32767.0;
          }
        }
        audio.pcm.push_back(static_cast<std::int16_t>(std::lround(sum / channels)));
      }
      return audio;
    }
    at = body + size + (size & 1);
  }
  throw fail("chunks", "a data chunk", "none");
}

Audio readWav(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  if (!stream) {
    throw InputError(errorText("speech::readWav", "cannot read file " + file.string(), "a readable WAV file",
                               "no such file"));
  }
  const std::string bytes((std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  return parseWav(bytes, file.string());
}

}  // namespace mien::speech
