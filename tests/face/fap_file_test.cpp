#include "face/fap_file.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "config/error.h"
#include "tests/support/shared_data.h"

namespace mien::face {
namespace {

std::string mask(std::initializer_list<int> faps, int length = 68) {
  std::string text;
  for (int k = 1; k <= length; ++k) {
    bool on = false;
    for (int f : faps) on = on || f == k;
    text += (k > 1 ? " " : "") + std::string(on ? "1" : "0");
  }
  return text;
}

std::string parseError(const std::string& text) {
  try {
    parseFap(text, "t.fap");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(FapRead, TinyFileCheckedByHand) {
  const std::string text =
      "2.1 tiny 25 2\n" + mask({1, 3, 49}) + "\n0 1 10 63 0 200 5000\n" + mask({3}) + "\n1 -12.5\n";
  const FapSequence s = parseFap(text, "t.fap");
  EXPECT_EQ(s.version, "2.1");
  EXPECT_EQ(s.name, "tiny");
  EXPECT_DOUBLE_EQ(s.fps, 25);
  ASSERT_EQ(s.frames.size(), 2u);
  EXPECT_EQ(s.frames[0].viseme, (VisemeFap{1, 10, 63, false}));
  EXPECT_FLOAT_EQ(s.frames[0].values[2], 200);
  EXPECT_FLOAT_EQ(s.frames[0].values[48], 5000);
  EXPECT_FLOAT_EQ(s.frames[1].values[2], -12.5f);
  EXPECT_FLOAT_EQ(s.frames[1].values[48], 0);
  EXPECT_EQ(s.fapsUsed(), (std::vector<int>{1, 3, 49}));
  EXPECT_DOUBLE_EQ(s.duration(), 0.08);
}

TEST(FapRead, ToleratesWhatRealFilesContain) {
  // Comments anywhere, CRLF, tabs, a name with spaces, 69 mask flags, version 2.0, FAP 2, gaps.
  const std::string text = "# leading comment\r\n2.0 AU Interpolation 1111\t30 3\r\n# between\r\n" +
                           mask({2, 4}, 69) + "\r\n0\t3 40 0 0 0 0 -7 # trailing comment\r\n" + mask({4}) +
                           "\r\n2 9\r\n";
  const FapSequence s = parseFap(text, "t.fap");
  EXPECT_EQ(s.version, "2.0");
  EXPECT_EQ(s.name, "AU Interpolation 1111");
  EXPECT_DOUBLE_EQ(s.fps, 30);
  ASSERT_EQ(s.frames.size(), 3u);
  EXPECT_EQ(s.frames[0].expression, (ExpressionFap{3, 40, 0, 0, false, false}));
  EXPECT_FLOAT_EQ(s.frames[0].values[3], -7);
  EXPECT_TRUE(s.frames[1].mask.none());  // the gap stays all zero
  EXPECT_FLOAT_EQ(s.frames[2].values[3], 9);
}

TEST(FapRead, AcceptsGretasOneValueHighLevelFaps) {
  const FapSequence s = parseFap("2.1 g 25 1\n" + mask({1, 2, 3}) + "\n0 5 2 100\n", "t.fap");
  EXPECT_EQ(s.frames[0].viseme, (VisemeFap{5, 0, 63, false}));
  EXPECT_EQ(s.frames[0].expression.select1, 2);
  EXPECT_EQ(s.frames[0].expression.intensity1, 63);
  EXPECT_FLOAT_EQ(s.frames[0].values[2], 100);
}

TEST(FapRead, RejectsBadFilesWithFileAndLine) {
  EXPECT_EQ(parseError(""),
            "t.fap:1: face::readFap(): header, expected <version> <name> <fps> <frames> but got an "
            "empty file");
  EXPECT_EQ(parseError("3.0 x 25 1\n"),
            "t.fap:1: face::readFap(): header version, expected 2.0, 2.1 or 2.2 but got \"3.0\"");
  EXPECT_EQ(parseError("2.1 x fast 1\n"),
            "t.fap:1: face::readFap(): header frame rate, expected a number but got \"fast\"");
  EXPECT_EQ(parseError("2.1 x 25 1\n1 0 1\n0 1\n"),
            "t.fap:2: face::readFap(): mask line, expected 68 flags (or Greta's 69) but got 3 tokens");
  EXPECT_EQ(parseError("2.1 x 25 1\n" + mask({3, 4}) + "\n0 1\n"),
            "t.fap:3: face::readFap(): values of frame 0, expected 2 numbers for 2 masked FAPs but got 1");
  EXPECT_EQ(parseError("2.1 x 25 1\n" + mask({3}) + "\n1001 5\n"),
            "t.fap:3: face::readFap(): frame number, expected an integer in [0, 1000] but got \"1001\"");
  EXPECT_EQ(parseError("2.1 x 25 10000000\n" + mask({3}) + "\n9999999 5\n"),
            "t.fap:3: face::readFap(): frame number, expected an integer in [0, 1000] but got \"9999999\"");
  EXPECT_EQ(parseError("2.1 x 25 10000001\n"),
            "t.fap:1: face::readFap(): header frame count, expected an integer in [0, 10000000] but got "
            "\"10000001\"");
  EXPECT_EQ(parseError("2.1 x 25 2\n" + mask({3}) + "\n1 5\n" + mask({3}) + "\n0 5\n"),
            "t.fap:5: face::readFap(): frame number, expected a number above 1 but got \"0\"");
  EXPECT_EQ(parseError("2.1 x 25 1\n" + mask({3}) + "\n0 5x\n"),
            "t.fap:3: face::readFap(): value of FAP 3, expected a number but got \"5x\"");
  EXPECT_EQ(parseError("2.1 x 25 1\n" + mask({1}) + "\n0 15 0 0 0\n"),
            "t.fap:3: face::readFap(): viseme_select1, expected an integer in [0, 14] but got \"15\"");
  EXPECT_EQ(parseError("2.1 x 25 1\n" + mask({}).replace(0, 1, "2") + "\n0\n"),
            "t.fap:2: face::readFap(): mask flag of FAP 1, expected 0 or 1 but got \"2\"");
}

TEST(FapRead, FrameCountsOtherThanTheHeadersAreReadWithOneWarning) {
  // A header claiming 10,000,000 frames over one frame of data allocates one frame.
  const FapSequence huge = parseFap("2.1 x 25 10000000\n" + mask({3}) + "\n0 5\n", "t.fap");
  ASSERT_EQ(huge.frames.size(), 1u);
  EXPECT_LT(huge.frames.capacity(), 16u);
  EXPECT_EQ(huge.warnings,
            std::vector<std::string>{"t.fap:1: header declares 10000000 frames but the file has 1; 1 read"});
  // VREng's eyes.fap: one frame past the header's count.
  const FapSequence past = parseFap("2.1 x 25 1\n" + mask({3}) + "\n0 5\n" + mask({3}) + "\n1 7\n", "t.fap");
  ASSERT_EQ(past.frames.size(), 2u);
  EXPECT_EQ(past.frames[1].values[2], 7.0f);  // FAP 3
  EXPECT_EQ(past.warnings,
            std::vector<std::string>{"t.fap:1: header declares 1 frames but the file has 2; 2 read"});
  // A file that ends inside its last frame: a mask line alone, or values without their newline.
  const FapSequence cut = parseFap("2.1 x 25 3\n" + mask({3}) + "\n0 5\n" + mask({3}) + "\n", "t.fap");
  EXPECT_EQ(cut.frames.size(), 1u);
  EXPECT_EQ(cut.warnings,
            std::vector<std::string>{"t.fap:1: header declares 3 frames but the file has 1; 1 read (the "
                                     "frame at line 4 is cut short: dropped)"});
  const FapSequence cut_values =
      parseFap("2.1 x 25 2\n" + mask({3}) + "\n0 5\n" + mask({3, 4}) + "\n1 5", "t.fap");
  EXPECT_EQ(cut_values.frames.size(), 1u);
  EXPECT_EQ(cut_values.warnings,
            std::vector<std::string>{"t.fap:1: header declares 2 frames but the file has 1; 1 "
                                     "read (the frame at line 5 is cut short: dropped)"});
  EXPECT_TRUE(parseFap("2.1 x 25 1\n" + mask({3}) + "\n0 5\n", "t.fap").warnings.empty());
  // Declared frames and not one whole frame: nothing to go on with.
  EXPECT_EQ(
      parseError("2.1 x 25 10000000\n"),
      "t.fap:1: face::readFap(): frames, expected at least one whole frame (the header declares 10000000) "
      "but got none");
  EXPECT_EQ(
      parseError("2.1 x 25 2\n" + mask({3}) + "\n"),
      "t.fap:1: face::readFap(): frames, expected at least one whole frame (the header declares 2) but got "
      "none (the frame at line 2 is cut short)");
  EXPECT_TRUE(parseFap("2.1 x 25 0\n", "t.fap").frames.empty());
}

TEST(FapRead, TruncatedFilesNeverCrash) {
  const std::string text = mien::test::readText(mien::test::testData("fap/example.fap"));
  for (std::size_t n = 0; n < text.size(); ++n) {
    try {
      parseFap(text.substr(0, n), "cut.fap");
    } catch (const InputError&) {
    }
  }
}

TEST(FapWrite, RoundTripsExactly) {
  const FapSequence original = readFapFile(mien::test::testData("fap/example.fap"));
  ASSERT_EQ(original.frames.size(), 10u);
  const std::string text = formatFap(original);
  const FapSequence back = parseFap(text, "round.fap");
  EXPECT_EQ(back.name, original.name);
  EXPECT_EQ(back.frames, original.frames);
  EXPECT_EQ(formatFap(back), text);
  EXPECT_EQ(text.substr(0, 22), "2.1 mien-example 25 10");
}

TEST(FapWrite, UnwritablePathIsARuntimeError) {
  EXPECT_THROW(writeFapFile("/nonexistent-dir/x.fap", FapSequence{}), RuntimeError);
}

TEST(FapRead, EverySharedFileParsesWithItsHeaderFrameCount) {
  MIEN_REQUIRE_SHARED_DATA(root, "");
  int files = 0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".fap") continue;
    const FapSequence s = readFapFile(entry.path());
    // The header's count is the truth; count the frame lines independently.
    const std::string text = mien::test::readText(entry.path());
    std::size_t value_lines = 0, non_comment = 0;
    std::size_t start = 0;
    while (start < text.size()) {
      std::size_t end = text.find('\n', start);
      if (end == std::string::npos) end = text.size();
      const std::string line = text.substr(start, end - start);
      start = end + 1;
      if (line.find_first_not_of(" \t\r") == std::string::npos || line[line.find_first_not_of(" \t")] == '#')
        continue;
      ++non_comment;
    }
    value_lines = (non_comment - 1) / 2;
    EXPECT_EQ(s.frames.size(), value_lines) << entry.path();
    EXPECT_GT(s.frames.size(), 0u) << entry.path();
    ++files;
  }
  EXPECT_GE(files, 12);
}

}  // namespace
}  // namespace mien::face
