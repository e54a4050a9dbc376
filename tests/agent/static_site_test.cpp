// StaticSite: what `mien serve --web DIR` answers plain HTTP GET with.
#include "agent/serve/static_site.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/error.h"

namespace mien::agent::serve {
namespace {

class StaticSiteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = std::filesystem::temp_directory_path() /
            ("mien_static_site_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    std::filesystem::create_directories(root_ / "faces");
    write(root_ / "index.html", "<p>page</p>");
    write(root_ / "mien_face.wasm", std::string("\0asm", 4));
    write(root_ / "faces" / "default.table", "mien-influence 1");
    write(root_ / ".secret", "no");
    write(root_.parent_path() / "mien_static_site_outside.txt", "outside");
  }
  void TearDown() override { std::filesystem::remove_all(root_); }
  static void write(const std::filesystem::path& file, const std::string& text) {
    std::ofstream(file) << text;
  }

  std::filesystem::path root_;
  std::string body_, type_;
};

TEST_F(StaticSiteTest, ServesFilesWithTheirTypes) {
  const StaticSite site(root_);
  ASSERT_EQ(site.get("GET", "/", body_, type_), 200);
  EXPECT_EQ(body_, "<p>page</p>");
  EXPECT_EQ(type_, "text/html; charset=utf-8");
  ASSERT_EQ(site.get("GET", "/mien_face.wasm?v=2", body_, type_), 200);
  EXPECT_EQ(body_.size(), 4u);
  EXPECT_EQ(type_, "application/wasm");
  ASSERT_EQ(site.get("GET", "/faces/default.table", body_, type_), 200);
  EXPECT_EQ(type_, "application/octet-stream");
  ASSERT_EQ(site.get("HEAD", "/", body_, type_), 200);
  EXPECT_TRUE(body_.empty());
}

TEST_F(StaticSiteTest, RefusesWhatIsNotUnderTheRoot) {
  const StaticSite site(root_);
  for (const char* path : {"/../mien_static_site_outside.txt", "/faces/../index.html", "/.secret", "/faces",
                           "/missing.js", "relative", "/a%2e%2e/x", "/faces//default.table"}) {
    EXPECT_EQ(site.get("GET", path, body_, type_), 404) << path;
  }
  EXPECT_EQ(site.get("POST", "/", body_, type_), 405);
}

TEST(StaticSite, RootMustBeADirectory) {
  try {
    StaticSite site("/nonexistent/mien-site");
    FAIL() << "no throw";
  } catch (const InputError& error) {
    EXPECT_STREQ(
        error.what(),
        "agent::serve::StaticSite(): web root, expected a directory but got \"/nonexistent/mien-site\"");
  }
}

}  // namespace
}  // namespace mien::agent::serve
