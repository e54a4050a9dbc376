// FAP values from a posed face's feature-point motion, by the MPEG-4 definition (ISO/IEC 14496-2
// §C.2, docs/mpeg4.md §3): a low-level FAP k moves its FDP by v * FAPU(k) along its axis times its
// sign (fap_table.h), so v = sign * m[axis] / FAPU(k), m the FDP's motion (posed - neutral), FAPU
// measured on the neutral (modelFapu). Measuring realism (face_realism_bench): pose the neutral with
// these values and compare with the posed face.
//
// The jaw composes as the deformer composes it (face/deformer.h): its FAPs (3 open, 14 thrust, 15
// shift) are read from 2.1, and they carry the lower lip and 2.10 (jawCarries,
// face/offline/influence_builder.h), whose FAPs move them relative to the jaw. So the FAPs of a carried
// FDP f read m_f minus the jaw's motion (the displacement of 2.1 that the fitted jaw FAPs give):
// FAP 5 of a shape whose lower lip drops with the chin is 0, not the chin's drop a second time (which
// the deformer would add to the jaw's).
//
// The tongue too: the deformer moves the tongue mesh's FDPs (6.1-6.4) by their own FAPs and then turns
// the whole tongue with the jaw (about the jaw pivot, jawPivot in influence_builder.h, by the angle
// whose arc at 2.1 is 2.1's drop, then FAPs 15 and 14 shift it; face/deformer.h). So their FAPs read
// their posed positions with that turn and shift undone: a tongue that rides the opening jaw and no
// more has tongue FAPs 0 (the ICT jawOpen scan's raise_tongue_tip is -593 MNS so, -1404 from the raw
// motion, which the jaw then lowered a second time).
//
// Only translations are fitted: rotations (eyeballs 23-26, head 48-50), pupil dilation (29, 30) and
// tongue roll (47) are left at 0, as are FAPs whose FDP the model lacks. Unidirectional FAPs (3, 14,
// 41, 42) are clamped to >= 0.
#pragma once

#include <span>

#include <glm/vec3.hpp>

#include "face/face_model.h"
#include "face/fap_table.h"

namespace mien::face::offline {

// One feature point's motion (posed - neutral), in model units.
struct FdpMotion {
  FdpId fdp;
  glm::vec3 moved{0.0f};
};

// The conversion above from FDP motions alone: fitFaps's, and the marker import's
// (marker_capture.h), so both read the jaw and what it carries the same way. FDPs not listed do not
// move; FAPs of a unit that `fapu` lacks stay 0.
FapValues fapsFromFdpMotion(const Fapu& fapu, std::span<const FdpMotion> motion);

// `posed`: `neutral` in another pose (same sub-meshes and vertex counts, e.g. readObjPose), its
// feature points those of `neutral`. Throws InputError when the vertex counts differ or the
// neutral's FAPU cannot be measured (computeFapu).
FapValues fitFaps(const FaceModel& neutral, const FaceModel& posed);

}  // namespace mien::face::offline
