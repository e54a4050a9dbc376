#include "speech/audio_file.h"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <span>
#include <string>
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

Audio readAudioFile(const std::filesystem::path& file, int sample_rate, std::size_t max_frames) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(file, error)) {
    throw InputError(errorText(kWhere, "cannot read file " + file.string(), "a readable audio file",
                               std::filesystem::exists(file, error) ? "not a regular file" : "no such file"));
  }
  const auto fail = [&](std::string_view what, std::string_view expected, std::string_view got) {
    return InputError(file.string() + ": " + errorText(kWhere, what, expected, got));
  };
  SF_INFO info{};
  const std::unique_ptr<SNDFILE, SndfileCloser> handle(sf_open(file.c_str(), SFM_READ, &info));
  if (!handle) {
    // libsndfile's own message depends on the decoder it last tried (the file name hints MP3): not given.
    throw fail("audio", "a WAV, FLAC, Ogg Vorbis/Opus or MP3 file", "contents of no known audio format");
  }
  if (info.channels < 1 || info.samplerate < kMinSampleRate || info.samplerate > kMaxSampleRate) {
    throw fail("format",
               "at least one channel and a sample rate of " + std::to_string(kMinSampleRate) + " to " +
                   std::to_string(kMaxSampleRate) + " Hz",
               std::to_string(info.channels) + " channels at " + std::to_string(info.samplerate) + " Hz");
  }
  // Frames are read in blocks, and the count in the header is only a hint (MP3 and Ogg files do not
  // always know their length; a damaged header may claim any length): nothing is allocated from it.
  constexpr std::size_t kBlock = 4096;
  const auto channels = static_cast<std::size_t>(info.channels);
  std::vector<float> block(kBlock * channels);
  std::vector<float> mono(kBlock);
  const bool resample = sample_rate > 0 && sample_rate != info.samplerate;
  std::optional<StreamResampler> resampler;
  if (resample) resampler.emplace(info.samplerate, sample_rate);
  Audio audio;
  audio.sample_rate = resample ? sample_rate : info.samplerate;
  std::size_t frames = 0;
  for (;;) {
    const sf_count_t got = sf_readf_float(handle.get(), block.data(), kBlock);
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

}  // namespace mien::speech
