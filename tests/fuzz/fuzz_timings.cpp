// The timings JSON of another TTS engine (speech/timings.h), against 1 s of silence at 1 kHz.
#include "speech/timings.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mien::fuzz::rejectsOrAccepts([&] {
    mien::speech::utteranceFromTimings(mien::fuzz::text(data, size), "fuzz.json",
                                       std::vector<std::int16_t>(1000), 1000, "en", nullptr);
  });
  return 0;
}
