// ARKit's 52 blendshape weights and Oculus's 15 visemes, to and from MPEG-4 FAPs.
//
// ARKit (Apple, ARFaceAnchor.BlendShapeLocation): 52 weights in [0, 1], named e.g. "jawOpen",
// "mouthSmileLeft"; Left and Right are the face's own sides (MPEG-4's: +x is the face's left).
// The order of kArkitBlendshapeNames is the one Live Link Face writes and Unreal's ARKit face
// enumeration uses (eyes, jaw, mouth, brows, cheeks, nose, tongue).
//
// The mapping is linear: blendshape b at weight 1 is a FAP vector (a row of the map, FAPU of the
// face it was measured on), and weights w give faps = sum_b w_b row_b. The rows shipped in
// config/faces/arkit_faps.yaml are measured, not written by hand: each is the MPEG-4 FAP vector of
// the ICT FaceKit's scan of that blendshape (face/offline/arkit_fit.h, `mien face fit-arkit`).
//
// The way back, FAPs -> weights, is a bounded least-squares solve per frame, the jaw's opening
// first. A is the 68 x 52 matrix of rows, f the frame's FAPs 3-68 (high-level FAPs 1 and 2 are
// ignored), d the mean diagonal of A^T A (so the damping weights are free of the FAP units), w_prev
// the previous frame's solution (temporal smoothing; 0 turns it off). Each stage minimises, over
// its blendshapes S and its FAPs K, weights in [0, 1],
//   |A_KS w_S - t_K|^2 + ridge * d |w_S|^2 + temporal * d |w_S - w_prev,S|^2,
// t the FAPs that the earlier stages leave (f minus A times their weights):
//   1. jawOpen alone on open_jaw (FAP 3);
//   2. the other 51 blendshapes on every other FAP, jawOpen held.
// Why the jaw first: ARKit gives the jaw's opening to jawOpen ("opening of the lower jaw"; the mouth
// shapes are lip motions), while ICT's mouth scans carry some opening of their own (mouthFunnel
// 194 FAPU, mouthLowerDown 99) and ICT's jawOpen also drops the lip corners and draws the lower lip
// back, which mien's spoken jaw does not. One joint solve over all FAPs therefore reads a spoken
// jaw as mouthFunnel and mouthLowerDown and leaves jawOpen near 0 (docs/arkit-and-capture.md has
// the figures). The price is on shapes whose own scan opens the jaw: their round trip reads that
// opening as jawOpen. `jaw_open_first = false` is the one joint solve of all 52 on all FAPs.
//
// Each stage is a strictly convex quadratic programme on the unit box (ridge > 0, or rows that are
// independent), solved exactly by the primal active-set method (Nocedal and Wright 2006, Algorithm
// 16.3; solveUnitBox in arkit.cpp): it ends when the KKT conditions hold (free weights at a zero
// gradient, weights at 0 with a gradient >= 0, at 1 with one <= 0), each step one Cholesky solve
// of at most 51 unknowns. Warm-started from w_prev (this changes the work, not the
// result), on fixed-size workspaces: no allocation. A blendshape whose row is zero on its stage's
// FAPs and undamped (ridge and temporal 0) takes weight 0.
//
// Oculus's 15 visemes (the Oculus Lipsync / Meta "viseme" set: sil, PP, FF, TH, DD, kk, CH, SS,
// nn, RR, aa, E, ih, oh, ou) are MPEG-4's visemes 0-14 (ISO/IEC 14496-2 Annex C; visemes.csv) by
// name and number: Oculus viseme i is MPEG-4 viseme i, 0 the silence ("none") viseme.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "face/fap_table.h"

namespace mien::face {

inline constexpr std::size_t kArkitBlendshapeCount = 52;

inline constexpr std::array<std::string_view, kArkitBlendshapeCount> kArkitBlendshapeNames = {
    "eyeBlinkLeft",      "eyeLookDownLeft",    "eyeLookInLeft",
    "eyeLookOutLeft",    "eyeLookUpLeft",      "eyeSquintLeft",
    "eyeWideLeft",       "eyeBlinkRight",      "eyeLookDownRight",
    "eyeLookInRight",    "eyeLookOutRight",    "eyeLookUpRight",
    "eyeSquintRight",    "eyeWideRight",       "jawForward",
    "jawLeft",           "jawRight",           "jawOpen",
    "mouthClose",        "mouthFunnel",        "mouthPucker",
    "mouthLeft",         "mouthRight",         "mouthSmileLeft",
    "mouthSmileRight",   "mouthFrownLeft",     "mouthFrownRight",
    "mouthDimpleLeft",   "mouthDimpleRight",   "mouthStretchLeft",
    "mouthStretchRight", "mouthRollLower",     "mouthRollUpper",
    "mouthShrugLower",   "mouthShrugUpper",    "mouthPressLeft",
    "mouthPressRight",   "mouthLowerDownLeft", "mouthLowerDownRight",
    "mouthUpperUpLeft",  "mouthUpperUpRight",  "browDownLeft",
    "browDownRight",     "browInnerUp",        "browOuterUpLeft",
    "browOuterUpRight",  "cheekPuff",          "cheekSquintLeft",
    "cheekSquintRight",  "noseSneerLeft",      "noseSneerRight",
    "tongueOut"};

// The index of an ARKit name, matched without regard to the first letter's case ("JawOpen", as
// Live Link Face writes it, is "jawOpen"), or nullopt.
std::optional<std::size_t> findArkitBlendshape(std::string_view name);

inline constexpr std::size_t kOculusVisemeCount = 15;

// Index i is MPEG-4 viseme number i (visemes.csv).
inline constexpr std::array<std::string_view, kOculusVisemeCount> kOculusVisemeNames = {
    "sil", "PP", "FF", "TH", "DD", "kk", "CH", "SS", "nn", "RR", "aa", "E", "ih", "oh", "ou"};

// Row b: the FAP values (index k-1 for FAP k, FAPU) of blendshape b at weight 1.
using ArkitFapRows = std::array<FapValues, kArkitBlendshapeCount>;

using ArkitWeights = std::array<float, kArkitBlendshapeCount>;

struct ArkitSolveOptions {
  float ridge = 1e-4f;    // weight of |w|^2, times the mean diagonal of A^T A; > 0 makes the solution unique
  float temporal = 0.0f;  // weight of |w - w_prev|^2, likewise; 0: no temporal smoothing
  bool jaw_open_first = true;  // jawOpen on open_jaw first (above); false: one joint solve
};

// The caller's state for fapsToWeights: the previous frame's weights (the warm start, and what
// temporal smoothing pulls toward). Start from zeros; reset() between unrelated sequences.
struct ArkitSolveState {
  ArkitWeights previous{};
  // false: the last frame's solve stopped short of the optimum (an iteration limit against rounding,
  // or a singular face of the box, possible only with ridge and temporal 0)
  bool converged = true;
  void reset() { previous.fill(0.0f); }
};

// The ARKit <-> FAP map: immutable, built once from its rows (loadArkitFapMap in
// face/offline/arkit_fit.h reads the shipped file), then used per frame without allocation.
class ArkitFapMap {
 public:
  explicit ArkitFapMap(const ArkitFapRows& rows, const ArkitSolveOptions& options = {});

  const ArkitFapRows& rows() const { return rows_; }
  const ArkitSolveOptions& options() const { return options_; }

  // faps[k-1] = sum_b weights[b] * rows[b][k-1] for FAPs 3-68; faps[0] and faps[1] (high-level)
  // are set to 0. False (nothing written) unless weights has 52 entries and faps 68.
  bool weightsToFaps(std::span<const float> weights, std::span<float> faps) const;

  // The bounded least-squares weights (above) for one frame of FAPs; `state` carries the previous
  // frame and is updated to this one. False (nothing written) unless faps has 68 entries and weights 52.
  bool fapsToWeights(std::span<const float> faps, std::span<float> weights, ArkitSolveState& state) const;

 private:
  ArkitFapRows rows_;
  ArkitSolveOptions options_;
  // One stage of the solve: its blendshapes, its FAPs and their damped Gram matrix.
  struct Stage {
    std::array<std::size_t, kArkitBlendshapeCount> shapes{};
    std::size_t count = 0;
    std::array<bool, kFapCount> faps{};
    std::array<double, kArkitBlendshapeCount * kArkitBlendshapeCount> gram{};  // row-major, stride 52
  };
  std::array<Stage, 2> stages_{};
  double scale_ = 0;  // d, the mean diagonal of A^T A
};

using OculusVisemeWeights = std::array<ArkitWeights, kOculusVisemeCount>;

// The ARKit weights of each Oculus viseme: viseme i's MPEG-4 target (mpeg4_targets[i], FAPU, e.g.
// speech's VisemeConfig::targets()) solved through `map` over the FAPs that target sets (non-zero;
// a viseme says nothing of the others: the tongue the scans move with the jaw, the brows), from a
// zero state, no temporal smoothing. sil (no FAPs) gets all zeros. Builds a map per viseme: call
// it once, not per frame.
OculusVisemeWeights oculusVisemeWeights(const ArkitFapMap& map,
                                        std::span<const FapValues, kOculusVisemeCount> mpeg4_targets);

// Oculus viseme weights o in [0, 1] whose blend of targets comes closest to a frame y:
// min |sum_i o_i t_i - y|^2 + r |o|^2, where r is `ridge` times the mean diagonal of the targets'
// Gram matrix, by projected Gauss-Seidel on the normal equations: 32 sweeps from the weights passed
// in (the last frame's, a warm start). The targets t_i share one length D: FAP vectors (a session
// streaming `oculus`), or ARKit weights (an Oculus-only avatar shown from ARKit weights). A zero
// target (sil's) gets weight 0. Built once; solve() does not allocate.
class VisemeBlendFit {
 public:
  static constexpr int kSweeps = 32;
  static constexpr float kRidge = 1e-3f;

  VisemeBlendFit() = default;
  template <std::size_t D>
  explicit VisemeBlendFit(const std::array<std::array<float, D>, kOculusVisemeCount>& targets,
                          float ridge = kRidge)
      : VisemeBlendFit(std::span<const float>(targets[0].data(), D * kOculusVisemeCount), D, ridge) {}
  // `targets`: viseme i's target at [i * dimension, (i + 1) * dimension).
  VisemeBlendFit(std::span<const float> targets, std::size_t dimension, float ridge = kRidge);

  std::size_t dimension() const { return dimension_; }
  // False (weights untouched) unless frame has dimension() entries.
  bool solve(std::span<const float> frame, std::span<float, kOculusVisemeCount> weights) const;

 private:
  std::vector<float> targets_;
  std::size_t dimension_ = 0;
  std::array<std::array<float, kOculusVisemeCount>, kOculusVisemeCount> gram_{};  // T T^T + r I
};

}  // namespace mien::face
