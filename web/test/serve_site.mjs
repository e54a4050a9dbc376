// `mien serve --web DIR` in headless Chromium: the page, the client library, the wasm module and
// the default face over plain HTTP on the WebSocket's port, then the page's WebSocket session.
//
//   node web/test/serve_site.mjs --mien MIEN --tool MIEN_WEB_TOOL --wasm-dir build/wasm/web
//        --work DIR --chromium /usr/bin/chromium
//
// Checks: GET / (text/html), the .mjs and .wasm (application/wasm) and the face files answer 200,
// a path out of the folder 404, POST 405; the page (mien-head.js) loads the face in wasm with no
// console error, draws it with WebGL2 (SwiftShader) filling the canvas, connects, decodes FAP
// frames, and a `say` brings speech_start, audio chunks, a mouth region whose pixels change, and
// speech_end. Reports the first frame on screen after `say` (ms) and the page's frame rate.
// Prints one JSON summary; exits 1 on any failure.
import { request } from "node:http";
import { Checks, launchChromium, newPage, parseArgs, stageSite, startServer } from "./support.mjs";

const args = parseArgs(["mien", "tool", "wasm-dir", "work", "chromium"]);
const checks = new Checks();
const check = (ok, message) => checks.check(ok, message);
const site = stageSite(args);
const { process: server, port } = await startServer(args.mien, ["--web", site]);
const base = `http://127.0.0.1:${port}`;

function http(method, path) {
  return new Promise((done, failed) => {
    // The path goes out as written (a URL would fold "/../" away), one connection per request.
    const r = request({ host: "127.0.0.1", port, path, method, agent: false }, (response) => {
      const chunks = [];
      response.on("data", (c) => chunks.push(c));
      response.on("end", () => done({ status: response.statusCode, type: response.headers["content-type"], size: Buffer.concat(chunks).length }));
    });
    r.on("error", failed);
    r.end();
  });
}

const summary = { port, http: {}, page: null };
let browser = null;
try {
  for (const [path, status, type] of [["/", 200, "text/html"], ["/mien-face.js", 200, "text/javascript"],
                                      ["/mien_face.mjs", 200, "text/javascript"], ["/mien_face.wasm", 200, "application/wasm"],
                                      ["/faces/default.mesh", 200, "application/octet-stream"],
                                      ["/faces/default.table", 200, "application/octet-stream"],
                                      ["/../CMakeLists.txt", 404, null], ["/faces/../index.html", 404, null], ["/.hidden", 404, null], ["/nothing.html", 404, null]]) {
    const got = await http("GET", path);
    summary.http[path] = got;
    check(got.status === status, `GET ${path}: status, expected ${status} but got ${got.status}`);
    if (type) check(got.type?.startsWith(type), `GET ${path}: content type, expected ${type} but got ${got.type}`);
  }
  const post = await http("POST", "/");
  check(post.status === 405, `POST /: status, expected 405 but got ${post.status}`);

  browser = await launchChromium(args);
  const consoleErrors = [];
  const page = await newPage(browser, consoleErrors);
  await page.goto(`${base}/`);
  await page.waitForFunction("window.mien && (window.mien.ready || window.mien.error)", { timeout: 30000 });
  await page.waitForFunction("window.mien.head && window.mien.head.frames >= 10", { timeout: 20000 });
  // Pixels: the share of the canvas the face covers, and the mouth region (the middle third across,
  // 55-80 % down) at rest against while speaking, as mean absolute difference (0-255).
  const rest = await page.evaluate(() => {
    const shot = window.mien.head.view.snapshot();
    window.mien.rest = shot;
    let face = 0;
    const [r0, g0] = shot.pixels;  // a corner: the backdrop
    for (let i = 0; i < shot.pixels.length; i += 4) face += Math.abs(shot.pixels[i] - r0) + Math.abs(shot.pixels[i + 1] - g0) > 12;
    return { width: shot.width, height: shot.height, coverage: face / (shot.width * shot.height) };
  });
  const speaking = await page.evaluate(async () => {
    const head = window.mien.head;
    const framesBefore = head.frames;
    const said = performance.now();
    let firstFrame = null;
    const started = new Promise((done) => {
      const previous = head.onevent;
      head.onevent = (message) => {
        previous?.(message);
        if (message.type === "speech_start") done();
      };
    });
    head.say(document.getElementById("text").value);
    await started;
    const frameAtStart = head.frames;
    while (head.frames === frameAtStart) await new Promise((r) => setTimeout(r, 1));
    firstFrame = performance.now() - said;
    await new Promise((r) => setTimeout(r, 400));
    const shot = head.view.snapshot(), rest = window.mien.rest;
    let diff = 0, n = 0;
    for (let y = Math.floor(shot.height * 0.2); y < Math.floor(shot.height * 0.45); ++y) {  // bottom row first
      for (let x = Math.floor(shot.width / 3); x < Math.floor((2 * shot.width) / 3); ++x) {
        const i = 4 * (y * shot.width + x);
        diff += Math.abs(shot.pixels[i] - rest.pixels[i]) + Math.abs(shot.pixels[i + 1] - rest.pixels[i + 1]) + Math.abs(shot.pixels[i + 2] - rest.pixels[i + 2]);
        n += 3;
      }
    }
    // The page's frame rate: requestAnimationFrame callbacks over one second.
    let ticks = 0;
    const t0 = performance.now();
    await new Promise((done) => {
      const tick = () => (performance.now() - t0 < 1000 ? (++ticks, requestAnimationFrame(tick)) : done());
      requestAnimationFrame(tick);
    });
    return { first_frame_ms: firstFrame, mouth_mean_abs_diff: diff / n, raf_fps: ticks / ((performance.now() - t0) / 1000),
             frames_during: head.frames - framesBefore };
  });
  await page.waitForFunction("window.mien.messages.includes('speech_end') || window.mien.error", { timeout: 30000 });
  summary.page = await page.evaluate(() => ({ error: window.mien.error, session: window.mien.head.session, frames: window.mien.head.frames,
                                              audioChunks: window.mien.head.audioChunks, messages: [...new Set(window.mien.messages)],
                                              vertices: window.mien.head.face.meshes.reduce((n, m) => n + m.vertexCount, 0) }));
  Object.assign(summary.page, { rest, speaking });
  check(!summary.page.error, `page: error, expected none but got ${summary.page.error}`);
  check(summary.page.vertices > 0, "page: face, expected the default head loaded in wasm but got none");
  check(summary.page.session > 0, `page: session, expected a welcome with a session number but got ${summary.page.session}`);
  check(summary.page.frames >= 10, `page: frames, expected at least 10 decoded but got ${summary.page.frames}`);
  check(summary.page.audioChunks > 0, `page: audio, expected chunks after say but got ${summary.page.audioChunks}`);
  for (const type of ["speech_start", "speech_end"]) {
    check(summary.page.messages.includes(type), `page: messages, expected ${type} but got ${summary.page.messages.join(", ")}`);
  }
  check(rest.coverage > 0.3, `page: canvas, expected the face over 30 % of it but got ${(100 * rest.coverage).toFixed(1)} %`);
  check(speaking.mouth_mean_abs_diff > 0.5, `page: mouth region, expected its pixels to change while speaking but got a mean difference of ${speaking.mouth_mean_abs_diff}`);
  check(consoleErrors.length === 0, `page: console, expected no error but got ${JSON.stringify(consoleErrors)}`);
} catch (error) {
  checks.check(false, String(error));
} finally {
  if (browser) await browser.close();
  server.kill("SIGTERM");
}
checks.report(summary);
