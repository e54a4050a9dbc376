// mien's head in a web page: the face runtime in WebAssembly (mien-face.js), drawn with WebGL2, fed
// by a `mien serve` session (agent/docs/protocol.md). One ES module, no build step.
//
//   import { MienHead } from "./mien-head.js";
//   const head = await MienHead.connect(canvas, "ws://127.0.0.1:8765/");
//   head.onword = (word) => console.log(word.text);
//   head.say("Hello [joy 0.8] there!");
//
// connect() loads mien_face.mjs / .wasm and the face (faces/default.mesh and .table: `mien serve
// --web` serves them, web/stage-site assembles them) from beside this file unless told otherwise.
// Frames are posed as they arrive. Rendering: web/mien-renderer.js, the native renderer's look from
// the same shader files (shaders/, render/shaders/ staged); the face fills the canvas; drag (mouse
// or touch) orbits the camera.

import createMienFaceModule from "./mien_face.mjs";
import { FapDecoder, MienFace } from "./mien-face.js";
import { FaceView } from "./mien-renderer.js";

export { FaceView };

export class MienHead {
  // Loads the wasm module and the face, opens the session and starts drawing. options.base: where
  // mien_face.mjs and faces/ are (default: beside this module); options.face: the face's path
  // without extension (default "faces/default").
  static async connect(canvas, url, options = {}) {
    const base = options.base ?? new URL(".", import.meta.url);
    const face = options.face ?? "faces/default";
    const fetchBytes = async (path) => {
      const response = await fetch(new URL(path, base));
      if (!response.ok) throw new Error(`web::MienHead.connect(): ${path}, expected 200 but got ${response.status}`);
      return new Uint8Array(await response.arrayBuffer());
    };
    const wasm = await createMienFaceModule();
    const runtime = MienFace.create(wasm, await fetchBytes(`${face}.mesh`), await fetchBytes(`${face}.table`));
    const view = await FaceView.create(canvas, runtime, new URL("shaders/", base));
    const head = new MienHead(canvas, url, wasm, runtime, view);
    await head.opened;
    return head;
  }

  constructor(canvas, url, wasm, face, view) {
    Object.assign(this, { face, decoder: new FapDecoder(wasm), view, frames: 0, audioChunks: 0, session: null,
                          onword: null, onviseme: null, onstate: null, onevent: null, onerror: null });
    this.socket = new WebSocket(url);
    this.socket.binaryType = "arraybuffer";
    this.opened = new Promise((done, failed) => {
      this.socket.onopen = () => done();
      this.socket.onerror = () => failed(new Error(`web::MienHead.connect(): ${url}, expected a WebSocket session but got a connection error`));
    });
    this.socket.onclose = () => this.onerror?.("disconnected");
    this.socket.onmessage = ({ data }) => this.receive(data);
    const loop = () => {
      this.view.draw();
      this.animation = requestAnimationFrame(loop);
    };
    this.animation = requestAnimationFrame(loop);
  }

  receive(data) {
    if (typeof data === "string") {
      const message = JSON.parse(data);
      if (message.type === "welcome") this.session = message.session;
      else if (message.type === "word") this.onword?.(message);
      else if (message.type === "viseme") this.onviseme?.(message);
      else if (message.type === "state") this.onstate?.(message);
      else if (message.type === "error") this.onerror?.(message.error);
      this.onevent?.(message);
      return;
    }
    const packet = new Uint8Array(data);
    if (packet[0] === 0xff && packet[1] === 0x4d && packet[2] === 0x41 && packet[3] === 0x55) {
      ++this.audioChunks;  // "\xFFMAU": PCM (agent/docs/protocol.md); playback is not part of this module yet
      return;
    }
    const kind = this.decoder.decode(packet);
    if (kind === "error") this.onerror?.(this.decoder.error);
    else if (kind === "frame") {
      this.face.applyFrame(this.decoder);
      this.view.faps = this.decoder.values;
      ++this.frames;
    }
  }

  send(message) { this.socket.send(JSON.stringify(message)); }
  say(text) { this.send({ type: "say", text }); }
  event(name, values = {}) { this.send({ type: "event", name, values }); }
  setEmotion(emotions, arousal) { this.send({ type: "set_emotion", emotions, ...(arousal === undefined ? {} : { arousal }) }); }
  setLiveliness(values) { this.send({ type: "set_liveliness", ...values }); }
  gesture(name) { this.send({ type: "gesture", name }); }
  interrupt() { this.send({ type: "interrupt" }); }
  close() {
    cancelAnimationFrame(this.animation);
    this.socket.close();
  }
}
