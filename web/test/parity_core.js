// The part of the web tests that runs the same in Node.js and in Chromium: the WebAssembly face
// poses the frames of a FAP stream, and we time it. No Node or DOM API here.
import { FapDecoder, MienFace, streamPackets } from "../mien-face.js";

// wasm: an instantiated mien_face module; mesh, stream: Uint8Array; table: string.
// Returns the decoded frames (mask and values as arrays), the positions of each frame in `poses`
// (all sub-meshes in order, by frame number), and ms per frame (decode + pose: the best mean of
// `passes` timed passes, each timed whole, after the first pass, which collects the results).
export function runParity(wasm, { mesh, table, stream, poses, passes = 5, now }) {
  const face = MienFace.create(wasm, mesh, table);
  const packets = streamPackets(stream);
  const decoder = new FapDecoder(wasm);
  const frames = [];
  const posed = {};
  let count = 0;
  for (const packet of packets) {  // the first pass: results
    const kind = decoder.decode(packet);
    if (kind === "error") throw new Error(decoder.error);
    if (kind !== "frame") continue;
    face.applyFrame(decoder);
    frames.push({ mask: Array.from(decoder.mask), values: Array.from(decoder.values) });
    if (poses.includes(count)) {
      posed[count] = [];
      for (let m = 0; m < face.meshes.length; ++m) for (const x of face.positions(m)) posed[count].push(x);
    }
    ++count;
  }
  let best = Infinity;
  for (let pass = 0; pass < passes; ++pass) {  // the timed passes: the same work, nothing kept
    const start = now();
    for (const packet of packets) {
      if (decoder.decode(packet) === "frame") face.applyFrame(decoder);
    }
    if (count) best = Math.min(best, (now() - start) / count);
  }
  const vertices = face.meshes.reduce((sum, m) => sum + m.vertexCount, 0);
  decoder.destroy();
  face.destroy();
  return { frames, posed, msPerFrame: best, vertices };
}
