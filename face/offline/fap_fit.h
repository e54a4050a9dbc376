// FAP values from a posed face's feature-point motion, by the MPEG-4 definition (ISO/IEC 14496-2
// §C.2, docs/mpeg4.md §3): a low-level FAP k moves its FDP by v * FAPU(k) along its axis times its
// sign (fap_table.h), so v = sign * (posed - neutral)[axis] of that FDP / FAPU(k), FAPU measured on
// the neutral (modelFapu). Measuring realism (face_realism_bench): pose the neutral with these
// values and compare with the posed face.
//
// Only translations are fitted: rotations (eyeballs 23-26, head 48-50), pupil dilation (29, 30) and
// tongue roll (47) are left at 0, as are FAPs whose FDP the model lacks. Unidirectional FAPs (3, 14,
// 41, 42) are clamped to >= 0. Each FAP reads its own FDP only: FAP 5 (2.3 up) is the whole motion of
// 2.3, jaw included, although the deformer's jaw (FAP 3) carries the lower lip too (deformer.h).
#pragma once

#include <utility>
#include <vector>

#include "face/deformer.h"
#include "face/face_model.h"

namespace mien::face::offline {

// `posed`: `neutral` in another pose (same sub-meshes and vertex counts, e.g. readObjPose), its
// feature points those of `neutral`. Throws InputError when the vertex counts differ or the
// neutral's FAPU cannot be measured (computeFapu).
FapValues fitFaps(const FaceModel& neutral, const FaceModel& posed);

// The FDP motion a frame requests by the same definition, the other way: per FDP that a non-zero
// translation FAP moves, the sum over its FAPs of v * FAPU * sign along each one's axis, model units,
// in the head's own frame. FDPs the model lacks are left out. Sorted by id.
std::vector<std::pair<FdpId, glm::vec3>> requestedFdpMotion(const FaceModel& model, const FapValues& values);

// How much of the requested FDP motion a posed deformer delivers ("motion kept"), measured from
// outside the deformer: per requested FDP f with request r (requestedFdpMotion) and
// delivered motion d (deformer.featurePoint(f) minus its rest position, the head's turn taken out:
// R^T about the neck pivot), kept_f = clamp(dot(d, r / |r|), 0, |r|). share = sum kept_f / sum |r|
// (1 when nothing is requested); worst_fdp the smallest kept_f / |r| and its FDP. Motion that other
// regions add (the jaw carries the lower lip, deformer.h) counts toward an FDP's request but never
// past it, so share = 1 when every request is met, guard or not, and < 1 where the fold guard (or
// opposing regions) held a point back. `deformer` must have been built from `model`, after apply().
struct MotionKept {
  float share = 1;
  float worst_fdp_share = 1;
  FdpId worst_fdp;
  std::size_t fdps = 0;  // FDPs with a request
};
MotionKept motionKept(const FaceModel& model, const FapValues& values, const FaceDeformer& deformer);

}  // namespace mien::face::offline
