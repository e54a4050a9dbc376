// Parts that ride on the skin: eyelashes, eyebrow meshes, a beard, the rim of a mouth bowl.
//
// Not in the paper, whose faces are one skin. Real face packages split off thin meshes that lie
// on the skin (Song of Crystal TTVS has separate upper and lower eyelash meshes, which must close
// with the eyelids). Such a part has no feature points of its own, so the paper's regions never
// reach it. A connected piece of an `other` sub-mesh all of whose vertices lie within
// `max_distance` of the skin (a thin shell on it) rides on the skin: each of its vertices is bound
// to its nearest skin vertex (Euclidean) and gets that vertex's weight in every region of the
// skin, as a region of its own sub-mesh. It therefore moves exactly as the skin under it, and the
// table stays the one flat, sorted format (exported and imported like any region). A piece that
// reaches farther (hair, a mouth bowl, eye sockets) stays rigid with the head, whole, so nothing
// tears.
#pragma once

#include <cstdint>
#include <tuple>
#include <vector>

#include "face/face_model.h"
#include "face/influence_table.h"

namespace mien::face::offline {

// One region under construction: (FDP, axis, sub-mesh) and its entries sorted by vertex.
using RegionRow = std::tuple<FdpId, int, std::uint32_t, std::vector<InfluenceEntry>>;

// Appends to `rows` the regions of every riding piece (above; `max_distance` in model units),
// copied from the skin regions already in `rows`.
// Returns how many vertices it bound. Nearest-vertex search on a uniform grid of cell
// `max_distance`: O(V) for V vertices. max_distance <= 0 binds nothing.
std::size_t attachToSkin(const FaceModel& model, float max_distance, std::vector<RegionRow>& rows);

}  // namespace mien::face::offline
