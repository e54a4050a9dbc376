// glTF and GLB (face/offline/gltf_loader.cpp): inputs that start with "glTF" are read as GLB.
#include "face/offline/face_loader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = mien::fuzz::text(data, size);
  const auto file = mien::fuzz::scratchFile(bytes.starts_with("glTF") ? "fuzz.glb" : "fuzz.gltf", bytes);
  mien::fuzz::rejectsOrAccepts([&] { mien::face::offline::readGltf(file); });
  return 0;
}
