#include "speech/audio_file.h"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <system_error>

#include "config/error.h"

namespace mien::speech {
namespace {

constexpr const char* kWhere = "speech::readAudioFile";

struct SndfileCloser {
  void operator()(SNDFILE* handle) const { sf_close(handle); }
};

// libsndfile's float scale: integer samples are divided by 2^(bits-1), so 16-bit input comes back exact.
std::int16_t toPcm16(float sample) {
  return static_cast<std::int16_t>(std::clamp(std::lround(sample * 32768.0f), -32768L, 32767L));
}

// libsamplerate's streaming converter: mono float blocks in, 16-bit samples appended to `out`.
class StreamResampler {
 public:
  StreamResampler(int from_rate, int to_rate, int converter = SRC_SINC_MEDIUM_QUALITY)
      : ratio_(static_cast<double>(to_rate) / from_rate), state_(src_new(converter, 1, &error_)) {
    if (!state_) fail();
    if (src_is_valid_ratio(ratio_) == 0) {
      throw RuntimeError(errorText("speech::resampleAudio", "resampling ratio", "one in [1/256, 256]",
                                   std::to_string(ratio_)));
    }
  }
  ~StreamResampler() { src_delete(state_); }
  StreamResampler(const StreamResampler&) = delete;
  StreamResampler& operator=(const StreamResampler&) = delete;

  // Converts `in` (the last block when `end` is set) and appends the result to `out`.
  void push(std::span<const float> in, bool end, std::vector<std::int16_t>& out) {
    output_.resize(static_cast<std::size_t>(std::ceil(static_cast<double>(in.size()) * ratio_)) + 64);
    SRC_DATA data{};
    data.data_in = in.data();
    data.input_frames = static_cast<long>(in.size());
    data.src_ratio = ratio_;
    data.end_of_input = end ? 1 : 0;
    for (;;) {
      data.data_out = output_.data();
      data.output_frames = static_cast<long>(output_.size());
      if ((error_ = src_process(state_, &data)) != 0) fail();
      for (long i = 0; i < data.output_frames_gen; ++i)
        out.push_back(toPcm16(output_[static_cast<std::size_t>(i)]));
      data.data_in += data.input_frames_used;
      data.input_frames -= data.input_frames_used;
      // At the end the converter drains its filter's tail in as many calls as it needs.
      if (data.input_frames == 0 && (!end || data.output_frames_gen == 0)) return;
    }
  }

 private:
  [[noreturn]] void fail() const {
    throw RuntimeError(
        errorText("speech::resampleAudio", "resampling", "libsamplerate to succeed", src_strerror(error_)));
  }
  double ratio_;
  int error_ = 0;
  SRC_STATE* state_;
  std::vector<float> output_;
};

}  // namespace

Audio resampleAudio(const Audio& audio, int sample_rate, ResampleQuality quality) {
  if (sample_rate <= 0 || audio.sample_rate == sample_rate || audio.pcm.empty()) {
    Audio same = audio;
    if (sample_rate > 0) same.sample_rate = sample_rate;
    return same;
  }
  StreamResampler resampler(
      audio.sample_rate, sample_rate,
      quality == ResampleQuality::kFastest ? SRC_SINC_FASTEST : SRC_SINC_MEDIUM_QUALITY);
  Audio result;
  result.sample_rate = sample_rate;
  result.pcm.reserve(static_cast<std::size_t>(
      std::ceil(static_cast<double>(audio.pcm.size()) * sample_rate / audio.sample_rate)));
  constexpr std::size_t kBlock = 4096;
  std::vector<float> block(kBlock);
  for (std::size_t at = 0; at < audio.pcm.size(); at += kBlock) {
    const std::size_t n = std::min(kBlock, audio.pcm.size() - at);
    src_short_to_float_array(audio.pcm.data() + at, block.data(), static_cast<int>(n));
    resampler.push(std::span(block).first(n), at + n == audio.pcm.size(), result.pcm);
  }
  return result;
}

namespace {

// An audio file's bytes as libsndfile's virtual I/O reads them: read-only, and a seek may go past
// the end (reads there give nothing), as on a file.
struct MemoryFile {
  std::string_view bytes;
  sf_count_t at = 0;
};

sf_count_t memoryLength(void* user) {
  return static_cast<sf_count_t>(static_cast<const MemoryFile*>(user)->bytes.size());
}

sf_count_t memorySeek(sf_count_t offset, int whence, void* user) {
  MemoryFile& file = *static_cast<MemoryFile*>(user);
  const sf_count_t base = whence == SEEK_SET   ? 0
                          : whence == SEEK_CUR ? file.at
                                               : static_cast<sf_count_t>(file.bytes.size());
  // A position before the start, or past what sf_count_t holds, is refused as lseek refuses it.
  if (offset < -base || offset > std::numeric_limits<sf_count_t>::max() - base) return -1;
  file.at = base + offset;
  return file.at;
}

sf_count_t memoryRead(void* out, sf_count_t count, void* user) {
  MemoryFile& file = *static_cast<MemoryFile*>(user);
  const auto size = static_cast<sf_count_t>(file.bytes.size());
  const sf_count_t n = std::clamp<sf_count_t>(std::min(count, size - file.at), 0, size);
  if (n > 0) std::memcpy(out, file.bytes.data() + file.at, static_cast<std::size_t>(n));
  file.at += n;
  return n;
}

sf_count_t memoryWrite(const void*, sf_count_t, void*) {
  return 0;
}

sf_count_t memoryTell(void* user) {
  return static_cast<const MemoryFile*>(user)->at;
}

// The decoder behind readAudioFile and decodeAudio; errors are `SOURCE: WHERE(): ...`.
Audio decode(std::string_view bytes, std::string_view source, std::string_view where, int sample_rate,
             std::size_t max_frames) {
  const auto fail = [&](std::string_view what, std::string_view expected, std::string_view got) {
    return InputError(std::string(source) + ": " + errorText(where, what, expected, got));
  };
  SF_VIRTUAL_IO io{memoryLength, memorySeek, memoryRead, memoryWrite, memoryTell};
  MemoryFile memory{bytes};
  SF_INFO info{};
  const std::unique_ptr<SNDFILE, SndfileCloser> handle(sf_open_virtual(&io, SFM_READ, &info, &memory));
  if (!handle) {
    // libsndfile's own message depends on the decoder it last tried: not given.
    throw fail("audio", "a WAV, FLAC, Ogg Vorbis/Opus or MP3 file", "contents of no known audio format");
  }
  if (info.channels < 1 || info.samplerate < kMinSampleRate || info.samplerate > kMaxSampleRate) {
    throw fail("format",
               "at least one channel and a sample rate of " + std::to_string(kMinSampleRate) + " to " +
                   std::to_string(kMaxSampleRate) + " Hz",
               std::to_string(info.channels) + " channels at " + std::to_string(info.samplerate) + " Hz");
  }
  // Frames are read in blocks of at most kBlockSamples samples, and the count in the header is only
  // a hint (MP3 and Ogg files do not always know their length; a damaged header may claim any
  // length): nothing is allocated from it.
  constexpr std::size_t kBlockSamples = 16384;
  const auto channels = static_cast<std::size_t>(info.channels);
  const std::size_t block_frames = std::max<std::size_t>(1, kBlockSamples / channels);
  std::vector<float> block(block_frames * channels);
  std::vector<float> mono(block_frames);
  const bool resample = sample_rate > 0 && sample_rate != info.samplerate;
  std::optional<StreamResampler> resampler;
  if (resample) resampler.emplace(info.samplerate, sample_rate);
  Audio audio;
  audio.sample_rate = resample ? sample_rate : info.samplerate;
  std::size_t frames = 0;
  for (;;) {
    const sf_count_t got = sf_readf_float(handle.get(), block.data(), static_cast<sf_count_t>(block_frames));
    const auto n = static_cast<std::size_t>(std::max<sf_count_t>(got, 0));
    frames += n;
    if (frames > max_frames) {
      throw fail("length", "at most " + std::to_string(max_frames) + " frames", "more");
    }
    for (std::size_t f = 0; f < n; ++f) {
      float sum = 0;
      for (std::size_t c = 0; c < channels; ++c) {
        const float sample = block[f * channels + c];
        if (!std::isfinite(sample)) {
          throw fail("sample of frame " + std::to_string(frames - n + f), "a finite value",
                     std::isnan(sample) ? "NaN" : "infinity");
        }
        sum += std::clamp(sample, -1.0f, 1.0f);
      }
      mono[f] = sum / static_cast<float>(channels);
    }
    if (resampler) {
      resampler->push(std::span(mono).first(n), n == 0, audio.pcm);
    } else {
      for (std::size_t f = 0; f < n; ++f) audio.pcm.push_back(toPcm16(mono[f]));
    }
    if (n == 0) break;
  }
  if (const int status = sf_error(handle.get()); status != SF_ERR_NO_ERROR) {
    throw fail("audio data", "samples that decode", sf_error_number(status));
  }
  if (frames == 0) throw fail("samples", "at least one", "0");
  return audio;
}

}  // namespace

Audio readAudioFile(const std::filesystem::path& file, int sample_rate, std::size_t max_frames) {
  std::error_code error;
  const auto cannot = [&](std::string_view got) {
    return InputError(errorText(kWhere, "cannot read file " + file.string(), "a readable audio file", got));
  };
  if (!std::filesystem::is_regular_file(file, error))
    throw cannot(std::filesystem::exists(file, error) ? "not a regular file" : "no such file");
  // Read whole, as readWav reads a WAV, then decoded from memory.
  const std::uintmax_t size = std::filesystem::file_size(file, error);
  std::ifstream stream(file, std::ios::binary);
  if (error || !stream) throw cannot("a file that cannot be opened");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  stream.read(bytes.data(), static_cast<std::streamsize>(size));
  bytes.resize(static_cast<std::size_t>(stream.gcount()));
  return decode(bytes, file.string(), kWhere, sample_rate, max_frames);
}

Audio decodeAudio(std::string_view bytes, std::string_view source, int sample_rate, std::size_t max_frames) {
  return decode(bytes, source, "speech::decodeAudio", sample_rate, max_frames);
}

}  // namespace mien::speech
