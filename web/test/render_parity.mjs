// The browser's renderer (web/mien-renderer.js, WebGL2 in headless Chromium through ANGLE on
// SwiftShader) against the native one (`mien render`, OpenGL on Mesa's llvmpipe): the same FAP
// frame of the default head, the same size and camera, no multisampling on either side.
//
//   node web/test/render_parity.mjs --mien MIEN --tool MIEN_WEB_TOOL --wasm-dir build/wasm/web
//        --work DIR --chromium /usr/bin/chromium [--size 512]
//
// Both run render/shaders/ (the browser fetches the files, the native build embeds them), so what
// differs is rasterisation and arithmetic: edge coverage of triangles, the interpolation of
// varyings, the shadow map's depth precision and filtering, transcendental functions in float.
// Checks: the mean absolute difference over all pixels and channels (8-bit levels) under
// kMeanBound, and the share of pixels off by more than 32 levels in any channel under kShareBound;
// the face covers a sensible share of both images. Writes the browser's frame to DIR/browser.png
// (the native one is DIR/native/frame_00000.png). Prints one JSON summary; exits 1 on any failure.
import { execFileSync } from "node:child_process";
import { existsSync, mkdirSync, rmSync, writeFileSync } from "node:fs";
import { dirname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";
import { launchChromium, newPage, serveFiles } from "./support.mjs";

// Measured on this machine (Mesa 22.3.6 llvmpipe, Chromium 156 with SwiftShader, 512x512): mean
// 0.025 levels, 0.011 % of the pixels (30) over 32 levels, all on silhouettes and the lip line,
// where a pixel's centre falls on the other side of an edge. The bounds allow ten times that, for
// another CPU, Mesa or Chromium build, and stay far under what a real difference of look gives: a
// missing shadow map alone gave 2.9 levels and 4.9 %.
const kMeanBound = 0.25;
const kShareBound = 0.001;

const here = dirname(fileURLToPath(import.meta.url));
const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
for (const key of ["mien", "tool", "wasm-dir", "work", "chromium"]) {
  if (!args[key]) {
    console.error(`web test: --${key}, expected a value but got nothing`);
    process.exit(1);
  }
}
const size = Number(args.size ?? 512);
const failures = [];
const check = (ok, message) => ok || failures.push(message);
const run = (program, argv) => execFileSync(program, argv, { encoding: "utf8", stdio: ["ignore", "pipe", "inherit"] });

// ---- native ----
const work = resolve(args.work);
mkdirSync(work, { recursive: true });
run(args.mien, ["face", "influence", "default", "-o", join(work, "head.table")]);
run(args.tool, ["pack", "default", "-o", join(work, "head.mesh")]);
// One frame that shows every material: the jaw open (teeth, tongue, the mouth bowl), a smile, raised
// brows, the eyes turned a little and the pupils dilated (FAPs 29, 30).
const faps = { 3: 500, 4: -60, 6: 80, 7: 80, 12: 120, 13: 120, 31: 150, 32: 150, 23: 40000, 24: 40000, 29: 200, 30: 200 };
const mask = Array.from({ length: 68 }, (_, k) => (faps[k + 1] !== undefined ? 1 : 0));
const values = Array.from({ length: 68 }, (_, k) => faps[k + 1] ?? 0);
writeFileSync(join(work, "frame.fap"), `2.1 render_parity 25 1\n${mask.join(" ")}\n0 ${values.filter((_, k) => mask[k]).join(" ")}\n`);
const pngDir = join(work, "native");
rmSync(pngDir, { recursive: true, force: true });
run(args.mien, ["render", join(work, "frame.fap"), "--png-dir", pngDir, "-o", join(work, "native.mp4"), "--width", String(size),
                "--height", String(size), "--msaa", "0", "--progress", "never"]);
check(existsSync(join(pngDir, "frame_00000.png")), "native: frame_00000.png, expected `mien render --png-dir` to write it but got nothing");

// ---- Chromium ----
const roots = { "/wasm/": resolve(args["wasm-dir"]), "/web/": resolve(here, ".."), "/shaders/": resolve(here, "../../render/shaders"), "/data/": work };
const types = { ".mjs": "text/javascript", ".js": "text/javascript", ".wasm": "application/wasm", ".html": "text/html", ".png": "image/png" };
const server = await serveFiles(roots, types);
const browser = await launchChromium(args);
const consoleErrors = [];
let result = null;
try {
  const page = await newPage(browser, consoleErrors);
  await page.goto(`http://127.0.0.1:${server.address().port}/web/test/page.html`);
  await page.waitForFunction("window.pageReady === true", { timeout: 30000 });
  result = await page.evaluate(async (values, size) => {
    const { default: createMienFaceModule } = await import("/wasm/mien_face.mjs");
    const { MienFace } = await import("/web/mien-face.js");
    const { MienRenderer, loadShaders, srgbEncode, kDefaultLook } = await import("/web/mien-renderer.js");
    const wasm = await createMienFaceModule();
    const bytes = async (url) => new Uint8Array(await (await fetch(url)).arrayBuffer());
    const face = MienFace.create(wasm, await bytes("/data/head.mesh"), await (await fetch("/data/head.table")).text());
    const canvas = document.createElement("canvas");
    canvas.width = canvas.height = size;
    const gl = canvas.getContext("webgl2", { antialias: false, preserveDrawingBuffer: true });
    const renderer = new MienRenderer(gl, face, await loadShaders("/shaders/"));
    face.apply(values);
    renderer.upload(values);
    const started = performance.now();
    renderer.draw(renderer.defaultCamera(1), [size, size]);
    const browser = new Uint8Array(size * size * 4);
    gl.readPixels(0, 0, size, size, gl.RGBA, gl.UNSIGNED_BYTE, browser);  // bottom row first
    const drawMs = performance.now() - started;
    const image = new Image();
    image.src = "/data/native/frame_00000.png";
    await image.decode();
    const context = Object.assign(document.createElement("canvas"), { width: size, height: size }).getContext("2d");
    context.drawImage(image, 0, 0);
    const native = context.getImageData(0, 0, size, size).data;  // top row first
    const backdrop = srgbEncode(kDefaultLook.background).map((c) => Math.round(c * 255));
    let sum = 0, over = 0, max = 0, faceBrowser = 0, faceNative = 0;
    for (let y = 0; y < size; ++y) {
      for (let x = 0; x < size; ++x) {
        const b = 4 * ((size - 1 - y) * size + x), n = 4 * (y * size + x);
        let worst = 0;
        for (let c = 0; c < 3; ++c) {
          const d = Math.abs(browser[b + c] - native[n + c]);
          sum += d;
          worst = Math.max(worst, d);
        }
        if (worst > 32) ++over;
        max = Math.max(max, worst);
        if ([0, 1, 2].some((c) => Math.abs(browser[b + c] - backdrop[c]) > 2)) ++faceBrowser;
        if ([0, 1, 2].some((c) => Math.abs(native[n + c] - backdrop[c]) > 2)) ++faceNative;
      }
    }
    const pixels = size * size;
    // The browser's frame as a PNG (top row first), for a look when the figures fail.
    const shot = new ImageData(size, size);
    for (let y = 0; y < size; ++y) shot.data.set(browser.subarray(4 * (size - 1 - y) * size, 4 * (size - y) * size), 4 * y * size);
    context.putImageData(shot, 0, 0);
    const png = context.canvas.toDataURL("image/png").split(",")[1];
    return { png, mean_abs: sum / (3 * pixels), share_over_32: over / pixels, max_abs: max, face_share_browser: faceBrowser / pixels,
             face_share_native: faceNative / pixels, browser_draw_ms: drawMs, renderer: gl.getParameter(gl.RENDERER) };
  }, values, size);
  result.chromium = await browser.version();
  writeFileSync(join(work, "browser.png"), Buffer.from(result.png, "base64"));
  delete result.png;
} finally {
  await browser.close();
  server.close();
}
check(consoleErrors.length === 0, `chromium: console, expected no error but got ${JSON.stringify(consoleErrors)}`);
check(result.face_share_native > 0.2 && result.face_share_native < 0.9, `native: face share, expected 0.2..0.9 but got ${result.face_share_native}`);
check(Math.abs(result.face_share_browser - result.face_share_native) < 0.01,
      `browser: face share, expected within 0.01 of native's ${result.face_share_native} but got ${result.face_share_browser}`);
check(result.mean_abs < kMeanBound, `browser vs native: mean absolute difference, expected under ${kMeanBound} levels but got ${result.mean_abs}`);
check(result.share_over_32 < kShareBound, `browser vs native: pixels over 32 levels, expected under ${kShareBound} but got ${result.share_over_32}`);
console.log(JSON.stringify({ size, faps, bounds: { mean_abs: kMeanBound, share_over_32: kShareBound }, ...result, failures }, null, 1));
if (failures.length) {
  for (const message of failures) console.error(message);
  process.exit(1);
}
