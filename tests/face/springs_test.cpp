// The spring correction between FDPs (face/spring_network.h): the deformer's pre-pass by hand, its
// file, the least-squares fit (face/offline/spring_fit.h) recovering a network it posed itself, and
// `mien face fit-springs` / `mien face pose --springs` with their bad-input errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/error.h"
#include "face/deform_plan.h"
#include "face/deformer.h"
#include "face/fap_table.h"
#include "face/offline/ict_head.h"
#include "face/offline/influence_builder.h"
#include "face/offline/procedural_head.h"
#include "face/offline/spring_fit.h"
#include "face/spring_network.h"
#include "tests/face/face_fixtures.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/run_mien.h"
#include "tests/support/shared_data.h"

namespace mien::face {
namespace {

using offline::buildInfluence;
using test::faps;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MIEN_BINARY_DIR) / "tests" / "springs_scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void write(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

const FaceModel& head() {
  static const FaceModel model = offline::makeProceduralHead();
  return model;
}
const InfluenceTable& table() {
  static const InfluenceTable built = buildInfluence(head());
  return built;
}

// raise_l_m_eyebrow (FAP 33) moves 4.3 up by v * ENS; one spring 4.3/y -> 4.3 with gain 0.5 along the
// face's z makes it move 0.5 times that out of the face too, and nothing else changes its own y.
TEST(Springs, OneSpringGivesItsFdpTheLostAxisByHand) {
  const Fapu fapu = modelFapu(head());
  const glm::mat3 frame = faceFrame(head());
  SpringNetwork network;
  network.springs.push_back({.from = {4, 3}, .axis = 1, .to = {4, 3}, .gain = {0, 0, 0.5f}});
  FaceDeformer plain(head(), table()), sprung(head(), table(), network);
  plain.setFoldGuard(false);
  sprung.setFoldGuard(false);
  const FapValues values = faps({{33, 100}});
  plain.apply(values);
  sprung.apply(values);
  const glm::vec3 rest = *head().fdpPosition({4, 3});
  const float dy = 100 * fapu.ens;
  EXPECT_NEAR(plain.featurePoint({4, 3}).y - rest.y, dy, 1e-6f);
  EXPECT_EQ(plain.featurePoint({4, 3}).z, rest.z);
  const glm::vec3 expected = rest + glm::vec3(0, dy, 0) + frame * glm::vec3(0, 0, 0.5f * dy);
  EXPECT_NEAR(sprung.featurePoint({4, 3}).x, expected.x, 1e-5f);
  EXPECT_NEAR(sprung.featurePoint({4, 3}).y, expected.y, 1e-5f);
  EXPECT_NEAR(sprung.featurePoint({4, 3}).z, expected.z, 1e-5f);
  EXPECT_GT(sprung.featurePoint({4, 3}).z - rest.z, 0.45f * dy);
  // The right brow is not connected: it stays as the plain rig leaves it.
  EXPECT_EQ(sprung.featurePoint({4, 4}), plain.featurePoint({4, 4}));
  EXPECT_EQ(sprung.plan()->springTerms(), 3u - (std::abs((frame * glm::vec3(0, 0, 0.5f)).x) < 1e-3f) -
                                              (std::abs((frame * glm::vec3(0, 0, 0.5f)).y) < 1e-3f));
  EXPECT_EQ(sprung.plan()->springsUnused(), 0u);
}

TEST(Springs, AnEmptyNetworkGivesTheSameBitsAndApplyAllocatesNothing) {
  FaceDeformer plain(head(), table()), empty(head(), table(), SpringNetwork{});
  SpringNetwork network;
  for (FdpId fdp : {FdpId{8, 3}, FdpId{8, 4}, FdpId{2, 1}, FdpId{4, 5}})
    network.springs.push_back({.from = fdp, .axis = 1, .to = fdp, .gain = {0.1f, 0.2f, 0.3f}});
  network.springs.push_back(
      {.from = {11, 5}, .axis = 1, .to = {2, 2}, .gain = {0, 0, 1}});  // no FAP moves 11.5
  FaceDeformer sprung(head(), table(), network);
  EXPECT_EQ(sprung.plan()->springsUnused(), 1u);
  FapValues values{};
  const std::size_t before = mien::test::allocationCount();
  for (int frame = 0; frame < 30; ++frame) {
    for (int k = 3; k <= 68; ++k)
      values[static_cast<std::size_t>(k - 1)] = 150.0f * std::sin(0.1f * static_cast<float>(frame + k));
    plain.apply(values);
    empty.apply(values);
    sprung.apply(values);
    for (std::size_t m = 0; m < head().meshes.size(); ++m) {
      const auto a = plain.positions(m), b = empty.positions(m);
      ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin())) << "frame " << frame << " mesh " << m;
    }
  }
  EXPECT_EQ(mien::test::allocationCount() - before, 0u);
}

// The pre-pass and the lost axes' regions, region by region as face/deform_plan.h states them, against
// the deformer (which displaces vertex by vertex, each group of an FDP's regions in one go): every skin
// vertex outside the lids within float rounding, over frames of brow and lip FAPs (guard off, no jaw).
TEST(Springs, TheDeformerMovesTheSkinAsTheSpringsRegionByRegionDo) {
  const Fapu fapu = modelFapu(head());
  const glm::mat3 frame = faceFrame(head());
  SpringNetwork network;
  for (FdpId fdp : {FdpId{4, 1}, FdpId{4, 3}, FdpId{4, 5}, FdpId{8, 3}, FdpId{8, 4}, FdpId{2, 2}})
    network.springs.push_back({.from = fdp, .axis = 1, .to = fdp, .gain = {0.05f, 0.1f, 0.4f}});
  network.springs.push_back({.from = {4, 3}, .axis = 1, .to = {4, 5}, .gain = {0, 0.2f, -0.3f}});
  network.springs.push_back({.from = {8, 3}, .axis = 0, .to = {8, 3}, .gain = {0, 0.3f, -0.2f}});
  network.springs.push_back({.from = {8, 3}, .axis = 0, .to = {2, 2}, .gain = {0.1f, 0, 0.25f}});
  FaceDeformer sprung(head(), table(), network);
  sprung.setFoldGuard(false);
  ASSERT_GT(sprung.plan()->springTerms(), 20u);
  const std::vector<int> moved = {31, 32, 33, 34, 35, 36, 51, 53, 54, 59, 60};
  const std::uint32_t skin = 0;
  ASSERT_EQ(head().meshes[skin].role, PartRole::kSkin);
  for (int k = 0; k < 6; ++k) {
    FapValues values{};
    for (int fap : moved) values[static_cast<std::size_t>(fap - 1)] = 60.0f * std::sin(0.9f * k + 0.4f * fap);
    sprung.apply(values);
    // u per (FDP, axis), then d = u + G u with G from the FAP-driven u only.
    std::map<std::pair<FdpId, int>, float> u, d;
    for (int fap : moved) {
      const FapInfo& info = fapInfo(fap);
      u[{info.fdp, info.axis}] += values[static_cast<std::size_t>(fap - 1)] * fapu.of(info.unit) * info.sign;
    }
    d = u;
    const auto has_region = [&](FdpId fdp, int axis) {
      return std::any_of(table().regions().begin(), table().regions().end(), [&](const InfluenceRegion& r) {
        return r.fdp == fdp && r.axis == axis && r.mesh == skin;
      });
    };
    const auto has_any = [&](FdpId fdp) {
      return has_region(fdp, 0) || has_region(fdp, 1) || has_region(fdp, 2);
    };
    for (const FdpSpring& spring : network.springs) {
      const auto from = u.find({spring.from, spring.axis});
      if (from == u.end() || !has_any(spring.to)) continue;
      const glm::vec3 gain = frame * spring.gain;
      for (int b = 0; b < 3; ++b) {
        if (std::abs(gain[b]) >= DeformPlan::kMinSpringGain) d[{spring.to, b}] += gain[b] * from->second;
      }
    }
    // Each FDP's region per axis: its own, or (a lost axis with a displacement) its largest.
    std::vector<glm::vec3> expected = head().meshes[skin].positions;
    for (const auto& [key, amount] : d) {
      const InfluenceRegion* own = nullptr;
      const InfluenceRegion* largest = nullptr;
      for (const InfluenceRegion& r : table().regions()) {
        if (r.fdp != key.first || r.mesh != skin) continue;
        if (r.axis == key.second) own = &r;
        if (!largest || r.end - r.begin > largest->end - largest->begin) largest = &r;
      }
      const InfluenceRegion* region = own ? own : largest;
      if (!region) continue;
      for (const InfluenceEntry& e : table().entries(*region))
        expected[e.vertex][key.second] += e.weight * amount;
    }
    // The lid regions' vertices are held off the eyeballs (deformer.h), which no region sum knows of.
    std::vector<char> lid(expected.size(), 0);
    for (const InfluenceRegion& r : table().regions()) {
      if (r.mesh == skin && r.fdp.group == 3 && r.fdp.index <= 4)
        for (const InfluenceEntry& e : table().entries(r)) lid[e.vertex] = 1;
    }
    const auto posed = sprung.positions(skin);
    float worst = 0, largest_motion = 0;
    for (std::size_t v = 0; v < expected.size(); ++v) {
      if (lid[v]) continue;
      worst = std::max(worst, glm::length(posed[v] - expected[v]));
      largest_motion = std::max(largest_motion, glm::length(expected[v] - head().meshes[skin].positions[v]));
    }
    EXPECT_GT(largest_motion, 1.0f) << "frame " << k;
    EXPECT_LT(worst, 1e-5f * largest_motion) << "frame " << k;
  }
}

// Poses made by the rig with a known network (guard off): the fit, barely regularised and each FDP
// connected to itself only (so that the poses determine every gain), finds the
// network's gains again and leaves no residual but float rounding.
TEST(Springs, TheFitRecoversANetworkThatPosedItsExamples) {
  SpringNetwork truth;
  truth.springs.push_back({.from = {4, 3}, .axis = 1, .to = {4, 3}, .gain = {0, 0, 0.4f}});
  truth.springs.push_back({.from = {8, 3}, .axis = 0, .to = {8, 3}, .gain = {0, 0, -0.3f}});
  FaceDeformer sprung(head(), table(), truth);
  sprung.setFoldGuard(false);
  std::vector<FaceModel> poses;
  const std::vector<std::vector<std::pair<int, float>>> frames = {
      {{33, 120}}, {{53, 80}}, {{33, -60}, {53, 40}}, {{33, 30}, {53, -70}}, {{31, 50}}, {{5, 60}}};
  for (const auto& frame : frames) {
    FapValues values{};
    for (const auto& [k, v] : frame) values[static_cast<std::size_t>(k - 1)] = v;
    sprung.apply(values);
    FaceModel pose = head();
    pose.name = "pose" + std::to_string(poses.size());
    for (std::size_t m = 0; m < pose.meshes.size(); ++m) {
      const auto p = sprung.positions(m);
      pose.meshes[m].positions.assign(p.begin(), p.end());
    }
    poses.push_back(pose);
  }
  const offline::SpringFit fit =
      offline::fitSprings(head(), table(), poses, {.neighbours = 0, .ridge = 1e-9});
  EXPECT_EQ(fit.poses, 6u);
  EXPECT_GT(fit.skin_residual_faps, 0);
  EXPECT_LT(fit.skin_residual_springs, 1e-5 * fit.skin_residual_faps);
  const auto gain = [&](FdpId from, int axis, FdpId to) {
    for (const FdpSpring& spring : fit.network.springs) {
      if (spring.from == from && spring.axis == axis && spring.to == to) return spring.gain;
    }
    return glm::vec3(0);
  };
  // The face's frame is tilted on this head, so a gain along its z has a part along the FAP's own
  // axis, which fitFaps reads as FAP motion: the pose holds u (1 + g_axis) along the axis and g u
  // off it, and the fit finds g' = (g without its own-axis part) / (1 + g_axis), in the frame.
  const glm::mat3 frame = faceFrame(head());
  const auto expected = [&](glm::vec3 truth_gain, int axis) {
    glm::vec3 g = frame * truth_gain;
    const float own = g[axis];
    g[axis] = 0;
    return glm::transpose(frame) * (g / (1 + own));
  };
  EXPECT_LT(glm::length(gain({4, 3}, 1, {4, 3}) - expected({0, 0, 0.4f}, 1)), 1e-3f);
  // 8.3's spring also moves it along y, which fitFaps reads as FAP 59: its x and y inputs are then
  // proportional and share the z gain between them (the residual above is what pins it down).
  EXPECT_GT(std::abs(gain({4, 3}, 1, {4, 3}).z), 0.35f);
}

TEST(Springs, FitRejectsBadInput) {
  EXPECT_THROW(
      {
        try {
          offline::fitSprings(head(), table(), {});
        } catch (const InputError& error) {
          EXPECT_STREQ(error.what(),
                       "face::offline::fitSprings(): example poses of \"procedural\", expected at least one "
                       "but got none");
          throw;
        }
      },
      InputError);
  FaceModel pose = head();
  pose.name = "broken";
  pose.meshes[0].positions[3].y = std::nanf("");
  try {
    offline::fitSprings(head(), table(), std::vector<FaceModel>{pose});
    ADD_FAILURE() << "no throw";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "face::offline::fitSprings(): vertex of pose \"broken\" sub-mesh \"" + head().meshes[0].name +
                  "\", expected finite coordinates but got a non-finite one");
  }
  try {
    offline::fitSprings(head(), table(), std::vector<FaceModel>{head()}, {.neighbours = 84});
    ADD_FAILURE() << "no throw";
  } catch (const InputError& error) {
    EXPECT_STREQ(error.what(), "face::offline::fitSprings(): neighbours, expected 0..83 but got 84");
  }
}

TEST(Springs, FileRoundTripsAndRejectsBadRecordsWithTheirPlace) {
  const fs::path dir = scratch("file");
  SpringNetwork network;
  network.springs.push_back({.from = {2, 1}, .axis = 1, .to = {2, 1}, .gain = {0, -0.1f, 0.45f}});
  network.springs.push_back({.from = {8, 3}, .axis = 0, .to = {5, 1}, .gain = {0.2f, 0, 0}});
  write(dir / "ok.yaml", offline::springsText(network, "test"));
  const SpringNetwork back = offline::loadSprings(dir / "ok.yaml");
  ASSERT_EQ(back.springs.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.springs[i].from, network.springs[i].from);
    EXPECT_EQ(back.springs[i].axis, network.springs[i].axis);
    EXPECT_EQ(back.springs[i].to, network.springs[i].to);
    EXPECT_LT(glm::length(back.springs[i].gain - network.springs[i].gain), 1e-3f);
  }
  write(dir / "half.yaml",
        "strength: 0.5\nsprings:\n  - {from: \"8.3\", axis: x, to: \"5.1\", direction: [2, 0, 0], gain: "
        "0.2}\n");
  EXPECT_NEAR(offline::loadSprings(dir / "half.yaml").springs[0].gain.x, 0.1f, 1e-7f);
  const auto error = [&](const std::string& text) {
    write(dir / "bad.yaml", text);
    try {
      offline::loadSprings(dir / "bad.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string file = (dir / "bad.yaml").string();
  EXPECT_EQ(
      error("springs:\n  - {from: \"2.x\", axis: y, to: \"2.1\", direction: [0, 0, 1], gain: 0.2}\n"),
      file +
          ":2:5: face::offline::loadSprings(): springs[0].from, expected an MPEG-4 feature point id such "
          "as \"2.1\" but got \"2.x\"");
  EXPECT_EQ(
      error("springs:\n  - {from: \"2.1\", axis: y, to: \"2.1\", direction: [0, 1], gain: 0.2}\n"),
      file +
          ":2:5: face::offline::loadSprings(): springs[0].direction, expected 3 numbers but got 2 numbers");
  EXPECT_EQ(
      error("springs:\n  - {from: \"2.1\", axis: y, to: \"2.1\", direction: [0, 0, 0], gain: 0.2}\n"),
      file +
          ":2:5: face::offline::loadSprings(): springs[0].direction, expected a vector of non-zero length "
          "but got [0, 0, 0]");
  EXPECT_EQ(error("springs:\n  - {from: \"2.1\", axis: w, to: \"2.1\", direction: [0, 0, 1], gain: 0.2}\n"),
            file + ":2:25: config::load(): springs[0].axis, expected one of x, y, z but got \"w\"");
  EXPECT_EQ(error("stiffness: 2\n"),
            file +
                ":1:1: config::load(): unknown key stiffness, expected one of: strength, springs but got "
                "\"stiffness\"");
}

// The CLI's bad input: the one wording, exit code 2.
TEST(Springs, FitSpringsCliRejectsBadPosesWithExitTwo) {
  const fs::path dir = scratch("cli");
  const std::string model = mien::test::testData("face/tiny.obj").string();
  const std::string out = (dir / "springs.yaml").string();
  const auto fit = [&](const fs::path& poses) {
    return mien::test::runMien("face fit-springs " + model + " --poses " + poses.string() + " -o " + out);
  };
  fs::create_directories(dir / "empty");
  auto run = fit(dir / "empty");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out, "mien: agent::face fit-springs(): --poses " + (dir / "empty").string() +
                         ", expected a folder of OBJ files but got none in it\n");
  run = fit(dir / "missing");
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(run.out, "mien: agent::face fit-springs(): --poses " + (dir / "missing").string() +
                         ", expected a folder of OBJ files but got no such folder\n");
  fs::create_directories(dir / "short");
  write(dir / "short" / "a.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\n");
  run = fit(dir / "short");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(
      run.out.find("mien: face::offline::readObjPose(): vertex count of pose " +
                   (dir / "short" / "a.obj").string() + ", expected 7 vertices (as model tiny) but got 3\n"),
      std::string::npos)
      << run.out;
  fs::create_directories(dir / "nan");
  write(dir / "nan" / "a.obj", "v 0 0 0\nv 1 0 0\nv 1 nan 0\nv 0 1 0\nv 2 0 0\nv 3 0 0\nv 2 1 0\n");
  run = fit(dir / "nan");
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.out.find(
                (dir / "nan" / "a.obj").string() +
                ":3: face::offline::readObj(): vertex coordinate, expected a finite number but got \"nan\""),
            std::string::npos)
      << run.out;
  EXPECT_FALSE(fs::exists(out));
}

// The `springs` config kind: its dump loads, `config check` rejects a bad file with exit code 2.
TEST(Springs, ConfigKindDumpLoadsAndCheckRejectsBadFiles) {
  const fs::path dir = scratch("kind");
  const auto dump = mien::test::runMien("config dump springs");
  ASSERT_EQ(dump.code, 0) << dump.out;
  write(dir / "dump.yaml", dump.out);
  EXPECT_EQ(offline::loadSprings(dir / "dump.yaml").springs.size(), 1u);
  const auto ok = mien::test::runMien("config check springs " + (dir / "dump.yaml").string());
  EXPECT_EQ(ok.code, 0) << ok.out;
  write(dir / "bad.yaml",
        "springs:\n  - {from: \"2.1\", axis: y, to: \"2.1\", direction: [0, 0, 0], gain: 0.2}\n");
  const auto bad = mien::test::runMien("config check springs " + (dir / "bad.yaml").string());
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.out,
            "mien: " + (dir / "bad.yaml").string() +
                ":2:5: face::offline::loadSprings(): springs[0].direction, expected a vector of non-zero "
                "length but got [0, 0, 0]\n");
}

// `mien say --springs`: a bad file is bad input of the video command too.
TEST(Springs, SayRejectsABadSpringsFileWithExitTwo) {
  const fs::path dir = scratch("say");
  write(dir / "bad.yaml",
        "springs:\n  - {from: \"4.3\", axis: y, to: \"4.x\", direction: [0, 0, 1], gain: 0.2}\n");
  const auto run = mien::test::runMien("say Hi -o " + (dir / "hi.mp4").string() + " --springs " +
                                       (dir / "bad.yaml").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(
      run.out.find("mien: " + (dir / "bad.yaml").string() +
                   ":2:5: face::offline::loadSprings(): springs[0].to, expected an MPEG-4 feature point id "
                   "such as \"2.1\" but got \"4.x\"\n"),
      std::string::npos)
      << run.out;
}

// A face names its springs in its FDP sidecar (`springs`, relative to the sidecar): `face pose` and `say`
// apply them with no flag, --springs FILE takes another file, --no-springs turns them off, and a sidecar
// naming a file that is not there is bad input naming the sidecar, the field and the path.
TEST(Springs, AFaceNamesItsSpringsInItsSidecarAndTheFlagsOverrideThem) {
  const fs::path dir = scratch("per_face");
  const fs::path shipped = offline::defaultHeadFile().parent_path();
  fs::copy_file(shipped / "ict_head.obj", dir / "head.obj");
  fs::copy_file(shipped / "ict_head.springs.yaml", dir / "head.springs.yaml");
  auto sidecar = nlohmann::json::parse(mien::test::readText(shipped / "ict_head.fdp.json"));
  ASSERT_FALSE(sidecar.contains("springs"));  // the default head ships without (docs/performance.md)
  sidecar["springs"] = "head.springs.yaml";
  write(dir / "head.fdp.json", sidecar.dump(2));
  const std::string model = (dir / "head.obj").string();
  const auto pose = [&](const std::string& extra) {
    const auto run = mien::test::runMien("face pose " + model + " --fap 33=300 --fap 59=200 " + extra);
    EXPECT_EQ(run.code, 0) << run.out;
    const std::size_t line = run.out.rfind("\n{");
    return nlohmann::json::parse(run.out.substr(line == std::string::npos ? 0 : line + 1));
  };
  const auto own = pose(""), off = pose("--no-springs");
  ASSERT_TRUE(own.contains("springs"));
  EXPECT_EQ(own["springs"]["file"], (dir / "head.springs.yaml").string());
  EXPECT_GT(own["springs"]["terms"].get<int>(), 100);
  EXPECT_FALSE(off.contains("springs"));
  EXPECT_NE(own["max_displacement"], off["max_displacement"]);
  // One spring instead of the face's: another file, another pose.
  write(dir / "one.yaml", "springs:\n  - {from: \"4.3\", axis: y, to: \"4.3\", direction: [0, 0, 1], gain: 0.5}\n");
  const auto other = pose("--springs " + (dir / "one.yaml").string());
  EXPECT_EQ(other["springs"]["file"], (dir / "one.yaml").string());
  EXPECT_GT(other["springs"]["terms"].get<int>(), 0);
  EXPECT_LE(other["springs"]["terms"].get<int>(), 3);  // one spring: at most a term per axis
  const auto both = mien::test::runMien("face pose " + model + " --fap 33=300 --no-springs --springs " +
                                        (dir / "one.yaml").string());
  EXPECT_EQ(both.code, 2);
  EXPECT_EQ(both.out,
            "mien: agent::cli(): command line of `mien face pose`, expected the arguments and options of `mien "
            "face pose --help` but got \"--springs excludes --no-springs\"\n");

  sidecar["springs"] = "gone.springs.yaml";
  write(dir / "head.fdp.json", sidecar.dump(2));
  const std::string expected = "mien: " + (dir / "head.fdp.json").string() +
                               ": face::offline::applyFdpSidecar(): field springs, expected a springs file, "
                               "relative to the sidecar's folder but got no such file " +
                               (dir / "gone.springs.yaml").string() + "\n";
  const auto bad = mien::test::runMien("face pose " + model + " --fap 33=300");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(bad.out, expected);
  const auto say = mien::test::runMien("say Hi --model " + model + " -o " + (dir / "hi.mp4").string());
  EXPECT_EQ(say.code, 2);
  EXPECT_NE(say.out.find(expected), std::string::npos) << say.out;
  sidecar["springs"] = 3;
  write(dir / "head.fdp.json", sidecar.dump(2));
  EXPECT_EQ(mien::test::runMien("face pose " + model + " --fap 33=300").out,
            "mien: " + (dir / "head.fdp.json").string() +
                ": face::offline::applyFdpSidecar(): field springs, expected a springs file, relative to the "
                "sidecar's folder but got 3\n");
}

// On the ICT FaceKit (shared data): fit-springs over its expressions, then pose with the file.
TEST(Springs, FitSpringsAndPoseOnTheIctHead) {
  MIEN_REQUIRE_SHARED_DATA(neutral, "ict-facekit/generic_neutral_mesh.obj");
  MIEN_REQUIRE_SHARED_DATA(indices, "ict-facekit/vertex_indices.json");
  MIEN_REQUIRE_SHARED_DATA(expressions, "ict-facekit/expressions");
  const fs::path dir = scratch("ict");
  const std::string sidecar = (dir / "ict.fdp.json").string(), springs = (dir / "ict.springs.yaml").string();
  ASSERT_EQ(mien::test::runMien("face place-fdp " + neutral.string() + " --landmarks " + indices.string() +
                                " -o " + sidecar)
                .code,
            0);
  const auto fit = mien::test::runMien("face fit-springs " + neutral.string() + " --fdp-sidecar " + sidecar +
                                       " --poses " + expressions.string() + " -o " + springs);
  ASSERT_EQ(fit.code, 0) << fit.out;
  const auto report = nlohmann::json::parse(fit.out.substr(fit.out.rfind("\n{") + 1));
  EXPECT_EQ(report["poses"], 57);
  EXPECT_GT(report["springs"].get<int>(), 50);
  // In-sample, the fit removes part of the skin's squared residual (the realism bench holds shapes out).
  EXPECT_LT(report["skin_residual_springs"].get<double>(), 0.9 * report["skin_residual_faps"].get<double>());
  const auto pose = [&](const std::string& extra) {
    const auto run = mien::test::runMien("face pose " + neutral.string() + " --fdp-sidecar " + sidecar +
                                         " --fap 33=300 " + extra);
    EXPECT_EQ(run.code, 0) << run.out;
    return nlohmann::json::parse(run.out.substr(run.out.rfind("\n{") + 1));
  };
  const auto plain = pose(""), sprung = pose("--springs " + springs);
  EXPECT_FALSE(plain.contains("springs"));
  EXPECT_GT(sprung["springs"]["terms"].get<int>(), 0);
  EXPECT_NE(sprung["max_displacement"], plain["max_displacement"]);
}

}  // namespace
}  // namespace mien::face
