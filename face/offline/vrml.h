// A reader for the subset of VRML 97 (ISO/IEC 14772) that face models use: Transform / Group /
// Shape / IndexedFaceSet with `coord Coordinate { point [...] }` and `coordIndex [...]` (polygons
// separated by -1, triangulated as fans), DEF/USE, Material diffuseColor. Other nodes and fields are
// parsed and skipped. Transforms (translation, rotation, scale, center) are applied to the points.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace mien::face::offline {

struct VrmlMesh {
  std::string name;         // DEF of the IndexedFaceSet, else of its Shape or Transform, else alias
  std::string alias;        // "<file name>_<k>" for the k-th IndexedFaceSet (Xface's submesh names)
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;
  glm::vec3 color{0.8f};    // Material diffuseColor (as written, sRGB-like), when there is one
  bool has_color = false;
  int line = 0;             // where its IndexedFaceSet starts
};

// Throws InputError "file:line: face::offline::readVrml(): ..." for syntax errors and indices out of range,
// RuntimeError when the file cannot be read. Polygons of fewer than 3 vertices are warned about and skipped.
std::vector<VrmlMesh> readVrml(const std::filesystem::path& file, std::vector<std::string>& warnings);
std::vector<VrmlMesh> parseVrml(std::string_view text, const std::string& source, std::vector<std::string>& warnings);

}  // namespace mien::face::offline
