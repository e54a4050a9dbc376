// The default head: made offline from the ICT FaceKit's neutral mesh (USC ICT Vision and Graphics
// Lab, MIT licence; config/faces/ICT-FaceKit-LICENSE) and shipped as config/faces/ict_head.obj with
// its FDP sidecar ict_head.fdp.json. `default` names it wherever a model is asked for
// (face_loader.h); `mien face make-default --ict DIR -o FILE.obj` regenerates it, byte for byte.
//
// From the kit (DIR holds generic_neutral_mesh.obj and vertex_indices.json; units centimetres, +y up,
// +z out of the face, +x the face's own left, vertex ranges in the kit's README topology table):
// - units become millimetres (x10), rounded to 0.001 mm as the file stores them, so the FDPs and
//   colours are made on exactly the positions a loader reads back;
// - skin: the face (M_Face, vertices 0-9408) and the head, neck, mouth socket and eye sockets
//   (M_BackHead, 9409-14061) as one sub-mesh, so influence regions run from the lips into the mouth
//   socket and from the jaw down the neck (regions never cross sub-meshes);
// - eye_left, eye_right: the scleras (M_ScleraLeft/Right), the side taken from their centres, each
//   with its pivot (SubMesh::pivot, in the sidecar): the centre of the sphere fitted to its rear
//   half (the bounding box's centre lies 1.3 mm in front of it, pulled by the cornea). The
//   sclera is the whole outer eyeball including the cornea, which covers the kit's iris meshes; drawn
//   opaque it would hide them, so the irises are left out and the sclera's cornea is painted instead;
// - upper_teeth, lower_teeth: M_Teeth split by the README's index ranges (17039-19246 the 16 upper
//   teeth, 19247-21450 the 16 lower);
// - upper_gum (role upper_teeth), lower_gum (lower_teeth) and tongue: M_GumsTongue split per vertex:
//   within 3 mm of a tooth it is that tooth row's gum, else tongue; a triangle goes to
//   the part most of its corners belong to (the tongue on a tie);
// - eyelashes (role other): M_EyeLashes, strips lying on the lids, which ride on the skin
//   (skin_attachment.h);
// - left out: the lacrimal fluid, eye blend and eye occlusion meshes (M_LacrimalFluid, M_EyeBlend,
//   M_EyeOcclusion), thin transparent films made for a blending shader that cannot be drawn opaque.
// Sub-mesh vertices are numbered in order of first use by the triangles, as the OBJ loader numbers
// them, so the sidecar's indices hold when the file is read back.
//
// Feature points: placeFdps (fdp_placement.h) from the kit's 68 landmarks, run with the face and the
// back of the head as two meshes (its hairline rule needs the face part's boundary, 11.1-11.3), then
// moved onto the one skin mesh.
//
// Vertex colours (linear RGB; SubMesh::colors), a generated albedo (the light kit ships none) times
// baked ambient occlusion:
// - skin kSkin; the lips inside the outer lip contour 8.4-8.6-8.9-8.1-8.10-8.5-8.3-8.7-8.2-8.8 seen
//   from the front (within 0.1 ES0 behind the mouth corners), faded over 0.03 MW0 at the border;
//   the brows in a band below the brow line 4.6-4.4-4.2 (4.1-4.3-4.5), 0.16 ES0 deep at the inner
//   end and 0.07 ES0 at the outer; a lash line within 0.012 ES0 of the upper lid line 3.12-3.2-3.8
//   (3.7-3.1-3.11); a blush about the cheek points 5.1/5.2; the mouth socket kMouthSocket and the eye
//   sockets kEyeSocket (by the kit's vertex ranges);
// - eyes: about the gaze axis (the pivot to the eyeball's foremost vertex) the pupil within 0.33 of
//   the iris radius, the iris (darker at its rim) out to the limbus, taken where the cornea's bulge
//   over the sclera's radius (the median distance of the rear half) has fallen to half its height,
//   then the sclera;
// - gums, tongue and teeth one colour each;
// - hair, cropped: above a line through the hairline FDPs 11.1-11.3, the tops of the ears and below
//   the lobes at the nape, the ears kept clear;
// - lashes dark at the root, fading toward the skin's colour at the tip (cards made for an alpha
//   texture, drawn opaque), the lower lashes fainter;
// - ambient occlusion (ambient_occlusion.h): 64 rays reaching 0.5 ES0, against every triangle of the
//   head; for the teeth, gums and tongue against all but the face part, whose closed lips would
//   otherwise leave the front teeth dark in every open-mouthed frame; the eye sockets (filling the
//   corners where the left-out blend meshes lay) at half strength.
#pragma once

#include <filesystem>

#include "face/face_model.h"
#include "face/offline/fdp_placement.h"

namespace mien::face::offline {

// The shipped default head: shippedConfigDir() / "faces" / "ict_head.obj".
std::filesystem::path defaultHeadFile();

struct IctHead {
  FaceModel model;         // roles, FDPs, colours set; normals computed
  FdpPlacement placement;  // on `model`: the FDPs with their rules, every sub-mesh's role
};

// Builds the head from the kit in `kit_dir`. Throws InputError when a file is missing or its
// topology is not the ICT Face Model Light's (the message names the file and what was expected).
// Deterministic: the same bytes on every run.
IctHead makeIctHead(const std::filesystem::path& kit_dir);

// Writes `head` as OBJ (`o` per sub-mesh, `v x y z r g b` lines with 3 decimals, triangles) to `obj`
// and its sidecar beside it (<stem>.fdp.json). Throws RuntimeError when a file cannot be written.
void writeHeadAsset(const IctHead& head, const std::filesystem::path& obj);

}  // namespace mien::face::offline
