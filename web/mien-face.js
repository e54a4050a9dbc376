// mien's face runtime in JavaScript: the WebAssembly build of face/ and of the FAP stream decoder
// (web/face_wasm.h), as two small classes. One ES module, no build step; it runs in the browser and
// in Node.js alike.
//
//   import createMienFaceModule from "./mien_face.mjs";   // the wasm preset's output (build/wasm/web/)
//   import { MienFace, FapDecoder } from "./mien-face.js";
//   const wasm = await createMienFaceModule();
//   const face = MienFace.create(wasm, meshBytes, tableText);  // web/face_mesh_file.h, `mien face influence -o`
//   const decoder = new FapDecoder(wasm);
//   for (const packet of packets) if (decoder.decode(packet) === "frame") face.applyFrame(decoder);
//   const xyz = face.positions(0);   // a Float32Array view on wasm memory: no copy per frame
//
// Views: positions(), normals(), faps and the decoder's values and mask look straight into wasm
// memory, which the frame calls never reallocate; they are renewed here when a later load grew the
// memory (an old view then reads nothing), and positions() and normals() may point into the other
// of the deformer's two pose buffers after an apply, so take them from these getters each frame.

const kFapCount = 68;
const kPacketCapacity = 4096;  // kMienPacketCapacity

function view(wasm, Type, pointer, length) {
  const heap = Type === Float32Array ? wasm.HEAPF32 : Type === Uint32Array ? wasm.HEAPU32 : wasm.HEAPU8;
  return new Type(heap.buffer, pointer, length);
}

// Views of a buffer whose address the runtime may switch between frames (the deformer keeps a pose
// in one of two buffers, after a head turn or without), each one cached while memory stays put.
class SwitchingView {
  constructor(wasm, Type, address, length) {
    Object.assign(this, { wasm, Type, address, length, views: new Map() });
  }
  get() {
    const pointer = this.address();
    let cached = this.views.get(pointer);
    if (!cached) this.views.set(pointer, (cached = new View(this.wasm, this.Type, pointer, this.length)));
    return cached.get();
  }
}

// A cached view that follows wasm memory when it grows.
class View {
  constructor(wasm, Type, pointer, length) {
    Object.assign(this, { wasm, Type, pointer, length, array: null });
  }
  get() {
    if (!this.array || this.array.buffer !== this.wasm.HEAPU8.buffer) {
      this.array = view(this.wasm, this.Type, this.pointer, this.length);
    }
    return this.array;
  }
}

function copyIn(wasm, bytes) {
  const pointer = wasm._malloc(Math.max(1, bytes.length));
  wasm.HEAPU8.set(bytes, pointer);
  return pointer;
}

export const kRoles = ["skin", "left_eye", "right_eye", "upper_teeth", "lower_teeth", "tongue", "other"];

export class MienFace {
  // meshBytes: Uint8Array of a face-mesh file; table: the influence table's text (string) or bytes.
  // Throws Error with the runtime's message when they are malformed or do not match.
  static create(wasm, meshBytes, table) {
    const tableBytes = typeof table === "string" ? new TextEncoder().encode(table) : table;
    const mesh = copyIn(wasm, meshBytes), text = copyIn(wasm, tableBytes);
    const handle = wasm._mien_face_create(mesh, meshBytes.length, text, tableBytes.length);
    wasm._free(mesh);
    wasm._free(text);
    if (!handle) throw new Error(wasm.UTF8ToString(wasm._mien_last_error()));
    return new MienFace(wasm, handle);
  }

  constructor(wasm, handle) {
    this.wasm = wasm;
    this.handle = handle;
    this.meshes = [];
    for (let m = 0; m < wasm._mien_face_mesh_count(handle); ++m) {
      const vertices = wasm._mien_face_vertex_count(handle, m);
      const colors = wasm._mien_face_colors(handle, m);
      this.meshes.push({
        name: wasm.UTF8ToString(wasm._mien_face_mesh_name(handle, m)),
        role: kRoles[wasm._mien_face_mesh_role(handle, m)],
        vertexCount: vertices,
        triangles: view(wasm, Uint32Array, wasm._mien_face_triangles(handle, m), 3 * wasm._mien_face_triangle_count(handle, m)).slice(),
        colors: colors ? view(wasm, Float32Array, colors, 3 * vertices).slice() : null,
        baseColor: view(wasm, Float32Array, wasm._mien_face_base_color(handle, m), 3).slice(),
        positions: new SwitchingView(wasm, Float32Array, () => wasm._mien_face_positions(handle, m), 3 * vertices),
        normals: new SwitchingView(wasm, Float32Array, () => wasm._mien_face_normals(handle, m), 3 * vertices),
      });
    }
    this.fapView = new View(wasm, Float32Array, wasm._mien_face_faps(handle), kFapCount);
    this.scratch = wasm._malloc(12 * 4);  // fdp() and headPose() write here
    this.scratchView = new View(wasm, Float32Array, this.scratch, 12);
  }

  // The 68 FAP values the next apply() uses: index k-1 = FAP k, FAPU (AU for angles).
  get faps() { return this.fapView.get(); }
  // Poses the face with `values` (68 numbers) when given, else with faps as they are.
  apply(values) {
    if (values) this.faps.set(values);
    this.wasm._mien_face_apply(this.handle);
  }
  // Poses the face with the decoder's last frame.
  applyFrame(decoder) { this.wasm._mien_face_apply_frame(this.handle, decoder.handle); }
  setFoldGuard(on) { this.wasm._mien_face_set_fold_guard(this.handle, on ? 1 : 0); }
  get foldRounds() { return this.wasm._mien_face_fold_rounds(this.handle); }
  // Feature point group.index of the rest pose as [x, y, z] (model units), or null when absent.
  fdp(group, index) {
    if (!this.wasm._mien_face_fdp(this.handle, group, index, this.scratch)) return null;
    return Array.from(this.scratchView.get().subarray(0, 3));
  }
  // The FAPU (model units per unit) the deformer animates with: {irisd, es, ens, mns, mw}.
  fapu() {
    this.wasm._mien_face_fapu(this.handle, this.scratch);
    const [irisd, es, ens, mns, mw] = this.scratchView.get();
    return { irisd, es, ens, mns, mw };
  }
  // The last apply's head turn: {rotation (9 numbers, column-major), pivot [x, y, z]}; p' = pivot +
  // rotation (p - pivot). Writes into a buffer made once (no allocation but the returned arrays).
  headPose() {
    this.wasm._mien_face_head_pose(this.handle, this.scratch);
    const out = this.scratchView.get();
    return { rotation: out.subarray(0, 9), pivot: out.subarray(9, 12) };
  }
  // Posed positions and unit normals of sub-mesh m: views, 3 floats per vertex.
  positions(m) { return this.meshes[m].positions.get(); }
  normals(m) { return this.meshes[m].normals.get(); }
  destroy() {
    this.wasm._free(this.scratch);
    this.wasm._mien_face_destroy(this.handle);
    this.handle = 0;
  }
}

// The compact FAP stream (agent/docs/fap-stream.md): one packet (a WebSocket binary message, or one
// length-prefixed record of a stream file) at a time.
export class FapDecoder {
  constructor(wasm) {
    this.wasm = wasm;
    this.handle = wasm._mien_fap_decoder_create();
    this.packet = new View(wasm, Uint8Array, wasm._mien_fap_decoder_packet(this.handle), kPacketCapacity);
    this.valueView = new View(wasm, Float32Array, wasm._mien_fap_decoder_values(this.handle), kFapCount);
    this.maskView = new View(wasm, Uint8Array, wasm._mien_fap_decoder_mask(this.handle), kFapCount);
    this.error = "";
  }
  // "header", "frame" or "error" (the reason in this.error). Allocates nothing.
  decode(packet) {
    if (packet.length > kPacketCapacity) {
      this.error = `web::FapDecoder::decode(): packet size, expected at most ${kPacketCapacity} bytes but got ${packet.length}`;
      return "error";
    }
    this.packet.get().set(packet);
    const kind = this.wasm._mien_fap_decoder_decode(this.handle, packet.length);
    if (kind === 1) return "header";
    if (kind === 2) return "frame";
    this.error = this.wasm.UTF8ToString(this.wasm._mien_fap_decoder_error(this.handle));
    return "error";
  }
  // The last frame's 68 values (FAPU, 0 where not masked) and mask bytes: views.
  get values() { return this.valueView.get(); }
  get mask() { return this.maskView.get(); }
  get fps() { return this.wasm._mien_fap_decoder_fps(this.handle); }
  destroy() {
    this.wasm._mien_fap_decoder_destroy(this.handle);
    this.handle = 0;
  }
}

// The packets of a length-prefixed stream file (`mien fap encode`: unsigned LEB128 lengths).
export function streamPackets(bytes) {
  const packets = [];
  let at = 0;
  while (at < bytes.length) {
    let size = 0, shift = 0, byte;
    do {
      if (at >= bytes.length || shift > 28) throw new Error("web::streamPackets(): packet length, expected an LEB128 varint but got a truncated one");
      byte = bytes[at++];
      size += (byte & 0x7f) * 2 ** shift;
      shift += 7;
    } while (byte & 0x80);
    if (size > bytes.length - at) throw new Error(`web::streamPackets(): packet ${packets.length}, expected ${size} bytes but got ${bytes.length - at}`);
    packets.push(bytes.subarray(at, at + size));
    at += size;
  }
  return packets;
}
