// The face-mesh file (web/face_mesh_file.h): bit-exact round trip, and every malformed input refused.
#include "web/face_mesh_file.h"

#include <gtest/gtest.h>

#include <string>

#include "config/error.h"
#include "face/influence_table.h"
#include "face/offline/face_loader.h"

namespace mien::web {
namespace {

const face::FaceModel& defaultHead() {
  static const face::FaceModel model = face::offline::loadFaceModel("default");
  return model;
}

std::string parseError(std::span<const std::uint8_t> bytes) {
  try {
    parseFaceMesh(bytes, "head.mesh");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(FaceMeshFile, RoundTripKeepsEveryBit) {
  const face::FaceModel& model = defaultHead();
  const auto bytes = formatFaceMesh(model);
  const face::FaceModel back = parseFaceMesh(bytes, "head.mesh");
  EXPECT_EQ(face::meshHash(back), face::meshHash(model));  // so a natively built table matches
  ASSERT_EQ(back.meshes.size(), model.meshes.size());
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    const face::SubMesh &a = model.meshes[m], &b = back.meshes[m];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.role, b.role);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_EQ(a.colors, b.colors);
    EXPECT_EQ(a.base_color, b.base_color);
    EXPECT_EQ(a.pivot, b.pivot);
    if (a.normals.size() == a.positions.size()) {
      EXPECT_EQ(a.normals, b.normals);
    }
  }
  ASSERT_EQ(back.feature_points.size(), model.feature_points.size());
  for (std::size_t p = 0; p < model.feature_points.size(); ++p) {
    EXPECT_EQ(back.feature_points[p].id, model.feature_points[p].id);
    EXPECT_EQ(back.feature_points[p].mesh, model.feature_points[p].mesh);
    EXPECT_EQ(back.feature_points[p].vertex, model.feature_points[p].vertex);
  }
  EXPECT_EQ(back.declared_fapu.has_value(), model.declared_fapu.has_value());
  EXPECT_EQ(formatFaceMesh(back), bytes);
}

TEST(FaceMeshFile, RefusesMalformedFiles) {
  const auto bytes = formatFaceMesh(defaultHead());
  EXPECT_EQ(
      parseError(std::span(bytes).first(5)),
      "head.mesh: byte 0: web::parseFaceMesh(): magic, expected 8 more bytes but got 5 (truncated file)");
  auto wrong = bytes;
  wrong[8] = 2;
  EXPECT_EQ(parseError(wrong), "head.mesh: byte 12: web::parseFaceMesh(): version, expected 1 but got 2");
  auto longer = bytes;
  longer.push_back(0);
  EXPECT_EQ(parseError(longer).find("end of file, expected no more bytes but got more") != std::string::npos,
            true);
  EXPECT_NE(parseError(std::span(bytes).first(bytes.size() - 1)).find("truncated file"), std::string::npos);
}

}  // namespace
}  // namespace mien::web
