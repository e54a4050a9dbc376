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
// BM_RealismIdentities does the same on identities 000-009 with the expression deltas added
// (identity + S - neutral: another face, the same expression), FDPs placed on each identity.
// Counters: the four mean errors, the current rig's mean motion kept and the number of shapes. Run time: a
// few seconds for the neutral, about three times that for the identities. Checks: every error is finite and
// >= 0; a shape that moves no skin, a head without FAPU or a load error fails the run (SkipWithError).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>

#include "tests/face/ict_realism.h"

namespace {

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

}  // namespace

BENCHMARK_MAIN();
