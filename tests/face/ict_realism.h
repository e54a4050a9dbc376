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
#include "face/offline/spring_fit.h"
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
  // The current rig (nearest-fellow), guard on, with springs (face/offline/spring_fit.h):
  // [0] fitted on all of this head's shapes (in-sample), [1] fitted on the other half of this head's
  // shapes (held out: even and odd shapes in turn), [2] the generic fit: on the other half of the
  // neutral's shapes (for the neutral head the same as [1]).
  double springs[3] = {};
};
inline constexpr const char* kSpringColumns[3] = {"in-sample", "held-out", "generic held-out"};

struct HeadResult {
  std::string name;
  std::vector<ShapeResult> shapes;
  double mean[2][2] = {};
  double worst[2][2] = {};
  double mean_kept[2][2] = {};                 // mean motion kept
  double worst_kept[2][2] = {{1, 1}, {1, 1}};  // the shape with the least motion kept
  double springs_mean[3] = {}, springs_worst[3] = {};
  std::size_t springs_count = 0;                             // springs of the in-sample fit
  double skin_residual_faps = 0, skin_residual_springs = 0;  // the in-sample fit's (SpringFit)
};

struct Study {
  bool ok = false;
  std::string why;
  HeadResult neutral;
  std::vector<HeadResult> identities;
  SpringNetwork neutral_halves[2];  // springs fitted on the neutral's even and odd shapes
};

// The shapes' targets on `head`: head + S - neutral.
inline std::vector<FaceModel> targets(const FaceModel& head, const FaceModel& neutral,
                                      const std::vector<std::pair<std::string, FaceModel>>& shapes) {
  std::vector<FaceModel> out;
  for (const auto& [shape_name, shape] : shapes) {
    FaceModel target = head;
    target.name = shape_name;
    for (std::size_t m = 0; m < head.meshes.size(); ++m) {
      for (std::size_t v = 0; v < head.meshes[m].positions.size(); ++v) {
        target.meshes[m].positions[v] += shape.meshes[m].positions[v] - neutral.meshes[m].positions[v];
      }
    }
    out.push_back(std::move(target));
  }
  return out;
}

// Which half of the shapes a shape is in: the even or odd position of its name without _L / _R among
// the sorted names, so a shape and its mirror image fall in the same half.
inline std::vector<int> halves(const std::vector<std::pair<std::string, FaceModel>>& shapes) {
  std::vector<std::string> bases;
  for (const auto& shape : shapes) {
    std::string base = shape.first;
    if (base.size() > 2 && (base.ends_with("_L") || base.ends_with("_R"))) base.resize(base.size() - 2);
    if (bases.empty() || bases.back() != base) bases.push_back(base);
  }
  std::vector<int> out;
  for (const auto& shape : shapes) {
    for (std::size_t b = 0; b < bases.size(); ++b) {
      if (shape.first.rfind(bases[b], 0) == 0 &&
          (shape.first.size() == bases[b].size() || shape.first.size() == bases[b].size() + 2))
        out.push_back(static_cast<int>(b % 2));
    }
  }
  return out;
}

// The springs fitted on the shapes of `all` in half `half` (halves()).
inline SpringNetwork halfFit(const FaceModel& head, const InfluenceTable& table,
                             const std::vector<FaceModel>& all, const std::vector<int>& half_of, int half) {
  std::vector<FaceModel> part;
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (half_of[i] == half) part.push_back(all[i]);
  }
  return fitSprings(head, table, part, SpringFitOptions{}).network;
}

// The model with FDPs and roles placed from the landmarks.
// The kit's expression shapes as poses of `neutral`, by name, sorted; the pupil dilations and
// cheekRaiser (no ARKit name) left out.
inline std::vector<std::pair<std::string, FaceModel>> ictShapes(const fs::path& root,
                                                                const FaceModel& neutral) {
  std::vector<std::pair<std::string, FaceModel>> shapes;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(root / "expressions")) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    const std::string name = file.stem().string();
    if (name.rfind("PupilDilate", 0) == 0 || name.rfind("cheekRaiser", 0) == 0) continue;
    shapes.push_back({name, readObjPose(neutral, file)});
  }
  return shapes;
}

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
// `generic_halves`: springs fitted on the neutral's halves (nullptr: this head's own, the neutral).
inline HeadResult measureHead(const std::string& name, const FaceModel& head, const FaceModel& neutral,
                              const std::vector<std::pair<std::string, FaceModel>>& shapes,
                              const SpringNetwork* generic_halves) {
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
  const std::vector<FaceModel> goals = targets(head, neutral, shapes);
  const std::vector<int> half_of = halves(shapes);
  const SpringFit in_sample = fitSprings(head, tables[1], goals, SpringFitOptions{});
  result.springs_count = in_sample.network.springs.size();
  result.skin_residual_faps = in_sample.skin_residual_faps;
  result.skin_residual_springs = in_sample.skin_residual_springs;
  const SpringNetwork own_halves[2] = {halfFit(head, tables[1], goals, half_of, 0),
                                       halfFit(head, tables[1], goals, half_of, 1)};
  const SpringNetwork* generic = generic_halves ? generic_halves : own_halves;
  std::optional<FaceDeformer> sprung[5];  // in-sample, own half 0 and 1, generic half 0 and 1
  sprung[0].emplace(head, tables[1], in_sample.network);
  for (int h = 0; h < 2; ++h) {
    sprung[1 + h].emplace(head, tables[1], own_halves[h]);
    if (generic_halves) sprung[3 + h].emplace(head, tables[1], generic[h]);
  }
  for (std::size_t index = 0; index < shapes.size(); ++index) {
    const FaceModel& target = goals[index];
    const FapValues faps = fitFaps(head, target);
    ShapeResult row;
    row.name = shapes[index].first;
    const int other = 1 - half_of[index];  // the half that did not see this shape
    FaceDeformer* spring_deformers[3] = {&*sprung[0], &*sprung[1 + other],
                                         generic_halves ? &*sprung[3 + other] : &*sprung[1 + other]};
    for (int c = 0; c < 3; ++c) {
      spring_deformers[c]->apply(faps);
      row.springs[c] = relativeError(head, target, *spring_deformers[c]);
    }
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
  for (const ShapeResult& row : result.shapes) {
    for (int c = 0; c < 3; ++c) {
      result.springs_mean[c] += row.springs[c] / static_cast<double>(result.shapes.size());
      result.springs_worst[c] = std::max(result.springs_worst[c], row.springs[c]);
    }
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
    for (double e : row.springs) {
      if (!std::isfinite(e) || e < 0) return false;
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
    const std::vector<std::pair<std::string, FaceModel>> shapes = ictShapes(*root, neutral);
    out.ok = true;
    if (!with_identities) {
      out.neutral = measureHead("neutral", neutral, neutral, shapes, nullptr);
      out.ok = valid(out.neutral);
      if (!out.ok) out.why = "an error is not finite";
    } else {
      const std::vector<FaceModel> goals = targets(neutral, neutral, shapes);
      const InfluenceTable table = buildInfluence(neutral, InfluenceOptions{});
      for (int h = 0; h < 2; ++h) out.neutral_halves[h] = halfFit(neutral, table, goals, halves(shapes), h);
      for (int i = 0; i < 10; ++i) {
        const std::string name = "identity00" + std::to_string(i);
        const FaceModel identity =
            rigged(readObjPose(base, *root / "identities" / (name + ".obj")), landmarks);
        out.identities.push_back(measureHead(name, identity, neutral, shapes, out.neutral_halves));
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
