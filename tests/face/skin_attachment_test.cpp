// Parts that ride on the skin (face/offline/skin_attachment.h): a tiny case by hand, and Song's
// eyelashes, which must close with its eyelids while its hair stays put.
#include "face/offline/skin_attachment.h"

#include <gtest/gtest.h>

#include "face/offline/face_loader.h"
#include "face/offline/influence_builder.h"
#include "face/deformer.h"
#include "tests/face/face_fixtures.h"
#include "tests/support/shared_data.h"

namespace {

using namespace mien::face;
using namespace mien::face::offline;

SubMesh triangle(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  SubMesh mesh;
  mesh.role = PartRole::kOther;
  mesh.positions = {a, b, c};
  mesh.triangles = {{0, 1, 2}};
  mesh.normals = computeNormals(mesh.positions, mesh.triangles);
  return mesh;
}

TEST(SkinAttachment, AThinPieceTakesTheWeightsOfTheSkinUnderIt) {
  FaceModel model;
  model.meshes.push_back(test::strip(3, 0.0f, 1.0f));  // skin: 0 1 2 along y = 0, 3 4 5 along y = 1
  // A piece 0.05 above skin vertices 0, 1 and 3, and one that reaches 3 units off the skin.
  model.meshes.push_back(triangle({0, 0, 0.05f}, {1, 0, 0.05f}, {0, 1, 0.05f}));
  model.meshes.push_back(triangle({2, 0, 0.05f}, {2, 1, 0.05f}, {2, 0.5f, 3.0f}));
  std::vector<offline::RegionRow> rows;
  rows.emplace_back(FdpId{2, 1}, 1, 0u, std::vector<InfluenceEntry>{{0, 1.0f}, {1, 0.5f}, {3, 0.25f}});
  rows.emplace_back(FdpId{2, 1}, 2, 0u, std::vector<InfluenceEntry>{{1, 0.75f}});

  EXPECT_EQ(offline::attachToSkin(model, 0.2f, rows), 3u);
  ASSERT_EQ(rows.size(), 4u);
  const auto& [fdp_y, axis_y, mesh_y, entries_y] = rows[2];
  EXPECT_EQ(fdp_y, (FdpId{2, 1}));
  EXPECT_EQ(axis_y, 1);
  EXPECT_EQ(mesh_y, 1u);
  EXPECT_EQ(entries_y, (std::vector<InfluenceEntry>{{0, 1.0f}, {1, 0.5f}, {2, 0.25f}}));
  const auto& [fdp_z, axis_z, mesh_z, entries_z] = rows[3];
  EXPECT_EQ(axis_z, 2);
  EXPECT_EQ(mesh_z, 1u);
  EXPECT_EQ(entries_z, (std::vector<InfluenceEntry>{{1, 0.75f}}));  // only the vertex over skin vertex 1
  // The piece that reaches off the skin stays rigid, whole: none of its vertices rides.
  for (const auto& row : rows) EXPECT_NE(std::get<2>(row), 2u);
}

TEST(SkinAttachment, NothingRidesWhenTurnedOff) {
  FaceModel model;
  model.meshes.push_back(test::strip(2, 0.0f, 1.0f));
  model.meshes.push_back(triangle({0, 0, 0.01f}, {1, 0, 0.01f}, {0, 1, 0.01f}));
  std::vector<offline::RegionRow> rows;
  rows.emplace_back(FdpId{2, 1}, 1, 0u, std::vector<InfluenceEntry>{{0, 1.0f}});
  EXPECT_EQ(offline::attachToSkin(model, 0.0f, rows), 0u);
  EXPECT_EQ(rows.size(), 1u);
}

TEST(SkinAttachment, SongsEyelashesCloseWithItsEyelidsAndItsHairStays) {
  MIEN_REQUIRE_SHARED_DATA(song, "crystal-ttvs/Song/song.fdp");
  const FaceModel model = loadFaceModel(song.string());
  const InfluenceTable table = offline::buildInfluence(model);
  const auto meshIndex = [&](std::string_view name) {
    for (std::size_t m = 0; m < model.meshes.size(); ++m) {
      if (model.meshes[m].name == name) return m;
    }
    ADD_FAILURE() << "no mesh " << name;
    return std::size_t{0};
  };
  const std::size_t upper = meshIndex("song_eyeblow_upper-FACES"), hair = meshIndex("song_hair3-FACES");
  FaceDeformer deformer(model, table);
  FapValues faps{};
  faps[18] = faps[19] = 1024.0f;  // FAPs 19, 20: close both upper eyelids
  deformer.apply(faps);
  float lash_drop = 0.0f, hair_motion = 0.0f;
  const auto lashes = deformer.positions(upper);
  for (std::size_t v = 0; v < lashes.size(); ++v) {
    lash_drop = std::max(lash_drop, model.meshes[upper].positions[v].y - lashes[v].y);
  }
  const auto strands = deformer.positions(hair);
  for (std::size_t v = 0; v < strands.size(); ++v) {
    hair_motion = std::max(hair_motion, glm::length(strands[v] - model.meshes[hair].positions[v]));
  }
  const float es0 = computeFapu(model).es * 1024.0f;
  EXPECT_GT(lash_drop, 0.05f * es0);  // the upper lashes come down with the lids
  EXPECT_EQ(hair_motion, 0.0f);
}

}  // namespace
