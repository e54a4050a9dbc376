// Geometry checks every loader runs: bad triangles are reported, and survived.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "face/face_model.h"

namespace mien::face::offline {

// Drops triangles that repeat a vertex (they have no surface) and reports, one warning line each
// kind: how many were dropped, zero-area triangles (kept), edges shared by more than two triangles
// (non-manifold) and edges that two triangles use in the same direction (inconsistent winding).
// Precondition: every index is < mesh.positions.size() (loaders check it while reading).
void checkMesh(SubMesh& mesh, std::string_view source, std::vector<std::string>& warnings);

}  // namespace mien::face::offline
