// The run-time influence data of a face: which vertices follow which feature point, and how much.
//
// Built offline by face/offline/influence_builder.h (Garchery, Egges and Magnenat-Thalmann 2005, §2.2)
// or read back from the versioned file below; the deformer (face/deformer.h) only reads it.
// Immutable: no public setters; only the builder or the loader creates one.
//
// Layout (flat and sorted): one Region per (FDP, displacement axis,
// sub-mesh), sorted by (fdp, axis, mesh); each region is a CSR row [begin, end) of entries
// sorted by vertex, so the deformer's writes run forward through memory.
//
// File format "mien-influence", version 1 (text, one token stream, `#` comments ignored), in the
// spirit of MPEG-4 FaceDefMesh (ISO/IEC 14496-1 BIFS; docs/mpeg4.md §7): for each FDP and axis, its vertices with weights.
//
//   mien-influence 1
//   source_hash 9f0c2a51d3e4b677            FNV-1a 64 of the source model (meshHash)
//   meshes 3 5781 482 482                   sub-mesh count, then each one's vertex count
//   eye_left 1 0.031 0.052 0.010            flag (0 = no such mesh), centre x y z (model units)
//   eye_right 1 -0.031 0.052 0.010
//   jaw 1 0 0.01 -0.06                      flag (0 = no 2.1: FAPs 3, 14, 15 move no teeth), pivot
//   neck 1 0 -0.08 -0.02                    1 = FDP 7.1, 0 = derived from the skin's bounds; pivot
//   tongue 2                                sub-mesh index of the tongue, -1 = none
//   regions 57
//   region 2.1 y 0 214                      FDP, axis x|y|z, sub-mesh, entry count
//   12 0.25 13 1 ...                        `vertex weight` pairs, vertices strictly ascending
//   ...
//   end
//
// Floats are written in the shortest form that reads back to the same bits, so importing an
// exported table gives a bit-identical deformation.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

#include "face/face_model.h"
#include "face/feature_points.h"

namespace mien::face {

namespace offline {
class InfluenceTableWriter;  // the builder's private access (face/offline)
}

// One vertex of a region and its weight, 0 < weight <= 1 (a unitless share of the FDP's motion).
struct InfluenceEntry {
  std::uint32_t vertex = 0;
  float weight = 0;
  bool operator==(const InfluenceEntry&) const = default;
};

// The vertices of sub-mesh `mesh` that follow FDP `fdp` along axis `axis`.
struct InfluenceRegion {
  FdpId fdp;
  std::uint8_t axis = 0;  // 0 = x, 1 = y, 2 = z
  std::uint32_t mesh = 0;
  std::uint32_t begin = 0, end = 0;  // into InfluenceTable::entries()
  bool operator==(const InfluenceRegion&) const = default;
};

// Pivots and parts of the rigid motions (face/deformer.h, "Rigid parts"). Model units.
struct RigidParts {
  bool has_left_eye = false, has_right_eye = false;
  glm::vec3 left_eye_centre{0}, right_eye_centre{0};  // centre of the eyeball mesh's bounding box
  bool has_jaw = false;                               // FDP 2.1 exists: FAPs 3, 14, 15 move the jaw
  glm::vec3 jaw_pivot{0};                             // midpoint of 10.9/10.10, else estimated from 2.1
  bool neck_from_fdp = false;                         // true: neck_pivot is FDP 7.1
  glm::vec3 neck_pivot{0};                            // centre of head rotation (FAPs 48-50)
  std::int32_t tongue_mesh = -1;                      // sub-mesh index, -1 = no tongue
  bool operator==(const RigidParts&) const = default;
};

class InfluenceTable {
 public:
  static constexpr int kFormatVersion = 1;
  static constexpr std::string_view kTag = "mien-influence";

  InfluenceTable() = default;

  // Regions sorted by (fdp, axis, mesh).
  std::span<const InfluenceRegion> regions() const { return regions_; }
  std::span<const InfluenceEntry> entries() const { return entries_; }
  std::span<const InfluenceEntry> entries(const InfluenceRegion& region) const {
    return std::span(entries_).subspan(region.begin, region.end - region.begin);
  }
  // The region of (fdp, axis, mesh), or nullptr.
  const InfluenceRegion* find(FdpId fdp, int axis, std::uint32_t mesh) const;
  const RigidParts& rigid() const { return rigid_; }
  // meshHash() of the model it was built from.
  std::uint64_t sourceHash() const { return source_hash_; }
  std::span<const std::uint32_t> meshVertexCounts() const { return mesh_vertex_counts_; }
  // Build-time warnings (a missing eye, teeth or tongue ...); empty for a loaded table.
  std::span<const std::string> warnings() const { return warnings_; }

  bool operator==(const InfluenceTable& other) const {
    return regions_ == other.regions_ && entries_ == other.entries_ && rigid_ == other.rigid_ &&
           source_hash_ == other.source_hash_ && mesh_vertex_counts_ == other.mesh_vertex_counts_;
  }

 private:
  friend class offline::InfluenceTableWriter;
  friend InfluenceTable parseInfluenceTable(std::string_view text, std::string_view source);

  std::vector<InfluenceRegion> regions_;
  std::vector<InfluenceEntry> entries_;
  RigidParts rigid_;
  std::uint64_t source_hash_ = 0;
  std::vector<std::uint32_t> mesh_vertex_counts_;
  std::vector<std::string> warnings_;
};

// FNV-1a 64 over what the influence depends on: each sub-mesh's role, positions (bits) and
// triangles, and the feature points. Names, colours and normals do not count.
std::uint64_t meshHash(const FaceModel& model);

// The file text of `table` (format above).
std::string formatInfluenceTable(const InfluenceTable& table);
// Parses the file text; `source` names it in messages. Throws InputError with `source:line`.
InfluenceTable parseInfluenceTable(std::string_view text, std::string_view source);

// Throws RuntimeError when the file cannot be written.
void writeInfluenceTable(const std::filesystem::path& file, const InfluenceTable& table);
// Throws InputError naming the file (unreadable, malformed).
InfluenceTable readInfluenceTable(const std::filesystem::path& file);

// Throws InputError unless `table` was built from `model` (same meshHash and vertex counts).
// `source` names the table in the message.
void checkTableMatches(const InfluenceTable& table, const FaceModel& model, std::string_view source);

// "x", "y" or "z".
std::string_view axisName(int axis);

}  // namespace mien::face
