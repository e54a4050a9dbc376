// The face rig: sub-meshes in the neutral pose, MPEG-4 feature points placed on their vertices,
// and the FAPU measured from those points. Loaders (face/offline) produce it; the influence builder
// and the deformer read it; render/ draws it.
//
// Coordinates follow MPEG-4 (ISO/IEC 14496-2; docs/mpeg4.md §1): right-handed, +y up, +z out of the face (the gaze),
// +x to the face's own left. Lengths are in model units, whatever the source file used.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "face/fap_table.h"
#include "face/feature_points.h"

namespace mien::face {

// What a sub-mesh is, which decides how FAPs move it.
enum class PartRole : std::uint8_t {
  kSkin,        // deformed by feature-point influence
  kLeftEye,     // rigid; rotates about its centre (FAPs 23, 25), the face's own left
  kRightEye,    // rigid; FAPs 24, 26
  kUpperTeeth,  // rigid; moves with the head only
  kLowerTeeth,  // rigid; follows the jaw (FAPs 3, 14, 15)
  kTongue,      // follows the jaw, and tongue FAPs 43-47 deform it
  kOther,       // hair, eyebrows, accessories: moves with the head only
};

// "skin", "left_eye", "right_eye", "upper_teeth", "lower_teeth", "tongue", "other".
std::string_view roleName(PartRole role);
std::optional<PartRole> parseRole(std::string_view name);

struct SubMesh {
  std::string name;
  PartRole role = PartRole::kSkin;
  std::vector<glm::vec3> positions;   // neutral pose, model units
  std::vector<glm::vec3> normals;     // unit, one per position (computeNormals fills them)
  std::vector<glm::uvec3> triangles;  // counter-clockwise seen from outside
  glm::vec3 base_color{0.8f};         // linear RGB; a hint for render/
  // Optional per-vertex linear RGB, one per position; empty means base_color everywhere. The default
  // head paints lips, brows and hair on its skin this way, and pupil, iris and sclera on its eyes.
  std::vector<glm::vec3> colors;
  // Centre of rotation of a rigid part (eyeball), model units, when the source gives one (Xface
  // <bind pivotX=...>, the default head). nullopt: the deformer finds the centre itself.
  std::optional<glm::vec3> pivot;
  // Per position, its index in the source file's vertex list, when the format has one list for all
  // sub-meshes (OBJ); empty otherwise. Poses stored as bare vertex lists are read through it.
  std::vector<std::uint32_t> source_vertices;
};

// A feature point placed on a vertex of one sub-mesh.
struct FeaturePoint {
  FdpId id;
  std::uint32_t mesh = 0;    // index into FaceModel::meshes
  std::uint32_t vertex = 0;  // index into that mesh's positions
};

// Facial Animation Parameter Units, in model units per FAPU (FAPU0 / 1024).
//
// Formula chosen where sources disagree (docs/mpeg4.md §10): the standard's axis-aligned
// differences, as absolute values, averaged over the left and right points where both exist:
//   IRISD0 = |3.1.y - 3.3.y| (and |3.2.y - 3.4.y|)   ES0 = |3.5.x - 3.6.x|
//   ENS0   = |3.5.y - 9.15.y| (and 3.6)              MNS0 = |9.15.y - 2.2.y|
//   MW0    = |8.3.x - 8.4.x|
// It is the only variant that two independent sources back for ES, MW and IRISD, and it needs
// nothing but the FDPs. Angles use the fixed AU of 1e-5 rad.
struct Fapu {
  float irisd = 0, es = 0, ens = 0, mns = 0, mw = 0;
  static constexpr float kAngle = 1e-5f;  // radians per AU

  // Model units (radians for kAu) per unit of `unit`; 0 for kNone.
  float of(FapUnit unit) const;
};

struct FaceModel {
  std::string name;
  std::vector<SubMesh> meshes;
  std::vector<FeaturePoint> feature_points;  // sorted by id, one per id
  // FAPU the source file states for this face (Xface .fdp <fapu>), when it does. FAP streams made
  // for that face were authored against them; see modelFapu().
  std::optional<Fapu> declared_fapu;
  // Length of the source file's vertex list (OBJ: its `v` lines, referenced by faces or not); 0 for
  // formats without one. See SubMesh::source_vertices.
  std::uint32_t source_vertex_count = 0;
  // The spring correction this face names (its FDP sidecar's `springs`: face/offline/face_loader.h): a
  // springs file (face/offline/spring_fit.h) that the commands playing the face apply unless told
  // otherwise. Empty (the default): none.
  std::string springs_file;

  std::size_t vertexCount() const;
  // The feature point `id`, or nullptr when the model lacks it.
  const FeaturePoint* find(FdpId id) const;
  // The neutral position of feature point `id`, or nullopt when the model lacks it.
  std::optional<glm::vec3> fdpPosition(FdpId id) const;
  // The first sub-mesh with `role`, or nullptr.
  const SubMesh* part(PartRole role) const;
  // Sorts feature_points by id. Throws InputError for duplicates or indices out of range.
  void validateFeaturePoints(std::string_view source);
};

// Measures FAPU on the neutral face. Throws InputError naming the missing feature points when
// 3.1/3.3 (or 3.2/3.4), 3.5, 3.6, 9.15, 2.2, 8.3 or 8.4 are absent, or a unit comes out as zero.
Fapu computeFapu(const FaceModel& model);

// The FAPU to animate `model` with: its declared_fapu when the source stated them, else computeFapu().
// Xface's editor measures FAPU its own way (3D distances between clicked surface points, MNS0 to the
// midpoint of the mouth corners: docs/mpeg4.md §10), so the standard formula cannot reproduce them
// (on Song MNS0 comes out 8.9 against the stated 13.9); the stated units are what its FAP files assume.
Fapu modelFapu(const FaceModel& model);

// Area-weighted vertex normals. Degenerate triangles add nothing; a vertex that no triangle
// reaches gets +z.
std::vector<glm::vec3> computeNormals(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles);
// The same into caller memory (normals.size() == positions.size()); allocates nothing.
void computeNormalsInto(std::span<const glm::vec3> positions, std::span<const glm::uvec3> triangles,
                        std::span<glm::vec3> normals);

}  // namespace mien::face
