// The VRML 97 reader (face/offline/vrml.h).
#include "face/offline/vrml.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> warnings;
  mien::fuzz::rejectsOrAccepts(
      [&] { mien::face::offline::parseVrml(mien::fuzz::text(data, size), "fuzz.wrl", warnings); });
  return 0;
}
