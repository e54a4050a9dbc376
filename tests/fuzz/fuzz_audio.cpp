// Audio files through libsndfile (speech/audio_file.h): WAV, FLAC, Ogg Vorbis/Opus, MP3, AIFF ...
// from a scratch file (the reader takes a path), decoded and resampled to 16 kHz.
#include "speech/audio_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = mien::fuzz::scratchFile("input.audio", mien::fuzz::text(data, size));
  mien::fuzz::rejectsOrAccepts([&] { mien::speech::readAudioFile(file, 16000); });
  return 0;
}
