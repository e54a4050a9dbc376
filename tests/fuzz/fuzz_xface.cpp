// The Xface .fdp XML (face/offline/xface_loader.cpp), over the mesh of tests/data/face/tiny.wrl.
#include <filesystem>

#include "face/offline/face_loader.h"
#include "tests/fuzz/fuzz_support.h"

// The mesh the package names, copied beside it once, before the first input.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::filesystem::copy_file(std::filesystem::path(MIEN_TEST_DATA) / "face/tiny.wrl",
                             mien::fuzz::scratchDir() / "tiny.wrl",
                             std::filesystem::copy_options::overwrite_existing);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = mien::fuzz::scratchFile("tiny.fdp", mien::fuzz::text(data, size));
  std::vector<std::string> warnings;
  mien::fuzz::rejectsOrAccepts([&] { mien::face::offline::readXfacePackage(file, warnings); });
  return 0;
}
