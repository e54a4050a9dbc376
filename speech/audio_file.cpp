#include "speech/audio_file.h"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <memory>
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

}  // namespace

Audio resampleAudio(const Audio& audio, int sample_rate) {
  if (sample_rate <= 0 || audio.sample_rate == sample_rate || audio.pcm.empty()) {
    Audio same = audio;
    if (sample_rate > 0) same.sample_rate = sample_rate;
    return same;
  }
  std::vector<float> in(audio.pcm.size());
  src_short_to_float_array(audio.pcm.data(), in.data(), static_cast<int>(in.size()));
  const double ratio = static_cast<double>(sample_rate) / audio.sample_rate;
  std::vector<float> out(static_cast<std::size_t>(std::ceil(static_cast<double>(in.size()) * ratio)) + 16);
  SRC_DATA data{};
  data.data_in = in.data();
  data.data_out = out.data();
  data.input_frames = static_cast<long>(in.size());
  data.output_frames = static_cast<long>(out.size());
  data.src_ratio = ratio;
  if (const int status = src_simple(&data, SRC_SINC_MEDIUM_QUALITY, 1); status != 0) {
    throw RuntimeError(
        errorText("speech::resampleAudio", "resampling", "libsamplerate to succeed", src_strerror(status)));
  }
  Audio result;
  result.sample_rate = sample_rate;
  result.pcm.resize(static_cast<std::size_t>(data.output_frames_gen));
  for (std::size_t i = 0; i < result.pcm.size(); ++i) result.pcm[i] = toPcm16(out[i]);
  return result;
}

Audio readAudioFile(const std::filesystem::path& file, int sample_rate) {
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
  if (info.channels < 1 || info.samplerate < 1000) {
    throw fail("format", "at least one channel and a sample rate >= 1000 Hz",
               std::to_string(info.channels) + " channels at " + std::to_string(info.samplerate) + " Hz");
  }
  // Frames are read in blocks: MP3 and Ogg files do not always know their length up front.
  const auto channels = static_cast<std::size_t>(info.channels);
  std::vector<float> block(4096 * channels);
  Audio audio;
  audio.sample_rate = info.samplerate;
  if (info.frames > 0 && info.frames < (sf_count_t{1} << 32))
    audio.pcm.reserve(static_cast<std::size_t>(info.frames));
  for (;;) {
    const sf_count_t got = sf_readf_float(handle.get(), block.data(), 4096);
    if (got <= 0) break;
    for (std::size_t f = 0; f < static_cast<std::size_t>(got); ++f) {
      float sum = 0;
      for (std::size_t c = 0; c < channels; ++c) sum += std::clamp(block[f * channels + c], -1.0f, 1.0f);
      audio.pcm.push_back(toPcm16(sum / static_cast<float>(channels)));
    }
  }
  if (const int status = sf_error(handle.get()); status != SF_ERR_NO_ERROR) {
    throw fail("audio data", "samples that decode", sf_error_number(status));
  }
  if (audio.pcm.empty()) throw fail("samples", "at least one", "0");
  return resampleAudio(audio, sample_rate);
}

}  // namespace mien::speech
