// The dialogue-mark language (agent/marks.h): "Hi! [nod] Good [joy 0.8] news [pause 0.3]".
#include "agent/marks.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mien::fuzz::rejectsOrAccepts([&] { mien::agent::parseMarks(mien::fuzz::text(data, size), "fuzz"); });
  return 0;
}
