// Loading a face: any supported file (or the built-in head) into a FaceModel in the neutral pose,
// with its feature points (FDPs) placed on vertices and its sub-meshes given roles.
//
// loadFaceModel(spec):
//   "default"        the default head, a scanned head shipped as config/faces/ict_head.obj with its
//                    sidecar (face/offline/ict_head.h), named "default"
//   "procedural"     the procedural head built by code (face/offline/procedural_head.h)
//   *.gltf, *.glb    glTF 2.0 through tinygltf: every triangle primitive of every mesh node becomes a
//                    sub-mesh (named after the node, or the mesh, then "_<primitive>" if it has several),
//                    node transforms applied, vertex colours (COLOR_0) kept. FDPs from a sidecar (below);
//                    without one, a head with ARKit or Oculus morph targets is a morph-target face
//                    (morph_loader.h). Rejected: JSON nested deeper
//                    than kMaxGltfJsonNesting, GLB versions other than 2, a default scene that does not
//                    exist, accessors or buffer views past the end of their view or buffer, a node
//                    reached twice, and non-finite node transforms or positions.
//   *.obj            Wavefront OBJ: each `o` (or `g`) starts a sub-mesh; in a file with neither, each
//                    material (`usemtl`, the sub-mesh named after it) does, as in the ICT FaceKit head.
//                    Vertices are renumbered per sub-mesh in order of first use (SubMesh::source_vertices
//                    keeps the file's numbers); quads and n-gons are triangulated as fans from their first
//                    corner; v/vt/vn indices (also negative) accepted, only positions kept, and vertex
//                    colours `v x y z r g b` (linear RGB, each 0 to 1) when every vertex of a sub-mesh
//                    has one (SubMesh::colors). FDPs from a sidecar.
//   *.fdp            an Xface face package: the XML FDP file (version 0.2) plus the VRML 2.0 mesh its
//                    <source><entity alias="Rest"><mesh file=...> names (one sub-mesh per IndexedFaceSet,
//                    named after its DEF). See xface.h for the conventions.
//   *.wrl            a VRML mesh with an Xface .fdp of the same stem next to it.
//   *.wfm            Candide-3, with its FDP table (CSV "fdp,candide_vertices,note"): the sidecar option,
//                    else mpeg4_fdp_to_candide3_vertex.csv next to the model. One skin mesh, no eyes.
//
// The FDP sidecar (JSON) of a glTF or OBJ model; by default <model stem>.fdp.json next to the model
// (head.obj -> head.fdp.json), or the path given in FaceLoadOptions::fdp_sidecar:
//
//   {
//     "feature_points": {
//       "2.1": {"mesh": "head", "vertex": 1043},   // mesh by name ...
//       "3.5": {"mesh": 1, "vertex": 0},           // ... or by index (load order, see `mien face info`)
//       "9.3": 5120                                // a plain vertex index: only for one-mesh models
//     },
//     "roles": {"eye.L": "left_eye", "Teeth_low": "lower_teeth"},  // optional, by sub-mesh name
//     "pivots": {"eye.L": [31.0, 36.0, 78.6]},                      // optional: SubMesh::pivot, model units
//     "springs": "head.springs.yaml"  // optional: the face's spring correction (FaceModel::springs_file),
//   }                                 // relative to the sidecar's folder; default: none
//
// Every key is checked: an id that is not one of the 84 MPEG-4 FDPs, a mesh that does not exist, a
// vertex index out of range, a springs file that does not exist or an unknown key is an InputError
// naming the sidecar and the field (the springs file is read when a command applies it).
//
// Roles not given are guessed from sub-mesh names (case-insensitive): "tongue"; "teeth"/"tooth" with
// "up"/"top" or "low"/"bot"; "eye"/"pupil"/"iris"/"sclera" with "left"/"right" (or a trailing l/r)
// and else the side of the mesh's centre (+x is the face's left); "hair", "brow", "blow", "lash",
// "lid", "throat", "cavity", "beard" -> other; anything else is skin.
//
// Errors: InputError (bad file: the message names the file and the line or field) or RuntimeError
// (unreadable file), in the wording of config/error.h. Warnings, one line each, go to `warnings`
// (when given): degenerate or non-manifold geometry (which is kept, or for triangles that repeat a
// vertex, dropped), FDPs that Xface places on several meshes, FDPs guessed (Song's 9.15), missing
// rigid parts (one warning for all: their FAPs do nothing).
//
// Every model returned has normals, FDPs sorted and valid, and MPEG-4 axes (see face_model.h).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "face/face_model.h"

namespace mien::face::offline {

// The deepest nesting of JSON arrays and objects a glTF file may have (checked before tinygltf,
// which converts `extras` and `extensions` recursively, parses it).
inline constexpr int kMaxGltfJsonNesting = 64;

struct FaceLoadOptions {
  std::filesystem::path fdp_sidecar;  // glTF/OBJ sidecar (empty: <stem>.fdp.json beside the model); .wfm FDP table
};

FaceModel loadFaceModel(const std::string& spec, std::vector<std::string>* warnings = nullptr);
FaceModel loadFaceModel(const std::string& spec, const FaceLoadOptions& options, std::vector<std::string>* warnings);

// The format readers behind loadFaceModel, for callers that know the format. They return the
// geometry with feature points, before the common finishing steps (roles, checks, normals).
FaceModel readObj(const std::filesystem::path& file);
FaceModel readGltf(const std::filesystem::path& file);
FaceModel readXfacePackage(const std::filesystem::path& fdp_file, std::vector<std::string>& warnings);
FaceModel readCandide(const std::filesystem::path& wfm, const std::filesystem::path& fdp_table,
                      std::vector<std::string>& warnings);

// Another pose of an OBJ model: `pose_file` is an OBJ whose `v` lines list the model's source
// vertices in the same order (faces, if any, are ignored), as the ICT FaceKit's expression and
// identity shapes do. Returns `model` with those positions (and normals recomputed); feature points,
// roles and triangles are kept. Throws InputError when `model` was not read from an OBJ or the
// vertex counts differ (the message gives both).
FaceModel readObjPose(const FaceModel& model, const std::filesystem::path& pose_file);

// Applies an FDP sidecar (format above) to `model`. Throws InputError naming `sidecar` and the field.
void applyFdpSidecar(FaceModel& model, const std::filesystem::path& sidecar);

// The role a sub-mesh name suggests, or nullopt for "no idea" (the loader then decides).
std::optional<PartRole> guessRole(std::string_view mesh_name);

// Writes the model as OBJ: one `o` per sub-mesh, vertices in their original order, 1-based indices
// counted over the whole file. Throws RuntimeError when the file cannot be written.
void writeObj(const FaceModel& model, const std::filesystem::path& file);

}  // namespace mien::face::offline
