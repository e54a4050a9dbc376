#include "face/influence_table.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "config/error.h"
#include "face/offline/influence_builder.h"
#include "face/offline/procedural_face.h"
#include "face/deformer.h"

namespace mien::face {
namespace {

using offline::buildInfluence;
using offline::proceduralFace;

std::string parseError(const std::string& text) {
  try {
    parseInfluenceTable(text, "t.influence");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(InfluenceTable, RoundTripGivesABitIdenticalDeformation) {
  const FaceModel face = proceduralFace({.columns = 41});
  const InfluenceTable built = buildInfluence(face);
  const std::string text = formatInfluenceTable(built);
  const InfluenceTable loaded = parseInfluenceTable(text, "t.influence");
  EXPECT_TRUE(loaded == built);
  EXPECT_EQ(formatInfluenceTable(loaded), text);
  FaceDeformer a(face, built), b(face, loaded);
  FapValues values{};
  for (int k = 3; k <= 68; ++k) values[static_cast<std::size_t>(k - 1)] = static_cast<float>((k * 37) % 400) - 200.0f;
  a.apply(values);
  b.apply(values);
  for (std::size_t m = 0; m < face.meshes.size(); ++m) {
    ASSERT_EQ(std::memcmp(a.positions(m).data(), b.positions(m).data(), a.positions(m).size_bytes()), 0);
    ASSERT_EQ(std::memcmp(a.normals(m).data(), b.normals(m).data(), a.normals(m).size_bytes()), 0);
  }
}

TEST(InfluenceTable, FileRoundTrip) {
  const FaceModel face = proceduralFace({.columns = 21});
  const InfluenceTable built = buildInfluence(face);
  const auto file = std::filesystem::temp_directory_path() / "mien_influence_test.influence";
  writeInfluenceTable(file, built);
  EXPECT_TRUE(readInfluenceTable(file) == built);
  std::filesystem::remove(file);
  EXPECT_THROW(readInfluenceTable(file), InputError);
}

TEST(InfluenceTable, HashFollowsGeometryOnly) {
  FaceModel face = proceduralFace({.columns = 21});
  const std::uint64_t hash = meshHash(face);
  face.name = "renamed";
  face.meshes[0].base_color = glm::vec3(1, 0, 0);
  EXPECT_EQ(meshHash(face), hash);
  face.meshes[0].positions[5].z += 1e-6f;
  EXPECT_NE(meshHash(face), hash);
}

TEST(InfluenceTable, MismatchedModelIsRejected) {
  FaceModel face = proceduralFace({.columns = 21});
  const InfluenceTable table = buildInfluence(face);
  face.meshes[0].positions[0].x += 0.5f;
  try {
    checkTableMatches(table, face, "head.influence");
    FAIL();
  } catch (const InputError& error) {
    const std::string text = error.what();
    EXPECT_EQ(text.rfind("head.influence: face::checkTableMatches(): source hash of the influence table for model "
                         "\"procedural:21\", expected ", 0),
              0u)
        << text;
    EXPECT_NE(text.find(" (rebuild the table) but got "), std::string::npos) << text;
  }
}

const char* kHeader =
    "mien-influence 1\nsource_hash 00000000000000ff\nmeshes 1 4\neye_left 0 0 0 0\neye_right 0 0 0 0\n"
    "jaw 0 0 0 0\nneck 0 0 0 0\ntongue -1\n";

TEST(InfluenceTable, ParsesAHandWrittenTable) {
  const InfluenceTable table = parseInfluenceTable(std::string(kHeader) +
                                                       "regions 2 # comments are fine\n"
                                                       "region 2.1 y 0 2\n0 1 3 0.25\n"
                                                       "region 2.3 x 0 1\n2 0.5\nend\n",
                                                   "t.influence");
  ASSERT_EQ(table.regions().size(), 2u);
  EXPECT_EQ(table.sourceHash(), 0xffu);
  const InfluenceRegion* chin = table.find({2, 1}, 1, 0);
  ASSERT_NE(chin, nullptr);
  EXPECT_EQ(table.entries(*chin)[1], (InfluenceEntry{3, 0.25f}));
  EXPECT_EQ(table.find({2, 1}, 0, 0), nullptr);
}

TEST(InfluenceTable, ErrorTexts) {
  EXPECT_EQ(parseError("ozz 1"),
            "t.influence:1: face::parseInfluenceTable(): file tag, expected \"mien-influence\" but got \"ozz\"");
  EXPECT_EQ(parseError("mien-influence 2"),
            "t.influence:1: face::parseInfluenceTable(): format version, expected 1 but got 2");
  const std::string h = kHeader;
  EXPECT_EQ(parseError(h + "regions 1\nregion 2.1 w 0 1\n"),
            "t.influence:10: face::parseInfluenceTable(): axis of region 2.1, expected x, y or z but got \"w\"");
  EXPECT_EQ(parseError(h + "regions 1\nregion 1.1 y 0 1\n"),
            "t.influence:10: face::parseInfluenceTable(): feature point of region 1, expected an MPEG-4 id such as 2.1 "
            "but got \"1.1\"");
  EXPECT_EQ(parseError(h + "regions 1\nregion 2.1 y 0 1\n4 0.5\nend\n"),
            "t.influence:11: face::parseInfluenceTable(): vertex of region 2.1 y, expected less than 4 but got 4");
  EXPECT_EQ(parseError(h + "regions 1\nregion 2.1 y 0 2\n2 0.5 1 0.5\nend\n"),
            "t.influence:11: face::parseInfluenceTable(): vertex of region 2.1 y, expected more than 2 (ascending) but "
            "got 1");
  EXPECT_EQ(parseError(h + "regions 1\nregion 2.1 y 0 1\n2 1.5\nend\n"),
            "t.influence:11: face::parseInfluenceTable(): weight of vertex 2 in region 2.1 y, expected a number in (0, "
            "1] but got 1.5");
  EXPECT_EQ(parseError(h + "regions 2\nregion 2.3 y 0 1\n2 1\nregion 2.1 y 0 1\n2 1\nend\n"),
            "t.influence:12: face::parseInfluenceTable(): order of region 2.1 y, expected regions sorted by feature "
            "point, axis and mesh, each once but got it after region 2.3 y 0");
  EXPECT_EQ(parseError(h + "regions 1\nregion 2.1 y 0 1\n2 1\n"),
            "t.influence:12: face::parseInfluenceTable(): keyword, expected \"end\" but got the end of the file");
  EXPECT_EQ(parseError(h + "regions 0\nend\nmore"),
            "t.influence:11: face::parseInfluenceTable(): text after end, expected nothing but got \"more\"");
  // Every truncation of a valid file is rejected, never a crash.
  const std::string valid = formatInfluenceTable(buildInfluence(proceduralFace({.columns = 13})));
  for (std::size_t cut = 0; cut + 1 < valid.size(); cut += 97) {
    EXPECT_THROW(parseInfluenceTable(valid.substr(0, cut), "t"), InputError) << cut;
  }
}

}  // namespace
}  // namespace mien::face

namespace mien::face {
namespace {

// A committed version-1 file (tests/data/face/procedural_9.influence, written by
// `formatInfluenceTable(buildInfluence(proceduralFace({.columns = 9, .eyes = false, .teeth = false,
// .tongue = false})))`) still loads and drives its model: the format stays readable.
TEST(InfluenceTable, CommittedVersion1FileLoads) {
  const FaceModel face = proceduralFace({.columns = 9, .eyes = false, .teeth = false, .tongue = false});
  const InfluenceTable table = readInfluenceTable(std::string(MIEN_TEST_DATA) + "/face/procedural_9.influence");
  checkTableMatches(table, face, "procedural_9.influence");
  EXPECT_GT(table.regions().size(), 20u);
  FaceDeformer deformer(face, table);
  FapValues values{};
  values[4] = 100;  // FAP 5 raises 2.3
  deformer.apply(values);
  EXPECT_NEAR(deformer.featurePoint({2, 3}).y - face.fdpPosition({2, 3})->y, 100 * computeFapu(face).mns, 1e-6f);
}

}  // namespace
}  // namespace mien::face
