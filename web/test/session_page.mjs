// The demo page's session in headless Chromium: errors shown, sessions resumed, the controls, and
// the page on a desktop and on a phone-sized touch screen.
//
//   node web/test/session_page.mjs --mien MIEN --tool MIEN_WEB_TOOL --wasm-dir build/wasm/web
//        --work DIR --chromium /usr/bin/chromium
//
// `mien serve --web --state-dir` behind a proxy (web/test/support.mjs). Checks:
// 1. Errors: a garbage FAP packet and a text message that is not JSON, put into the stream by the
//    proxy, and the server stopped mid-session each show the error element with its reason; the
//    Reconnect button (the server restarted on the same --state-dir for the last) resumes the
//    same session ("resumed": true, the page URL's ?session=ID), its state intact (joy, set with
//    the page's button, still the strongest; gaze liveliness as its slider set it); loading the
//    page's URL resumes it too.
// 2. Controls: one button per emotion of the server's model (from get_state), a button sets that
//    emotion, the liveliness sliders set the server's liveliness, the state (emotions, mood) shown.
// 3. Viewports: 1280x800 and a phone's 390x844 (touch, 2x pixels): no console error, the canvas as
//    wide as its area and the face filling it, no sideways scrolling, and a one-finger drag orbits.
// Prints one JSON summary; exits 1 on any failure.
import { join, resolve } from "node:path";

import { Checks, StreamProxy, launchChromium, newPage, parseArgs, stageSite, startServer } from "./support.mjs";

const args = parseArgs(["mien", "tool", "wasm-dir", "work", "chromium"]);
const checks = new Checks(), check = checks.check.bind(checks);
const site = stageSite(args);
const stateDir = join(resolve(args.work), "sessions");
const serverArgs = ["--web", site, "--state-dir", stateDir];
let server = await startServer(args.mien, serverArgs);
const proxy = new StreamProxy(server.port);
await proxy.listen();
const sleep = (ms) => new Promise((done) => setTimeout(done, ms));
const base = `http://127.0.0.1:${proxy.port}/`;

// The page's state as the tests read it.
const pageState = (page) => page.evaluate(() => {
  const head = window.mien.head, error = document.getElementById("error");
  return { status: head?.status, session: head?.session, resumed: head?.resumed, url: location.search,
           error: error.hidden ? null : document.getElementById("reason").textContent, errorShown: !error.hidden && error.getBoundingClientRect().height > 0,
           reconnectShown: !document.getElementById("reconnect").hidden };
});
// The server's state now: a get_state round trip.
const serverState = (page) => page.evaluate(() => new Promise((done) => {
  const head = window.mien.head, previous = head.onstate;
  head.onstate = (state) => {
    head.onstate = previous;
    previous?.(state);
    done(state);
  };
  head.getState();
}));
const strongest = (state) => Object.entries(state.emotion).sort((a, b) => b[1] - a[1])[0];

const summary = { errors: [], viewports: {} };
let browser = null;
try {
  browser = await launchChromium(args);
  const page = await newPage(browser);
  await page.setViewport({ width: 1280, height: 800 });
  await page.goto(base);
  await page.waitForFunction("window.mien && (window.mien.ready || window.mien.error)", { timeout: 60000 });
  await page.waitForFunction("document.querySelectorAll('#emotions button').length > 0", { timeout: 10000 });

  // 2. Controls.
  const first = await serverState(page);
  const buttons = await page.$$eval("#emotions button", (list) => list.map((b) => b.dataset.emotion));
  summary.controls = { model: first.model, emotions: Object.keys(first.emotion), buttons };
  check(buttons.join() === Object.keys(first.emotion).join() && buttons.length > 0,
        `controls: emotion buttons, expected one per emotion of ${first.model} (${Object.keys(first.emotion).join(", ")}) but got ${buttons.join(", ")}`);
  await page.click("#emotions button[data-emotion=joy]");
  await sleep(300);
  const joyful = await serverState(page);
  check(strongest(joyful)[0] === "joy" && joyful.emotion.joy > 0.5, `controls: the joy button, expected joy strongest above 0.5 but got ${JSON.stringify(strongest(joyful))}`);
  await page.$eval("#liveliness input[name=gaze]", (slider) => {
    slider.value = "0.25";
    slider.dispatchEvent(new Event("input"));
  });
  await sleep(300);
  const lively = await serverState(page);
  check(lively.liveliness.gaze === 0.25, `controls: the gaze slider at 0.25, expected the server's gaze liveliness 0.25 but got ${lively.liveliness.gaze}`);
  const shown = await page.$eval("#state", (e) => e.textContent);
  summary.controls.state_text = shown;
  check(/emotions: .*joy 0\.\d\d/.test(shown) && /mood: .*(pleasure|arousal)/.test(shown), `controls: state, expected emotions (joy) and mood shown but got ${JSON.stringify(shown)}`);

  // 1. Errors and resumption.
  const session = (await pageState(page)).session;
  const breakAndResume = async (name, breakIt, expected, resume) => {
    await page.click("#emotions button[data-emotion=joy]");
    await sleep(100);
    const before = await serverState(page);
    await breakIt();
    await page.waitForFunction("window.mien.head.status === 'failed'", { timeout: 10000 }).catch(() => {});
    const broken = await pageState(page);
    await resume();
    await page.waitForFunction("window.mien.head?.status === 'open'", { timeout: 20000 }).catch(() => {});
    await sleep(200);
    const after = await pageState(page), state = after.status === "open" ? await serverState(page) : null;
    const report = { name, broken, after, joy_before: before.emotion.joy, joy_after: state?.emotion.joy, strongest_after: state && strongest(state)[0],
                     gaze_after: state?.liveliness.gaze };
    summary.errors.push(report);
    check(broken.status === "failed" && broken.errorShown && expected.test(broken.error ?? "") && broken.reconnectShown,
          `${name}: expected the error shown with a reason matching ${expected} and a Reconnect button but got ${JSON.stringify(broken)}`);
    check(after.status === "open" && after.session === session && after.resumed && !after.errorShown && after.url === `?session=${session}`,
          `${name}: reconnect, expected session ${session} resumed (?session=${session}) with no error shown but got ${JSON.stringify(after)}`);
    // A new session starts with every emotion at 0 and gaze liveliness at its default: joy still the
    // strongest (decaying from where it was) and the gaze slider's 0.25 show the session's own state.
    check(state && report.strongest_after === "joy" && state.emotion.joy > 0.02 && state.emotion.joy < before.emotion.joy,
          `${name}: emotion after resuming, expected joy strongest, decaying from its ${before.emotion.joy} but got ${JSON.stringify(state && strongest(state))}`);
    check(state?.liveliness.gaze === 0.25, `${name}: liveliness after resuming, expected gaze 0.25 (the slider's) but got ${state?.liveliness.gaze}`);
  };
  const clickReconnect = () => page.click("#reconnect");
  await breakAndResume("garbage FAP packet", () => proxy.inject(2, [0xc3, 0x12]), /^web::MienHead: FAP stream: agent::FapStreamDecoder::decode\(\): packet \d+ \(reserved type 3\) type, expected 0 \(P\), 1 \(I\) or 2 \(repeat\) but got 3$/, clickReconnect);
  await breakAndResume("text not JSON", () => proxy.inject(1, "{not json"), /^web::MienHead: server message, expected JSON but got "\{not json"$/, clickReconnect);
  await breakAndResume("server stopped", async () => {
    server.process.kill("SIGTERM");
    await new Promise((done) => server.process.on("exit", done));
  }, /^web::MienHead: connection, expected it open but got it closed \(code \d+/, async () => {
    server = await startServer(args.mien, serverArgs);
    proxy.upstreamPort = server.port;
    await clickReconnect();
  });
  await breakAndResume("page reloaded", () => proxy.drop(), /^web::MienHead: connection, expected it open but got it closed \(code 1006\)$/, async () => {
    await page.goto(`${base}?session=${session}`);
    await page.waitForFunction("window.mien && (window.mien.ready || window.mien.error)", { timeout: 60000 });
  });

  // 3. Viewports.
  const layout = async (name) => {
    await sleep(300);
    const got = await page.evaluate(() => {
      const canvas = document.getElementById("head"), stage = document.getElementById("stage");
      const shot = window.mien.head.view.snapshot();
      let face = 0;
      const [r0, g0] = shot.pixels;  // a corner: the backdrop
      for (let i = 0; i < shot.pixels.length; i += 4) face += Math.abs(shot.pixels[i] - r0) + Math.abs(shot.pixels[i + 1] - g0) > 12;
      const c = canvas.getBoundingClientRect(), s = stage.getBoundingClientRect();
      return { canvas: [c.width, c.height], area: [s.width, s.height], buffer: [shot.width, shot.height], coverage: face / (shot.width * shot.height),
               scrollWidth: document.scrollingElement.scrollWidth, viewport: innerWidth, say: document.getElementById("say").getBoundingClientRect().width };
    });
    summary.viewports[name] = got;
    check(Math.abs(got.canvas[0] - got.area[0]) < 1 && got.canvas[0] > 0.5 * Math.min(got.viewport, 1024),
          `${name}: canvas, expected it as wide as its area (${got.area[0]} px) but got ${got.canvas[0]} px`);
    check(got.coverage > 0.3, `${name}: canvas, expected the face over 30 % of it but got ${(100 * got.coverage).toFixed(1)} %`);
    check(got.scrollWidth <= got.viewport, `${name}: page, expected no sideways scrolling (width ${got.viewport}) but got ${got.scrollWidth}`);
    check(got.say > 0, `${name}: the say box, expected it laid out but got width ${got.say}`);
  };
  await layout("desktop 1280x800");
  await page.setViewport({ width: 390, height: 844, deviceScaleFactor: 2, isMobile: true, hasTouch: true });
  await page.reload();
  await page.waitForFunction("window.mien && (window.mien.ready || window.mien.error)", { timeout: 60000 });
  await layout("phone 390x844");
  const box = await (await page.$("#head")).boundingBox();
  const yaw0 = await page.evaluate(() => window.mien.head.view.yaw);
  const [x, y] = [box.x + box.width / 2, box.y + box.height / 2];
  await page.touchscreen.touchStart(x, y);
  for (let i = 1; i <= 8; ++i) await page.touchscreen.touchMove(x + 10 * i, y);
  await page.touchscreen.touchEnd();
  const yaw1 = await page.evaluate(() => window.mien.head.view.yaw);
  summary.viewports["phone 390x844"].drag_yaw = yaw1 - yaw0;
  check(Math.abs(yaw1 - yaw0) > 0.3, `phone: a one-finger drag of 80 px, expected the camera to orbit but got a yaw change of ${yaw1 - yaw0}`);
  const finalState = await pageState(page);
  check(finalState.session === session && finalState.resumed, `phone: reload, expected session ${session} resumed but got ${JSON.stringify(finalState)}`);
  check(page.consoleErrors.length === 0, `page: console, expected no error but got ${JSON.stringify(page.consoleErrors)}`);
} catch (error) {
  checks.failures.push(String(error?.stack ?? error));
} finally {
  if (browser) await browser.close();
  proxy.close();
  server.process.kill("SIGTERM");
}
checks.report(summary);
