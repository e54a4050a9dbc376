// The face runtime in WebAssembly against the native build, in Node.js and in headless Chromium.
//
//   node web/test/face_parity.mjs --mien MIEN --tool MIEN_WEB_TOOL --wasm-dir build/wasm/web
//        --data SHARED_DATA --work DIR [--chromium /usr/bin/chromium] [--passes N] [--rounds R]
//
// 1. Natively: `mien face influence default -o head.table`, `mien_web_tool pack default -o
//    head.mesh`, `mien fap encode` (the C++ encoder) of Crystal TTVS's interpolation_emot.fap and
//    of 8 s of `mien behave` (blinks, gaze, head turns), and `mien fap decode` of each stream (the
//    C++ decoder's reference .fap).
// 2. In wasm (Node.js, then Chromium): decode the stream with the C++ decoder compiled to wasm and
//    check every frame's mask and values against the reference .fap; pose the frames where the
//    most moves and compare the positions with `mien face pose --fap-file reference.fap --obj`
//    (printed to 6 digits: the same text when formatted alike, else within 1e-4 of the smallest
//    FAPU) and with mien_web_tool's float32 dump of the same code built natively (bit for bit
//    expected; the figure reports how many coordinates differ and by how much).
// 3. Time decode + pose per frame (best of N passes) natively on one thread (mien_web_tool bench)
//    and in Chromium, in R rounds that alternate the two, so a busy machine slows both alike: the
//    browser's median ratio over the rounds must stay within 2x native. Node.js is
//    timed once and reported.
// Prints one JSON summary; exits 1 on any failure.
import { execFileSync } from "node:child_process";
import { mkdirSync, readFileSync, existsSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { performance } from "node:perf_hooks";
import { fileURLToPath, pathToFileURL } from "node:url";

import { runParity } from "./parity_core.js";
import { launchChromium, newPage, serveFiles } from "./support.mjs";

const here = dirname(fileURLToPath(import.meta.url));
const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
for (const key of ["mien", "tool", "wasm-dir", "data", "work"]) {
  if (!args[key]) fail(`web test: --${key}, expected a path but got nothing`);
}
const passes = Number(args.passes ?? 5);
const rounds = Number(args.rounds ?? 7);
const kMaxSlowdown = 2;  // the browser against native, the median of the rounds' ratios

function fail(message) {
  console.error(message);
  process.exit(1);
}
const failures = [];
function check(ok, message) {
  if (!ok) failures.push(message);
}
const run = (program, argv) => execFileSync(program, argv, { encoding: "utf8", stdio: ["ignore", "pipe", "inherit"] });

// ---- native ----
const work = resolve(args.work);
mkdirSync(work, { recursive: true });
const source = join(args.data, "crystal-ttvs", "Expression", "interpolation_emot.fap");
if (!existsSync(source)) {
  console.error(`web test: skipped, Crystal TTVS data not at ${source}`);
  process.exit(77);
}
const table = join(work, "head.table"), mesh = join(work, "head.mesh");
run(args.mien, ["face", "influence", "default", "-o", table]);
run(args.tool, ["pack", "default", "-o", mesh]);
const info = JSON.parse(run(args.mien, ["face", "info", "default"]));
// Two streams: Crystal TTVS's expressions (timed), and mien's own behaviour (blinks, gaze, head
// turns: the eyes' and the head's rotations, the deformer's second pose buffer).
const cases = [{ name: "emotion", source }, { name: "behave", source: join(work, "behave.fap") }];
run(args.mien, ["behave", "-o", cases[1].source, "--seconds", "8", "--seed", "7"]);

// The reference .fap (version 2.1 text: header, then per frame a mask line and a values line).
function parseFap(text) {
  const tokens = text.split(/\s+/).filter((t) => t.length);
  let at = 4;
  const count = Number(tokens[3]);
  const frames = [];
  for (let f = 0; f < count; ++f) {
    const mask = tokens.slice(at, at + 68).map(Number);
    at += 68 + 1;  // the mask, then the frame number
    const values = new Array(68).fill(0);
    for (let k = 0; k < 68; ++k) {
      if (!mask[k]) continue;
      if (k === 0) at += 4;
      else if (k === 1) at += 6;
      else values[k] = Number(tokens[at++]);
    }
    frames.push({ mask, values });
  }
  return frames;
}

for (const c of cases) {
  c.stream = join(work, `${c.name}.mfs`);
  c.reference = join(work, `${c.name}_decoded.fap`);
  run(args.mien, ["fap", "encode", c.source, "-o", c.stream]);
  run(args.mien, ["fap", "decode", c.stream, "-o", c.reference]);
  c.expected = parseFap(readFileSync(c.reference, "utf8"));
  // Pose the frames where the face moves most (sum of |FAPU|, angles in AU too) and a middle one.
  const motion = c.expected.map((f, i) => [f.values.reduce((sum, v) => sum + Math.abs(v), 0), i]).sort((a, b) => b[0] - a[0]);
  c.poses = [...new Set([motion[0][1], motion[1][1], Math.floor(c.expected.length / 2)])].sort((a, b) => a - b);
  c.native = { obj: {}, dump: {} };
  for (const k of c.poses) {
    const obj = join(work, `${c.name}_native_${k}.obj`), dump = join(work, `${c.name}_native_${k}.f32`);
    run(args.mien, ["face", "pose", "default", "--table", table, "--fap-file", c.reference, "--frame", String(k), "--obj", obj]);
    run(args.tool, ["bench", mesh, table, c.stream, "--passes", "1", "--dump-frame", String(k), "--dump", dump]);
    c.native.obj[k] = readFileSync(obj, "utf8").split("\n").filter((l) => l.startsWith("v ")).flatMap((l) => l.slice(2).split(" ").map(Number));
    c.native.dump[k] = new Float32Array(readFileSync(dump).buffer.slice(0));
  }
}
const stream = cases[0].stream;
const benchNative = () => JSON.parse(run(args.tool, ["bench", mesh, table, stream, "--passes", String(passes)]));

// `mien face info` gives FAPU0 (IRISD0 ...) in model units; a FAPU is FAPU0 / 1024. The tolerance
// is 1e-4 of the smallest FAPU.
const units = Object.values(info.fapu ?? {}).filter((v) => typeof v === "number" && v > 0);
if (!units.length) fail(`web test: FAPU of the default head, expected five numbers but got ${JSON.stringify(info.fapu)}`);
const tolerance = 1e-4 * Math.min(...units) / 1024;

function compare(where, c, result) {
  const { expected, poses, native } = c;
  check(result.frames.length === expected.length, `${where}: frames, expected ${expected.length} but got ${result.frames.length}`);
  let badFrames = 0;
  for (let f = 0; f < Math.min(expected.length, result.frames.length); ++f) {
    const a = result.frames[f], b = expected[f];
    const same = a.mask.every((m, k) => m === b.mask[k]) && a.values.every((v, k) => k < 2 || v === b.values[k]);
    if (!same) ++badFrames;
  }
  check(badFrames === 0, `${where}: decoded frames, expected all ${expected.length} as the C++ decoder's but got ${badFrames} different`);
  const poseReport = {};
  for (const k of poses) {
    const posed = result.posed[k];
    const obj = native.obj[k], dump = native.dump[k];
    if (!posed || posed.length !== dump.length || obj.length !== dump.length) {
      check(false, `${where}: frame ${k} positions, expected ${dump.length} numbers but got ${posed?.length}`);
      continue;
    }
    let objText = 0, objMax = 0, bitDiff = 0, dumpMax = 0;
    for (let i = 0; i < posed.length; ++i) {
      const w = Math.fround(posed[i]);
      if (Number(w.toPrecision(6)) !== obj[i]) ++objText;
      objMax = Math.max(objMax, Math.abs(w - obj[i]));
      if (w !== dump[i]) ++bitDiff;
      dumpMax = Math.max(dumpMax, Math.abs(w - dump[i]));
    }
    // The OBJ holds 6 significant digits: a coordinate printed differently must still lie within
    // the print's rounding (half a unit of the 6th digit) plus the tolerance.
    let objOff = 0;
    for (let i = 0; i < posed.length; ++i) {
      const w = Math.fround(posed[i]);
      const digit = obj[i] === 0 ? 0 : 10 ** (Math.floor(Math.log10(Math.abs(obj[i]))) - 5);
      if (Math.abs(w - obj[i]) > 0.5 * digit + tolerance) ++objOff;
    }
    check(objOff === 0, `${where}: frame ${k}, expected every coordinate within ${tolerance.toExponential(2)} of \`mien face pose\` but got ${objOff} off`);
    check(dumpMax <= tolerance, `${where}: frame ${k}, expected the native build's positions within ${tolerance.toExponential(2)} but got ${dumpMax}`);
    poseReport[k] = { coordinates: posed.length, obj_text_differs: objText, obj_max_abs_diff: objMax, native_bits_differ: bitDiff, native_max_abs_diff: dumpMax };
  }
  return { ms_per_frame: result.msPerFrame, poses: poseReport };
}

// ---- Node.js ----
const nativeBench = benchNative();  // beside Node.js's timing, for its ratio
const wasmDir = resolve(args["wasm-dir"]);
const { default: createMienFaceModule } = await import(pathToFileURL(join(wasmDir, "mien_face.mjs")).href);
const wasm = await createMienFaceModule({ wasmBinary: readFileSync(join(wasmDir, "mien_face.wasm")) });
const files = { mesh: new Uint8Array(readFileSync(mesh)), table: readFileSync(table, "utf8") };
const nodeResults = cases.map((c, i) => compare(`node ${c.name}`, c, runParity(wasm, {
  ...files, stream: new Uint8Array(readFileSync(c.stream)), poses: c.poses, passes: i === 0 ? passes : 1, now: () => performance.now() })));
const nodeResult = nodeResults[0];

// ---- Chromium ----
let chromiumResult = null;
if (args.chromium) {
  const roots = { "/wasm/": wasmDir, "/web/": resolve(here, ".."), "/data/": work };
  const types = { ".mjs": "text/javascript", ".js": "text/javascript", ".wasm": "application/wasm", ".html": "text/html" };
  const server = await serveFiles(roots, types);
  const browser = await launchChromium(args);
  const consoleErrors = [];
  try {
    const page = await newPage(browser, consoleErrors);
    await page.goto(`http://127.0.0.1:${server.address().port}/web/test/page.html`);
    await page.waitForFunction("window.pageReady === true", { timeout: 30000 });
    const results = [];
    for (const [i, c] of cases.entries()) {
      const result = await page.evaluate((p, n, s) => window.runParityInPage(p, n, s), c.poses, 1, `${c.name}.mfs`);
      results.push(compare(`chromium ${c.name}`, c, result));
    }
    // The rounds: native, then the browser, each the best of `passes` passes over the stream.
    const timing = [];
    for (let r = 0; r < rounds; ++r) {
      const native = benchNative().ms_per_frame;
      const wasmMs = (await page.evaluate((n, s) => window.runParityInPage([], n, s), passes, `${cases[0].name}.mfs`)).msPerFrame;
      timing.push({ native, chromium: wasmMs, ratio: wasmMs / native });
    }
    chromiumResult = { version: await browser.version(), ...results[0], behave: results[1], rounds: timing };
  } finally {
    await browser.close();
    server.close();
  }
  check(consoleErrors.length === 0, `chromium: console, expected no error but got ${JSON.stringify(consoleErrors)}`);
}

nodeResult.slowdown = nodeResult.ms_per_frame / nativeBench.ms_per_frame;
const median = (values) => {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted.length % 2 ? sorted[(sorted.length - 1) / 2] : (sorted[sorted.length / 2 - 1] + sorted[sorted.length / 2]) / 2;
};
if (chromiumResult) {
  Object.assign(chromiumResult, { ms_per_frame: median(chromiumResult.rounds.map((r) => r.chromium)),
                                  native_ms_per_frame: median(chromiumResult.rounds.map((r) => r.native)),
                                  slowdown: median(chromiumResult.rounds.map((r) => r.ratio)) });
  // The 2x bound, gated: rounds alternate the two, so load on the machine slows both.
  check(chromiumResult.slowdown <= kMaxSlowdown,
        `chromium: deform time, expected at most ${kMaxSlowdown}x native (median of ${rounds} rounds) but got ${chromiumResult.slowdown.toFixed(2)}x`);
}
console.log(JSON.stringify({ vertices: info.vertices ?? null, frames: cases.map((c) => c.expected.length), poses: cases.map((c) => c.poses),
                             tolerance, native: nativeBench, node: { ...nodeResult, behave: nodeResults[1] }, chromium: chromiumResult, failures }, null, 1));
if (failures.length) {
  for (const message of failures) console.error(message);
  process.exit(1);
}
