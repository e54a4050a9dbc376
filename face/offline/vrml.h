// A reader for the subset of VRML 97 (ISO/IEC 14772) that face models use: Transform / Group /
// Shape / IndexedFaceSet with `coord Coordinate { point [...] }` and `coordIndex [...]` (polygons
// separated by -1, triangulated as fans), DEF/USE, Material diffuseColor. Other nodes and fields are
// parsed and skipped. Transforms (translation, rotation, scale, center) are applied to the points.
//
// Limits against hostile files: nodes nest at most kMaxVrmlNesting deep (in the file, and through
// USE when the scene is walked); walking the scene visits at most kMaxVrmlWalkedNodes nodes and
// instances at most kMaxVrmlPoints points (each USE counts again, so that a chain of DEFs each
// using the last twice cannot grow without bound); a node may not USE itself inside its own DEF (a
// cycle); every number and every transformed point must be finite.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace mien::face::offline {

inline constexpr int kMaxVrmlNesting = 256;
inline constexpr std::size_t kMaxVrmlWalkedNodes = 1'000'000;
inline constexpr std::size_t kMaxVrmlPoints = 10'000'000;

struct VrmlMesh {
  std::string name;         // DEF of the IndexedFaceSet, else of its Shape or Transform, else alias
  std::string alias;        // "<file name>_<k>" for the k-th IndexedFaceSet (Xface's submesh names)
  std::vector<glm::vec3> positions;
  std::vector<glm::uvec3> triangles;
  glm::vec3 color{0.8f};    // Material diffuseColor (as written, sRGB-like), when there is one
  bool has_color = false;
  int line = 0;             // where its IndexedFaceSet starts
};

// Throws InputError "file:line: face::offline::readVrml(): ..." for syntax errors, indices out of range,
// non-finite numbers and the limits above,
// RuntimeError when the file cannot be read. Polygons of fewer than 3 vertices are warned about and skipped.
std::vector<VrmlMesh> readVrml(const std::filesystem::path& file, std::vector<std::string>& warnings);
std::vector<VrmlMesh> parseVrml(std::string_view text, const std::string& source, std::vector<std::string>& warnings);

}  // namespace mien::face::offline
