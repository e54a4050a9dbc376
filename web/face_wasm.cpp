#include "web/face_wasm.h"

#include <exception>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "agent/fap_stream.h"
#include "face/deformer.h"
#include "face/high_level.h"
#include "face/influence_table.h"
#include "web/face_mesh_file.h"

#if defined(__EMSCRIPTEN__)
#include <emscripten/emscripten.h>
#define MIEN_EXPORT EMSCRIPTEN_KEEPALIVE
#else
#define MIEN_EXPORT
#endif

using namespace mien;

struct MienFace {
  face::FaceModel model;  // the deformer reads it per frame: a MienFace never moves
  std::unique_ptr<face::FaceDeformer> deformer;
  face::FapValues faps{};
  face::HighLevelTables high_level;  // empty: FAPs 1 and 2 expand to nothing, as in `mien face pose`
};

struct MienFapDecoder {
  agent::FapStreamDecoder decoder;
  face::FapFrame frame;
  std::vector<std::uint8_t> packet = std::vector<std::uint8_t>(kMienPacketCapacity);
  face::FapValues values{};
  std::uint8_t mask[face::kFapCount] = {};
  std::string error;
};

namespace {
std::string& lastError() {
  static std::string error;
  return error;
}
}  // namespace

extern "C" {

MIEN_EXPORT const char* mien_last_error() {
  return lastError().c_str();
}

MIEN_EXPORT MienFace* mien_face_create(const std::uint8_t* mesh, std::uint32_t mesh_size, const char* table,
                                       std::uint32_t table_size) {
  lastError().clear();
  try {
    auto out = std::make_unique<MienFace>();
    out->model = web::parseFaceMesh(std::span(mesh, mesh_size), "face mesh");
    const face::InfluenceTable influence =
        face::parseInfluenceTable(std::string_view(table, table_size), "influence table");
    out->deformer = std::make_unique<face::FaceDeformer>(out->model, influence);
    return out.release();
  } catch (const std::exception& error) {
    lastError() = error.what();
    return nullptr;
  }
}

MIEN_EXPORT void mien_face_destroy(MienFace* face) {
  delete face;
}

MIEN_EXPORT std::uint32_t mien_face_mesh_count(const MienFace* face) {
  return static_cast<std::uint32_t>(face->model.meshes.size());
}
MIEN_EXPORT const char* mien_face_mesh_name(const MienFace* face, std::uint32_t mesh) {
  return face->model.meshes[mesh].name.c_str();
}
MIEN_EXPORT int mien_face_mesh_role(const MienFace* face, std::uint32_t mesh) {
  return static_cast<int>(face->model.meshes[mesh].role);
}
MIEN_EXPORT std::uint32_t mien_face_vertex_count(const MienFace* face, std::uint32_t mesh) {
  return static_cast<std::uint32_t>(face->model.meshes[mesh].positions.size());
}
MIEN_EXPORT std::uint32_t mien_face_triangle_count(const MienFace* face, std::uint32_t mesh) {
  return static_cast<std::uint32_t>(face->model.meshes[mesh].triangles.size());
}
MIEN_EXPORT const std::uint32_t* mien_face_triangles(const MienFace* face, std::uint32_t mesh) {
  return &face->model.meshes[mesh].triangles.data()->x;
}
MIEN_EXPORT const float* mien_face_positions(const MienFace* face, std::uint32_t mesh) {
  return &face->deformer->positions(mesh).data()->x;
}
MIEN_EXPORT const float* mien_face_normals(const MienFace* face, std::uint32_t mesh) {
  return &face->deformer->normals(mesh).data()->x;
}
MIEN_EXPORT const float* mien_face_colors(const MienFace* face, std::uint32_t mesh) {
  const auto& colors = face->model.meshes[mesh].colors;
  return colors.empty() ? nullptr : &colors.data()->x;
}
MIEN_EXPORT const float* mien_face_base_color(const MienFace* face, std::uint32_t mesh) {
  return &face->model.meshes[mesh].base_color.x;
}

MIEN_EXPORT float* mien_face_faps(MienFace* face) {
  return face->faps.data();
}
MIEN_EXPORT void mien_face_apply(MienFace* face) {
  face->deformer->apply(face->faps);
}
MIEN_EXPORT void mien_face_apply_frame(MienFace* face, const MienFapDecoder* decoder) {
  face->faps = face::expandHighLevel(decoder->frame, face->high_level);
  face->deformer->apply(face->faps);
}
MIEN_EXPORT void mien_face_set_fold_guard(MienFace* face, int on) {
  face->deformer->setFoldGuard(on != 0);
}
MIEN_EXPORT int mien_face_fold_rounds(const MienFace* face) {
  return face->deformer->lastFoldGuard().rounds;
}
MIEN_EXPORT int mien_face_fdp(const MienFace* face, int group, int index, float* out) {
  if (group < 0 || group > 255 || index < 0 || index > 255) return 0;
  const auto position =
      face->model.fdpPosition({static_cast<std::uint8_t>(group), static_cast<std::uint8_t>(index)});
  if (!position) return 0;
  out[0] = position->x;
  out[1] = position->y;
  out[2] = position->z;
  return 1;
}
MIEN_EXPORT void mien_face_fapu(const MienFace* face, float* out) {
  const face::Fapu& fapu = face->deformer->fapu();
  out[0] = fapu.irisd;
  out[1] = fapu.es;
  out[2] = fapu.ens;
  out[3] = fapu.mns;
  out[4] = fapu.mw;
}
MIEN_EXPORT void mien_face_head_pose(const MienFace* face, float* out) {
  const glm::mat3& rotation = face->deformer->headRotation();
  for (int column = 0; column < 3; ++column)
    for (int row = 0; row < 3; ++row) out[3 * column + row] = rotation[column][row];
  const glm::vec3 pivot = face->deformer->neckPivot();
  out[9] = pivot.x;
  out[10] = pivot.y;
  out[11] = pivot.z;
}

MIEN_EXPORT MienFapDecoder* mien_fap_decoder_create() {
  return new MienFapDecoder;
}
MIEN_EXPORT void mien_fap_decoder_destroy(MienFapDecoder* decoder) {
  delete decoder;
}
MIEN_EXPORT std::uint8_t* mien_fap_decoder_packet(MienFapDecoder* decoder) {
  return decoder->packet.data();
}

MIEN_EXPORT int mien_fap_decoder_decode(MienFapDecoder* decoder, std::uint32_t size) {
  if (size > kMienPacketCapacity) {
    decoder->error = "web::mien_fap_decoder_decode(): packet size, expected at most 4096 bytes but got more";
    return 0;
  }
  if (!decoder->decoder.decode(std::span(decoder->packet.data(), size), decoder->frame)) {
    decoder->error = decoder->decoder.error();
    return 0;
  }
  if (decoder->decoder.lastWasHeader()) return 1;
  decoder->values = decoder->frame.values;
  for (std::size_t k = 0; k < face::kFapCount; ++k) decoder->mask[k] = decoder->frame.mask[k] ? 1 : 0;
  return 2;
}

MIEN_EXPORT const float* mien_fap_decoder_values(const MienFapDecoder* decoder) {
  return decoder->values.data();
}
MIEN_EXPORT const std::uint8_t* mien_fap_decoder_mask(const MienFapDecoder* decoder) {
  return decoder->mask;
}
MIEN_EXPORT double mien_fap_decoder_fps(const MienFapDecoder* decoder) {
  return decoder->decoder.fps();
}
MIEN_EXPORT const char* mien_fap_decoder_error(const MienFapDecoder* decoder) {
  return decoder->error.c_str();
}

}  // extern "C"
