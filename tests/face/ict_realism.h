// The realism study on the ICT FaceKit (shared data), shared by face_realism_bench and
// face_realism_test; the measure is described in face_realism_bench.cpp.
#pragma once

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "face/deformer.h"
#include "face/offline/face_loader.h"
#include "face/offline/fap_fit.h"
#include "face/offline/fdp_placement.h"
#include "face/offline/influence_builder.h"
#include "tests/support/shared_data.h"

namespace mien::face::test {

using namespace mien::face::offline;
namespace fs = std::filesystem;

inline constexpr float kMovedThreshold = 0.01f;  // 0.1 mm in the ICT head's centimetres

struct ShapeResult {
  std::string name;
  double error[2][2] = {};  // [weights: 0 paper, 1 nearest-fellow][guard: 0 on, 1 off]
  float smallest_scale[2] = {1, 1};
  std::uint32_t limited_regions[2] = {};
  float motion_kept[2][2] = {};  // FaceDeformer::lastMotionKept().share, [weights][guard]
};

struct HeadResult {
  std::string name;
  std::vector<ShapeResult> shapes;
  double mean[2][2] = {};
  double worst[2][2] = {};
  double mean_kept[2][2] = {};                 // mean motion kept
  double worst_kept[2][2] = {{1, 1}, {1, 1}};  // the shape with the least motion kept
};

struct Study {
  bool ok = false;
  std::string why;
  HeadResult neutral;
  std::vector<HeadResult> identities;
};

// The model with FDPs and roles placed from the landmarks.
inline FaceModel rigged(FaceModel model, const Landmarks& landmarks) {
  const FdpPlacement placement = placeFdps(model, landmarks);
  model.feature_points = placement.placed;
  for (const auto& [m, role] : placement.roles) model.meshes[m].role = role;
  model.validateFeaturePoints(model.name);
  return model;
}

inline double relativeError(const FaceModel& neutral, const FaceModel& target, const FaceDeformer& deformer) {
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
inline HeadResult measureHead(const std::string& name, const FaceModel& head, const FaceModel& neutral,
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
        row.motion_kept[w][g] = deformers[w]->lastMotionKept().share;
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
        result.mean_kept[w][g] += row.motion_kept[w][g] / static_cast<double>(result.shapes.size());
        result.worst_kept[w][g] =
            std::min(result.worst_kept[w][g], static_cast<double>(row.motion_kept[w][g]));
      }
    }
  }
  return result;
}

inline bool valid(const HeadResult& head) {
  for (const ShapeResult& row : head.shapes) {
    for (const auto& weights : row.error) {
      for (double e : weights) {
        if (!std::isfinite(e) || e < 0) return false;
      }
    }
  }
  return !head.shapes.empty();
}

inline Study& study(bool with_identities) {
  static Study neutral_only, full;
  static bool done[2] = {false, false};
  Study& out = with_identities ? full : neutral_only;
  if (done[with_identities]) return out;
  done[with_identities] = true;
  const auto root = mien::test::sharedData("ict-facekit");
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

}  // namespace mien::face::test
