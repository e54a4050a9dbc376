// Realism, measured against real expressions: the ICT FaceKit's scanned shapes (shared data) against
// the rig posed with the FAPs those shapes' feature points define.
//
// For each ARKit-named ICT shape S (the 53 of expressions/ but PupilDilate_* and cheekRaiser_*):
//   1. FAPs from S's FDP displacements by the MPEG-4 definition (face/offline/fap_fit.h), FDPs placed
//      from the 68 landmarks (face/offline/fdp_placement.h), FAPU of the neutral;
//   2. the neutral posed with them (FaceDeformer, fold guard on, then off);
//   3. relative error = sum |posed - S| / sum |S - neutral| over the skin vertices (skin-role
//      meshes: the face and the back of the head) that S moves by more than 0.1 mm.
// Printed per shape: the error under the paper's weights and under the current rig (kPaper,
// kNearestFellow: face/offline/influence_builder.h), each with the fold guard on and off, and how
// far the guard scaled down (FoldGuardReport::smallest_scale, limited regions); then the means.
// BM_RealismIdentities does the same on identities 000-009 with the expression deltas added
// (identity + S - neutral: another face, the same expression), FDPs placed on each identity.
// Counters: the four mean errors and the number of shapes. Run time: a few seconds for the neutral,
// about three times that for the identities.
// Checks: every error is finite and >= 0; a shape that moves no skin, a head without FAPU or a load
// error fails the run (SkipWithError).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "face/deformer.h"
#include "face/offline/face_loader.h"
#include "face/offline/fap_fit.h"
#include "face/offline/fdp_placement.h"
#include "face/offline/influence_builder.h"
#include "tests/support/shared_data.h"

namespace {

using namespace mien;
using namespace mien::face;
using namespace mien::face::offline;
namespace fs = std::filesystem;

constexpr float kMovedThreshold = 0.01f;  // 0.1 mm in the ICT head's centimetres

struct ShapeResult {
  std::string name;
  double error[2][2] = {};  // [weights: 0 paper, 1 nearest-fellow][guard: 0 on, 1 off]
  float smallest_scale[2] = {1, 1};
  std::uint32_t limited_regions[2] = {};
};

struct HeadResult {
  std::string name;
  std::vector<ShapeResult> shapes;
  double mean[2][2] = {};
  double worst[2][2] = {};
};

struct Study {
  bool ok = false;
  std::string why;
  HeadResult neutral;
  std::vector<HeadResult> identities;
};

// The model with FDPs and roles placed from the landmarks.
FaceModel rigged(FaceModel model, const Landmarks& landmarks) {
  const FdpPlacement placement = placeFdps(model, landmarks);
  model.feature_points = placement.placed;
  for (const auto& [m, role] : placement.roles) model.meshes[m].role = role;
  model.validateFeaturePoints(model.name);
  return model;
}

double relativeError(const FaceModel& neutral, const FaceModel& target, const FaceDeformer& deformer) {
  double off = 0, motion = 0;
  for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
    if (neutral.meshes[m].role != PartRole::kSkin) continue;
    const auto posed = deformer.positions(m);
    const auto& rest = neutral.meshes[m].positions;
    const auto& goal = target.meshes[m].positions;
    for (std::size_t v = 0; v < rest.size(); ++v) {
      const float moved = glm::distance(goal[v], rest[v]);
      if (moved <= kMovedThreshold) continue;
      motion += moved;
      off += glm::distance(posed[v], goal[v]);
    }
  }
  return motion > 0 ? off / motion : std::nan("");
}

// One head against every shape; `shapes` are the neutral's poses, applied as deltas to `head`.
HeadResult measureHead(const std::string& name, const FaceModel& head, const FaceModel& neutral,
                       const std::vector<std::pair<std::string, FaceModel>>& shapes) {
  HeadResult result;
  result.name = name;
  std::optional<FaceDeformer> deformers[2];
  std::vector<InfluenceTable> tables;
  for (int w = 0; w < 2; ++w) {
    InfluenceOptions options;
    options.weights = w == 0 ? InfluenceOptions::Weights::kPaper : InfluenceOptions::Weights::kNearestFellow;
    tables.push_back(buildInfluence(head, options));
  }
  for (int w = 0; w < 2; ++w) deformers[w].emplace(head, tables[static_cast<std::size_t>(w)]);
  for (const auto& [shape_name, shape] : shapes) {
    FaceModel target = head;
    for (std::size_t m = 0; m < head.meshes.size(); ++m) {
      for (std::size_t v = 0; v < head.meshes[m].positions.size(); ++v) {
        target.meshes[m].positions[v] += shape.meshes[m].positions[v] - neutral.meshes[m].positions[v];
      }
    }
    const FapValues faps = fitFaps(head, target);
    ShapeResult row;
    row.name = shape_name;
    for (int w = 0; w < 2; ++w) {
      for (int g = 0; g < 2; ++g) {
        deformers[w]->setFoldGuard(g == 0);
        deformers[w]->apply(faps);
        row.error[w][g] = relativeError(head, target, *deformers[w]);
        if (g == 0) {
          row.smallest_scale[w] = deformers[w]->lastFoldGuard().smallest_scale;
          row.limited_regions[w] = deformers[w]->lastFoldGuard().limited_regions;
        }
      }
    }
    result.shapes.push_back(row);
  }
  for (int w = 0; w < 2; ++w) {
    for (int g = 0; g < 2; ++g) {
      for (const ShapeResult& row : result.shapes) {
        result.mean[w][g] += row.error[w][g] / static_cast<double>(result.shapes.size());
        result.worst[w][g] = std::max(result.worst[w][g], row.error[w][g]);
      }
    }
  }
  return result;
}

bool valid(const HeadResult& head) {
  for (const ShapeResult& row : head.shapes) {
    for (const auto& weights : row.error) {
      for (double e : weights) {
        if (!std::isfinite(e) || e < 0) return false;
      }
    }
  }
  return !head.shapes.empty();
}

Study& study(bool with_identities) {
  static Study neutral_only, full;
  static bool done[2] = {false, false};
  Study& out = with_identities ? full : neutral_only;
  if (done[with_identities]) return out;
  done[with_identities] = true;
  const auto root = test::sharedData("ict-facekit");
  if (!root || !fs::exists(*root / "generic_neutral_mesh.obj")) {
    out.why = "MIEN_SHARED_DATA lacks ict-facekit";
    return out;
  }
  try {
    const Landmarks landmarks = readLandmarks(*root / "vertex_indices.json");
    const FaceModel base = loadFaceModel((*root / "generic_neutral_mesh.obj").string(), {}, nullptr);
    const FaceModel neutral = rigged(base, landmarks);
    std::vector<std::pair<std::string, FaceModel>> shapes;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(*root / "expressions")) files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      const std::string name = file.stem().string();
      if (name.rfind("PupilDilate", 0) == 0 || name.rfind("cheekRaiser", 0) == 0) continue;
      shapes.push_back({name, readObjPose(neutral, file)});
    }
    out.ok = true;
    if (!with_identities) {
      out.neutral = measureHead("neutral", neutral, neutral, shapes);
      out.ok = valid(out.neutral);
      if (!out.ok) out.why = "an error is not finite";
    } else {
      for (int i = 0; i < 10; ++i) {
        const std::string name = "identity00" + std::to_string(i);
        const FaceModel identity =
            rigged(readObjPose(base, *root / "identities" / (name + ".obj")), landmarks);
        out.identities.push_back(measureHead(name, identity, neutral, shapes));
        if (!valid(out.identities.back())) out.ok = false, out.why = name + ": an error is not finite";
      }
    }
  } catch (const std::exception& error) {
    out.ok = false;
    out.why = error.what();
  }
  return out;
}

void printHead(const HeadResult& head, bool per_shape) {
  if (per_shape) {
    std::printf("\n%-20s %8s %8s %8s %8s %7s %7s %5s %5s\n", head.name.c_str(), "paper", "paper-ng",
                "nearest", "near-ng", "scale-p", "scale-n", "reg-p", "reg-n");
    for (const ShapeResult& row : head.shapes) {
      std::printf("%-20s %8.3f %8.3f %8.3f %8.3f %7.2f %7.2f %5u %5u\n", row.name.c_str(), row.error[0][0],
                  row.error[0][1], row.error[1][0], row.error[1][1], row.smallest_scale[0],
                  row.smallest_scale[1], row.limited_regions[0], row.limited_regions[1]);
    }
  }
  std::printf("%-20s %8.3f %8.3f %8.3f %8.3f   (mean of %zu shapes; worst %.3f %.3f %.3f %.3f)\n",
              (head.name + " mean").c_str(), head.mean[0][0], head.mean[0][1], head.mean[1][0],
              head.mean[1][1], head.shapes.size(), head.worst[0][0], head.worst[0][1], head.worst[1][0],
              head.worst[1][1]);
}

void setCounters(benchmark::State& state, const HeadResult& head, double shapes) {
  state.counters["paper"] = head.mean[0][0];
  state.counters["paper_no_guard"] = head.mean[0][1];
  state.counters["nearest_fellow"] = head.mean[1][0];
  state.counters["nearest_fellow_no_guard"] = head.mean[1][1];
  state.counters["shapes"] = shapes;
}

void BM_RealismNeutral(benchmark::State& state) {
  for (auto _ : state) {
    const Study& result = study(false);
    if (!result.ok) {
      state.SkipWithError(result.why.c_str());
      return;
    }
    benchmark::DoNotOptimize(result.neutral.mean[0][0]);
  }
  const Study& result = study(false);
  std::printf(
      "\nICT FaceKit neutral: relative error per shape (-ng: fold guard off; scale: the guard's smallest "
      "region scale, reg: regions it scaled; -p paper weights, -n nearest-fellow)\n");
  printHead(result.neutral, true);
  setCounters(state, result.neutral, static_cast<double>(result.neutral.shapes.size()));
}
BENCHMARK(BM_RealismNeutral)->Iterations(1)->Unit(benchmark::kSecond);

void BM_RealismIdentities(benchmark::State& state) {
  for (auto _ : state) {
    const Study& result = study(true);
    if (!result.ok) {
      state.SkipWithError(result.why.c_str());
      return;
    }
  }
  const Study& result = study(true);
  std::printf(
      "\nICT FaceKit identities 000-009 with the expression deltas: mean relative error per identity\n");
  std::printf("%-20s %8s %8s %8s %8s\n", "", "paper", "paper-ng", "nearest", "near-ng");
  HeadResult all;
  all.name = "all identities";
  for (const HeadResult& head : result.identities) {
    printHead(head, false);
    for (int w = 0; w < 2; ++w) {
      for (int g = 0; g < 2; ++g) {
        all.mean[w][g] += head.mean[w][g] / static_cast<double>(result.identities.size());
        all.worst[w][g] = std::max(all.worst[w][g], head.worst[w][g]);
      }
    }
    all.shapes.insert(all.shapes.end(), head.shapes.begin(), head.shapes.end());
  }
  printHead(all, false);
  setCounters(state, all, static_cast<double>(all.shapes.size()));
}
BENCHMARK(BM_RealismIdentities)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
