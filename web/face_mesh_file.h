// The face-mesh file: a FaceModel's rest pose as the WebAssembly face runtime loads it (web/README.md).
//
// The browser has no face loaders (glTF, OBJ, Xface and the default head live in face/offline, which
// needs the host's libraries), so `mien_web_tool pack MODEL` writes the loaded model in this form,
// beside its influence table from `mien face influence MODEL -o`. Floats are stored as their bits, so
// the model read back hashes the same (meshHash) and the table built natively matches it
// (checkTableMatches).
//
// Format "mien-face-mesh", version 1: binary, little-endian, no alignment, no compression.
//
//   magic "MIENFACE" (8 bytes), version u32 = 1
//   name: length u32, UTF-8 bytes
//   mesh count u32, then per sub-mesh:
//     name: length u32, UTF-8 bytes
//     role u8 (0 skin, 1 left_eye, 2 right_eye, 3 upper_teeth, 4 lower_teeth, 5 tongue, 6 other:
//              face::PartRole's order)
//     flags u8 (bit 0: pivot given, bit 1: normals given, bit 2: per-vertex colours given), 2 zero bytes
//     base colour f32 x3 (linear RGB), pivot f32 x3 (model units; zeros when not given)
//     vertex count V u32, triangle count T u32
//     positions f32 x3V, [normals f32 x3V], [colours f32 x3V], triangles u32 x3T (counter-clockwise)
//   feature point count u32, then per point: group u8, index u8, 2 zero bytes, mesh u32, vertex u32
//   declared FAPU flag u8, then (when 1) irisd es ens mns mw as f32 x5 (model units per FAPU)
//   nothing after
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "face/face_model.h"

namespace mien::web {

inline constexpr std::uint32_t kFaceMeshVersion = 1;
inline constexpr std::string_view kFaceMeshMagic = "MIENFACE";

// The file bytes of `model`.
std::vector<std::uint8_t> formatFaceMesh(const face::FaceModel& model);
// Parses the file bytes; `source` names them in messages. Throws InputError ("source: ..." with the
// byte offset) for a wrong magic or version, a truncated file, an unknown role, a triangle or feature
// point out of range, or bytes after the end.
face::FaceModel parseFaceMesh(std::span<const std::uint8_t> bytes, std::string_view source);

}  // namespace mien::web
