// The spring correction between feature points (face/spring_network.h), fitted from example poses, and
// its YAML file: `mien face fit-springs MODEL --poses DIR -o SPRINGS.yaml` writes it, `mien face pose
// --springs SPRINGS.yaml` applies it.
//
// What is fitted (Garchery, Egges and Magnenat-Thalmann 2005 §3.3, the paper's "ultimate goal": the
// spring parameters from data). For each example pose P of the neutral N, the FAPs of P by the MPEG-4
// definition (fitFaps, face/offline/fap_fit.h) give u, the FAP-driven FDP displacements (FAP value *
// FAPU * sign, each FDP along its FAP axes, the jaw's carried FDPs relative to the jaw), and the rig
// (`table`, fold guard off) posed with them leaves a residual r = P - posed over the skin. The springs'
// steady state d = u + G u moves each slot's region (DeformPlan: one per (FDP, axis), the axes an FDP
// lacks taking its largest region), so the skin is linear in the gains: the fit minimises
//   sum over poses and skin vertices |r(v) - sum_(t, s) g_ts u_s W_t(v) e_axis(t)|^2 + lambda |g|^2,
// W_t the regions' weights, by the normal equations: N = Gram(W_t, W_t') * sum_P u_s u_s', with
// lambda = ridge * the mean of N's diagonal (ridge regression: an input the poses never move gets gain
// 0, and few poses do not overfit). Which FDPs connect: each moved FDP j (a skin FDP a translation FAP
// moves) takes inputs from itself and its `neighbours` nearest moved FDPs (rest positions: a choice
// independent of the face's size and mesh); its three axes are the targets. Gains are stated in the
// face's frame (faceFrame) as a direction and a gain |g|, those below DeformPlan::kMinSpringGain left
// out. A gain is a ratio of displacements, so FAPU cancel: the file carries to a face of another size
// or topology with the same FDPs, whose own regions then carry the corrected FDP motion.
//
// File (strict: config/schema.h; unknown keys, ids, axes and directions are rejected with their place):
//   # mien springs ...
//   strength: 1           # multiplies every gain (0 = off, overrides welcome)
//   springs:
//     - {from: "4.1", axis: y, to: "4.1", direction: [0, 0.1, 0.99], gain: 0.31}
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "config/schema.h"
#include "face/face_model.h"
#include "face/influence_table.h"
#include "face/spring_network.h"

namespace mien::face::offline {

struct SpringRecord {
  static constexpr std::array<std::string_view, 3> kAxes = {"x", "y", "z"};
  std::string from, axis = "y", to;
  std::vector<double> direction;  // face frame, normalised on reading
  double gain = 0;
  config::Place place;  // where it was read (messages)

  void describe(config::Schema& s) {
    if (s.loading()) place = s.place();
    s.field("from", from, "The FDP whose FAP-driven displacement pulls, e.g. \"2.1\".", {.required = true});
    s.field("axis", axis, "The axis of that displacement (the FAPs' axes): x, y or z.", {.choices = kAxes});
    s.field("to", to, "The FDP it moves (may be `from`: its axes the FAPs lack).", {.required = true});
    s.field("direction", direction,
            "Direction of the motion of `to`, 3 numbers in the face's frame (x from the right pupil to the "
            "left, y up, z out of the face).",
            {.required = true});
    s.field("gain", gain, "Displacement of `to` per unit displacement of `from` (dimensionless).",
            {.min = 0.0, .max = 100.0, .required = true});
  }
};

struct SpringsFile {
  double strength = 1.0;
  std::vector<SpringRecord> springs;

  void describe(config::Schema& s) {
    s.field("strength", strength, "Multiplies every gain: 1 = as fitted, 0 = springs off.",
            {.min = 0.0, .max = 10.0});
    s.field("springs", springs,
            "The springs: the steady state of the network, d = u + G u (face/spring_network.h).");
  }
};

// Reads a springs file. Throws InputError with file:line:column and the key (a malformed FDP id, a
// direction that is not 3 finite numbers of non-zero length, the config layer's checks).
SpringNetwork loadSprings(const std::filesystem::path& file);
// The file text of `network` (strength 1); `header` opens it as a comment.
std::string springsText(const SpringNetwork& network, std::string_view header);

struct SpringFitOptions {
  int neighbours = 4;  // other FDPs each moved FDP connects to
  double ridge = 1.0;  // regularisation, relative to the normal matrix's mean diagonal
};

struct SpringFit {
  SpringNetwork network;
  std::size_t poses = 0;
  std::size_t moved_fdps = 0;  // FDPs the fit corrects
  std::size_t unknowns = 0;    // gain components solved for
  // Sum over the poses and skin vertices of |P - posed|^2 (model units squared), in-sample: the rig with
  // the FAPs alone, and with the fitted springs as the linear model predicts it (fold guard off).
  double skin_residual_faps = 0, skin_residual_springs = 0;
};

// Fits the springs of `neutral` (rigged by `table`) from `poses` (each `neutral` in another pose, same
// sub-meshes and vertex counts: readObjPose). Throws InputError when there are no poses, a pose's vertex
// counts differ or a coordinate is not finite (naming the pose by its model name), the options are out
// of range (neighbours 0..83, ridge > 0), the table is not `neutral`'s (checkTableMatches) or faceFrame
// fails.
SpringFit fitSprings(const FaceModel& neutral, const InfluenceTable& table, std::span<const FaceModel> poses,
                     const SpringFitOptions& options = {});

}  // namespace mien::face::offline
