// Internal to face/offline: the builder's access to InfluenceTable's private members.
#pragma once

#include <string>
#include <vector>

#include "face/influence_table.h"

namespace mien::face::offline {

class InfluenceTableWriter {
 public:
  // Precondition: regions sorted by (fdp, axis, mesh), entries of each sorted by vertex.
  static InfluenceTable make(std::vector<InfluenceRegion> regions, std::vector<InfluenceEntry> entries,
                             const RigidParts& rigid, std::uint64_t source_hash,
                             std::vector<std::uint32_t> mesh_vertex_counts, std::vector<std::string> warnings) {
    InfluenceTable table;
    table.regions_ = std::move(regions);
    table.entries_ = std::move(entries);
    table.rigid_ = rigid;
    table.source_hash_ = source_hash;
    table.mesh_vertex_counts_ = std::move(mesh_vertex_counts);
    table.warnings_ = std::move(warnings);
    return table;
  }
};

}  // namespace mien::face::offline
