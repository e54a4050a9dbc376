// The ASCII .fap reader (face/fap_file.h).
#include "face/fap_file.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mien::fuzz::rejectsOrAccepts([&] { mien::face::parseFap(mien::fuzz::text(data, size), "fuzz.fap"); });
  return 0;
}
