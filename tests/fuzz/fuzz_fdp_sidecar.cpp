// The FDP sidecar JSON of glTF and OBJ models (face/offline/face_loader.h), on tests/data/face/tiny.obj.
#include "face/offline/face_loader.h"
#include "tests/fuzz/fuzz_support.h"

namespace {
const mien::face::FaceModel* tiny = nullptr;  // read once, before the first input
}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tiny = new mien::face::FaceModel(
      mien::face::offline::readObj(std::filesystem::path(MIEN_TEST_DATA) / "face/tiny.obj"));
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = mien::fuzz::scratchFile("fuzz.fdp.json", mien::fuzz::text(data, size));
  mien::face::FaceModel model = *tiny;
  mien::fuzz::rejectsOrAccepts([&] { mien::face::offline::applyFdpSidecar(model, file); });
  return 0;
}
