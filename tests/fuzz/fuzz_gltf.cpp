// glTF and GLB (face/offline/gltf_loader.cpp): inputs that start with "glTF" are read as GLB, as a
// face, with their morph targets, and for a weights animation.
#include "face/offline/face_loader.h"
#include "face/offline/morph_loader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes = mien::fuzz::text(data, size);
  const auto file = mien::fuzz::scratchFile(bytes.starts_with("glTF") ? "fuzz.glb" : "fuzz.gltf", bytes);
  mien::fuzz::rejectsOrAccepts([&] { mien::face::offline::readGltf(file); });
  mien::fuzz::rejectsOrAccepts([&] {
    mien::face::offline::GltfMorphTargets morphs;
    mien::face::offline::readGltf(file, morphs);
  });
  mien::fuzz::rejectsOrAccepts([&] { mien::face::offline::readGltfWeightsAnimation(file); });
  return 0;
}
