// Live Link Face CSV -> FAPs (face/offline/live_link.h).
#include <gtest/gtest.h>

#include <string>

#include "config/error.h"
#include "face/offline/live_link.h"

namespace mien::face {
namespace {

using offline::parseLiveLinkCsv;

// Live Link Face's header (capitalised names), `extra` appended; two rows: jawOpen 0.5 with the
// head turned 0.1 rad, then mouthSmileLeft 1.
std::string takeText(const std::string& extra_header = "", const std::string& extra_cells = "") {
  std::string header = "Timecode,BlendShapeCount", first = "16:52:22:32.567,61",
              second = "16:52:22:33.012,61";
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    std::string name(kArkitBlendshapeNames[b]);
    name[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    header += "," + name;
    first += b == 17 ? ",0.5" : ",0";
    second += b == 23 ? ",1" : ",0";
  }
  header +=
      ",HeadYaw,HeadPitch,HeadRoll,LeftEyeYaw,LeftEyePitch,LeftEyeRoll,RightEyeYaw,RightEyePitch,"
      "RightEyeRoll" +
      extra_header;
  first += ",0.1,-0.02,0.03,0.2,0,0.5,0.2,0,0.5" + extra_cells;
  second += ",0,0,0,0,0.1,0,0,0.1,0" + extra_cells;
  return header + "\n" + first + "\r\n" + second + "\n\n";
}

std::string parseError(const std::string& text) {
  try {
    parseLiveLinkCsv(text, "take.csv");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(LiveLinkCsv, ReadsWeightsAndAnglesByHand) {
  const offline::LiveLinkTake take = parseLiveLinkCsv(takeText(), "take.csv");
  ASSERT_EQ(take.frames.size(), 2u);
  EXPECT_TRUE(take.has_head);
  EXPECT_TRUE(take.has_eyes);
  EXPECT_EQ(take.frames[0].weights[17], 0.5f);
  EXPECT_EQ(take.frames[1].weights[23], 1.0f);
  EXPECT_NEAR(take.frames[0].head_yaw, 10000, 1e-2);  // 0.1 rad in 1e-5 rad
  EXPECT_NEAR(take.frames[0].head_pitch, -2000, 1e-2);
  EXPECT_NEAR(take.frames[0].head_roll, 3000, 1e-2);
  EXPECT_NEAR(take.frames[0].left_eye_yaw, 20000, 1e-2);
  EXPECT_NEAR(take.frames[1].right_eye_pitch, 10000, 1e-2);

  // Through a one-row map (jawOpen = open_jaw 1000): FAP 3 = 500 in frame 0, 0 in frame 1.
  ArkitFapRows rows{};
  rows[17][2] = 1000;
  const FapSequence faps = offline::liveLinkToFaps(take, ArkitFapMap(rows), 60);
  ASSERT_EQ(faps.frames.size(), 2u);
  EXPECT_EQ(faps.fps, 60);
  EXPECT_EQ(faps.fapsUsed(), (std::vector<int>{3, 23, 24, 25, 26, 48, 49, 50}));
  EXPECT_FLOAT_EQ(faps.frames[0].values[2], 500);
  EXPECT_FLOAT_EQ(faps.frames[1].values[2], 0);
  EXPECT_NEAR(faps.frames[0].values[48], 10000, 1e-2);  // head_yaw
  EXPECT_NEAR(faps.frames[0].values[47], -2000, 1e-2);  // head_pitch
  EXPECT_NEAR(faps.frames[0].values[22], 20000, 1e-2);  // yaw_l_eyeball
}

TEST(LiveLinkCsv, WithoutAngleColumnsNoHeadFaps) {
  std::string header = "Timecode,BlendShapeCount", row = "00:00:00:00.000,52";
  for (std::string_view name : kArkitBlendshapeNames) header += "," + std::string(name), row += ",0.25";
  const offline::LiveLinkTake take = parseLiveLinkCsv(header + "\n" + row + "\n", "take.csv");
  EXPECT_FALSE(take.has_head);
  EXPECT_FALSE(take.has_eyes);
  const FapSequence faps = offline::liveLinkToFaps(take, ArkitFapMap(ArkitFapRows{}), 30);
  EXPECT_TRUE(faps.fapsUsed().empty());
}

TEST(LiveLinkCsv, BadFilesNameTheLineAndColumn) {
  EXPECT_EQ(parseError(""),
            "take.csv: face::offline::readLiveLinkCsv(): the file, expected a header row naming the columns "
            "but got "
            "no rows");
  EXPECT_EQ(
      parseError(takeText(",Mood", ",1")),
      "take.csv:1: face::offline::readLiveLinkCsv(): column \"Mood\", expected Timecode, BlendShapeCount, "
      "ARKit's 52 blendshapes, head and eye angles (face/offline/live_link.h) but got an unknown name");
  EXPECT_EQ(
      parseError(takeText(",jawOpen", ",1")),
      "take.csv:1: face::offline::readLiveLinkCsv(): column \"jawOpen\", expected each column once but got "
      "it twice");
  EXPECT_EQ(
      parseError(takeText(",headYaw", ",1")),
      "take.csv:1: face::offline::readLiveLinkCsv(): column \"headYaw\", expected each column once but got "
      "it twice");
  const std::string missing = parseError("Timecode,JawOpen\n1,0\n");
  EXPECT_EQ(
      missing.rfind("take.csv:1: face::offline::readLiveLinkCsv(): header, expected all 52 ARKit blendshape "
                    "columns but got none for eyeBlinkLeft, eyeLookDownLeft,",
                    0),
      0u)
      << missing;
  EXPECT_EQ(missing.find("jawOpen"), std::string::npos);
  EXPECT_NE(missing.find("jawForward, jawLeft, jawRight, mouthClose"), std::string::npos);
  const std::string text = takeText();
  EXPECT_EQ(parseError(text.substr(0, text.rfind(",0,0,0,0,0.1")) + "\n"),
            "take.csv:3: face::offline::readLiveLinkCsv(): row, expected 63 cells as the header but got 54");
  const std::size_t cell = text.find(",0.5,");
  EXPECT_EQ(parseError(text.substr(0, cell) + ",1.5," + text.substr(cell + 5)),
            "take.csv:2: face::offline::readLiveLinkCsv(): column 20 (JawOpen), expected a weight in [0, 1] "
            "but got "
            "\"1.5\"");
  EXPECT_EQ(
      parseError(text.substr(0, cell) + ",abc," + text.substr(cell + 5)),
      "take.csv:2: face::offline::readLiveLinkCsv(): column 20 (JawOpen), expected a finite number but got "
      "\"abc\"");
  EXPECT_EQ(
      parseError(text.substr(0, cell) + ",nan," + text.substr(cell + 5)),
      "take.csv:2: face::offline::readLiveLinkCsv(): column 20 (JawOpen), expected a finite number but got "
      "\"nan\"");
  // An angle is a double, but 1e39 rad is no float of AU: it would have become an infinite FAP.
  const std::size_t yaw = text.find(",0.1,-0.02,");
  EXPECT_EQ(parseError(text.substr(0, yaw) + ",1e39," + text.substr(yaw + 5)),
            "take.csv:2: face::offline::readLiveLinkCsv(): column 55 (HeadYaw), expected an angle in radians "
            "within [-6.28319, 6.28319] but got \"1e39\"");
  // A header and no frame is no take.
  EXPECT_EQ(
      parseError(text.substr(0, text.find('\n') + 1)),
      "take.csv: face::offline::readLiveLinkCsv(): the file, expected a row per frame after the header but "
      "got none");
}

}  // namespace
}  // namespace mien::face
