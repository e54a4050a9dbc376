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

#include <filesystem>

#include "speech/wav.h"

namespace mien::speech {

// Reads `file` and, when `sample_rate` > 0 differs from the file's, resamples it to `sample_rate`
// Hz. Throws InputError naming the file and what is wrong with it:
//   `FILE: speech::readAudioFile(): audio, expected a WAV, FLAC, Ogg Vorbis/Opus or MP3 file but got
//    contents of no known audio format`
//   `FILE: speech::readAudioFile(): samples, expected at least one but got 0`
//   `speech::readAudioFile(): cannot read file FILE, expected a readable audio file but got no such file`
Audio readAudioFile(const std::filesystem::path& file, int sample_rate = 0);

// Resamples mono 16-bit `audio` to `sample_rate` Hz (libsamplerate, as above); the same audio when
// the rates agree. Throws RuntimeError when libsamplerate fails.
Audio resampleAudio(const Audio& audio, int sample_rate);

}  // namespace mien::speech
