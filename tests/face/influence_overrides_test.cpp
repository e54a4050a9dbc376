#include "face/offline/influence_overrides.h"

#include <gtest/gtest.h>

#include "config/error.h"
#include "face/offline/influence_builder.h"
#include "face/offline/procedural_face.h"

namespace mien::face::offline {
namespace {

InfluenceOverrides overridesFrom(const std::string& yaml) {
  InfluenceOverrides overrides = config::loadText<InfluenceOverrides>(yaml, "edits.yaml");
  overrides.source = "edits.yaml";
  return overrides;
}

std::string buildError(const FaceModel& face, const std::string& yaml) {
  try {
    buildInfluence(face, {.overrides = overridesFrom(yaml)});
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

float weightOf(const InfluenceTable& table, FdpId fdp, int axis, std::uint32_t vertex) {
  const InfluenceRegion* region = table.find(fdp, axis, 0);
  if (!region) return 0;
  for (const InfluenceEntry& e : table.entries(*region)) {
    if (e.vertex == vertex) return e.weight;
  }
  return 0;
}

TEST(Overrides, ExcludeSetAndReachSurviveARebuild) {
  const FaceModel face = proceduralFace({.columns = 41});
  const InfluenceTable automatic = buildInfluence(face);
  const InfluenceRegion* lip = automatic.find({2, 3}, 1, 0);
  ASSERT_NE(lip, nullptr);
  ASSERT_GE(lip->end - lip->begin, 3u);
  const std::uint32_t a = automatic.entries(*lip)[0].vertex, b = automatic.entries(*lip)[1].vertex;
  const std::string yaml =
      "regions:\n"
      "  - fdp: \"2.3\"\n    axis: y\n    exclude: [" + std::to_string(a) + "]\n"
      "    weights:\n      - {vertex: " + std::to_string(b) + ", weight: 0.125}\n      - {vertex: 3, weight: 0.5}\n"
      "  - fdp: \"2.1\"\n    reach: 1.5\n";
  InfluenceOptions options{.overrides = overridesFrom(yaml)};
  const InfluenceTable edited = buildInfluence(face, options);
  EXPECT_EQ(weightOf(edited, {2, 3}, 1, a), 0);
  EXPECT_FLOAT_EQ(weightOf(edited, {2, 3}, 1, b), 0.125f);
  EXPECT_FLOAT_EQ(weightOf(edited, {2, 3}, 1, 3), 0.5f);
  EXPECT_GT(weightOf(edited, {2, 3}, 2, a), 0);  // the z pass was not edited
  const auto size = [](const InfluenceTable& t, FdpId id) {
    const InfluenceRegion* r = t.find(id, 1, 0);
    return r ? r->end - r->begin : 0u;
  };
  EXPECT_GT(size(edited, {2, 1}), size(automatic, {2, 1}));  // reach 1.5 grows the chin's region
  // A rebuild with the same overrides gives the same table: the edits survive.
  EXPECT_TRUE(buildInfluence(face, options) == edited);
}

TEST(Overrides, ErrorTexts) {
  const FaceModel face = proceduralFace({.columns = 21});
  EXPECT_EQ(buildError(face, "regions:\n  - fdp: \"2.14\"\n"),
            "edits.yaml: face::offline::buildInfluence(): regions[0].fdp, expected a feature point of model "
            "\"procedural:21\" on mesh 0 that a FAP moves but got \"2.14\"");
  EXPECT_EQ(buildError(face, "regions:\n  - fdp: \"2.4\"\n    axis: z\n"),
            "edits.yaml: face::offline::buildInfluence(): regions[0].axis, expected an axis some FAP moves 2.4 along (x, "
            "y) or all but got \"z\"");
  EXPECT_EQ(buildError(face, "regions:\n  - fdp: \"2.3\"\n    exclude: [1, 99999]\n"),
            "edits.yaml: face::offline::buildInfluence(): regions[0].exclude[1], expected a vertex index less than 530 "
            "(vertices of skin) but got 99999");
  EXPECT_EQ(buildError(face, "regions:\n  - fdp: \"2.3\"\n    mesh: 9\n"),
            "edits.yaml: face::offline::buildInfluence(): regions[0].mesh, expected a sub-mesh index less than 6 but got 9");
  try {
    overridesFrom("regions:\n  - fdp: \"2.3\"\n    raech: 2\n");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("edits.yaml:3:5: config::load(): unknown key regions[0].raech"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace mien::face::offline
