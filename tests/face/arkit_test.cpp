// ARKit <-> FAP (face/arkit.h) and the shipped map measured on the ICT scans (face/offline/arkit_fit.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "config/error.h"
#include "config/paths.h"
#include "face/arkit.h"
#include "face/offline/arkit_fit.h"
#include "speech/speech_config.h"
#include "tests/support/allocation_counter.h"
#include "tests/support/shared_data.h"

namespace mien::face {
namespace {

using offline::arkitFapRowsFromText;

std::size_t fapIndex(std::string_view name) {
  return static_cast<std::size_t>(*findFap(name) - 1);
}

// Two blendshapes on orthogonal FAPs: jawOpen on open_jaw (100 FAPU), mouthSmileLeft on
// stretch_l_cornerlip (40) and raise_l_cornerlip_o (30); the rest zero.
ArkitFapRows tinyRows() {
  ArkitFapRows rows{};
  rows[17][fapIndex("open_jaw")] = 100;
  rows[23][fapIndex("stretch_l_cornerlip")] = 40;
  rows[23][fapIndex("raise_l_cornerlip_o")] = 30;
  return rows;
}

TEST(ArkitNames, FiftyTwoDistinctInLiveLinkOrder) {
  const std::set<std::string_view> names(kArkitBlendshapeNames.begin(), kArkitBlendshapeNames.end());
  EXPECT_EQ(names.size(), 52u);
  EXPECT_EQ(kArkitBlendshapeNames[0], "eyeBlinkLeft");
  EXPECT_EQ(kArkitBlendshapeNames[17], "jawOpen");
  EXPECT_EQ(kArkitBlendshapeNames[51], "tongueOut");
  EXPECT_EQ(findArkitBlendshape("jawOpen"), 17u);
  EXPECT_EQ(findArkitBlendshape("JawOpen"), 17u);  // Live Link Face's spelling
  EXPECT_EQ(findArkitBlendshape("jawopen"), std::nullopt);
  EXPECT_EQ(findArkitBlendshape("J"), std::nullopt);
  EXPECT_EQ(findArkitBlendshape(""), std::nullopt);
  EXPECT_EQ(kOculusVisemeNames[0], "sil");
  EXPECT_EQ(kOculusVisemeNames[14], "ou");
}

TEST(ArkitNames, IctScansOfEachName) {
  using offline::ictScansOf;
  EXPECT_EQ(ictScansOf("mouthSmileLeft"), std::vector<std::string>{"mouthSmile_L"});
  EXPECT_EQ(ictScansOf("eyeBlinkRight"), std::vector<std::string>{"eyeBlink_R"});
  EXPECT_EQ(ictScansOf("jawLeft"), std::vector<std::string>{"jawLeft"});
  EXPECT_EQ(ictScansOf("mouthRight"), std::vector<std::string>{"mouthRight"});
  EXPECT_EQ(ictScansOf("browInnerUp"), (std::vector<std::string>{"browInnerUp_L", "browInnerUp_R"}));
  EXPECT_EQ(ictScansOf("cheekPuff"), (std::vector<std::string>{"cheekPuff_L", "cheekPuff_R"}));
  EXPECT_TRUE(ictScansOf("tongueOut").empty());
}

TEST(ArkitFapMap, WeightsToFapsByHand) {
  const ArkitFapMap map(tinyRows());
  ArkitWeights weights{};
  weights[17] = 0.5f;
  weights[23] = 0.2f;
  FapValues faps;
  faps.fill(7);
  ASSERT_TRUE(map.weightsToFaps(weights, faps));
  EXPECT_FLOAT_EQ(faps[fapIndex("open_jaw")], 50);
  EXPECT_FLOAT_EQ(faps[fapIndex("stretch_l_cornerlip")], 8);
  EXPECT_FLOAT_EQ(faps[fapIndex("raise_l_cornerlip_o")], 6);
  float others = 0;
  for (float v : faps) others += std::abs(v);
  EXPECT_FLOAT_EQ(others, 64);  // everything else (high-level slots included) set to 0
  const std::array<float, 51> short_weights{};
  EXPECT_FALSE(map.weightsToFaps(short_weights, faps));
  std::array<float, 67> short_faps{};
  EXPECT_FALSE(map.weightsToFaps(weights, short_faps));
}

TEST(ArkitFapMap, FapsToWeightsByHandAndInBounds) {
  // No ridge: the solve is exact on these orthogonal rows. open_jaw 50 -> jawOpen 0.5; the smile's
  // FAPs (8, 6) = 0.2 of its row.
  const ArkitFapMap map(tinyRows(), {.ridge = 0, .temporal = 0});
  FapValues faps{};
  faps[fapIndex("open_jaw")] = 50;
  faps[fapIndex("stretch_l_cornerlip")] = 8;
  faps[fapIndex("raise_l_cornerlip_o")] = 6;
  ArkitWeights weights{};
  ArkitSolveState state;
  ASSERT_TRUE(map.fapsToWeights(faps, weights, state));
  EXPECT_NEAR(weights[17], 0.5f, 1e-6);
  EXPECT_NEAR(weights[23], 0.2f, 1e-6);
  EXPECT_EQ(state.previous, weights);
  // Beyond the box: 300 wants jawOpen 3, held at 1; a negative opening wants -1, held at 0. A FAP
  // no row moves (head_yaw) takes no weight.
  faps = {};
  faps[fapIndex("open_jaw")] = 300;
  faps[fapIndex("stretch_l_cornerlip")] = -40;
  faps[fapIndex("head_yaw")] = 5000;
  state.reset();
  ASSERT_TRUE(map.fapsToWeights(faps, weights, state));
  EXPECT_EQ(weights[17], 1.0f);
  EXPECT_EQ(weights[23], 0.0f);
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    if (b != 17) {
      EXPECT_EQ(weights[b], 0.0f) << kArkitBlendshapeNames[b];
    }
  }
  EXPECT_FALSE(map.fapsToWeights(std::span<const float>(faps).first(60), weights, state));
  EXPECT_FALSE(map.fapsToWeights(faps, std::span<float>(weights).first(51), state));
}

TEST(ArkitFapMap, BoundedOptimumOfCoupledRowsByHand) {
  // Three rows over X = stretch_l_cornerlip, Y = raise_l_cornerlip_o, Z = lower_t_midlip, no ridge:
  // mouthSmileLeft a = (100, 0, 0), mouthDimpleLeft b = (0, 100, 0), mouthFunnel c = (50, 50, 100);
  // target f = (100, -20, 60). Unbounded, c = 0.6, a = 0.7, b = -0.5. With b held at 0: a = 1 - c/2
  // zeroes X, and c minimises (50c + 20)^2 + (100c - 60)^2: 12500 c = 5000, c = 0.4, a = 0.8. The KKT
  // conditions hold there: b's gradient is 100 x (Y residual 40) > 0 at its lower bound.
  ArkitFapRows rows{};
  const std::size_t x = fapIndex("stretch_l_cornerlip"), y = fapIndex("raise_l_cornerlip_o"),
                    z = fapIndex("lower_t_midlip");
  rows[23][x] = 100;
  rows[27][y] = 100;
  rows[19][x] = 50, rows[19][y] = 50, rows[19][z] = 100;
  FapValues faps{};
  faps[x] = 100, faps[y] = -20, faps[z] = 60;
  for (bool jaw_open_first : {true, false}) {  // no open_jaw in any row: the same answer
    const ArkitFapMap map(rows, {.ridge = 0, .jaw_open_first = jaw_open_first});
    for (float start : {0.0f, 1.0f}) {  // the warm start changes the work, not the optimum
      ArkitSolveState state;
      state.previous.fill(start);
      ArkitWeights weights{};
      ASSERT_TRUE(map.fapsToWeights(faps, weights, state));
      EXPECT_TRUE(state.converged);
      EXPECT_NEAR(weights[23], 0.8f, 1e-6) << start;
      EXPECT_EQ(weights[27], 0.0f) << start;
      EXPECT_NEAR(weights[19], 0.4f, 1e-6) << start;
    }
  }
}

TEST(ArkitFapMap, JawOpenExplainsTheOpeningFirstByHand) {
  // jawOpen = (open_jaw 100, lower_t_midlip 50), mouthFunnel = (50, 100); the frame (100, 100), no
  // ridge. One joint solve: 100 j + 50 c = 100 and 50 j + 100 c = 100, j = c = 2/3. The jaw first:
  // jawOpen alone on open_jaw, j = 1; then mouthFunnel on what is left of lower_t_midlip,
  // 100 - 50 = 50, c = 0.5.
  ArkitFapRows rows{};
  const std::size_t open = fapIndex("open_jaw"), lip = fapIndex("lower_t_midlip");
  rows[17][open] = 100, rows[17][lip] = 50;
  rows[19][open] = 50, rows[19][lip] = 100;
  FapValues faps{};
  faps[open] = 100, faps[lip] = 100;
  ArkitWeights weights{};
  ArkitSolveState state;
  ASSERT_TRUE(ArkitFapMap(rows, {.ridge = 0, .jaw_open_first = false}).fapsToWeights(faps, weights, state));
  EXPECT_NEAR(weights[17], 2.0f / 3.0f, 1e-6);
  EXPECT_NEAR(weights[19], 2.0f / 3.0f, 1e-6);
  state.reset();
  ASSERT_TRUE(ArkitFapMap(rows, {.ridge = 0}).fapsToWeights(faps, weights, state));
  EXPECT_NEAR(weights[17], 1.0f, 1e-6);
  EXPECT_NEAR(weights[19], 0.5f, 1e-6);
}

TEST(ArkitFapMap, TemporalSmoothingByHand) {
  // One row, open_jaw 100: a = 100, A^T A = 10^4, d = 10^4 / 52. With temporal t the weight after a
  // step from 0 to open_jaw 100 (target 1) is w1 = 10^4 / (10^4 + t d); each next frame closes the
  // same share of the remaining gap.
  ArkitFapRows rows{};
  rows[17][fapIndex("open_jaw")] = 100;
  const float t = 5.2f;  // t d = 1000
  const ArkitFapMap map(rows, {.ridge = 0, .temporal = t});
  FapValues faps{};
  faps[fapIndex("open_jaw")] = 100;
  ArkitWeights weights{};
  ArkitSolveState state;
  ASSERT_TRUE(map.fapsToWeights(faps, weights, state));
  EXPECT_NEAR(weights[17], 1e4f / 1.1e4f, 1e-5);
  ASSERT_TRUE(map.fapsToWeights(faps, weights, state));
  EXPECT_NEAR(weights[17], (1e4f + 1000 * (1e4f / 1.1e4f)) / 1.1e4f, 1e-5);
}

TEST(ArkitFapMap, SolveAllocatesNothing) {
  const ArkitFapMap map(offline::loadArkitFapRows(offline::shippedArkitFapFile()), {.temporal = 0.1f});
  FapValues faps{};
  ArkitWeights weights{}, solved{};
  ArkitSolveState state;
  weights[17] = 0.6f;
  weights[23] = 0.4f;
  const std::size_t before = test::allocationCount();
  map.weightsToFaps(weights, faps);
  map.fapsToWeights(faps, solved, state);
  EXPECT_EQ(test::allocationCount() - before, 0u);
}

// A valid file of the 52 names, `entry` replacing entry 17's line (jawOpen) when given.
std::string mapText(
    const std::string& entry17 = "  - {name: jawOpen, scans: [jawOpen], faps: {open_jaw: 100}}\n") {
  std::string text = "blendshapes:\n";
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    if (b == 17) {
      text += entry17;
      continue;
    }
    text += "  - {name: " + std::string(kArkitBlendshapeNames[b]) + "}\n";
  }
  return text;
}

std::string loadError(const std::string& text) {
  try {
    arkitFapRowsFromText(text, "map.yaml");
  } catch (const InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(ArkitFapFile, ReadsNamesAndValues) {
  const ArkitFapRows rows = arkitFapRowsFromText(mapText(), "map.yaml");
  EXPECT_EQ(rows[17][fapIndex("open_jaw")], 100);
  float sum = 0;
  for (const FapValues& row : rows)
    for (float v : row) sum += std::abs(v);
  EXPECT_EQ(sum, 100);
}

TEST(ArkitFapFile, BadFilesNameTheField) {
  EXPECT_EQ(loadError("blendshapes:\n  - {name: eyeBlinkLeft}\n"),
            "map.yaml:1:1: config::load(): blendshapes, expected 52 entries but got 1");
  EXPECT_EQ(loadError(mapText("  - {name: jawOpened}\n")),
            "map.yaml:1:1: config::load(): blendshapes[17].name, expected \"jawOpen\" (canonical order, "
            "face/arkit.h) but got \"jawOpened\"");
  EXPECT_EQ(loadError(mapText("  - {name: jawOpen, faps: {open_mouth: 3}}\n")),
            "map.yaml:19:5: config::load(): blendshapes[17]: faps.open_mouth, expected a low-level FAP name "
            "such as open_jaw but got \"open_mouth\"");
  EXPECT_EQ(loadError(mapText("  - {name: jawOpen, faps: {viseme: 3}}\n")),
            "map.yaml:19:5: config::load(): blendshapes[17]: faps.viseme, expected a low-level FAP name such "
            "as open_jaw but got \"viseme\"");
  EXPECT_EQ(
      loadError(mapText("  - {name: jawOpen, faps: {open_jaw: .nan}}\n")),
      "map.yaml:19:38: config::load(): blendshapes[17].faps.open_jaw, expected a number but got \".nan\"");
  EXPECT_EQ(
      loadError(mapText("  - {name: jawOpen, faps: {open_jaw: .inf}}\n")),
      "map.yaml:19:38: config::load(): blendshapes[17].faps.open_jaw, expected a number but got \".inf\"");
  EXPECT_EQ(
      loadError(mapText("  - {name: jawOpen, weight: 1}\n")),
      "map.yaml:19:21: config::load(): unknown key blendshapes[17].weight, expected one of: name, scans, "
      "faps but got \"weight\"");
  EXPECT_EQ(loadError("blendshapes: 3\n"),
            "map.yaml:1:14: config::load(): blendshapes, expected a sequence but got \"3\"");
  EXPECT_EQ(loadError(""),
            "map.yaml: face::offline::arkitFapRowsFromText(): blendshapes, expected 52 entries but got 0");
}

// The round trips on the shipped map, whose rows are the ICT scans' FAPs. ARKit -> FAP -> ARKit:
// blendshape b alone at weight 1 -> its FAPs -> the solve; error = |w - e_b| (Euclidean over the
// 52). FAP -> ARKit -> FAP: row b -> weights -> FAPs again; error = |f' - f| / |f|. Printed per shape.
struct RoundTrip {
  std::array<float, kArkitBlendshapeCount> weights_error{}, faps_error{};
};

RoundTrip roundTrips(const ArkitFapMap& map) {
  RoundTrip out;
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    ArkitWeights unit{}, solved{};
    unit[b] = 1;
    FapValues faps{}, again{};
    ArkitSolveState state;
    map.weightsToFaps(unit, faps);
    map.fapsToWeights(faps, solved, state);
    double off = 0;
    for (std::size_t c = 0; c < kArkitBlendshapeCount; ++c)
      off += (solved[c] - unit[c]) * (solved[c] - unit[c]);
    out.weights_error[b] = static_cast<float>(std::sqrt(off));
    map.weightsToFaps(solved, again);
    double residual = 0, norm = 0;
    for (std::size_t k = 0; k < kFapCount; ++k) {
      residual += (again[k] - faps[k]) * (again[k] - faps[k]);
      norm += faps[k] * faps[k];
    }
    out.faps_error[b] = norm > 0 ? static_cast<float>(std::sqrt(residual / norm)) : 0.0f;
  }
  return out;
}

struct RoundTripFigures {
  double weights_mean = 0, faps_mean = 0, faps_worst = 0;
  std::size_t exact = 0;  // shapes back within 0.05
};

RoundTripFigures printRoundTrips(const char* title, const ArkitFapMap& map) {
  const RoundTrip trip = roundTrips(map);
  RoundTripFigures out;
  std::printf("%s\n%-20s %14s %14s\n", title, "blendshape", "ARKit->FAP->AR", "FAP->AR->FAP");
  for (std::size_t b = 0; b + 1 < kArkitBlendshapeCount; ++b) {  // tongueOut has no scan
    std::printf("%-20s %14.3f %14.4f\n", std::string(kArkitBlendshapeNames[b]).c_str(), trip.weights_error[b],
                trip.faps_error[b]);
    out.weights_mean += trip.weights_error[b] / 51.0;
    out.faps_mean += trip.faps_error[b] / 51.0;
    out.faps_worst = std::max(out.faps_worst, static_cast<double>(trip.faps_error[b]));
    out.exact += trip.weights_error[b] < 0.05f;
  }
  std::printf("%s: mean %.3f (%zu of 51 within 0.05), FAP residual mean %.4f worst %.4f\n", title,
              out.weights_mean, out.exact, out.faps_mean, out.faps_worst);
  return out;
}

TEST(ArkitShippedMap, RoundTripsOnTheIctShapes) {
  const ArkitFapRows rows = offline::loadArkitFapRows(offline::shippedArkitFapFile());
  // The one joint solve, exact: the bounded least-squares optimum (measured: mean 0.135, 39 of 51,
  // FAP residual mean 0.0043, worst 0.023). The shapes ICT's FAPs cannot tell apart (eyeLookIn/Out
  // without eyeball motion, eyeSquint, eyeLookUp) dominate.
  const RoundTripFigures joint = printRoundTrips("joint", ArkitFapMap(rows, {.jaw_open_first = false}));
  EXPECT_LT(joint.weights_mean, 0.15);
  EXPECT_GE(joint.exact, 36u);
  EXPECT_LT(joint.faps_worst, 0.03);
  EXPECT_LT(joint.faps_mean, 0.006);
  // jawOpen first (the default; measured: mean 0.159, 35 of 51, FAP residual mean 0.043, worst 0.67).
  // The shapes whose scans open the jaw (mouthLowerDown 99 FAPU, mouthFunnel 194, jawForward 83)
  // come back with that opening as jawOpen, whose corners, lower lip and tongue the others cannot
  // take back: their FAP residuals (mouthLowerDown 0.67, mouthFunnel 0.38, jawForward 0.23) are the
  // price of a jawOpen that follows open_jaw.
  const RoundTripFigures first = printRoundTrips("jawOpen first", ArkitFapMap(rows));
  EXPECT_LT(first.weights_mean, 0.2);
  EXPECT_GE(first.exact, 32u);
  EXPECT_LT(first.faps_worst, 0.7);
  EXPECT_LT(first.faps_mean, 0.05);
}

TEST(OculusVisemes, WeightsThroughMpeg4VisemesByHand) {
  // Viseme aa (10) asks open_jaw 50: jawOpen 0.5; sil (0) asks nothing: all 0.
  const ArkitFapMap map(tinyRows(), {.ridge = 0});
  std::array<FapValues, kOculusVisemeCount> targets{};
  targets[10][fapIndex("open_jaw")] = 50;
  const OculusVisemeWeights weights = oculusVisemeWeights(map, targets);
  EXPECT_NEAR(weights[10][17], 0.5f, 1e-6);
  for (float w : weights[0]) EXPECT_EQ(w, 0.0f);
}

TEST(VisemeBlendFit, BoundedBlendByHand) {
  // Three dimensions; viseme 1 is the first axis, viseme 2 the second, the others (sil among them) zero.
  std::array<std::array<float, 3>, kOculusVisemeCount> targets{};
  targets[1] = {1, 0, 0};
  targets[2] = {0, 1, 0};
  const VisemeBlendFit fit(targets);
  std::array<float, kOculusVisemeCount> weights{};
  weights[5] = 0.7f;  // a warm start on a zero target is cleared
  const std::array<float, 3> frame = {0.5f, 2.0f, 0.3f};
  ASSERT_TRUE(fit.solve(frame, weights));
  // Ridge r = 1e-3 times the mean diagonal (2 / 15): o_1 = 0.5 / (1 + r); o_2 = 2 / (1 + r), clamped to 1.
  const float ridge = 1e-3f * 2.0f / 15.0f;
  EXPECT_NEAR(weights[1], 0.5f / (1 + ridge), 1e-6f);
  EXPECT_EQ(weights[2], 1.0f);
  for (std::size_t v : {0u, 3u, 5u, 14u}) EXPECT_EQ(weights[v], 0.0f) << v;
  const std::array<float, 2> short_frame = {1, 1};
  weights[1] = 0.25f;
  EXPECT_FALSE(fit.solve(short_frame, weights));
  EXPECT_EQ(weights[1], 0.25f);
  EXPECT_FALSE(VisemeBlendFit().solve(frame, weights));
}

TEST(OculusVisemes, ShippedMapOnSpeechVisemes) {
  // mien's own viseme targets (config/speech/visemes.yaml) through the shipped map: jawOpen is
  // each viseme's open_jaw over the row's (aa 330 MNS, PP 20, against 1390.69; the ridge takes a
  // hair off), and the rounded ou puckers more than the spread E.
  const ArkitFapMap map(offline::loadArkitFapRows(offline::shippedArkitFapFile()));
  const auto targets =
      speech::loadVisemeConfig(config::shippedConfigDir() / "speech" / "visemes.yaml").targets();
  const OculusVisemeWeights weights = oculusVisemeWeights(map, targets);
  const std::size_t jaw = *findArkitBlendshape("jawOpen"), pucker = *findArkitBlendshape("mouthPucker");
  for (float w : weights[0]) EXPECT_EQ(w, 0.0f);
  FapValues open{}, closed{};
  ASSERT_TRUE(map.weightsToFaps(weights[10], open));
  ASSERT_TRUE(map.weightsToFaps(weights[1], closed));
  const std::size_t open_jaw = fapIndex("open_jaw");
  EXPECT_GT(open[open_jaw], closed[open_jaw] + 150.0f);  // aa sets 330 MNS, PP 20
  EXPECT_NEAR(weights[10][jaw], 330 / 1390.69f, 1e-3);
  EXPECT_NEAR(weights[1][jaw], 20 / 1390.69f, 1e-3);
  EXPECT_GT(weights[14][pucker], weights[11][pucker] + 0.1f);
  for (const ArkitWeights& viseme : weights)
    for (float w : viseme) EXPECT_TRUE(w >= 0 && w <= 1);
}

TEST(ArkitShippedMap, MatchesAFitOfTheIctScans) {
  MIEN_REQUIRE_SHARED_DATA(ict, "ict-facekit");
  const offline::ArkitFit fit = offline::fitArkitFaps(ict);
  // The eyeballs (ICT's sclera and iris meshes) stay exactly still in the eyeLook* scans.
  EXPECT_EQ(fit.eyeball_vertices, 3140u);
  EXPECT_EQ(fit.eyeball_motion, 0.0f);
  EXPECT_EQ(fit.skipped,
            (std::vector<std::string>{"PupilDilate_L", "PupilDilate_R", "cheekRaiser_L", "cheekRaiser_R"}));
  // ICT's _L is the face's own left (+x): its left blink closes the left upper lid (FAP 19).
  EXPECT_GT(fit.rows[0][fapIndex("close_t_l_eyelid")], 100);
  EXPECT_LT(std::abs(fit.rows[0][fapIndex("close_t_r_eyelid")]), 1);
  const ArkitFapRows shipped = offline::loadArkitFapRows(offline::shippedArkitFapFile());
  for (std::size_t b = 0; b < kArkitBlendshapeCount; ++b) {
    for (std::size_t k = 2; k < kFapCount; ++k) {
      // The file rounds to 0.01 FAPU.
      EXPECT_NEAR(shipped[b][k], fit.rows[b][k], 0.0051 + 1e-5 * std::abs(fit.rows[b][k]))
          << kArkitBlendshapeNames[b] << " FAP " << k + 1;
    }
  }
  // The whole text (comments included), compared line by line to keep a failure short.
  std::istringstream fitted(offline::arkitFapMapText(fit)),
      file(test::readText(offline::shippedArkitFapFile()));
  std::string a, b;
  for (int line = 1; fitted || file; ++line) {
    a.clear(), b.clear();
    std::getline(fitted, a);
    std::getline(file, b);
    ASSERT_EQ(a.substr(0, 200), b.substr(0, 200)) << "line " << line;
    ASSERT_EQ(a, b) << "line " << line;
  }
}

}  // namespace
}  // namespace mien::face
