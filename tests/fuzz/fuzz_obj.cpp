// Wavefront OBJ (face/offline/obj_loader.cpp).
#include "face/offline/face_loader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = mien::fuzz::scratchFile("fuzz.obj", mien::fuzz::text(data, size));
  mien::fuzz::rejectsOrAccepts([&] { mien::face::offline::readObj(file); });
  return 0;
}
