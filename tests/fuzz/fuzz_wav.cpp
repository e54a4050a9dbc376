// WAV files (speech/wav.h).
#include "speech/wav.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mien::fuzz::rejectsOrAccepts([&] { mien::speech::parseWav(mien::fuzz::text(data, size), "fuzz.wav"); });
  return 0;
}
