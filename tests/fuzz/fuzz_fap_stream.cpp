// The compact FAP stream decoder (agent/fap_stream.h).
#include "agent/fap_stream.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mien::fuzz::rejectsOrAccepts([&] { mien::agent::decodeFapStream({data, size}, "fuzz.faps"); });
  return 0;
}
