// Audio files in any common format, decoded to the mono 16-bit PCM the speech pipeline reads.
//
// Decoding: libsndfile (Debian's 1.2: WAV and WAVE_FORMAT_EXTENSIBLE with 8/16/24/32-bit integer
// or 32/64-bit float samples at any rate and channel count, FLAC, Ogg Vorbis, Ogg Opus, MP3 through
// mpg123, AIFF, W64 ...). The format is found from the file's contents, not its name.
// Channels are averaged into one; float input is clipped to [-1, 1] before scaling to 16 bits.
// Resampling: libsamplerate's SRC_SINC_MEDIUM_QUALITY (band-limited sinc interpolation, 97 dB SNR,
// 90 % bandwidth: Castro Lopo, "libsamplerate", libsndfile.github.io/libsamplerate), when the
// file's rate is not the one asked for.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string_view>

#include "speech/wav.h"

namespace mien::speech {

// The longest file readAudioFile decodes by default, in frames at the file's rate: 2^28, about 93
// minutes at 48 kHz (512 MB of 16-bit samples). Compressed formats can pack hours of silence into a
// few kilobytes, so the bound is on what decodes, not on the file's size or its header.
inline constexpr std::size_t kMaxAudioFrames = std::size_t{1} << 28;

// Reads `file` and, when `sample_rate` > 0 differs from the file's, resamples it to `sample_rate`
// Hz as it decodes. Throws InputError naming the file and what is wrong with it:
//   `FILE: speech::readAudioFile(): audio, expected a WAV, FLAC, Ogg Vorbis/Opus or MP3 file but got
//    contents of no known audio format`
//   `FILE: speech::readAudioFile(): format, expected at least one channel and a sample rate of 1000 to
//    384000 Hz but got 1 channels at 10000000 Hz`
//   `FILE: speech::readAudioFile(): length, expected at most MAX frames but got more`
//   `FILE: speech::readAudioFile(): samples, expected at least one but got 0`
//   `speech::readAudioFile(): cannot read file FILE, expected a readable audio file but got no such file`
// The file is read whole (as readWav reads a WAV) and decoded from memory, as decodeAudio does.
Audio readAudioFile(const std::filesystem::path& file, int sample_rate = 0,
                    std::size_t max_frames = kMaxAudioFrames);

// An audio file's contents already in memory, decoded as readAudioFile decodes the file it reads
// (libsndfile's virtual I/O over `bytes`). `source` names the bytes in errors, which are
// readAudioFile's with speech::decodeAudio() as the function:
//   `SOURCE: speech::decodeAudio(): audio, expected a WAV, FLAC, Ogg Vorbis/Opus or MP3 file but got
//    contents of no known audio format`
Audio decodeAudio(std::string_view bytes, std::string_view source, int sample_rate = 0,
                  std::size_t max_frames = kMaxAudioFrames);

// libsamplerate's converters: kMedium (SRC_SINC_MEDIUM_QUALITY: 90 % of the band, 97 dB SNR) for
// audio that is kept or compared; kFastest (SRC_SINC_FASTEST: 80 % of the band, 97 dB SNR, about a
// fifth of the cost) where only features up to 0.8 of the output's Nyquist frequency are wanted
// (recognition at 16 kHz: PocketSphinx's filters end at 6.8 kHz).
enum class ResampleQuality { kMedium, kFastest };

// Resamples mono 16-bit `audio` to `sample_rate` Hz (libsamplerate, as above); the same audio when
// the rates agree. Throws RuntimeError when libsamplerate fails or the ratio of the rates is outside
// [1/256, 256] (rates within kMinSampleRate..kMaxSampleRate never are, to or from 16 kHz).
Audio resampleAudio(const Audio& audio, int sample_rate, ResampleQuality quality = ResampleQuality::kMedium);

}  // namespace mien::speech
