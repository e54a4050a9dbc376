// The WebGL2 view of a MienFace (web/mien-face.js): the native renderer's look, drawn by the same
// GLSL. render/shaders/ (lighting.glsl, face.vert, face.frag; web/stage-site copies them to
// shaders/ beside this module) is compiled as `#version 300 es` with `precision highp float;` and
// the MATERIAL define, as render/face_renderer.cpp compiles it as `#version 330 core`. What the
// native renderer prepares on the CPU is done here the same way: materials by role, the eye frames
// and painted irises, the lip tint of an unpainted skin, the mouth bowl, culling of closed parts,
// the key light's shadow map and its bake into each vertex, and the portrait framing (render/camera.cpp's frameFace). One ES
// module, no build step.
//
//   const renderer = await MienRenderer.create(canvas.getContext("webgl2"), face);
//   renderer.upload(faps);
//   renderer.draw(renderer.defaultCamera(), [canvas.width, canvas.height]);
//
// FaceView wraps it for a page: the canvas sized to its element, the face filling it, orbit by drag.

// face_renderer.cpp's Material numbers.
const kSkin = 0, kEye = 1, kTeeth = 2, kTongue = 3, kCavity = 4, kOther = 5, kPaintedEye = 6, kSkinPerPixel = 7, kShadowPass = 8, kShadowBake = 9;
const kMaterialCount = 10;
const kRoleMaterial = { skin: kSkin, left_eye: kEye, right_eye: kEye, upper_teeth: kTeeth, lower_teeth: kTeeth, tongue: kTongue, other: kOther };
const kShadowMapSize = 512;
// The shadow bake's target: one RGBA8 texel per vertex, kBakeWidth wide (face.vert's kBakeWidth).
const kBakeWidth = 256, kKeyVisibilityLocation = 5;
// The procedural eye (face_renderer.h): iris radius 0.48, neutral pupil 0.2, in eye-frame units.
const kProceduralIris = 0.48, kProceduralPupil = 0.2, kPupilMin = 0.1, kPupilMax = 0.95;

// render::Look's defaults, linear RGB.
export const kDefaultLook = { background: [0.30, 0.32, 0.35], iris: [0.16, 0.30, 0.45], cavity: [0.045, 0.008, 0.010], perPixelSkin: false };

const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const length = (a) => Math.hypot(a[0], a[1], a[2]);
const normalize = (a) => scale(a, 1 / length(a));
const smoothstep = (e0, e1, x) => { const t = Math.min(Math.max((x - e0) / (e1 - e0), 0), 1); return t * t * (3 - 2 * t); };

// sRGB's encoding of a linear colour (render::srgbEncode).
export function srgbEncode(linear) {
  return linear.map((v) => { const c = Math.min(Math.max(v, 0), 1); return c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055; });
}

// Column-major 4x4 matrices, as glm builds them.
function perspective(fovY, aspect, near, far) {
  const f = 1 / Math.tan(fovY / 2);
  return [f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / (near - far), -1, 0, 0, (2 * far * near) / (near - far), 0];
}
function lookAt(eye, target, up) {
  const f = normalize(sub(target, eye)), s = normalize(cross(f, up)), u = cross(s, f);
  return [s[0], u[0], -f[0], 0, s[1], u[1], -f[1], 0, s[2], u[2], -f[2], 0, -dot(s, eye), -dot(u, eye), dot(f, eye), 1];
}
function multiply(a, b) {
  const out = new Float32Array(16);
  for (let c = 0; c < 4; ++c) for (let r = 0; r < 4; ++r) { let sum = 0; for (let k = 0; k < 4; ++k) sum += a[k * 4 + r] * b[c * 4 + k]; out[c * 4 + r] = sum; }
  return out;
}

function bounds(arrays) {
  const low = [Infinity, Infinity, Infinity], high = [-Infinity, -Infinity, -Infinity];
  for (const p of arrays) for (let i = 0; i < p.length; ++i) { low[i % 3] = Math.min(low[i % 3], p[i]); high[i % 3] = Math.max(high[i % 3], p[i]); }
  return { low, high };
}

// render/camera.cpp's frameFace(): a portrait framing from the feature points. {eye, target, up,
// fovY, near, far}, model units and radians.
export function frameFace(face, aspect = 1) {
  const skin = face.meshes.findIndex((m) => m.role === "skin");
  let { low, high } = bounds(skin >= 0 ? [face.restPositions[skin]] : face.restPositions);
  if (low[0] > high[0]) { low = [-1, -1, -1]; high = [1, 1, 1]; }
  const leftPupil = face.fdp(3, 5), rightPupil = face.fdp(3, 6), chin = face.fdp(2, 1), skullTop = face.fdp(11, 4), hairline = face.fdp(11, 1);
  let centreX = 0.5 * (low[0] + high[0]), bottom = low[1], top = high[1];
  if (leftPupil && rightPupil) centreX = 0.5 * (leftPupil[0] + rightPupil[0]);
  if (chin) bottom = chin[1];
  if (skullTop) top = skullTop[1];
  else if (hairline && chin) top = hairline[1] + (hairline[1] - chin[1]) / 3;
  if (top <= bottom) { bottom = low[1]; top = high[1]; }
  const height = top - bottom, halfHeight = 0.5 * height * 1.18, halfWidth = 0.5 * (high[0] - low[0]) * 1.1;
  const centreY = 0.5 * (top + bottom) - 0.02 * height;
  const fovY = 0.44, tanHalf = Math.tan(0.5 * fovY);
  const fit = Math.max(halfHeight, halfWidth / Math.max(aspect, 1e-3));
  const distance = fit / tanHalf + (high[2] - 0.5 * (low[2] + high[2]));
  const target = [centreX, centreY, 0.5 * (low[2] + high[2])];
  const depth = Math.max(high[2] - low[2], height);
  return { eye: add(target, [0, 0, distance]), target, up: [0, 1, 0], fovY, near: Math.max(distance - 2 * depth, 0.02 * distance), far: distance + 2 * depth };
}

// The camera turned about its target (render::Camera::orbited): yaw about +y, then pitch.
export function orbit(camera, yaw, pitch) {
  const offset = sub(camera.eye, camera.target), distance = length(offset);
  const azimuth = Math.atan2(offset[0], offset[2]) + yaw;
  const elevation = Math.min(Math.max(Math.asin(Math.min(Math.max(offset[1] / distance, -1), 1)) + pitch, -1.45), 1.45);
  return { ...camera, up: [0, 1, 0], eye: add(camera.target, scale([Math.cos(elevation) * Math.sin(azimuth), Math.sin(elevation), Math.cos(elevation) * Math.cos(azimuth)], distance)) };
}

// face_renderer.cpp's eyeFrame(): each eye vertex as a unit direction in the eye's frame (+z from
// the eyeball's centre through its pupil feature point).
function eyeFrame(face, m) {
  const p = face.restPositions[m];
  const { low, high } = bounds([p]);
  const centre = scale(add(low, high), 0.5);
  const radius = 0.5 * Math.max(high[0] - low[0], high[1] - low[1], high[2] - low[2]);
  let axis = [0, 0, 1];
  const pupil = face.meshes[m].role === "left_eye" ? face.fdp(3, 5) : face.fdp(3, 6);
  if (pupil) {
    const towards = sub(pupil, centre);
    if (length(towards) > 1e-6 && length(towards) < 1.5 * length(sub(high, low)) && normalize(towards)[2] > 0.5) axis = normalize(towards);
  }
  const side = normalize(cross([0, 1, 0], axis)), up = cross(axis, side);
  const local = new Float32Array(p.length);
  for (let i = 0; i < p.length; i += 3) {
    const d = [p[i] - centre[0], p[i + 1] - centre[1], p[i + 2] - centre[2]];
    const l = length(d), u = l > 0 ? scale(d, 1 / l) : [0, 0, 0];
    local.set([dot(u, side), dot(u, up), dot(u, axis)], i);
  }
  return { local, radius };
}

// face_renderer.cpp's paintedIris(): the mean paint of the iris ring.
function paintedIris(local, colours, pupil, iris, fallback) {
  const sum = [0, 0, 0];
  let count = 0;
  for (let i = 0; i < local.length; i += 3) {
    const r = Math.hypot(local[i], local[i + 1]);
    if (local[i + 2] > 0 && r > pupil * 1.05 && r < iris * 0.95) { for (let c = 0; c < 3; ++c) sum[c] += colours[i + c]; ++count; }
  }
  return count > 0 ? scale(sum, 1 / count) : fallback;
}

// face_renderer.cpp's lipWeights(): how much each vertex of an unpainted skin belongs to the lips.
function lipWeights(face, positions) {
  const upper = face.fdp(8, 1), lower = face.fdp(8, 2), left = face.fdp(8, 3), right = face.fdp(8, 4);
  if (!upper || !lower || !left || !right) return null;
  const halfWidth = 0.5 * Math.abs(left[0] - right[0]);
  const halfHeight = Math.max(0.5 * Math.abs(upper[1] - lower[1]), 0.05 * halfWidth);
  if (halfWidth <= 0) return null;
  const centre = [0.5 * (left[0] + right[0]), 0.5 * (upper[1] + lower[1])];
  const frontZ = Math.min(upper[2], lower[2]) - 0.5 * halfWidth;
  const weights = new Float32Array(positions.length / 3);
  for (let v = 0; v < weights.length; ++v) {
    if (positions[3 * v + 2] < frontZ) continue;
    const r = Math.hypot((positions[3 * v] - centre[0]) / (halfWidth * 1.02), (positions[3 * v + 1] - centre[1]) / (halfHeight * 1.1));
    weights[v] = 1 - smoothstep(0.75, 1.05, r);
  }
  return weights;
}

// face_renderer.cpp's closedOutward(): every edge used once each way and a positive volume.
function closedOutward(positions, triangles) {
  if (!triangles.length) return false;
  const edges = new Float64Array(triangles.length), reversed = new Float64Array(triangles.length);
  const key = (a, b) => a * 4294967296 + b;
  let volume = 0;
  for (let t = 0; t < triangles.length; t += 3) {
    for (let i = 0; i < 3; ++i) {
      const a = triangles[t + i], b = triangles[t + (i + 1) % 3];
      edges[t + i] = key(a, b);
      reversed[t + i] = key(b, a);
    }
    const p = (k) => [positions[3 * triangles[t + k]], positions[3 * triangles[t + k] + 1], positions[3 * triangles[t + k] + 2]];
    volume += dot(p(0), cross(p(1), p(2)));
  }
  edges.sort();
  reversed.sort();
  for (let i = 0; i < edges.length; ++i) if (edges[i] !== reversed[i] || (i > 0 && edges[i] === edges[i - 1])) return false;
  return volume > 0;
}

// face_renderer.cpp's makeBowl(): an open-fronted half-ellipsoid seen from inside.
function makeBowl(centre, radii) {
  const rings = 12, segments = 24, positions = [], normals = [], triangles = [];
  for (let ring = 0; ring <= rings; ++ring) {
    const polar = 0.5 * Math.PI * ring / rings;
    for (let segment = 0; segment <= segments; ++segment) {
      const azimuth = 2 * Math.PI * segment / segments;
      const unit = [Math.cos(polar) * Math.cos(azimuth), Math.cos(polar) * Math.sin(azimuth), -Math.sin(polar)];
      positions.push(...add(centre, [unit[0] * radii[0], unit[1] * radii[1], unit[2] * radii[2]]));
      normals.push(...scale(normalize([unit[0] / radii[0], unit[1] / radii[1], unit[2] / radii[2]]), -1));
    }
  }
  const at = (r, s) => r * (segments + 1) + s;
  for (let ring = 0; ring < rings; ++ring) {
    for (let segment = 0; segment < segments; ++segment) {
      triangles.push(at(ring, segment), at(ring + 1, segment), at(ring + 1, segment + 1));
      triangles.push(at(ring, segment), at(ring + 1, segment + 1), at(ring, segment + 1));
    }
  }
  return { positions: new Float32Array(positions), normals: new Float32Array(normals), triangles: new Uint32Array(triangles) };
}

// The shader files, fetched from `base` (a URL, or a path relative to this module; default: shaders/
// beside it).
export async function loadShaders(base = "./shaders/") {
  const folder = new URL(base, import.meta.url);
  const get = async (name) => {
    const response = await fetch(new URL(name, folder));
    if (!response.ok) throw new Error(`web::loadShaders(): ${name}, expected 200 but got ${response.status}`);
    return response.text();
  };
  const [lighting, vertex, fragment] = await Promise.all(["lighting.glsl", "face.vert", "face.frag"].map(get));
  return { lighting, vertex, fragment };
}

function compile(gl, type, source, name) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, source);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(`web::MienRenderer: shader ${name}, expected it to compile but got ${gl.getShaderInfoLog(shader)}`);
  return shader;
}

export class MienRenderer {
  // gl: a WebGL2 context; face: a MienFace in its rest pose (not yet applied); look: kDefaultLook's
  // fields to change.
  static async create(gl, face, look = {}, shaders = null) {
    return new MienRenderer(gl, face, shaders ?? (await loadShaders()), look);
  }

  constructor(gl, face, shaders, look = {}) {
    Object.assign(this, { gl, face, look: { ...kDefaultLook, ...look } });
    face.restPositions ??= face.meshes.map((_, m) => face.positions(m).slice());
    this.programs = [];
    for (let material = 0; material < kMaterialCount; ++material) {
      const prelude = `#version 300 es\nprecision highp float;\n#define MATERIAL ${material}\n`;
      const program = gl.createProgram();
      gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, prelude + shaders.lighting + shaders.vertex, `face.vert ${material}`));
      gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, prelude + shaders.lighting + shaders.fragment, `face.frag ${material}`));
      gl.linkProgram(program);
      if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`web::MienRenderer: program ${material}, expected it to link but got ${gl.getProgramInfoLog(program)}`);
      const uniforms = {};
      for (const name of ["u_view_projection", "u_camera", "u_iris", "u_cavity", "u_mouth", "u_mouth_depth", "u_pupil", "u_pupil_rest",
                          "u_shadow_sphere", "u_shadow_map", "u_shadow_texel", "u_shadow_offset", "u_bake_rows"]) uniforms[name] = gl.getUniformLocation(program, name);
      this.programs.push({ program, uniforms });
    }

    let fapu = null;
    try { fapu = face.fapu(); } catch { fapu = null; }
    this.meshes = face.meshes.map((mesh, m) => {
      let material = kRoleMaterial[mesh.role] ?? kOther;
      const rest = face.restPositions[m];
      const painted = mesh.colors && mesh.colors.length === rest.length;
      let local = null, radius = 0, pupilRest = kProceduralPupil, pupilScale = kProceduralIris / 1024, iris = this.look.iris, colours;
      if (material === kEye) ({ local, radius } = eyeFrame(face, m));
      if (painted) {
        colours = mesh.colors;
        if (material === kEye) {
          material = kPaintedEye;
          const irisd0 = (fapu?.irisd ?? 0) * 1024;
          pupilScale = 0;
          if (irisd0 > 0 && radius > 0) {
            pupilRest = irisd0 / 6 / radius;
            pupilScale = fapu.irisd / 2 / radius;
            iris = paintedIris(local, colours, pupilRest, irisd0 / 2 / radius, this.look.iris);
          }
        }
      } else {
        colours = new Float32Array(rest.length).map((_, i) => mesh.baseColor[i % 3]);
        const lips = material === kSkin ? lipWeights(face, rest) : null;
        if (lips) {
          const tint = [0.86, 0.52, 0.52];
          for (let v = 0; v < lips.length; ++v) for (let c = 0; c < 3; ++c) colours[3 * v + c] *= 1 + (tint[c] - 1) * lips[v];
        }
      }
      const gpu = this.makeMesh(face.positions(m), face.normals(m), mesh.triangles, local, colours);
      const isEye = material === kEye || material === kPaintedEye;
      const cull = material === kSkin || isEye || closedOutward(rest, mesh.triangles);
      if (material === kSkin && this.look.perPixelSkin) material = kSkinPerPixel;
      return { ...gpu, material, cull, pupil: pupilRest, pupilRest, pupilScale, iris, leftEye: mesh.role === "left_eye" };
    });

    // The mouth bowl and the inner-mouth shadow (face_renderer.cpp's constructor).
    this.mouth = [0, 0, 0];
    this.mouthDepth = 0;
    this.bowl = null;
    const cornerLeft = face.fdp(8, 3), cornerRight = face.fdp(8, 4);
    if (cornerLeft && cornerRight) {
      const mouthWidth = Math.abs(cornerLeft[0] - cornerRight[0]);
      const mouth = scale(add(cornerLeft, cornerRight), 0.5);
      const upper = face.fdp(8, 1), lower = face.fdp(8, 2);
      if (upper && lower) mouth[2] = Math.max(upper[2], lower[2]);
      this.mouth = mouth;
      this.mouthDepth = Math.max(0.6 * mouthWidth, 1e-4);
      const bowl = makeBowl([mouth[0], mouth[1] - 0.1 * mouthWidth, mouth[2] - 0.5 * mouthWidth], scale([0.4, 0.4, 0.5], mouthWidth));
      this.bowl = { ...this.makeMesh(bowl.positions, bowl.normals, bowl.triangles, null, new Float32Array(bowl.positions.length).map((_, i) => this.look.cavity[i % 3])),
                    material: kCavity, cull: false, rest: bowl, positions: bowl.positions.slice(), normals: bowl.normals.slice(), rotation: null };
    }

    // The key light's shadow map over the bounding sphere of the model at rest, with a margin of 2 %.
    const { low, high } = bounds(face.restPositions);
    const shadowSphere = low[0] <= high[0] ? [...scale(add(low, high), 0.5), Math.max(0.5 * length(sub(high, low)) * 1.02, 1e-6)] : [0, 0, 0, 1];
    const shadowOffset = 3 * 2 * shadowSphere[3] / kShadowMapSize;
    const shadowDepth = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, shadowDepth);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.DEPTH_COMPONENT24, kShadowMapSize, kShadowMapSize, 0, gl.DEPTH_COMPONENT, gl.UNSIGNED_INT, null);
    for (const [name, value] of [[gl.TEXTURE_MIN_FILTER, gl.LINEAR], [gl.TEXTURE_MAG_FILTER, gl.LINEAR], [gl.TEXTURE_WRAP_S, gl.CLAMP_TO_EDGE],
                                 [gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE], [gl.TEXTURE_COMPARE_MODE, gl.COMPARE_REF_TO_TEXTURE], [gl.TEXTURE_COMPARE_FUNC, gl.LEQUAL]]) gl.texParameteri(gl.TEXTURE_2D, name, value);
    gl.bindTexture(gl.TEXTURE_2D, null);
    const shadowFbo = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, shadowFbo);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.DEPTH_ATTACHMENT, gl.TEXTURE_2D, shadowDepth, 0);
    gl.drawBuffers([gl.NONE]);
    const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    if (status !== gl.FRAMEBUFFER_COMPLETE) throw new Error(`web::MienRenderer: shadow map framebuffer, expected FRAMEBUFFER_COMPLETE but got ${status}`);
    // The key light's depth pass, once, of the rest pose (render/face_renderer.h).
    gl.bindFramebuffer(gl.FRAMEBUFFER, shadowFbo);
    gl.viewport(0, 0, kShadowMapSize, kShadowMapSize);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.disable(gl.CULL_FACE);
    gl.clear(gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.POLYGON_OFFSET_FILL);
    gl.polygonOffset(1.5, 2.0);
    const shadow = this.programs[kShadowPass];
    gl.useProgram(shadow.program);
    gl.uniform4fv(shadow.uniforms.u_shadow_sphere, shadowSphere);
    for (const mesh of this.meshes) {
      gl.bindVertexArray(mesh.vao);
      gl.drawElements(gl.TRIANGLES, mesh.count, gl.UNSIGNED_INT, 0);
    }
    gl.disable(gl.POLYGON_OFFSET_FILL);

    // The bake: each vertex's key visibility filtered from the map, one point per vertex into an
    // RGBA8 target, read back and kept as the vertex attribute a_key_visibility (face_renderer.cpp).
    const bakeRows = Math.max(1, ...this.meshes.map((mesh) => Math.ceil(mesh.vertices / kBakeWidth)));
    const bakeColour = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, bakeColour);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, kBakeWidth, bakeRows, 0, gl.RGBA, gl.UNSIGNED_BYTE, null);
    const bakeFbo = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, bakeFbo);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, bakeColour, 0);
    gl.drawBuffers([gl.COLOR_ATTACHMENT0]);
    const bakeStatus = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
    if (bakeStatus !== gl.FRAMEBUFFER_COMPLETE) throw new Error(`web::MienRenderer: shadow bake framebuffer, expected FRAMEBUFFER_COMPLETE but got ${bakeStatus}`);
    gl.viewport(0, 0, kBakeWidth, bakeRows);
    gl.disable(gl.DEPTH_TEST);
    gl.disable(gl.BLEND);
    gl.bindTexture(gl.TEXTURE_2D, shadowDepth);
    const bake = this.programs[kShadowBake];
    gl.useProgram(bake.program);
    gl.uniform4fv(bake.uniforms.u_shadow_sphere, shadowSphere);
    gl.uniform1i(bake.uniforms.u_shadow_map, 0);
    gl.uniform1f(bake.uniforms.u_shadow_texel, 1 / kShadowMapSize);
    gl.uniform1f(bake.uniforms.u_shadow_offset, shadowOffset);
    gl.uniform1f(bake.uniforms.u_bake_rows, bakeRows);
    for (const mesh of this.meshes) {
      const rows = Math.ceil(mesh.vertices / kBakeWidth);
      gl.bindVertexArray(mesh.vao);
      gl.drawArrays(gl.POINTS, 0, mesh.vertices);
      const baked = new Uint8Array(rows * kBakeWidth * 4);
      gl.readPixels(0, 0, kBakeWidth, rows, gl.RGBA, gl.UNSIGNED_BYTE, baked);
      gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
      gl.bufferData(gl.ARRAY_BUFFER, baked.subarray(0, mesh.vertices * 4), gl.STATIC_DRAW);
      gl.enableVertexAttribArray(kKeyVisibilityLocation);
      gl.vertexAttribPointer(kKeyVisibilityLocation, 1, gl.UNSIGNED_BYTE, true, 4, 0);
    }
    gl.bindTexture(gl.TEXTURE_2D, null);
    gl.enable(gl.DEPTH_TEST);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.bindVertexArray(null);
    for (const texture of [shadowDepth, bakeColour]) gl.deleteTexture(texture);
    for (const framebuffer of [shadowFbo, bakeFbo]) gl.deleteFramebuffer(framebuffer);
  }

  makeMesh(positions, normals, triangles, local, colours) {
    const { gl } = this;
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const attribute = (location, data, usage) => {
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, data, usage);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
      return buffer;
    };
    const mesh = { vao, count: triangles.length, vertices: positions.length / 3, positionBuffer: attribute(0, positions, gl.DYNAMIC_DRAW), normalBuffer: attribute(1, normals, gl.DYNAMIC_DRAW) };
    attribute(4, positions, gl.STATIC_DRAW);  // the rest pose, where the shadow map saw each point
    if (local) attribute(2, local, gl.STATIC_DRAW);
    else gl.disableVertexAttribArray(2);
    attribute(3, colours, gl.STATIC_DRAW);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer());
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, triangles, gl.STATIC_DRAW);
    return mesh;
  }

  defaultCamera(aspect = 1) { return frameFace(this.face, aspect); }

  // render::FaceRenderer::setPupilDilation: FAPs 29 and 30 in IRISD.
  setPupilDilation(left, right) {
    for (const mesh of this.meshes) {
      if (mesh.material !== kEye && mesh.material !== kPaintedEye) continue;
      const value = mesh.leftEye ? left : right;
      const iris = mesh.material === kEye ? kProceduralIris : mesh.pupilRest * 3;
      const pupil = mesh.pupilRest + (Number.isFinite(value) ? value : 0) * mesh.pupilScale;
      mesh.pupil = Math.min(Math.max(pupil, kPupilMin * iris), kPupilMax * iris);
    }
  }

  // Sends the face's pose as posed now (positions, normals, the bowl's head turn) and, when given
  // the frame's 68 FAP values, its pupils (FAPs 29 and 30).
  upload(faps = null) {
    const { gl, face } = this;
    this.meshes.forEach((mesh, m) => {
      gl.bindBuffer(gl.ARRAY_BUFFER, mesh.positionBuffer);
      gl.bufferSubData(gl.ARRAY_BUFFER, 0, face.positions(m));
      gl.bindBuffer(gl.ARRAY_BUFFER, mesh.normalBuffer);
      gl.bufferSubData(gl.ARRAY_BUFFER, 0, face.normals(m));
    });
    if (faps) this.setPupilDilation(faps[28], faps[29]);
    const bowl = this.bowl;
    if (!bowl) return;
    const { rotation: r, pivot } = face.headPose();
    if (bowl.rotation && r.every((x, i) => x === bowl.rotation[i])) return;
    bowl.rotation = Float32Array.from(r);
    const turn = (out, source, offset) => {
      for (let i = 0; i < source.length; i += 3) {
        const d = offset ? [source[i] - pivot[0], source[i + 1] - pivot[1], source[i + 2] - pivot[2]] : [source[i], source[i + 1], source[i + 2]];
        for (let row = 0; row < 3; ++row) out[i + row] = (offset ? pivot[row] : 0) + r[row] * d[0] + r[3 + row] * d[1] + r[6 + row] * d[2];
      }
    };
    turn(bowl.positions, bowl.rest.positions, true);
    turn(bowl.normals, bowl.rest.normals, false);
    gl.bindBuffer(gl.ARRAY_BUFFER, bowl.positionBuffer);
    gl.bufferSubData(gl.ARRAY_BUFFER, 0, bowl.positions);
    gl.bindBuffer(gl.ARRAY_BUFFER, bowl.normalBuffer);
    gl.bufferSubData(gl.ARRAY_BUFFER, 0, bowl.normals);
  }

  // render::FaceRenderer::draw: the face into `framebuffer` (null: the canvas) over its
  // viewport [width, height].
  draw(camera, viewport, framebuffer = null) {
    const { gl } = this;
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.cullFace(gl.BACK);
    gl.frontFace(gl.CCW);
    gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
    gl.viewport(0, 0, viewport[0], viewport[1]);

    const background = srgbEncode(this.look.background);
    gl.clearColor(background[0], background[1], background[2], 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    const aspect = viewport[1] > 0 ? viewport[0] / viewport[1] : 1;
    const viewProjection = multiply(perspective(camera.fovY, aspect, camera.near, camera.far), lookAt(camera.eye, camera.target, camera.up));
    let bound = -1;
    const drawMesh = (mesh) => {
      const { program, uniforms: u } = this.programs[mesh.material];
      if (mesh.material !== bound) {
        bound = mesh.material;
        gl.useProgram(program);
        gl.uniformMatrix4fv(u.u_view_projection, false, viewProjection);
        gl.uniform3fv(u.u_camera, camera.eye);
        gl.uniform3fv(u.u_iris, this.look.iris);
        gl.uniform3fv(u.u_cavity, this.look.cavity);
        gl.uniform3fv(u.u_mouth, this.mouth);
        gl.uniform1f(u.u_mouth_depth, this.mouthDepth);
      }
      if (mesh.material === kEye || mesh.material === kPaintedEye) {
        gl.uniform1f(u.u_pupil, mesh.pupil);
        gl.uniform1f(u.u_pupil_rest, mesh.pupilRest);
        gl.uniform3fv(u.u_iris, mesh.iris);
      }
      if (mesh.cull) gl.enable(gl.CULL_FACE);
      else gl.disable(gl.CULL_FACE);
      gl.bindVertexArray(mesh.vao);
      gl.drawElements(gl.TRIANGLES, mesh.count, gl.UNSIGNED_INT, 0);
    };
    this.meshes.forEach(drawMesh);
    if (this.bowl) drawMesh(this.bowl);
    gl.bindVertexArray(null);
  }
}

// A canvas showing a MienFace: drawn at the element's size in device pixels, the portrait framing
// turned by dragging (mouse or touch).
export class FaceView {
  // shaderBase: where lighting.glsl, face.vert and face.frag are (default: shaders/ beside this module).
  static async create(canvas, face, shaderBase = undefined, look = {}) {
    const gl = canvas.getContext("webgl2", { antialias: true });
    if (!gl) throw new Error("web::FaceView: canvas, expected a WebGL2 context but got none");
    return new FaceView(canvas, gl, face, await loadShaders(shaderBase), look);
  }

  constructor(canvas, gl, face, shaders, look) {
    Object.assign(this, { canvas, gl, face, yaw: 0, pitch: 0, faps: null });
    this.renderer = new MienRenderer(gl, face, shaders, look);
    let last = null;
    canvas.style.touchAction = "none";
    canvas.addEventListener("pointerdown", (e) => { last = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener("pointerup", () => { last = null; });
    canvas.addEventListener("pointermove", (e) => {
      if (!last) return;
      this.yaw -= (e.clientX - last[0]) * 0.01;
      this.pitch = Math.max(-1.2, Math.min(1.2, this.pitch + (e.clientY - last[1]) * 0.01));
      last = [e.clientX, e.clientY];
    });
  }

  // Draws the face as posed now; `faps` (the frame's 68 values) sets the pupils.
  draw(faps = this.faps) {
    const { gl, canvas } = this;
    const width = canvas.clientWidth * devicePixelRatio | 0, height = canvas.clientHeight * devicePixelRatio | 0;
    if (width && height && (canvas.width !== width || canvas.height !== height)) Object.assign(canvas, { width, height });
    const aspect = canvas.width / Math.max(1, canvas.height);
    this.renderer.upload(faps);
    this.renderer.draw(orbit(this.renderer.defaultCamera(aspect), this.yaw, this.pitch), [canvas.width, canvas.height]);
  }

  // Draws now and reads the pixels back in the same task (the drawing buffer is not kept after it):
  // {width, height, pixels} with pixels RGBA, bottom row first. For tests and screenshots.
  snapshot() {
    this.draw();
    const { gl } = this;
    const pixels = new Uint8Array(gl.drawingBufferWidth * gl.drawingBufferHeight * 4);
    gl.readPixels(0, 0, gl.drawingBufferWidth, gl.drawingBufferHeight, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
    return { width: gl.drawingBufferWidth, height: gl.drawingBufferHeight, pixels };
  }
}
