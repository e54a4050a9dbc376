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
// far the guard scaled down (FoldGuardReport::smallest_scale, limited regions) and the motion kept
// (FaceDeformer::lastMotionKept, face/deformer.h, guard on and off); then the means.
// Springs (face/offline/spring_fit.h, default options; current rig, guard on): spr-in fitted on all of the
// head's shapes (in-sample, not a result), spr-out fitted on the other half of its shapes (held out: a
// shape and its mirror in the same half, halves in turn), spr-gen the generic fit, on the other half of
// the ICT neutral's shapes (the same as spr-out on the neutral).
// BM_RealismIdentities does the same on identities 000-009 with the expression deltas added
// (identity + S - neutral: another face, the same expression), FDPs placed on each identity; spr-out is
// then the personal fit, spr-gen the generic one. BM_RealismRemeshed: the ICT neutral re-meshed to
// another topology (meshoptimizer's simplifier: half the skin's triangles, FDPs on the nearest kept
// vertex) against the shapes at its vertices, spr-gen the springs fitted on the ICT topology.
// Counters: the four mean errors, the springs' three, the current rig's mean motion kept and the number of
// shapes. Run time: a few seconds for the neutral, about three times that for the identities and the
// re-meshed head. Checks: every error is finite and
// >= 0; a shape that moves no skin, a head without FAPU or a load error fails the run (SkipWithError).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include <meshoptimizer.h>

#include "tests/face/ict_realism.h"

namespace {

using namespace mien::face;
using namespace mien::face::test;

void printHead(const HeadResult& head, bool per_shape) {
  if (per_shape) {
    std::printf("\n%-20s %8s %8s %8s %8s %7s %7s %5s %5s %6s %6s %6s %6s %7s %7s %7s\n", head.name.c_str(),
                "paper", "paper-ng", "nearest", "near-ng", "scale-p", "scale-n", "reg-p", "reg-n", "kept-p",
                "kept-n", "kpt-pn", "kpt-nn", "spr-in", "spr-out", "spr-gen");
    for (const ShapeResult& row : head.shapes) {
      std::printf(
          "%-20s %8.3f %8.3f %8.3f %8.3f %7.2f %7.2f %5u %5u %6.2f %6.2f %6.2f %6.2f %7.3f %7.3f %7.3f\n",
          row.name.c_str(), row.error[0][0], row.error[0][1], row.error[1][0], row.error[1][1],
          row.smallest_scale[0], row.smallest_scale[1], row.limited_regions[0], row.limited_regions[1],
          row.motion_kept[0][0], row.motion_kept[1][0], row.motion_kept[0][1], row.motion_kept[1][1],
          row.springs[0], row.springs[1], row.springs[2]);
    }
  }
  std::printf("%-20s %8.3f %8.3f %8.3f %8.3f   (mean of %zu shapes; worst %.3f %.3f %.3f %.3f)\n",
              (head.name + " mean").c_str(), head.mean[0][0], head.mean[0][1], head.mean[1][0],
              head.mean[1][1], head.shapes.size(), head.worst[0][0], head.worst[0][1], head.worst[1][0],
              head.worst[1][1]);
  std::printf("%-20s %8.3f %8.3f %8.3f %8.3f   (motion kept, mean; worst shape %.2f %.2f %.2f %.2f)\n", "",
              head.mean_kept[0][0], head.mean_kept[0][1], head.mean_kept[1][0], head.mean_kept[1][1],
              head.worst_kept[0][0], head.worst_kept[0][1], head.worst_kept[1][0], head.worst_kept[1][1]);
  std::printf(
      "%-20s %8.3f %8.3f %8.3f   (springs, nearest-fellow, guard on: in-sample, held-out, generic "
      "held-out; worst shape %.3f %.3f %.3f)\n",
      "", head.springs_mean[0], head.springs_mean[1], head.springs_mean[2], head.springs_worst[0],
      head.springs_worst[1], head.springs_worst[2]);
}

void setCounters(benchmark::State& state, const HeadResult& head, double shapes) {
  state.counters["paper"] = head.mean[0][0];
  state.counters["paper_no_guard"] = head.mean[0][1];
  state.counters["nearest_fellow"] = head.mean[1][0];
  state.counters["nearest_fellow_no_guard"] = head.mean[1][1];
  state.counters["motion_kept_nearest_fellow"] = head.mean_kept[1][0];
  state.counters["springs_in_sample"] = head.springs_mean[0];
  state.counters["springs_held_out"] = head.springs_mean[1];
  state.counters["springs_generic_held_out"] = head.springs_mean[2];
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
      "region scale, reg: regions it scaled; kept: motion kept, guard on, kpt-?n guard off; -p paper "
      "weights, -n nearest-fellow)\n");
  printHead(result.neutral, true);
  std::printf(
      "springs fitted on all %zu shapes: %zu springs; skin residual (sum of squares, the fit's "
      "linear model, guard off) %.4g with the FAPs alone, %.4g with the springs (in-sample)\n",
      result.neutral.shapes.size(), result.neutral.springs_count, result.neutral.skin_residual_faps,
      result.neutral.skin_residual_springs);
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
        all.mean_kept[w][g] += head.mean_kept[w][g] / static_cast<double>(result.identities.size());
        all.worst_kept[w][g] = std::min(all.worst_kept[w][g], head.worst_kept[w][g]);
      }
    }
    for (int c = 0; c < 3; ++c) {
      all.springs_mean[c] += head.springs_mean[c] / static_cast<double>(result.identities.size());
      all.springs_worst[c] = std::max(all.springs_worst[c], head.springs_worst[c]);
    }
    all.shapes.insert(all.shapes.end(), head.shapes.begin(), head.shapes.end());
  }
  printHead(all, false);
  setCounters(state, all, static_cast<double>(all.shapes.size()));
}
BENCHMARK(BM_RealismIdentities)->Iterations(1)->Unit(benchmark::kSecond);

// A face of another topology: the ICT neutral with each skin sub-mesh simplified by meshoptimizer to
// half its triangles (borders kept), so a subset of its vertices joined by other, larger triangles.
// Its FDPs are placed on the vertex nearest each ICT FDP. `kept[m]`: per sub-mesh, the ICT vertex of
// each of its vertices (every vertex for the other parts), the correspondence to the ICT shapes: the
// nearest ICT vertex of each re-meshed vertex is itself.
struct Remeshed {
  FaceModel head;
  std::vector<std::vector<std::uint32_t>> kept;
};

Remeshed remesh(const FaceModel& neutral) {
  Remeshed out{neutral, {}};
  out.head.name = "ict-remeshed";
  out.kept.resize(neutral.meshes.size());
  std::vector<std::vector<std::int64_t>> index_of(neutral.meshes.size());
  for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
    const SubMesh& mesh = neutral.meshes[m];
    std::vector<std::uint32_t>& kept = out.kept[m];
    index_of[m].assign(mesh.positions.size(), -1);
    if (mesh.role != PartRole::kSkin) {
      for (std::uint32_t v = 0; v < mesh.positions.size(); ++v) index_of[m][v] = kept.emplace_back(v);
      continue;
    }
    std::vector<unsigned> indices;
    for (const glm::uvec3& t : mesh.triangles) indices.insert(indices.end(), {t.x, t.y, t.z});
    std::vector<unsigned> simplified(indices.size());
    simplified.resize(meshopt_simplify(simplified.data(), indices.data(), indices.size(),
                                       &mesh.positions[0].x, mesh.positions.size(), sizeof(glm::vec3),
                                       indices.size() / 2, 0.02f, meshopt_SimplifyLockBorder, nullptr));
    for (unsigned v : simplified) index_of[m][v] = 0;
    for (std::uint32_t v = 0; v < mesh.positions.size(); ++v) {
      if (index_of[m][v] == 0) index_of[m][v] = static_cast<std::int64_t>(kept.size()), kept.push_back(v);
    }
    SubMesh& target = out.head.meshes[m];
    target.positions.clear();
    target.colors.clear();
    target.source_vertices.clear();
    for (std::uint32_t v : kept) {
      target.positions.push_back(mesh.positions[v]);
      if (mesh.colors.size() == mesh.positions.size()) target.colors.push_back(mesh.colors[v]);
    }
    target.triangles.clear();
    for (std::size_t i = 0; i + 2 < simplified.size(); i += 3) {
      target.triangles.push_back(glm::uvec3(index_of[m][simplified[i]], index_of[m][simplified[i + 1]],
                                            index_of[m][simplified[i + 2]]));
    }
    target.normals = computeNormals(target.positions, target.triangles);
  }
  for (FeaturePoint& point : out.head.feature_points) {
    if (index_of[point.mesh][point.vertex] >= 0) {
      point.vertex = static_cast<std::uint32_t>(index_of[point.mesh][point.vertex]);
      continue;
    }
    const glm::vec3 at = neutral.meshes[point.mesh].positions[point.vertex];
    const auto& positions = out.head.meshes[point.mesh].positions;
    std::uint32_t best = 0;
    for (std::uint32_t v = 1; v < positions.size(); ++v) {
      if (glm::distance(positions[v], at) < glm::distance(positions[best], at)) best = v;
    }
    point.vertex = best;
  }
  out.head.validateFeaturePoints(out.head.name);
  return out;
}

// The springs fitted on the ICT topology (the neutral's halves) applied to the re-meshed head, against
// the re-meshed shapes (each shape at the kept vertices); and the re-meshed head's own fit.
void BM_RealismRemeshed(benchmark::State& state) {
  static Study remeshed_study;
  static std::size_t ict_vertices = 0, remeshed_vertices = 0, remeshed_triangles = 0, ict_triangles = 0;
  static double fdp_shift = 0;  // mean distance of the re-meshed FDPs from the ICT ones, model units
  for (auto _ : state) {
    if (remeshed_study.ok || !remeshed_study.why.empty()) break;
    const Study& base = study(false);
    if (!base.ok) {
      state.SkipWithError(base.why.c_str());
      return;
    }
    try {
      const auto root = mien::test::sharedData("ict-facekit");
      const Landmarks landmarks = readLandmarks(*root / "vertex_indices.json");
      const FaceModel neutral =
          rigged(loadFaceModel((*root / "generic_neutral_mesh.obj").string(), {}, nullptr), landmarks);
      std::vector<std::pair<std::string, FaceModel>> shapes, remeshed_shapes;
      std::vector<fs::path> files;
      for (const auto& entry : fs::directory_iterator(*root / "expressions")) files.push_back(entry.path());
      std::sort(files.begin(), files.end());
      const Remeshed remeshed = remesh(neutral);
      for (const fs::path& file : files) {
        const std::string name = file.stem().string();
        if (name.rfind("PupilDilate", 0) == 0 || name.rfind("cheekRaiser", 0) == 0) continue;
        const FaceModel shape = readObjPose(neutral, file);
        FaceModel on_remesh = remeshed.head;
        for (std::size_t m = 0; m < on_remesh.meshes.size(); ++m) {
          for (std::size_t v = 0; v < remeshed.kept[m].size(); ++v)
            on_remesh.meshes[m].positions[v] = shape.meshes[m].positions[remeshed.kept[m][v]];
        }
        shapes.push_back({name, shape});
        remeshed_shapes.push_back({name, std::move(on_remesh)});
      }
      const std::vector<FaceModel> goals = targets(neutral, neutral, shapes);
      const InfluenceTable table = buildInfluence(neutral, InfluenceOptions{});
      const std::vector<int> half_of = halves(shapes);
      for (int h = 0; h < 2; ++h)
        remeshed_study.neutral_halves[h] = halfFit(neutral, table, goals, half_of, h);
      remeshed_study.neutral = measureHead("ict-remeshed", remeshed.head, remeshed.head, remeshed_shapes,
                                           remeshed_study.neutral_halves);
      remeshed_study.ok = valid(remeshed_study.neutral);
      if (!remeshed_study.ok) remeshed_study.why = "an error is not finite";
      for (std::size_t m = 0; m < neutral.meshes.size(); ++m) {
        if (neutral.meshes[m].role != PartRole::kSkin) continue;
        ict_vertices += neutral.meshes[m].positions.size();
        ict_triangles += neutral.meshes[m].triangles.size();
        remeshed_vertices += remeshed.head.meshes[m].positions.size();
        remeshed_triangles += remeshed.head.meshes[m].triangles.size();
      }
      for (const FeaturePoint& point : remeshed.head.feature_points) {
        fdp_shift += glm::distance(*remeshed.head.fdpPosition(point.id), *neutral.fdpPosition(point.id)) /
                     static_cast<double>(remeshed.head.feature_points.size());
      }
    } catch (const std::exception& error) {
      remeshed_study.why = error.what();
    }
  }
  if (!remeshed_study.ok) {
    state.SkipWithError(remeshed_study.why.c_str());
    return;
  }
  std::printf(
      "\nICT head re-meshed (skin %zu -> %zu vertices, %zu -> %zu triangles; FDPs on the nearest kept "
      "vertex, "
      "mean shift %.3f cm): spr-gen = springs fitted on the ICT topology (the other half of the shapes), "
      "spr-out = fitted on the re-meshed head's own other half\n",
      ict_vertices, remeshed_vertices, ict_triangles, remeshed_triangles, fdp_shift);
  printHead(remeshed_study.neutral, true);
  setCounters(state, remeshed_study.neutral, static_cast<double>(remeshed_study.neutral.shapes.size()));
}
BENCHMARK(BM_RealismRemeshed)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

