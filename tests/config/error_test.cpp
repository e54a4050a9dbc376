#include "config/error.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace mien {
namespace {

TEST(ErrorText, FollowsTheOneWording) {
  EXPECT_EQ(errorText("face::load", "vertex 12", "an index below 10", "12"),
            "face::load(): vertex 12, expected an index below 10 but got 12");
  EXPECT_EQ(errorText("speech::init", "espeak-ng data missing"), "speech::init(): espeak-ng data missing");
}

TEST(ErrorText, PlacesAndQuotes) {
  EXPECT_EQ(placeText("a.fap", 3, 0, "m"), "a.fap:3: m");
  EXPECT_EQ(placeText("a.yaml", 3, 7, "m"), "a.yaml:3:7: m");
  EXPECT_EQ(quote("abc"), "\"abc\"");
  EXPECT_EQ(quote(std::string(50, 'x')), "\"" + std::string(40, 'x') + "...\"");
  // 39 bytes, then "é" (C3 A9) across the 40-byte cut: the cut moves before it, never inside.
  EXPECT_EQ(quote(std::string(39, 'x') + "\xC3\xA9yy"), "\"" + std::string(39, 'x') + "...\"");
  // A 4-byte character (U+1F600) straddling the cut at every offset is kept whole or left out.
  for (std::size_t lead = 36; lead <= 40; ++lead) {
    const std::string shortened = quote(std::string(lead, 'x') + "\xF0\x9F\x98\x80" + "z");
    const std::string kept = lead + 4 <= 40 ? "\xF0\x9F\x98\x80" : "";
    EXPECT_EQ(shortened, "\"" + std::string(lead, 'x') + kept + "...\"") << lead;
  }
  // Control characters escaped: a quoted token never breaks the message's line.
  EXPECT_EQ(quote(" \n\t\r "), "\" \\n\\t\\r \"");
  EXPECT_EQ(quote(std::string("a\0b\x1f\x7f", 5)), "\"a\\x00b\\x1f\\x7f\"");
}

TEST(NumberText, TinyCasesByHand) {
  EXPECT_EQ(numberText(0), "0");
  EXPECT_EQ(numberText(-0.0), "-0");
  EXPECT_EQ(numberText(1), "1");
  EXPECT_EQ(numberText(-1.5), "-1.5");
  EXPECT_EQ(numberText(0.01), "0.01");
  EXPECT_EQ(numberText(655.35), "655.35");
  EXPECT_EQ(numberText(1e-7), "1e-07");
  EXPECT_EQ(numberText(1e21), "1e+21");
  EXPECT_EQ(numberText(100000), "100000");    // %g's form, not "1e+05"
  EXPECT_EQ(numberText(1234567), "1234567");  // %g alone would say 1.23457e+06
  EXPECT_EQ(numberText(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(numberText(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(numberText(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(numberText(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(NumberText, ReadsBackAsTheSameDouble) {
  for (const double value :
       {1.0 / 3.0, 2.0 / 3.0, 1e-300, 5e-324, 1.7976931348623157e308, 123456.789, -0.1}) {
    EXPECT_EQ(std::strtod(numberText(value).c_str(), nullptr), value) << numberText(value);
  }
}

TEST(JoinNames, TinyCasesByHand) {
  EXPECT_EQ(joinNames(std::vector<std::string>{}), "");
  EXPECT_EQ(joinNames(std::vector<std::string>{"a"}), "a");
  EXPECT_EQ(joinNames(std::vector<std::string>{"a", "b"}), "a, b");
  constexpr std::string_view kMany[] = {"say", "event", "wait", "goto"};
  EXPECT_EQ(joinNames(kMany), "say, event, wait, goto");
  struct Named {
    std::string name;
  };
  EXPECT_EQ(joinNames(std::vector<Named>{{"x"}, {""}, {"z"}}, &Named::name), "x, , z");
}

TEST(ExitCodes, AreTheDocumentedNumbers) {
  EXPECT_EQ(static_cast<int>(ExitCode::kOk), 0);
  EXPECT_EQ(static_cast<int>(ExitCode::kRuntimeFailure), 1);
  EXPECT_EQ(static_cast<int>(ExitCode::kBadInput), 2);
}

// RFC 3629's table 3, by hand: ASCII, 2-4 byte forms, and what is not UTF-8.
TEST(ValidUtf8, TinyCasesByHand) {
  EXPECT_TRUE(validUtf8(""));
  EXPECT_TRUE(validUtf8("plain"));
  EXPECT_TRUE(validUtf8("caf\xC3\xA9"));        // é, U+00E9
  EXPECT_TRUE(validUtf8("\xE2\x82\xAC"));       // €, U+20AC
  EXPECT_TRUE(validUtf8("\xF0\x9F\x98\x80"));   // U+1F600
  EXPECT_TRUE(validUtf8("\xF4\x8F\xBF\xBF"));   // U+10FFFF, the last
  EXPECT_FALSE(validUtf8("caf\xE9"));           // Latin-1 é
  EXPECT_FALSE(validUtf8("\xC3"));              // cut
  EXPECT_FALSE(validUtf8("\xC0\xAF"));          // overlong "/"
  EXPECT_FALSE(validUtf8("\xE0\x80\xAF"));      // overlong, 3 bytes
  EXPECT_FALSE(validUtf8("\xED\xA0\x80"));      // a surrogate, U+D800
  EXPECT_FALSE(validUtf8("\xF4\x90\x80\x80"));  // past U+10FFFF
  EXPECT_FALSE(validUtf8("\xE2\x82x"));         // a continuation missing
  EXPECT_FALSE(validUtf8("\xFF"));
}

}  // namespace
}  // namespace mien
