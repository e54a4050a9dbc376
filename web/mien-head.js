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
// Sound: the PCM chunks play through Web Audio, and the audio clock picks the frame posed (MienHead).
// Rendering: the native renderer's studio light
// (render/face_renderer.cpp: the same three lights, ambient hemisphere, wrapped diffuse on skin,
// gamma 2.0), lit per vertex; the face fills the canvas; drag (mouse or touch) orbits the camera.

import createMienFaceModule from "./mien_face.mjs";
import { FapDecoder, MienFace } from "./mien-face.js";

// The native renderer's kLighting, in GLSL ES 3.00.
const kLighting = `
uniform vec3 u_camera;
const vec3 kKeyDir = normalize(vec3(-0.45, 0.55, 0.75));
const vec3 kKeyColour = vec3(1.00, 0.97, 0.92) * 1.05;
const vec3 kFillDir = normalize(vec3(0.65, 0.10, 0.70));
const vec3 kFillColour = vec3(0.80, 0.86, 1.00) * 0.38;
const vec3 kRimDir = normalize(vec3(0.20, 0.60, -0.80));
const vec3 kRimColour = vec3(1.0) * 0.35;
const vec3 kSky = vec3(0.32, 0.34, 0.38);
const vec3 kGround = vec3(0.16, 0.14, 0.13);
vec3 diffuse(vec3 dir, vec3 colour, vec3 albedo, vec3 n, float wrap) {
  float ndl = dot(n, dir);
  float lit = max((ndl + wrap) / (1.0 + wrap), 0.0);
  vec3 tint = mix(vec3(1.0), vec3(1.0, 0.55, 0.45), wrap * (1.0 - clamp(ndl * 2.0, 0.0, 1.0)) * 0.8);
  return colour * albedo * lit * tint;
}
vec3 diffuseLight(vec3 albedo, vec3 n, float wrap) {
  return mix(kGround, kSky, 0.5 + 0.5 * n.y) * albedo + diffuse(kKeyDir, kKeyColour, albedo, n, wrap) +
         diffuse(kFillDir, kFillColour, albedo, n, wrap) + diffuse(kRimDir, kRimColour, albedo, n, wrap);
}
vec3 keyHighlight(vec3 n, vec3 h, float specular, float shininess) {
  return kKeyColour * (pow(max(dot(n, h), 0.0), shininess) * specular * step(0.0, dot(n, kKeyDir)));
}
`;

const kVertexShader = `#version 300 es
precision highp float;
${kLighting}
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec3 a_colour;
uniform mat4 u_view_projection;
uniform vec3 u_material;  // wrap, specular, shininess
out vec3 v_lit;
void main() {
  vec3 n = normalize(a_normal);
  vec3 v = normalize(u_camera - a_position);
  v_lit = diffuseLight(a_colour, n, u_material.x) + keyHighlight(n, normalize(kKeyDir + v), u_material.y, u_material.z);
  gl_Position = u_view_projection * vec4(a_position, 1.0);
}`;

const kFragmentShader = `#version 300 es
precision highp float;
in vec3 v_lit;
out vec4 o_colour;
void main() { o_colour = vec4(sqrt(max(v_lit, vec3(0.0))), 1.0); }`;

// Wrap, specular, shininess per role: the native renderer's skin, eye, teeth, tongue and other.
const kMaterials = {
  skin: [0.45, 0.12, 18], left_eye: [0.1, 0.9, 90], right_eye: [0.1, 0.9, 90], upper_teeth: [0.2, 0.35, 40],
  lower_teeth: [0.2, 0.35, 40], tongue: [0.2, 0.25, 20], other: [0.15, 0.06, 12],
};

function compile(gl, type, source) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(`web::MienHead: shader, expected it to compile but got ${gl.getShaderInfoLog(shader)}`);
  return shader;
}

// Column-major 4x4 matrices.
function perspective(fovY, aspect, near, far) {
  const f = 1 / Math.tan(fovY / 2);
  return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / (near - far), -1, 0, 0, (2 * far * near) / (near - far), 0];
}
function lookAt(eye, target) {
  const sub = (a, b) => a.map((x, i) => x - b[i]);
  const norm = (a) => { const l = Math.hypot(...a); return a.map((x) => x / l); };
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  const z = norm(sub(eye, target)), x = norm(cross([0, 1, 0], z)), y = cross(z, x);
  return [x[0], y[0], z[0], 0, x[1], y[1], z[1], 0, x[2], y[2], z[2], 0, -dot(x, eye), -dot(y, eye), -dot(z, eye), 1];
}
function multiply(a, b) {
  const out = new Array(16).fill(0);
  for (let c = 0; c < 4; ++c) for (let r = 0; r < 4; ++r) for (let k = 0; k < 4; ++k) out[c * 4 + r] += a[k * 4 + r] * b[c * 4 + k];
  return out;
}

// The WebGL2 view of a MienFace: buffers per sub-mesh, positions and normals re-sent each frame
// straight from the wasm views.
export class FaceView {
  constructor(canvas, face) {
    const gl = canvas.getContext("webgl2", { antialias: true });
    if (!gl) throw new Error("web::FaceView: canvas, expected a WebGL2 context but got none");
    Object.assign(this, { canvas, gl, face, yaw: 0, pitch: 0 });
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, kVertexShader));
    gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, kFragmentShader));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`web::FaceView: program, expected it to link but got ${gl.getProgramInfoLog(program)}`);
    this.program = program;
    this.uniforms = Object.fromEntries(["u_view_projection", "u_camera", "u_material"].map((n) => [n, gl.getUniformLocation(program, n)]));
    let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    this.parts = face.meshes.map((mesh, m) => {
      const vao = gl.createVertexArray();
      gl.bindVertexArray(vao);
      const buffer = (location, data, usage) => {
        const b = gl.createBuffer();
        gl.bindBuffer(gl.ARRAY_BUFFER, b);
        gl.bufferData(gl.ARRAY_BUFFER, data, usage);
        gl.enableVertexAttribArray(location);
        gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
        return b;
      };
      const positions = face.positions(m);
      const colours = mesh.colors ?? new Float32Array(3 * mesh.vertexCount).map((_, i) => mesh.baseColor[i % 3]);
      const part = {
        vao, count: mesh.triangles.length, material: kMaterials[mesh.role] ?? kMaterials.other,
        positions: buffer(0, positions, gl.DYNAMIC_DRAW), normals: buffer(1, face.normals(m), gl.DYNAMIC_DRAW),
      };
      buffer(2, colours, gl.STATIC_DRAW);
      const indices = gl.createBuffer();
      gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, indices);
      gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, mesh.triangles, gl.STATIC_DRAW);
      if (mesh.role === "skin") {
        for (let i = 0; i < positions.length; ++i) {
          lo[i % 3] = Math.min(lo[i % 3], positions[i]);
          hi[i % 3] = Math.max(hi[i % 3], positions[i]);
        }
      }
      return part;
    });
    gl.bindVertexArray(null);
    this.centre = lo.map((x, i) => (x + hi[i]) / 2);
    this.radius = Math.hypot(...hi.map((x, i) => x - lo[i])) / 2;
    this.orbitByDrag();
  }

  orbitByDrag() {
    let last = null;
    this.canvas.style.touchAction = "none";
    this.canvas.addEventListener("pointerdown", (e) => { last = [e.clientX, e.clientY]; this.canvas.setPointerCapture(e.pointerId); });
    this.canvas.addEventListener("pointerup", () => { last = null; });
    this.canvas.addEventListener("pointermove", (e) => {
      if (!last) return;
      this.yaw -= (e.clientX - last[0]) * 0.01;
      this.pitch = Math.max(-1.2, Math.min(1.2, this.pitch + (e.clientY - last[1]) * 0.01));
      last = [e.clientX, e.clientY];
    });
  }

  // Draws the face as posed now.
  draw() {
    const { gl, canvas, face } = this;
    const width = canvas.clientWidth * devicePixelRatio | 0, height = canvas.clientHeight * devicePixelRatio | 0;
    if (width && height && (canvas.width !== width || canvas.height !== height)) Object.assign(canvas, { width, height });
    gl.viewport(0, 0, canvas.width, canvas.height);
    gl.clearColor(0.09, 0.1, 0.12, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    const fov = 0.5, aspect = canvas.width / Math.max(1, canvas.height);
    // Far enough that the skin's bounding sphere fills the narrower side of the view.
    const distance = this.radius / Math.sin(Math.min(fov, fov * aspect) / 2) * 0.8;
    const eye = [this.centre[0] + distance * Math.sin(this.yaw) * Math.cos(this.pitch), this.centre[1] + distance * Math.sin(this.pitch),
                 this.centre[2] + distance * Math.cos(this.yaw) * Math.cos(this.pitch)];
    const viewProjection = multiply(perspective(fov, aspect, distance / 20, distance * 4), lookAt(eye, this.centre));
    gl.useProgram(this.program);
    gl.uniformMatrix4fv(this.uniforms.u_view_projection, false, viewProjection);
    gl.uniform3fv(this.uniforms.u_camera, eye);
    this.parts.forEach((part, m) => {
      gl.bindBuffer(gl.ARRAY_BUFFER, part.positions);
      gl.bufferSubData(gl.ARRAY_BUFFER, 0, face.positions(m));
      gl.bindBuffer(gl.ARRAY_BUFFER, part.normals);
      gl.bufferSubData(gl.ARRAY_BUFFER, 0, face.normals(m));
      gl.uniform3fv(this.uniforms.u_material, part.material);
      gl.bindVertexArray(part.vao);
      gl.drawElements(gl.TRIANGLES, part.count, gl.UNSIGNED_INT, 0);
    });
    gl.bindVertexArray(null);
  }
}

// Draws now and reads the pixels back in the same task (the drawing buffer is not kept after it):
// {width, height, pixels} with pixels RGBA, bottom row first. For tests and screenshots.
FaceView.prototype.snapshot = function snapshot() {
  this.draw();
  const { gl } = this;
  const pixels = new Uint8Array(gl.drawingBufferWidth * gl.drawingBufferHeight * 4);
  gl.readPixels(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
  return { width: gl.drawingBufferWidth, height: gl.drawingBufferHeight, pixels };
};

// Seconds from the arrival of an utterance's first audio chunk to its sample 0 playing: room for
// the frames, which arrive one period at a time while the audio runs agent/docs/protocol.md's
// audio_lead (0.2 s) ahead, and for the jitter of their arrival.
const kAudioLead = 0.06;
// Seconds a chunk must still have to play for it to be scheduled; the rest of a late chunk (after a
// network stall) is skipped, so the sound stays on the utterance's clock.
const kScheduleMargin = 0.01;
// Packets held until their frame is due: 20 s at 25 fps (a tab the browser stops drawing decodes
// the oldest then, so the stream stays in order).
const kQueueCapacity = 512;

const quote = (text) => JSON.stringify(text.length > 80 ? `${text.slice(0, 80)}...` : text);

// The session of a `mien serve` head in a page. Frames are decoded in order as they become due and
// only the frame due is posed: while an utterance plays, the frame due at heard audio time t (from
// the utterance's sample 0) is speech_start.frame + round(t * fps); otherwise the page clock decides
// (performance.now() against the session clock n / fps, estimated from the earliest arrival of any
// frame, delayed by what the audio path adds), so after a stall the face skips to the frame due,
// and the sound skips what came too late, on the same clock: nothing drifts.
export class MienHead {
  // Loads the wasm module and the face, opens the session and starts drawing; resolves at the
  // server's welcome. options.base: where mien_face.mjs and faces/ are (default: beside this
  // module); options.face: the face's path without extension (default "faces/default");
  // options.session: a session number to resume (agent/docs/protocol.md, Persistence).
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
    const head = new MienHead(canvas, url, wasm, runtime, options);
    await head.opened;
    return head;
  }

  constructor(canvas, url, wasm, face, options = {}) {
    Object.assign(this, {
      face, url, decoder: new FapDecoder(wasm), view: new FaceView(canvas, face), session: options.session ?? null, fps: 25,
      status: "connecting", failure: null, state: null, model: null, emotions: [],
      onword: null, onviseme: null, onstate: null, onevent: null, onerror: null, onstatus: null, onsound: null,
    });
    this.counts = { received: 0, decoded: 0, applied: 0, audioChunks: 0 };
    this.queue = Array.from({ length: kQueueCapacity }, () => ({ packet: null, frame: 0 }));
    // Browsers start a context made without a user gesture suspended: startSound() from a click
    // resumes it. Until then utterances are not heard and their frames follow the page clock.
    this.audio = new AudioContext();
    this.audio.onstatechange = () => this.onsound?.(this.audio.state);
    this.open();
    const loop = (now) => {
      this.step(now);
      this.animation = requestAnimationFrame(loop);
    };
    this.animation = requestAnimationFrame(loop);
  }

  // Opens the WebSocket, resuming this.session when there is one (?session=ID).
  open() {
    const url = new URL(this.url);
    if (this.session !== null) url.searchParams.set("session", String(this.session));
    Object.assign(this, { queueHead: 0, queueSize: 0, nextFrame: 0, shownFrame: -Infinity, dueFrame: -Infinity,
                          clockOffset: -Infinity, utterance: null, spoken: null, clock: "page", audioTime: null, failure: null });
    const socket = new WebSocket(url);
    socket.binaryType = "arraybuffer";
    this.socket = socket;
    this.setStatus("connecting");
    this.opened = new Promise((done, failed) => {
      this.welcomed = done;
      socket.onclose = (event) => {
        if (this.socket !== socket) return;
        const reason = this.status === "connecting"
          ? `web::MienHead.connect(): ${url}, expected a WebSocket session but got ${event.code === 1006 ? "a connection error" : `close code ${event.code}`}`
          : `web::MienHead: connection, expected it open but got it closed (code ${event.code}${event.reason ? `, ${event.reason}` : ""})`;
        this.fail(reason);
        failed(new Error(reason));
      };
    });
    this.opened.catch(() => {});  // reported through onerror and status as well
    socket.onmessage = ({ data }) => {
      if (this.socket === socket) this.receive(data);
    };
  }

  // Resumes the same session after a failure; resolves at the welcome.
  reconnect() {
    if (this.status !== "failed") throw new Error(`web::MienHead.reconnect(): status, expected failed but got ${this.status}`);
    this.open();
    return this.opened;
  }

  setStatus(status, reason = null) {
    this.status = status;
    this.onstatus?.(status, reason);
  }

  // A broken stream or a lost connection: the socket closes, the sound stops, and the page is told
  // why (status "failed", onerror). reconnect() resumes the session.
  fail(reason) {
    if (this.status === "failed" || this.status === "closed") return;
    const socket = this.socket;
    this.socket = null;
    socket?.close();
    this.stopSound();
    this.failure = reason;
    this.setStatus("failed", reason);
    this.onerror?.(reason);
  }

  receive(data) {
    if (typeof data === "string") {
      this.receiveText(data);
      return;
    }
    const packet = new Uint8Array(data);
    if (packet.length >= 4 && packet[0] === 0xff && packet[1] === 0x4d && packet[2] === 0x41 && packet[3] === 0x55) {
      this.receiveAudio(data);  // "\xFFMAU": PCM (agent/docs/protocol.md)
      return;
    }
    // A stream header ("\xFFMFS") or a frame; a frame's number is the session clock's.
    const header = packet.length > 0 && packet[0] === 0xff;
    if (!header) {
      this.clockOffset = Math.max(this.clockOffset, this.nextFrame / this.fps - performance.now() / 1000);
      ++this.counts.received;
    }
    if (this.queueSize === kQueueCapacity) this.decodeDue(Infinity, 1);
    const entry = this.queue[(this.queueHead + this.queueSize++) % kQueueCapacity];
    entry.packet = packet;
    entry.frame = header ? -Infinity : this.nextFrame++;
  }

  receiveText(text) {
    let message;
    try {
      message = JSON.parse(text);
    } catch {
      this.fail(`web::MienHead: server message, expected JSON but got ${quote(text)}`);
      return;
    }
    if (typeof message !== "object" || message === null || typeof message.type !== "string") {
      this.fail(`web::MienHead: server message, expected an object with a type but got ${quote(text)}`);
      return;
    }
    const number = (field, lowest) => Number.isFinite(message[field]) && message[field] >= lowest;
    const expect = (ok, field, what) => ok || this.fail(`web::MienHead: ${message.type}.${field}, expected ${what} but got ${JSON.stringify(message[field])?.slice(0, 80) ?? "nothing"}`);
    switch (message.type) {
      case "welcome":
        if (!expect(number("fps", 0.01), "fps", "a frame rate") || !expect(Number.isInteger(message.session), "session", "a session number")) return;
        Object.assign(this, { fps: message.fps, session: message.session, resumed: message.resumed === true });
        this.setStatus("open");
        this.send({ type: "get_state" });  // the clock's frame number and the model's emotions
        this.welcomed();
        break;
      case "speech_start":
        if (!expect(Number.isInteger(message.frame) && message.frame >= 0, "frame", "a frame number") ||
            !expect(number("sample_rate", 3000), "sample_rate", "a sample rate in Hz") || !expect(number("duration", 0), "duration", "seconds")) return;
        this.stopSound();
        this.anchor(message.frame);
        this.utterance = this.spoken = { id: message.utterance, frame: message.frame, duration: message.duration, sampleRate: message.sample_rate,
                                         start: null, heard: this.audio.state === "running", sources: new Set(), scheduled: 0, skipped: 0, ended: false };
        break;
      case "speech_end":
        if (this.utterance?.id === message.utterance) {
          this.utterance.ended = true;
          if (message.reason !== "done") this.stopSound();
        }
        break;
      case "state":
        if (Number.isInteger(message.frame)) this.anchor(message.frame);
        if (message.emotion) Object.assign(this, { model: message.model, emotions: Object.keys(message.emotion) });
        this.state = message;
        this.onstate?.(message);
        break;
      case "word": this.onword?.(message); break;
      case "viseme": this.onviseme?.(message); break;
      case "error": this.onerror?.(message.error); break;  // a reply to a message: the session goes on
      default: break;
    }
    this.onevent?.(message);
  }

  // The server's number for the next frame (a speech_start's or a state's `frame`): frames already
  // here are renumbered when the count kept here differs (a new connection, frames the server
  // skipped for a slow reader).
  anchor(next) {
    const shift = next - this.nextFrame;
    if (!shift) return;
    for (let i = 0; i < this.queueSize; ++i) this.queue[(this.queueHead + i) % kQueueCapacity].frame += shift;
    this.shownFrame += shift;
    this.clockOffset += shift / this.fps;
    this.nextFrame = next;
  }

  // Schedules a chunk at speech_start's clock: sample s of the utterance plays at start + s / rate.
  receiveAudio(data) {
    ++this.counts.audioChunks;
    if (data.byteLength < 16 || (data.byteLength - 16) % 2) {
      this.fail(`web::MienHead: audio chunk, expected a 16-byte header and 16-bit samples but got ${data.byteLength} bytes`);
      return;
    }
    const header = new DataView(data, 0, 16);
    const u = this.utterance, first = header.getUint32(8, true), rate = header.getUint32(12, true);
    if (!u || u.id !== header.getUint32(4, true) || u.ended) return;  // the rest of an utterance stopped here
    if (rate !== u.sampleRate) {
      this.fail(`web::MienHead: audio chunk sample rate, expected ${u.sampleRate} (speech_start's) but got ${rate}`);
      return;
    }
    if (!u.heard) return;
    const count = (data.byteLength - 16) / 2, now = this.audio.currentTime;
    if (u.start === null) u.start = now + kAudioLead - first / rate;
    const when = u.start + first / rate;
    const skip = Math.min(count, Math.max(0, Math.ceil((now + kScheduleMargin - when) * rate)));
    u.skipped += skip;
    if (skip === count) return;
    const buffer = this.audio.createBuffer(1, count - skip, rate);
    const samples = new Int16Array(data, 16 + 2 * skip, count - skip);  // little-endian, as every browser's host
    const channel = buffer.getChannelData(0);
    for (let i = 0; i < samples.length; ++i) channel[i] = samples[i] / 32768;
    const source = this.audio.createBufferSource();
    source.buffer = buffer;
    source.connect(this.audio.destination);
    source.onended = () => u.sources.delete(source);
    source.start(when + skip / rate);
    u.sources.add(source);
    u.scheduled += count - skip;
  }

  stopSound() {
    for (const source of this.utterance?.sources ?? []) source.stop();
    this.utterance = null;
  }

  // The frame due now (performance.now() in ms), and which clock said so.
  frameDue(now) {
    const u = this.utterance, latency = this.audio.outputLatency || 0;
    const pageFrame = Math.round((now / 1000 + this.clockOffset - kAudioLead - latency) * this.fps);
    this.audioTime = null;
    if (u?.heard && this.audio.state === "running") {
      if (u.start === null) return Math.min(pageFrame, u.frame - 1);  // its sound is not playing yet
      const t = this.audio.currentTime - latency - u.start;
      if (t <= u.duration || !u.ended) {
        this.clock = "audio";
        this.audioTime = t;
        return u.frame + Math.round(t * this.fps);
      }
      this.utterance = null;
    }
    this.clock = "page";
    return pageFrame;
  }

  // Decodes the packets due (at most `limit` of them) in order, and poses the last frame among them.
  decodeDue(due, limit = Infinity) {
    let posed = false;
    for (; this.queueSize && limit > 0; --limit) {
      const entry = this.queue[this.queueHead];
      if (entry.frame > due) break;
      this.queueHead = (this.queueHead + 1) % kQueueCapacity;
      --this.queueSize;
      const kind = this.decoder.decode(entry.packet);
      entry.packet = null;
      if (kind === "error") {
        this.fail(`web::MienHead: FAP stream: ${this.decoder.error}`);
        return;
      }
      if (kind === "frame") {
        ++this.counts.decoded;
        this.shownFrame = entry.frame;
        posed = true;
      }
    }
    if (posed) {
      this.face.applyFrame(this.decoder);
      ++this.counts.applied;
    }
  }

  step(now) {
    if (this.status === "open") {
      this.dueFrame = this.frameDue(now);
      this.decodeDue(this.dueFrame);
    }
    this.view.draw();
  }

  // What the tests and a debugging page read: the frame posed, the one due and the newest received, the clock that chose
  // it (audio time in seconds from the utterance's sample 0 as heard, or null), frame and audio
  // counts, the sound's state, and the last utterance's sound (seconds scheduled and skipped).
  stats() {
    const u = this.spoken;
    return {
      status: this.status, session: this.session, fps: this.fps, clock: this.clock, audioTime: this.audioTime, frameShown: this.shownFrame,
      frameDue: this.dueFrame, frameNewest: this.nextFrame - 1, framesReceived: this.counts.received, framesDecoded: this.counts.decoded, framesPosed: this.counts.applied,
      framesQueued: this.queueSize, audioChunks: this.counts.audioChunks, sound: this.audio.state, outputLatency: this.audio.outputLatency || 0,
      utterance: u && { id: u.id, frame: u.frame, duration: u.duration, start: u.start, heard: u.heard, scheduledSeconds: u.scheduled / u.sampleRate,
                        skippedSeconds: u.skipped / u.sampleRate, ended: u.ended },
    };
  }

  get frames() { return this.counts.decoded; }
  get audioChunks() { return this.counts.audioChunks; }

  // Resumes the audio context; call it from a user gesture (a click), as browsers require.
  startSound() { return this.audio.resume(); }

  send(message) {
    if (this.status !== "open") throw new Error(`web::MienHead: send, expected an open session but got status ${this.status}`);
    this.socket.send(JSON.stringify(message));
  }
  say(text) { this.send({ type: "say", text }); }
  event(name, values = {}) { this.send({ type: "event", name, values }); }
  setEmotion(emotions, arousal) { this.send({ type: "set_emotion", emotions, ...(arousal === undefined ? {} : { arousal }) }); }
  setLiveliness(values) { this.send({ type: "set_liveliness", ...values }); }
  gesture(name) { this.send({ type: "gesture", name }); }
  interrupt() { this.send({ type: "interrupt" }); }
  getState() { this.send({ type: "get_state" }); }
  close() {
    cancelAnimationFrame(this.animation);
    this.setStatus("closed");
    const socket = this.socket;
    this.socket = null;
    socket?.close();
    this.stopSound();
    this.audio.close();
  }
}
