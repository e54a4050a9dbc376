// The face runtime and the FAP stream decoder behind a plain C interface, for WebAssembly
// (web/CMakeLists.txt builds web/mien_face.{mjs,wasm} from it) and for the native tool that measures
// the same code (web/web_tool.cpp). JavaScript calls it through web/mien-face.js.
//
// Memory: every buffer these functions return lives as long as its face or decoder and never moves
// (the pose is in one of two such buffers: mien_face_positions):
// mien_face_create() and mien_fap_decoder_create() allocate everything, and the frame calls
// (mien_face_apply*, mien_fap_decoder_decode) allocate nothing and throw nothing. So JavaScript
// keeps typed-array views on wasm memory (positions, normals, FAP values, the packet buffer) and
// reads them each frame without a copy; a view needs renewing only when wasm memory grew, which
// only the create calls can do.
//
// Errors: a create call returns null and mien_last_error() gives the message (config/error.h
// wording); a decode returns 0 and mien_fap_decoder_error() says why.
#pragma once

#include <cstdint>

extern "C" {

struct MienFace;
struct MienFapDecoder;

// The message of the last failed create call ("" when none failed), valid until the next one.
const char* mien_last_error();

// A face from its face-mesh file (web/face_mesh_file.h) and its influence table's text (`mien face
// influence MODEL -o`, face/influence_table.h), which must have been built from that mesh. The
// inputs are copied; the caller may free them. Null on error.
MienFace* mien_face_create(const std::uint8_t* mesh, std::uint32_t mesh_size, const char* table,
                           std::uint32_t table_size);
void mien_face_destroy(MienFace* face);

std::uint32_t mien_face_mesh_count(const MienFace* face);
const char* mien_face_mesh_name(const MienFace* face, std::uint32_t mesh);
// face::PartRole: 0 skin, 1 left_eye, 2 right_eye, 3 upper_teeth, 4 lower_teeth, 5 tongue, 6 other.
int mien_face_mesh_role(const MienFace* face, std::uint32_t mesh);
std::uint32_t mien_face_vertex_count(const MienFace* face, std::uint32_t mesh);
std::uint32_t mien_face_triangle_count(const MienFace* face, std::uint32_t mesh);
// 3 vertex indices per triangle, counter-clockwise seen from outside.
const std::uint32_t* mien_face_triangles(const MienFace* face, std::uint32_t mesh);
// Posed positions (model units, MPEG-4 axes) and unit normals, 3 floats per vertex, as of the last
// apply (the rest pose before any). Ask again after each apply: the deformer keeps the pose in one of
// two buffers (with or without a head turn, FAPs 48-50), both allocated once, so the address is one
// of two that never move (a caller may keep a view of each).
const float* mien_face_positions(const MienFace* face, std::uint32_t mesh);
const float* mien_face_normals(const MienFace* face, std::uint32_t mesh);
// Linear RGB, 3 floats per vertex, or null when the mesh has one colour (mien_face_base_color).
const float* mien_face_colors(const MienFace* face, std::uint32_t mesh);
const float* mien_face_base_color(const MienFace* face, std::uint32_t mesh);

// The frame's FAP values, 68 floats the caller writes: index k-1 = FAP k, in FAPU (AU for angles);
// slots 0 and 1 (the high-level FAPs) are ignored by mien_face_apply.
float* mien_face_faps(MienFace* face);
// Poses the face with mien_face_faps() (face::FaceDeformer::apply).
void mien_face_apply(MienFace* face);
// Poses the face with the decoder's last frame, its high-level FAPs expanded with empty tables as
// `mien face pose --fap-file` does (face::expandHighLevel).
void mien_face_apply_frame(MienFace* face, const MienFapDecoder* decoder);
// The fold guard (face/deformer.h), on by default.
void mien_face_set_fold_guard(MienFace* face, int on);
// The last apply's fold-guard rounds (0 = nothing folded).
int mien_face_fold_rounds(const MienFace* face);
// Feature point `group`.`index` of the rest pose (model units) into out[0..2]: 1, or 0 (out
// untouched) when the model lacks it. For the renderer's framing and eye and mouth geometry.
int mien_face_fdp(const MienFace* face, int group, int index, float* out);
// The last apply's head turn, p' = pivot + R (p - pivot) (face::FaceDeformer::headRotation() and
// neckPivot()): R column-major into out[0..8], the pivot into out[9..11].
void mien_face_head_pose(const MienFace* face, float* out);
// The FAPU the deformer animates with (face::modelFapu), model units per unit: IRISD, ES, ENS, MNS,
// MW into out[0..4].
void mien_face_fapu(const MienFace* face, float* out);

// A decoder of the compact FAP stream (agent/fap_stream.h, agent/docs/fap-stream.md).
MienFapDecoder* mien_fap_decoder_create();
void mien_fap_decoder_destroy(MienFapDecoder* decoder);
// The buffer the caller writes a packet into, kMienPacketCapacity bytes.
std::uint8_t* mien_fap_decoder_packet(MienFapDecoder* decoder);
// Decodes the packet's first `size` bytes: 1 = a header, 2 = a frame (mien_fap_decoder_values and
// _mask), 0 = bad input or a packet larger than the buffer (mien_fap_decoder_error).
int mien_fap_decoder_decode(MienFapDecoder* decoder, std::uint32_t size);
// The last frame: 68 FAP values (FAPU, AU for angles; 0 where not masked) and 68 mask bytes (0 or 1).
const float* mien_fap_decoder_values(const MienFapDecoder* decoder);
const std::uint8_t* mien_fap_decoder_mask(const MienFapDecoder* decoder);
double mien_fap_decoder_fps(const MienFapDecoder* decoder);
const char* mien_fap_decoder_error(const MienFapDecoder* decoder);

}  // extern "C"

// Bytes of mien_fap_decoder_packet(): far above the largest frame packet (68 FAPs of at most a few
// bytes each, agent/docs/fap-stream.md).
inline constexpr std::uint32_t kMienPacketCapacity = 4096;
