// Runs the real `mien` executable and checks its output and exit codes.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/run_mien.h"

#include "tests/support/shared_data.h"

namespace {

using mien::test::CommandResult;

CommandResult mien(const std::string& args) {
  return mien::test::runMien(args);
}

TEST(Cli, HelpListsTheSubcommands) {
  const CommandResult run = mien("--help");
  EXPECT_EQ(run.code, 0);
  for (const char* command : {"config", "fap"})
    EXPECT_NE(run.out.find(std::string("  ") + command), std::string::npos);
  EXPECT_NE(run.out.find("Exit codes: 0 ok, 1 runtime failure, 2 bad input or usage."), std::string::npos);
  EXPECT_EQ(mien("fap --help").code, 0);
  EXPECT_EQ(mien("fap info --help").code, 0);
}

TEST(Cli, VersionAndUsageErrors) {
  const CommandResult version = mien("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_EQ(version.out, "mien " MIEN_VERSION "\n");
  EXPECT_EQ(mien("").code, 2);
  EXPECT_EQ(mien("no-such-command").code, 2);
  EXPECT_EQ(mien("fap info").code, 2);
}

TEST(Cli, FapInfoPrintsJson) {
  const CommandResult run = mien("fap info " + mien::test::testData("fap/example.fap").string());
  EXPECT_EQ(run.code, 0);
  EXPECT_EQ(
      run.out,
      "{\"version\":\"2.1\",\"name\":\"mien-example\",\"fps\":25.0,\"frames\":10,\"faps_used\":[1,3,48]}\n");
}

TEST(Cli, BadInputExitsWithTwoAndTheMessage) {
  const CommandResult run = mien("fap info /nonexistent.fap");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out,
            "mien: face::readFap(): cannot read file /nonexistent.fap, expected a readable .fap file but got "
            "no such "
            "file\n");
  const CommandResult kind = mien("config dump no-such-kind");
  EXPECT_EQ(kind.code, 2);
  EXPECT_NE(kind.out.find("agent::ConfigKinds::get(): config kind, expected one of: "), std::string::npos);
}

// What a careless user types: each is exit 2 with a message in mien's words.
TEST(Cli, HostileArgumentsExitWithTwoAndSayWhy) {
  const CommandResult unknown = mien("frobnicate");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_TRUE(unknown.out.starts_with(
      "mien: agent::cli(): command \"frobnicate\" of `mien`, expected one of: say, view, "))
      << unknown.out;
  EXPECT_TRUE(unknown.out.ends_with(" but got an unknown command\n")) << unknown.out;
  const CommandResult nested = mien("fap frobnicate x.fap");
  EXPECT_EQ(nested.code, 2);
  EXPECT_EQ(
      nested.out,
      "mien: agent::cli(): command \"frobnicate\" of `mien fap`, expected one of: info, encode, decode, "
      "export-gltf but got an unknown command\n");
  const std::string scratch = std::string(MIEN_BINARY_DIR) + "/tests/cli_hostile";
  const std::string events = mien::test::testData("emotion/scene.yaml").string();
  std::filesystem::create_directories(scratch);
  for (const std::string& args :
       {"behave --seconds nan -o " + scratch + "/b.fap", "behave --seconds inf -o " + scratch + "/b.fap",
        "behave --liveliness nan -o " + scratch + "/b.fap",
        "emotion simulate --events " + events + " --csv " + scratch + "/e.csv --duration -5",
        "emotion simulate --events " + events + " --csv " + scratch + "/e.csv --duration nan",
        "face pose default --fap-file " + mien::test::testData("fap/example.fap").string() + " --frame ''",
        "face pose default --fap-file " + mien::test::testData("fap/example.fap").string() + " --frame -1"}) {
    const CommandResult run = mien(args);
    EXPECT_EQ(run.code, 2) << args << "\n" << run.out;
    const bool says_range = run.out.find("expected a number in") != std::string::npos ||
                            run.out.find("expected an integer in") != std::string::npos;
    EXPECT_TRUE(says_range) << args << "\n" << run.out;
  }
}

TEST(Cli, FapInfoWarnsOfAFrameCountOtherThanTheHeaders) {
  const std::string file = std::string(MIEN_BINARY_DIR) + "/tests/one_past.fap";
  std::string mask;
  for (int k = 1; k <= 68; ++k) mask += std::string(k == 3 ? "1" : "0") + (k < 68 ? " " : "\n");
  {
    std::ofstream out(file);
    out << "2.1 eyes 25 1\n" << mask << "0 10\n" << mask << "1 20\n";
  }
  const CommandResult run = mien("fap info " + file);
  EXPECT_EQ(run.code, 0);
  EXPECT_EQ(run.out, "mien: warning: " + file + ":1: header declares 1 frames but the file has 2; 2 read\n" +
                         "{\"version\":\"2.1\",\"name\":\"eyes\",\"fps\":25.0,\"frames\":2,\"faps_used\":[3],"
                         "\"warnings\":[\"" +
                         file + ":1: header declares 1 frames but the file has 2; 2 read\"]}\n");
}

TEST(Cli, FapInfoOnEverySharedFile) {
  MIEN_REQUIRE_SHARED_DATA(joy, "xface/Faps/joy.fap");
  const CommandResult run = mien("fap info " + joy.string());
  EXPECT_EQ(run.code, 0);
  EXPECT_NE(run.out.find("\"frames\":108"), std::string::npos);
}

}  // namespace
