// FAP values from a posed face's feature-point motion, by the MPEG-4 definition (ISO/IEC 14496-2
// §C.2, mpeg4-fba.md §3): a low-level FAP k moves its FDP by v * FAPU(k) along its axis times its
// sign (fap_table.h), so v = sign * (posed - neutral)[axis] of that FDP / FAPU(k), FAPU measured on
// the neutral (modelFapu). Measuring realism (face_realism_bench): pose the neutral with these
// values and compare with the posed face.
//
// Only translations are fitted: rotations (eyeballs 23-26, head 48-50), pupil dilation (29, 30) and
// tongue roll (47) are left at 0, as are FAPs whose FDP the model lacks. Unidirectional FAPs (3, 14,
// 41, 42) are clamped to >= 0. Each FAP reads its own FDP only: FAP 5 (2.3 up) is the whole motion of
// 2.3, jaw included, although the deformer's jaw (FAP 3) carries the lower lip too (deformer.h).
#pragma once

#include "face/face_model.h"

namespace mien::face::offline {

// `posed`: `neutral` in another pose (same sub-meshes and vertex counts, e.g. readObjPose), its
// feature points those of `neutral`. Throws InputError when the vertex counts differ or the
// neutral's FAPU cannot be measured (computeFapu).
FapValues fitFaps(const FaceModel& neutral, const FaceModel& posed);

}  // namespace mien::face::offline
