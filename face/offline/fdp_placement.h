// Placing the MPEG-4 feature points (FDPs) of a face from 68 landmark vertices plus its geometry:
// a face set up in minutes rather than by clicking 84 points (Garchery et al. 2005 §1: "a minimum of
// time to set up a model").
//
// Landmarks: the 68 points of the Multi-PIE annotation (Gross et al. 2010), as dlib, OpenFace and the
// ICT FaceKit number them, 0-based: 0-16 the jaw line from the face's right to its left (8 the chin),
// 17-21 the right brow and 22-26 the left brow (outer to inner, inner to outer), 27-30 the nose bridge
// down to the tip, 31-35 the base of the nose (33 the middle), 36-41 the right eye and 42-47 the left
// (from the outer corner, upper lid first, resp. from the inner corner), 48-59 the outer lip contour
// from the right corner (51 the upper middle, 54 the left corner, 57 the lower middle) and 60-67 the
// inner contour (62 upper middle, 64 left corner, 66 lower middle). Left and right are the face's own
// (+x is its left, MPEG-4 axes: face_model.h); the landmarks must say the same (45 at larger x than 36).
//
// Each FDP is one vertex; ids and descriptions are ISO/IEC 14496-2 Annex C (feature_points.h). The
// "face mesh" is the sub-mesh holding most landmarks; "midline" means |x - m| <= 0.05 MW0 with m the
// mean x of landmarks 8, 27-30, 33, 51 and 57 and MW0 = |x54 - x48|; surface(x, y) is the
// forward-facing (normal z > 0) face-mesh vertex with the largest z within 1.5 mean edge lengths of
// (x, y) in the image plane, the skin a frontal camera sees there. The rules:
//
// From landmarks (the landmark vertex itself):
//   2.2 <- 62, 2.3 <- 66, 2.4 <- 64, 2.5 <- 60; 2.11 <- 9, 2.12 <- 7 (chin corners); 2.13 <- 13,
//   2.14 <- 3 (jaw angles); 3.7 <- 45, 3.8 <- 39, 3.11 <- 42, 3.12 <- 36; 4.1 <- 22, 4.2 <- 21,
//   4.5 <- 26, 4.6 <- 17, 4.3 <- the highest of 23-25, 4.4 <- the highest of 18-20; 8.1 <- 51,
//   8.2 <- 57, 8.3 <- 54, 8.4 <- 48, 8.9 <- 50, 8.10 <- 52 (the Cupid's bow); 9.4 <- 31, 9.5 <- 35,
//   9.15 <- 33.
// From landmark contours (the face-mesh vertex nearest the contour polyline at the x the standard
// gives, e.g. 8.5 at x = (8.3.x + 8.1.x) / 2 on 51-52-53-54):
//   2.6 on 62-63-64, 2.7 on 62-61-60, 2.8 on 66-65-64, 2.9 on 66-67-60 (x midway to the corner);
//   8.5 on 51-54, 8.6 on 51-48, 8.7 on 57-54, 8.8 on 57-48 (x midway between corner and middle);
//   3.1 on 42-45 upper, 3.3 on 42-45 lower, 3.2 on 39-36 upper, 3.4 on 39-36 lower (x midway between
//   the eye corners).
// From geometry:
//   2.1   the lowest midline face-mesh vertex of the chin's front (normal n with n.z >= -n.y: facing
//         forward more than down, which leaves out the underside and the neck) within 0.5 MW0 of
//         landmark 8.
//   2.10  the midline face-mesh vertex with the largest z between 8.2.y and 2.1.y (chin boss).
//   3.5/6 the pupil: of the eye's iris (a mesh named iris or pupil on that side), else of its eye
//         meshes, the vertex in front of the eyeball centre nearest the +z axis through it (the
//         gaze at rest); the centre is the centroid of the side's sclera/eyeball meshes, else of
//         all its eye meshes. No eye mesh on a side: 3.5 (3.6) missing.
//   3.13/14, 3.9/10  the outer eyelids: surface(3.1.x, 3.1.y + h) and surface(3.3.x, 3.3.y - h),
//         h = (4.3.y - 3.1.y) / 3 (a third of the way to the brow; right side alike).
//   5.1/2 surface((8.3.x + x12) / 2, 8.3.y), surface((8.4.x + x4) / 2, 8.4.y) (cheek centres).
//   5.3/4 surface((3.5.x + 3.7.x) / 2, (9.15.y + 9.12.y) / 2), right alike (3.1.x without a pupil).
//   6.1   the tongue tip: the most forward (largest z) midline vertex of the tongue mesh (role or name
//         "tongue"); with lower teeth, only behind the central lower incisors (z below their smallest
//         z) and above their lowest point, which keeps gums that share the mesh out.
//   6.2   the highest midline tongue vertex between 0.25 and 0.5 MW0 behind 6.1 (below 9.10 when there
//         are upper teeth); 6.3/6.4 the tongue vertices of largest / smallest x within 0.15 MW0 below
//         6.2 in that band. No tongue mesh: group 6 missing.
//   7.1   the skin vertex nearest the centre of the neck at the height of 2.1 (midline, z midway between
//         the front and back of the skin at that height): the pivot of head rotation.
//   9.1/2 the alae: the face-mesh vertex of largest (smallest) x between 33.y and 30.y, in front of
//         landmark 35 (31) and within 1.6 |x35 - m| of the midline.
//   9.3   the largest-z face-mesh vertex within |30 - 27| of landmark 30 (pronasale).
//   9.6/7 surface(m -+ d, y28), d = |3.11.x - 3.8.x| / 4; 9.12 surface(m, (9.6.y + 9.3.y) / 2);
//         9.13/14 surface(m +- d, the same y).
//   9.8-9.11  the teeth: the rows are the upper_teeth and lower_teeth meshes, or, for one teeth mesh
//         holding both (ICT), its connected parts split in two by their centroid heights (two-means);
//         of each row's vertices within 0.1 MW0 of the midline (the central incisors) 9.8 is the
//         highest upper, 9.10 the lowest upper, 9.11 the highest lower, 9.9 the lowest lower. A row
//         absent: its two FDPs missing.
//   10.x  the ears: skin vertices beyond 1.15 |x16 - m| of the midline (left; right with x0), between
//         2.1.y and 4.3.y + (4.3.y - 3.1.y): 10.1 the highest, 10.5 the lowest, 10.3 the rearmost
//         within 0.1 MW0 of their mid-height, 10.9 / 10.7 the innermost (smallest |x - m|) of the
//         upper / lower third. None there: that ear's FDPs missing.
//   11.1  the hairline middle: the highest midline boundary vertex of the face mesh above the brows
//         (a scan's face part ends at the hairline); 11.2/11.3 the highest boundary vertex above the
//         brows nearest x of 4.6 / 4.5. A face mesh closed above the brows: 11.1-11.3 missing.
//   11.4  the highest midline skin vertex; 11.6 the rearmost midline skin vertex within 0.1 MW0 of
//         3.5.y (3.1.y without a pupil). 11.5 (top of the hair) only with a mesh named hair: its
//         highest midline vertex; else missing.
//
// Sub-mesh roles the placement decides, for the sidecar: the side's iris and sclera meshes are
// left_eye / right_eye; other meshes named eye that are not eyeballs (eye blend, occlusion, lacrimal)
// are other; the tongue mesh is tongue; teeth meshes take their row (one mesh holding both rows
// is upper_teeth, with a warning: a sidecar cannot split a mesh).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "face/face_model.h"

namespace mien::face::offline {

inline constexpr int kLandmarkCount = 68;

// The 68 landmark vertex indices: into the model's source vertex list for a model read from OBJ
// (SubMesh::source_vertices), else into its sub-meshes' vertices counted in load order.
using Landmarks = std::array<std::uint32_t, kLandmarkCount>;

// Reads a landmark file: a JSON list of 68 whole numbers, or an object holding that list under
// "idx_to_landmark_verts" (the ICT FaceKit's vertex_indices.json). Throws InputError naming the file.
Landmarks readLandmarks(const std::filesystem::path& file);

struct FdpPlacement {
  std::vector<FeaturePoint> placed;                       // sorted by id
  std::vector<std::pair<FdpId, std::string>> rules;       // per placed FDP, the rule that placed it
  std::vector<std::pair<FdpId, std::string>> missing;     // per FDP not placed, why
  std::vector<std::pair<std::uint32_t, PartRole>> roles;  // sub-mesh index, role decided
  std::vector<std::string> warnings;
};

// Places every FDP the rules above can on `model` (its own feature points are ignored). Throws
// InputError when a landmark index is out of range or the landmarks are mirrored.
FdpPlacement placeFdps(const FaceModel& model, const Landmarks& landmarks);

// Writes `placement` as an FDP sidecar (face_loader.h): meshes by name, the roles decided, and the
// model's eye pivots (SubMesh::pivot) when it has any. Throws
// RuntimeError when the file cannot be written.
void writeFdpSidecar(const FaceModel& model, const FdpPlacement& placement,
                     const std::filesystem::path& file);

}  // namespace mien::face::offline
