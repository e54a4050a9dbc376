// Audio files: every format and sample layout the pipeline accepts, decoded and resampled to
// 22050 Hz; bad files rejected with the file's name and what is wrong. The inputs are tiny files
// written here with libsndfile itself: 0.4 s of a 440 Hz tone at half scale.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "config/error.h"
#include "speech/audio_file.h"
#include "tests/support/shared_data.h"

namespace {

using namespace mien;

constexpr double kTone = 440;       // Hz
constexpr double kAmplitude = 0.5;  // of full scale
constexpr double kSeconds = 0.4;

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "mien_audio_file_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

// Writes `samples` (interleaved, `channels` per frame) with `format` at `rate` Hz.
std::filesystem::path writeSamples(const std::string& name, int format, int rate, int channels,
                                   const std::vector<float>& samples) {
  const auto file = scratch(name);
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  SNDFILE* handle = sf_open(file.c_str(), SFM_WRITE, &info);
  EXPECT_NE(handle, nullptr) << name << ": " << sf_strerror(nullptr);
  if (!handle) return file;
  sf_writef_float(handle, samples.data(),
                  static_cast<sf_count_t>(samples.size() / static_cast<std::size_t>(channels)));
  sf_close(handle);
  return file;
}

// Writes the tone with `format` at `rate` Hz; channel 0 carries it, any other channel is silent.
std::filesystem::path writeTone(const std::string& name, int format, int rate, int channels) {
  const auto frames = static_cast<std::size_t>(kSeconds * rate);
  std::vector<float> samples(frames * static_cast<std::size_t>(channels), 0.0f);
  for (std::size_t i = 0; i < frames; ++i) {
    samples[i * static_cast<std::size_t>(channels)] = static_cast<float>(
        kAmplitude * std::sin(2 * std::numbers::pi * kTone * static_cast<double>(i) / rate));
  }
  return writeSamples(name, format, rate, channels, samples);
}

double rms(const speech::Audio& audio) {
  double sum = 0;
  for (const std::int16_t s : audio.pcm) sum += double(s) * s;
  return std::sqrt(sum / static_cast<double>(audio.pcm.size())) / 32768.0;
}

// Frequency from the upward zero crossings over the loud part (lossy codecs fade in and out).
double frequency(const speech::Audio& audio) {
  const std::size_t begin = audio.pcm.size() / 8, end = audio.pcm.size() * 7 / 8;
  int crossings = 0;
  std::size_t first = 0, last = 0;
  for (std::size_t i = begin + 1; i < end; ++i) {
    if (audio.pcm[i - 1] < 0 && audio.pcm[i] >= 0) {
      if (crossings == 0) first = i;
      last = i;
      ++crossings;
    }
  }
  return crossings > 1
             ? (crossings - 1) * static_cast<double>(audio.sample_rate) / static_cast<double>(last - first)
             : 0.0;
}

struct Case {
  std::string name;
  int format;
  int rate;
  int channels;
};

TEST(AudioFile, EveryFormatDecodesAndResamplesTo22050) {
  const std::vector<Case> cases = {
      {"u8.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_U8, 8000, 1},
      {"s16.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000, 1},
      {"s16-stereo.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 44100, 2},
      {"s24.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_24, 48000, 1},
      {"s32.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_32, 22050, 1},
      {"float.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 24000, 2},
      {"extensible.wav", SF_FORMAT_WAVEX | SF_FORMAT_PCM_16, 32000, 1},
      {"tone.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 44100, 1},
      {"tone.ogg", SF_FORMAT_OGG | SF_FORMAT_VORBIS, 44100, 1},
      {"tone.opus", SF_FORMAT_OGG | SF_FORMAT_OPUS, 48000, 1},
      {"tone.mp3", SF_FORMAT_MPEG | SF_FORMAT_MPEG_LAYER_III, 44100, 1},
  };
  for (const Case& c : cases) {
    const auto file = writeTone(c.name, c.format, c.rate, c.channels);
    const speech::Audio audio = speech::readAudioFile(file, 22050);
    EXPECT_EQ(audio.sample_rate, 22050) << c.name;
    // Lossy codecs add up to a few tens of ms of priming and padding.
    EXPECT_NEAR(static_cast<double>(audio.pcm.size()) / 22050, kSeconds, 0.06) << c.name;
    // A second, silent channel halves the mono mix.
    const double expected_rms = kAmplitude / std::numbers::sqrt2 / c.channels;
    EXPECT_NEAR(rms(audio), expected_rms, 0.1 * expected_rms) << c.name;
    EXPECT_NEAR(frequency(audio), kTone, 0.01 * kTone) << c.name;
  }
}

TEST(AudioFile, SixteenBitAtTheSameRateIsExact) {
  const auto file = writeTone("exact.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 22050, 1);
  const speech::Audio decoded = speech::readAudioFile(file, 22050);
  const speech::Audio plain = speech::readWav(file);
  EXPECT_EQ(decoded.pcm, plain.pcm);
  EXPECT_EQ(speech::readAudioFile(file).sample_rate, 22050);
}

std::string fileBytes(const std::filesystem::path& file) {
  std::ifstream stream(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(stream), std::istreambuf_iterator<char>()};
}

TEST(AudioFile, BytesInMemoryDecodeAsTheFile) {
  // The decoders that seek back and forth (FLAC, Ogg, MP3), from a buffer holding the file.
  for (const Case& c :
       std::vector<Case>{{"memory.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 44100, 2},
                         {"memory.ogg", SF_FORMAT_OGG | SF_FORMAT_VORBIS, 44100, 1},
                         {"memory.mp3", SF_FORMAT_MPEG | SF_FORMAT_MPEG_LAYER_III, 44100, 1}}) {
    const auto file = writeTone(c.name, c.format, c.rate, c.channels);
    const speech::Audio from_memory = speech::decodeAudio(fileBytes(file), c.name, 22050);
    EXPECT_EQ(from_memory.sample_rate, 22050) << c.name;
    EXPECT_NEAR(frequency(from_memory), kTone, 0.01 * kTone) << c.name;
    EXPECT_EQ(from_memory.pcm, speech::readAudioFile(file, 22050).pcm) << c.name;
  }
  // Errors name the source, with decodeAudio as the function.
  const auto error = [](std::string_view bytes) {
    try {
      speech::decodeAudio(bytes, "upload", 22050);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(""),
            "upload: speech::decodeAudio(): audio, expected a WAV, FLAC, Ogg Vorbis/Opus or MP3 file but got "
            "contents of no known audio format");
  const std::string flac = fileBytes(writeTone("cut.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 16000, 1));
  EXPECT_EQ(error(flac.substr(0, 4)),
            "upload: speech::decodeAudio(): audio, expected a WAV, FLAC, Ogg Vorbis/Opus or MP3 file but got "
            "contents of no known audio format");
  // A FLAC file cut in half: its decoder's own complaint, as from the file.
  EXPECT_EQ(
      error(flac.substr(0, flac.size() / 2)),
      "upload: speech::decodeAudio(): audio data, expected samples that decode but got Error : flac decoder "
      "lost sync.");
}

TEST(AudioFile, ManyChannelsAreReadInBlocksOfSamples) {
  // 1000 channels at 8 kHz, the tone in channel 0: 3,200 frames read 16 at a time, mixed to a
  // thousandth of the tone's level.
  const auto file = writeTone("thousand.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 8000, 1000);
  const speech::Audio audio = speech::readAudioFile(file);
  EXPECT_EQ(audio.pcm.size(), static_cast<std::size_t>(kSeconds * 8000));
  const double expected_rms = kAmplitude / std::numbers::sqrt2 / 1000;
  EXPECT_NEAR(rms(audio), expected_rms, 0.1 * expected_rms);
}

std::string message(const std::filesystem::path& file, std::size_t max_frames = speech::kMaxAudioFrames) {
  try {
    speech::readAudioFile(file, 22050, max_frames);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(AudioFile, BadFilesNameTheFileAndTheFault) {
  const auto text = scratch("not-audio.wav");
  std::ofstream(text) << "these are words, not sound\n";
  EXPECT_EQ(message(text),
            text.string() +
                ": speech::readAudioFile(): audio, expected a WAV, FLAC, Ogg Vorbis/Opus or MP3 "
                "file but got contents of no known audio format");

  const auto empty = writeSamples("empty.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 16000, 1, {});
  EXPECT_EQ(message(empty),
            empty.string() + ": speech::readAudioFile(): samples, expected at least one but got 0");

  EXPECT_EQ(
      message("/nonexistent.mp3"),
      "speech::readAudioFile(): cannot read file /nonexistent.mp3, expected a readable audio file but got "
      "no such file");
  const auto folder = scratch("");
  EXPECT_EQ(message(folder), "speech::readAudioFile(): cannot read file " + folder.string() +
                                 ", expected a readable audio file but got not a regular file");
}

// A RIFF WAVE header of 16-bit mono PCM at `rate` Hz followed by `frames` silent frames.
std::string wavBytes(std::uint32_t rate, std::uint32_t frames) {
  std::string bytes;
  const auto put = [&](std::uint32_t value, int size) {
    for (int i = 0; i < size; ++i) bytes.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
  };
  bytes += "RIFF";
  put(36 + 2 * frames, 4);
  bytes += "WAVEfmt ";
  put(16, 4);
  put(1, 2);  // PCM
  put(1, 2);  // mono
  put(rate, 4);
  put(rate * 2, 4);
  put(2, 2);
  put(16, 2);
  bytes += "data";
  put(2 * frames, 4);
  bytes.append(2 * static_cast<std::size_t>(frames), '\0');
  return bytes;
}

TEST(AudioFile, SampleRatesOutsideTheResamplersRangeAreRejected) {
  const auto file = scratch("ten-megahertz.wav");
  std::ofstream(file, std::ios::binary) << wavBytes(10'000'000, 100);
  EXPECT_EQ(message(file),
            file.string() +
                ": speech::readAudioFile(): format, expected at least one channel and a sample "
                "rate of 1000 to 384000 Hz but got 1 channels at 10000000 Hz");
  try {
    speech::readWav(file);
    ADD_FAILURE() << "readWav accepted 10 MHz";
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        file.string() +
            ": speech::readWav(): fmt chunk, expected at least one channel and a sample rate of 1000 to "
            "384000 Hz but got 1 channels at 10000000 Hz");
  }
  const auto highest = scratch("highest.wav");
  std::ofstream(highest, std::ios::binary) << wavBytes(384'000, 3840);
  const speech::Audio audio = speech::readAudioFile(highest, 16000);
  EXPECT_EQ(audio.sample_rate, 16000);
  EXPECT_NEAR(static_cast<double>(audio.pcm.size()), 160.0, 2.0);  // 10 ms
}

TEST(AudioFile, NonFiniteFloatSamplesAreRejected) {
  const auto file =
      writeSamples("nan.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 16000, 1, {0.1f, 0.2f, std::nanf(""), 0.3f});
  EXPECT_EQ(
      message(file),
      file.string() + ": speech::readAudioFile(): sample of frame 2, expected a finite value but got NaN");
  try {
    speech::readWav(file);
    ADD_FAILURE() << "readWav accepted NaN";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              file.string() + ": speech::readWav(): sample of frame 2, expected a finite value but got NaN");
  }
}

TEST(AudioFile, TheLengthBoundCountsDecodedFramesNotTheHeader) {
  // 0.4 s at 16 kHz is 6,400 frames: one more than the bound is refused, the bound itself decodes.
  const auto file = writeTone("bounded.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 16000, 1);
  EXPECT_EQ(message(file, 6399),
            file.string() + ": speech::readAudioFile(): length, expected at most 6399 frames but got more");
  EXPECT_EQ(message(file, 6400), "no error");
  // A data chunk claiming 4 G frames over 100 real ones: the 100 decode, nothing is sized by the claim.
  const auto claim = scratch("claims-more.wav");
  std::string bytes = wavBytes(16000, 100);
  bytes.replace(40, 4, std::string("\xf0\xff\xff\xff", 4));
  std::ofstream(claim, std::ios::binary) << bytes;
  EXPECT_EQ(speech::readAudioFile(claim).pcm.size(), 100u);
}

}  // namespace
