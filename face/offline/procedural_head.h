// mien's procedural head: a human head built by deterministic code (no data file), so that it is
// reproducible from the repository. `procedural` names it wherever a model is asked for; tests that
// rely on its synthetic properties (slit lips, eyelids tangent to the iris) use it.
//
// Geometry (model units are millimetres; MPEG-4 frame: +y up, +z out of the face, +x the face's own left):
// - skin: one sheet over a (azimuth, height) grid. Its shape is an implicit surface (smooth unions of
//   ellipsoids and capsules: cranium, mid-face, jaw, chin, neck, nose, brow ridge, cheekbones, cheeks,
//   lips, eye sockets; ears with a helix, antihelix, concha, tragus and lobe) found by marching rays
//   from the vertical axis (from a centre point for the cranium). Columns crowd the face and the ears.
//   The mouth and the two eyes are slits in the grid: the vertices along the slit are doubled, one
//   copy for the rows above and one for the rows below. The lips therefore touch in the neutral pose
//   (2.2 and 2.3 are two vertices at one place) and part when the lower lip moves; the eyelid copies
//   are spread apart to an almond opening whose height at the pupil is the iris diameter (eyelids
//   tangent to the iris, docs/mpeg4.md §1). Near the eye the skin lies on a sphere 1 mm outside the
//   eyeball, so the lids wrap it. At the mouth corners the rows next to the lip line stand 2.7 mm
//   off it (1.6 mm elsewhere), so that a raised corner does not fold its first ring of triangles.
//   The neck ends in an open boundary.
// - left_eye, right_eye: UV spheres whose pole looks along +z; `pivot` is the centre. Vertex colors
//   paint the pupil (diameter one third of the iris), the iris and the sclera: rings of vertices lie
//   exactly on the pupil and iris borders, so a renderer that interpolates `colors` draws clean edges.
// - upper_teeth, lower_teeth: 14 rounded teeth each along an elliptic arch, meeting at the occlusal
//   plane (the mouth is closed, upper teeth touching lower teeth).
// - tongue: a flattened ellipsoid on the floor of the mouth, its tip behind the lower incisors.
// - mouth_cavity (role other): a dark pouch behind the lips whose triangles face inward, toward a
//   viewer looking into the open mouth, so the inside of the head never shows. 7.1 (top of the spine,
//   the head's rotation centre) is its rearmost vertex.
// - eye_sockets (role other): a pink ellipsoid behind each eyeball that fills the eye corners.
// Skin `colors` paint the lips, the eyebrows, the lash lines along the lid margins and the hair.
//
// All 84 feature points are placed on vertices (11.5, the top of the hair, shares 11.4's vertex: the
// hair is painted, it has no thickness). FAPU come out near an adult's: IRISD0 11.8, ES0 64, MW0 ~49.
#pragma once

#include "face/face_model.h"

namespace mien::face::offline {

// Builds the head (24,559 vertices, 48,728 triangles; face_loader_bench BM_BuildProceduralHead times it).
// Deterministic: the same on every call.
FaceModel makeProceduralHead();

}  // namespace mien::face::offline
