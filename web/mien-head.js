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
// Frames are posed as they arrive. Rendering: the native renderer's studio light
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
    const head = new MienHead(canvas, url, wasm, runtime);
    await head.opened;
    return head;
  }

  constructor(canvas, url, wasm, face) {
    Object.assign(this, { face, decoder: new FapDecoder(wasm), view: new FaceView(canvas, face), frames: 0, audioChunks: 0, session: null,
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
