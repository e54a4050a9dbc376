// The ARKit -> FAP map measured on the ICT FaceKit (USC ICT, MIT; ../shared/data/ict-facekit), and
// the file that ships it (config/faces/arkit_faps.yaml; the runtime half is face/arkit.h).
//
// Each of ARKit's 52 blendshapes (kArkitBlendshapeNames) is matched to the ICT expression scans of
// the same name in ICT's spelling: "mouthSmileLeft" <- mouthSmile_L, "jawOpen" <- jawOpen; jawLeft,
// jawRight, mouthLeft and mouthRight (motions toward a side, not one side's shape) keep their names. ARKit's
// two symmetric shapes have two half scans in ICT, summed as deltas (a face at both at weight 1):
// browInnerUp <- browInnerUp_L + browInnerUp_R, cheekPuff <- cheekPuff_L + cheekPuff_R. ICT has no
// scan of tongueOut: its row is all zeros (it never takes weight in the solve). ICT's shapes outside
// the 52 are skipped: PupilDilate_L/R and cheekRaiser_L/R.
//
// A row is fitFaps (fap_fit.h: FAPs 3-68 by the MPEG-4 definition, in FAPU of the ICT neutral) of
// the neutral with the shape's delta added, the neutral rigged as `mien face place-fdp` rigs it
// (placeFdps on vertex_indices.json's 68 landmarks, its sub-mesh roles applied). Translations only,
// as fitFaps: rotations are 0 in every row. ICT's eyeLook* scans move the lids but not the eyeballs:
// not one of the sclera and iris meshes' 3140 vertices moves in any of the eight (ArkitFit::
// eyeball_motion, 0 cm; upstream turns the eyes apart from the blendshapes). With no rotation to
// fit, the eyeball FAPs 23-26 are left out of those rows rather than guessed: ARKit documents the
// eyeLook* shapes as eyelid motion consistent with a gaze, with no angle at weight 1. So the
// eyeball FAPs never reach a weight.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "face/arkit.h"
#include "face/face_model.h"

namespace mien::face::offline {

// The ICT scans an ARKit name is made of (rule above); empty for tongueOut. Precondition: `arkit`
// is one of kArkitBlendshapeNames.
std::vector<std::string> ictScansOf(std::string_view arkit);

struct ArkitFit {
  ArkitFapRows rows{};
  std::array<std::vector<std::string>, kArkitBlendshapeCount> scans;  // per blendshape, ictScansOf
  std::vector<std::string> skipped;  // the ICT scans in expressions/ that no blendshape uses, sorted
  Fapu fapu;                         // of the ICT neutral
  // The largest displacement (cm) of a vertex of the eyeball meshes (roles left_eye and right_eye:
  // ICT's sclera and iris) in the eyeLook* scans, against the neutral.
  float eyeball_motion = 0;
  std::size_t eyeball_vertices = 0;  // the vertices of those meshes, each compared in every eyeLook* scan
};

// Fits the 52 rows from an ICT FaceKit folder (generic_neutral_mesh.obj, vertex_indices.json,
// expressions/NAME.obj). Throws InputError naming the file when one is missing or malformed.
ArkitFit fitArkitFaps(const std::filesystem::path& ict_dir);

// The shipped file's text: a commented YAML record, one entry per blendshape
// in canonical order with its scans and its non-zero FAPs by name, values rounded to 0.01 FAPU.
std::string arkitFapMapText(const ArkitFit& fit);

// Reads such a file strictly: 52 entries in canonical order, each named as kArkitBlendshapeNames
// says, FAPs by low-level name (3-68), values finite; unknown keys rejected. Throws InputError
// with `file:line:column` and the field's path.
ArkitFapRows loadArkitFapRows(const std::filesystem::path& file);
ArkitFapRows arkitFapRowsFromText(std::string_view text, std::string_view source);

// The shipped map: config/faces/arkit_faps.yaml under config::shippedConfigDir().
std::filesystem::path shippedArkitFapFile();

}  // namespace mien::face::offline
