// Sound and lips in headless Chromium: the demo page of `mien serve --web`, behind a proxy that
// can stall the stream (web/test/support.mjs), with the browser's autoplay rule as a user meets it.
//
//   node web/test/audio_sync.mjs --mien MIEN --tool MIEN_WEB_TOOL --wasm-dir build/wasm/web
//        --work DIR --chromium /usr/bin/chromium
//
// Checks, each against what the page received on the wire (DevTools Protocol) and what it gave
// Web Audio (AudioBufferSourceNode.start, recorded), not against the client library's own figures:
// 1. Autoplay: the page shows "click to start sound" while its AudioContext is suspended, and hides
//    it once a click resumed the context.
// 2. Sync: sampled at every animation frame of an utterance, the FAPs posed at heard audio time t
//    (AudioContext.currentTime as the frame is picked, - outputLatency - the time sample 0 was
//    scheduled at) are those of frame speech_start.frame + round(t * fps), +-1 frame (the frames
//    decoded here from the wire); when the page has not read frame due yet (a machine too busy
//    to give it the CPU), the newest frame it has, and those samples are counted apart.
// 3. A 1 s stall of the stream in the middle of the utterance: afterwards (100 ms to settle) the
//    frames are in sync again and every piece of sound scheduled lies on the utterance's clock
//    (sample s at start + s / rate), what came too late skipped: no drift.
// 4. Audio: the chunks add up to speech_start.samples; played and skipped add up to the utterance;
//    AudioContext time advances by the utterance's duration while it plays.
// 5. Frames: with the stream held, the page has received and decoded as many frames as the wire
//    brought.
// 6. The mouth region's pixels change while speaking and come back to rest after speech_end, the
//    mouth FAPs back to 0 (liveliness 0: no head motion to move the mouth).
// Reports the first frame on screen after `say` (ms) and the page's frame rate while speaking.
// Prints one JSON summary; exits 1 on any failure.
import { readFileSync } from "node:fs";
import { join, resolve } from "node:path";
import { fileURLToPath, pathToFileURL } from "node:url";

import { Checks, StreamProxy, launchChromium, newPage, parseArgs, stageSite, startServer, watchWebSocket } from "./support.mjs";

const args = parseArgs(["mien", "tool", "wasm-dir", "work", "chromium"]);
const checks = new Checks(), check = checks.check.bind(checks);
const site = stageSite(args);
const server = await startServer(args.mien, ["--web", site]);
const proxy = new StreamProxy(server.port);
await proxy.listen();
const sleep = (ms) => new Promise((done) => setTimeout(done, ms));
const kText = "The quick brown fox jumps over the lazy dog, and then it runs far away into the woods. " +
              "Later that day the dog wakes up, looks around the quiet garden and goes back to sleep.";
// FAPs of the mouth: jaw (3), lips (4-13, 51-60), lip corners and cheeks.
const kMouth = [3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60];

// Mean absolute difference (0-255) of the mouth region (the middle third across, 55-80 % down).
function mouthDifference(a, b) {
  let diff = 0, n = 0;
  for (let y = Math.floor(a.height * 0.2); y < Math.floor(a.height * 0.45); ++y) {  // bottom row first
    for (let x = Math.floor(a.width / 3); x < Math.floor((2 * a.width) / 3); ++x) {
      for (let c = 0, i = 4 * (y * a.width + x); c < 3; ++c) diff += Math.abs(a.pixels[i + c] - b.pixels[i + c]);
      n += 3;
    }
  }
  return diff / n;
}

const summary = {};
let browser = null;
try {
  browser = await launchChromium(args);  // the default autoplay policy: sound waits for a gesture
  const page = await newPage(browser);
  await page.evaluateOnNewDocument(() => {
    const starts = (window.audioStarts = []);
    const start = AudioBufferSourceNode.prototype.start;
    AudioBufferSourceNode.prototype.start = function recordedStart(when = 0, ...rest) {
      starts.push({ when, length: this.buffer.length, rate: this.buffer.sampleRate, now: this.context.currentTime });
      return start.call(this, when, ...rest);
    };
  });
  const wire = await watchWebSocket(page);
  // Until the click, the page is read without a user gesture: puppeteer's evaluate() gives the page
  // one (Runtime.callFunctionOn's userGesture), which would let its sound start.
  const cdp = await page.createCDPSession();
  const read = async (expression) => (await cdp.send("Runtime.evaluate", { expression, returnByValue: true, userGesture: false })).result.value;
  await page.goto(`http://127.0.0.1:${proxy.port}/`);
  for (let i = 0; i < 600 && !(await read("!!(window.mien && (window.mien.ready || window.mien.error))")); ++i) await sleep(100);
  const loadError = await read("window.mien.error");
  check(!loadError, `page: error, expected none but got ${loadError}`);

  // 1. The autoplay rule.
  const soundState = async () => JSON.parse(await read(`JSON.stringify({ context: window.mien.head.audio.state, overlay: !document.getElementById("sound").hidden,
                                                  visible: document.getElementById("sound").getBoundingClientRect().height > 0 })`));
  summary.autoplay = { before: await soundState() };
  check(summary.autoplay.before.context === "suspended" && summary.autoplay.before.overlay && summary.autoplay.before.visible,
        `autoplay: before a click, expected a suspended context and the "click to start sound" overlay shown but got ${JSON.stringify(summary.autoplay.before)}`);
  await page.click("#start-sound");
  await page.waitForFunction("window.mien.head.audio.state === 'running'", { timeout: 10000 });
  await sleep(100);
  summary.autoplay.after = await soundState();
  check(summary.autoplay.after.context === "running" && !summary.autoplay.after.overlay,
        `autoplay: after the click, expected a running context and no overlay but got ${JSON.stringify(summary.autoplay.after)}`);

  // Rest: no head motion, then the mouth at rest.
  await page.evaluate(() => window.mien.head.setLiveliness({ overall: 0 }));
  await sleep(1500);
  await page.evaluate(() => { window.restShot = window.mien.head.view.snapshot(); });

  // 2-3. The utterance, sampled at every animation frame, with a stall in the middle.
  await page.evaluate((text, mouth) => {
    const head = window.mien.head;
    const run = (window.run = { samples: [], phase: "before", said: performance.now(), firstFrameMs: null, speakingShot: null });
    head.say(text);
    // Each animation frame: the AudioContext's time as the head's step begins (it picks the frame
    // and draws it), then the FAPs it posed.
    const step = head.step;
    head.step = (now) => {
      const context = head.audio.currentTime;
      step.call(head, now);
      const stats = head.stats(), u = head.utterance;
      if (u && run.firstFrameMs === null && stats.frameShown >= u.frame) run.firstFrameMs = performance.now() - run.said;
      if (run.phase === "done") return;
      run.samples.push({ now: performance.now(), context, latency: head.audio.outputLatency || 0, shown: stats.frameShown,
                         clock: stats.clock, newest: stats.frameNewest, phase: run.phase, faps: mouth.map((k) => head.face.faps[k - 1]) });
    };
  }, kText, kMouth);
  const waitMessage = async (type) => {
    for (let i = 0; i < 2000 && !wire.messages.some((m) => m.message?.type === type); ++i) await sleep(10);
    return wire.messages.find((m) => m.message?.type === type);
  };
  const start = await waitMessage("speech_start");
  if (!start) throw new Error("say: speech_start, expected it within 20 s but got none");
  const { frame: F0, duration, samples: totalSamples } = start.message;
  await sleep(500);
  await page.evaluate(() => { window.run.speakingShot = window.mien.head.view.snapshot(); });
  await sleep(2500);
  proxy.pause();
  await page.evaluate(() => { window.run.phase = "stall"; });
  await sleep(1000);
  proxy.resume();
  await page.evaluate(() => { window.run.phase = "after"; window.run.resumed = performance.now(); });
  const end = await waitMessage("speech_end");
  check(end?.message.reason === "done", `say: speech_end, expected reason done but got ${JSON.stringify(end?.message)}`);
  await sleep(800);  // the sound's last 60 ms and output latency, then rest
  const run = await page.evaluate(() => {
    window.run.phase = "done";
    const u = window.mien.head.stats().utterance;
    return { ...window.run, speakingShot: null, utteranceAtEnd: u };
  });
  const starts = await page.evaluate(() => window.audioStarts);
  const fps = await page.evaluate(() => window.mien.head.fps);

  // The frames as the wire brought them, decoded here by the same decoder (Node.js, wasm).
  const wasmDir = resolve(args["wasm-dir"]);
  const { default: createMienFaceModule } = await import(pathToFileURL(join(wasmDir, "mien_face.mjs")).href);
  const { FapDecoder } = await import(pathToFileURL(fileURLToPath(new URL("../mien-face.js", import.meta.url))).href);
  const wasm = await createMienFaceModule({ wasmBinary: readFileSync(join(wasmDir, "mien_face.wasm")) });
  const decoder = new FapDecoder(wasm);
  const frameValues = new Map();  // frame number -> the mouth FAPs
  let index = 0;
  for (const packet of wire.framePackets) {
    const kind = decoder.decode(new Uint8Array(packet));
    if (kind === "error") throw new Error(`wire: ${decoder.error}`);
    if (kind !== "frame") continue;
    if (index >= start.frames) frameValues.set(F0 + index - start.frames, kMouth.map((k) => decoder.values[k - 1]));
    ++index;
  }

  // Sample 0's time on the AudioContext clock: the first chunk's start call.
  const rate = start.message.sample_rate;
  const chunks = wire.audio.filter((a) => a.utterance === start.message.utterance);
  const t0 = starts.length ? starts[0].when - chunks[0].first / rate : NaN;
  const ends = new Set(chunks.map((c) => c.first + c.count));
  const offClock = starts.filter((s) => !ends.has(Math.round((s.when - t0) * rate) + s.length));
  const sync = { before: { n: 0, starved: 0, off: 0 }, after: { n: 0, starved: 0, off: 0 }, stall: { n: 0, lagging: 0 } };
  let maxLag = 0;
  const offSamples = [];
  for (const s of run.samples) {
    const t = s.context - s.latency - t0;
    if (t < 0 || t > duration || s.phase === "done") continue;
    if (s.phase === "after" && s.now - run.resumed < 100) continue;
    const due = F0 + Math.round(t * fps);
    const bucket = sync[s.phase];
    if (s.phase === "stall") {
      ++bucket.n;
      bucket.lagging += s.shown < due - 1;
      continue;
    }
    // A frame the page has not read yet cannot be shown: the page then shows the newest it has.
    const starved = s.newest < due - 1;
    const expected = starved ? s.newest : due;
    const matches = [expected - 1, expected, expected + 1].some((n) => frameValues.get(n)?.every((v, i) => v === s.faps[i]));
    if (starved) ++bucket.starved;
    else ++bucket.n;
    if (!matches || Math.abs(s.shown - expected) > 1) {
      ++bucket.off;
      if (offSamples.length < 10) offSamples.push({ phase: s.phase, t, due, shown: s.shown, newest: s.newest });
    }
    maxLag = Math.max(maxLag, due - s.shown);
  }
  const speakingSamples = run.samples.filter((s) => s.context - s.latency - t0 >= 0 && s.context - s.latency - t0 <= duration);
  const span = speakingSamples.length > 1 ? (speakingSamples.at(-1).now - speakingSamples[0].now) / 1000 : 0;
  const last = run.samples.at(-1);
  const mouth = await page.evaluate(`(${mouthDifference})(window.run.speakingShot, window.restShot)`);
  const mouthAfter = await page.evaluate(`(${mouthDifference})(window.mien.head.view.snapshot(), window.restShot)`);
  Object.assign(summary, {
    fps, utterance: { frame: F0, duration, samples: totalSamples, chunks: chunks.length, chunk_samples: chunks.reduce((n, c) => n + c.count, 0) },
    sync, off_samples: offSamples, max_lag_frames: maxLag,
    audio: { start_calls: starts.length, off_clock: offClock.length, scheduled_seconds: run.utteranceAtEnd?.scheduledSeconds ?? null,
             skipped_seconds: run.utteranceAtEnd?.skippedSeconds ?? null, context_advance: last.context - last.latency - t0 },
    first_frame_ms: run.firstFrameMs, page_fps: (speakingSamples.length - 1) / span,
    mouth: { speaking_vs_rest: mouth, after_vs_rest: mouthAfter,
             faps_after: last.faps },
  });

  // Few samples are enough to fail: SwiftShader on a machine busy with other work may draw only
  // one or two frames a second (hundreds of samples on an idle one), and the page then reads its
  // socket so late that most samples check the newest frame read rather than the one due.
  const all = sync.before.n + sync.after.n + sync.before.starved + sync.after.starved;
  check(all >= 6 && sync.before.n + sync.before.starved > 0 && sync.after.n + sync.after.starved > 0,
        `sync: samples, expected at least 6, on both sides of the stall, but got ${all}`);
  for (const phase of ["before", "after"]) {
    const { n, starved, off } = sync[phase];
    check(off === 0, `sync: ${phase} the stall, expected every frame posed within 1 of round(t * fps) (or of the newest read, when the page had not read that one) but got ${off} of ${n + starved} off`);
  }
  check(summary.utterance.chunk_samples === totalSamples, `audio: chunks, expected ${totalSamples} samples in all but got ${summary.utterance.chunk_samples}`);
  check(offClock.length === 0 && starts.length > 0, `audio: expected every scheduled piece on the utterance's clock but got ${offClock.length} of ${starts.length} off it`);
  const played = summary.audio.scheduled_seconds + summary.audio.skipped_seconds;
  check(Math.abs(played - totalSamples / rate) < 1e-6, `audio: played + skipped, expected ${totalSamples / rate} s but got ${played} s`);
  check(summary.audio.skipped_seconds > 0, `audio: expected the stall to skip late sound but got ${summary.audio.skipped_seconds} s skipped`);
  check(summary.audio.context_advance >= duration, `audio: AudioContext time, expected it to advance by the utterance's ${duration} s but got ${summary.audio.context_advance} s`);
  check(summary.mouth.speaking_vs_rest > 0.5, `mouth: expected its pixels to change while speaking but got a mean difference of ${summary.mouth.speaking_vs_rest}`);
  check(summary.mouth.after_vs_rest < summary.mouth.speaking_vs_rest / 4, `mouth: after speech_end, expected it back to rest (under a quarter of the speaking difference, ${summary.mouth.speaking_vs_rest / 4}) but got ${summary.mouth.after_vs_rest}`);
  check(last.faps.every((v) => v === 0), `mouth: after speech_end, expected the mouth FAPs at 0 but got ${JSON.stringify(last.faps)}`);

  // 5. Frames decoded = frames on the wire, with the stream held so both counts stand still.
  proxy.pause();
  await sleep(300);
  await page.waitForFunction("window.mien.head.stats().framesQueued === 0", { timeout: 10000 }).catch(() => {});
  const stats = await page.evaluate(() => window.mien.head.stats());
  summary.frames = { wire: wire.frames, received: stats.framesReceived, decoded: stats.framesDecoded, queued: stats.framesQueued };
  check(stats.framesReceived === wire.frames && stats.framesDecoded === wire.frames,
        `frames: expected the ${wire.frames} frames on the wire received and decoded but got ${stats.framesReceived} received, ${stats.framesDecoded} decoded`);
  proxy.resume();
  check(page.consoleErrors.length === 0, `page: console, expected no error but got ${JSON.stringify(page.consoleErrors)}`);
} catch (error) {
  checks.failures.push(String(error?.stack ?? error));
} finally {
  if (browser) await browser.close();
  proxy.close();
  server.process.kill("SIGTERM");
}
checks.report(summary);
