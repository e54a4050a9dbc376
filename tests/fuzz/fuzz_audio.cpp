// Audio files through libsndfile (speech/audio_file.h): WAV, FLAC, Ogg Vorbis/Opus, MP3, AIFF ...
// decoded from memory (decodeAudio, the decoder readAudioFile runs on the file it reads whole) and
// resampled to 16 kHz. The length bound is lowered to 2^22 frames (87 s at 48 kHz) so that a few
// kilobytes of compressed silence decode well within libFuzzer's time limit; the default bound is
// checked by tests/speech/audio_file_test.
#include "speech/audio_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mien::fuzz::rejectsOrAccepts([&] {
    mien::speech::decodeAudio(mien::fuzz::text(data, size), "fuzz.audio", 16000, std::size_t{1} << 22);
  });
  return 0;
}
