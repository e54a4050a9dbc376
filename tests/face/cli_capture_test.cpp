// `mien capture import` and `mien face fit-arkit` end to end: the mien binary of the build tree.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "face/arkit.h"
#include "face/fap_file.h"
#include "tests/support/run_mien.h"

namespace mien::face {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "mien-cli-capture-test";
  fs::create_directories(dir);
  return dir / name;
}

// A two-frame Live Link Face take: jawOpen 0.5 and HeadYaw 0.1 rad, then all zero.
std::string take(const std::string& extra_header = "") {
  std::string header = "Timecode,BlendShapeCount", first = "00:00:00:00.000,52",
              second = "00:00:00:01.000,52";
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    header += "," + std::string(kArkitBlendshapeNames[b]);
    first += b == 17 ? ",0.5" : ",0";
    second += ",0";
  }
  return header + ",HeadYaw" + extra_header + "\n" + first + ",0.1\n" + second + ",0\n";
}

TEST(CaptureCli, LiveLinkTakeToFapFile) {
  const fs::path csv = scratch("take.csv"), fap = scratch("take.fap");
  std::ofstream(csv) << take();
  const test::CommandResult run =
      test::runMien("capture import " + csv.string() + " --fps 30 -o " + fap.string());
  ASSERT_EQ(run.code, 0) << run.out;
  EXPECT_NE(run.out.find("\"frames\":2"), std::string::npos) << run.out;
  const FapSequence sequence = readFapFile(fap);
  ASSERT_EQ(sequence.frames.size(), 2u);
  EXPECT_EQ(sequence.fps, 30);
  // open_jaw: half the shipped jawOpen row (1390.69 FAPU), whole FAPU in the file; head_yaw 0.1 rad.
  EXPECT_EQ(sequence.frames[0].values[2], 695);
  EXPECT_EQ(sequence.frames[0].values[48], 10000);
  EXPECT_EQ(sequence.frames[1].values[2], 0);
}

TEST(CaptureCli, BadInputExitsTwoWithTheReason) {
  const fs::path csv = scratch("bad.csv");
  std::ofstream(csv) << take(",Mood");
  test::CommandResult run =
      test::runMien("capture import " + csv.string() + " -o " + scratch("bad.fap").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: " + csv.string() +
                ":1: face::offline::readLiveLinkCsv(): column \"Mood\", expected Timecode, BlendShapeCount, "
                "ARKit's 52 blendshapes, head and eye angles (face/offline/live_link.h) but got an unknown "
                "name\n");
  run = test::runMien("capture import take.trc --markers " + std::string(MIEN_SOURCE_DIR) +
                      "/config/examples/capture/markers-27.yaml -o x.fap");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: agent::capture import(): --markers, expected --model MODEL too but got no --model\n");
  run = test::runMien("face fit-arkit --ict " + scratch("no-such-kit").string() + " -o x.yaml");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.out.find("face::offline::fitArkitFaps(): ICT FaceKit folder"), std::string::npos) << run.out;
}

TEST(CaptureCli, ShippedMarkerMapChecks) {
  const test::CommandResult run =
      test::runMien("config check capture-markers " + std::string(MIEN_SOURCE_DIR) +
                    "/config/examples/capture/markers-27.yaml");
  EXPECT_EQ(run.code, 0) << run.out;
}

}  // namespace
}  // namespace mien::face
