// A procedural test face: a gently curved patch of skin with a mouth slit (the lips are separate
// rows of vertices, joined only at the corners), MPEG-4 feature points on the lips, chin, cheeks,
// nose, eyelids and brows, and optional eyeballs, teeth and tongue. Exactly reproducible; used by
// tests, benchmarks and `mien face ... procedural:COLUMNS`. It is not the default head.
//
// Units: the patch spans x in [-1, 1] and y in [-1.2, 1.2]; the mouth slit runs along y = -0.5
// for |x| < 0.3. +x is the face's own left, +z out of the face (face_model.h).
#pragma once

#include "face/face_model.h"

namespace mien::face::offline {

struct ProceduralFaceOptions {
  int columns = 41;  // grid vertices across; rows = round(1.2 * columns); >= 9
  bool eyes = true, teeth = true, tongue = true;
  float mirror_noise = 0;  // 0: mirror-symmetric about x = 0; > 0 jitters heights (asymmetric)
};

FaceModel proceduralFace(const ProceduralFaceOptions& options = {});

// Skin vertices of a procedural face at `columns`: columns * rows plus the slit's duplicates.
std::size_t proceduralSkinVertices(int columns);

}  // namespace mien::face::offline
