// What the browser tests share: arguments, the staged site, the server, a static file server, the
// headless Chromium, and a TCP proxy that can stall, break or corrupt a WebSocket stream.
import { execFileSync, spawn } from "node:child_process";
import { existsSync, mkdirSync, readFileSync } from "node:fs";
import { createServer as createHttpServer } from "node:http";
import { createConnection, createServer } from "node:net";
import { dirname, extname, join, resolve } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));

// --key value pairs; every key of `required` must be there.
export function parseArgs(required) {
  const args = {};
  for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
  for (const key of required) {
    if (!args[key]) {
      console.error(`web test: --${key}, expected a value but got nothing`);
      process.exit(1);
    }
  }
  return args;
}

// Failures collected with their message; report() prints the summary and exits 1 on any.
export class Checks {
  constructor() { this.failures = []; }
  check(ok, message) {
    if (!ok) this.failures.push(message);
    return ok;
  }
  report(summary) {
    console.log(JSON.stringify({ ...summary, failures: this.failures }, null, 1));
    if (this.failures.length) {
      for (const message of this.failures) console.error(message);
      process.exit(1);
    }
  }
}

// web/stage-site into WORK/site; returns its path.
export function stageSite(args) {
  const work = resolve(args.work), site = join(work, "site");
  mkdirSync(work, { recursive: true });
  execFileSync(join(here, "..", "stage-site"), [site, "--mien", args.mien, "--tool", args.tool, "--wasm-dir", args["wasm-dir"]],
               { stdio: ["ignore", "inherit", "inherit"] });
  return site;
}

// `mien serve --port 0 ...extra`; resolves to {process, port} once it listens.
export function startServer(mien, extra) {
  const server = spawn(mien, ["serve", "--port", "0", ...extra], { stdio: ["ignore", "pipe", "inherit"] });
  return new Promise((done, failed) => {
    let text = "";
    server.stdout.on("data", (chunk) => {
      text += chunk;
      const match = text.match(/"listening":"[^"]*:(\d+)"/);
      if (match) done({ process: server, port: Number(match[1]) });
    });
    server.on("exit", (code) => failed(new Error(`mien serve exited with ${code} before listening`)));
  });
}

// An HTTP server on 127.0.0.1 (a free port) of the files under `roots` ({"/url/prefix/": folder}),
// typed by extension from `types`; anything outside a root or missing is 404. Resolves once it listens.
export async function serveFiles(roots, types) {
  const server = createHttpServer((request, response) => {
    const path = new URL(request.url, "http://x").pathname;
    const root = Object.keys(roots).find((prefix) => path.startsWith(prefix));
    const file = root && resolve(roots[root], "." + path.slice(root.length - 1));
    if (!file || !file.startsWith(roots[root]) || !existsSync(file)) {
      response.writeHead(404).end();
      return;
    }
    response.writeHead(200, { "Content-Type": types[extname(file)] ?? "application/octet-stream" });
    response.end(readFileSync(file));
  });
  await new Promise((done) => server.listen(0, "127.0.0.1", done));
  return server;
}

// Headless Chromium with WebGL2 on SwiftShader; extraFlags e.g. an autoplay policy.
export async function launchChromium(args, extraFlags = []) {
  const { default: puppeteer } = await import("puppeteer-core");
  return puppeteer.launch({
    executablePath: args.chromium, headless: true, userDataDir: join(resolve(args.work), "chromium-profile"),
    args: ["--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--disable-quic", "--no-first-run",
           "--disable-background-networking", "--disable-component-update", "--disable-sync", ...extraFlags],
  });
}

// A page that records its console errors in page.consoleErrors (the array passed, or a new one).
export async function newPage(browser, consoleErrors = []) {
  const page = await browser.newPage();
  page.consoleErrors = consoleErrors;
  page.on("console", (message) => message.type() === "error" && page.consoleErrors.push(message.text()));
  page.on("pageerror", (error) => page.consoleErrors.push(String(error)));
  return page;
}

// One WebSocket frame from the server (unmasked, FIN set), RFC 6455 §5.2.
export function webSocketFrame(opcode, payload) {
  const length = payload.length;
  const head = length < 126 ? Buffer.from([0x80 | opcode, length])
             : length < 65536 ? Buffer.from([0x80 | opcode, 126, length >> 8, length & 0xff])
             : Buffer.concat([Buffer.from([0x80 | opcode, 127, 0, 0, 0, 0]), Buffer.from([length >>> 24, (length >> 16) & 0xff, (length >> 8) & 0xff, length & 0xff])]);
  return Buffer.concat([head, payload]);
}

// A TCP proxy in front of the server: HTTP passes through as it is; on a WebSocket connection the
// server's stream is cut into whole frames, so the test can hold them back (stall), add frames of
// its own between them (inject) or close the connection (drop).
export class StreamProxy {
  constructor(upstreamPort) {
    Object.assign(this, { upstreamPort, links: new Set(), paused: false });
    this.server = createServer((client) => this.link(client));
  }
  listen() { return new Promise((done) => this.server.listen(0, "127.0.0.1", () => done((this.port = this.server.address().port)))); }
  link(client) {
    const upstream = createConnection({ host: "127.0.0.1", port: this.upstreamPort });
    const link = { client, upstream, pending: Buffer.alloc(0), mode: "head", held: [] };
    this.links.add(link);
    client.setNoDelay(true);
    upstream.setNoDelay(true);
    client.on("data", (data) => upstream.write(data));
    upstream.on("data", (data) => this.fromServer(link, data));
    const end = () => {
      this.links.delete(link);
      client.destroy();
      upstream.destroy();
    };
    client.on("close", end).on("error", end);
    upstream.on("close", end).on("error", end);
  }
  fromServer(link, data) {
    if (link.mode === "raw") {
      link.client.write(data);
      return;
    }
    link.pending = Buffer.concat([link.pending, data]);
    if (link.mode === "head") {
      const end = link.pending.indexOf("\r\n\r\n");
      if (end < 0) return;
      const head = link.pending.subarray(0, end + 4);
      link.mode = head.toString("latin1").startsWith("HTTP/1.1 101") ? "frames" : "raw";
      link.client.write(link.mode === "raw" ? link.pending : head);
      link.pending = link.mode === "raw" ? Buffer.alloc(0) : link.pending.subarray(end + 4);
      if (link.mode === "raw") return;
    }
    for (;;) {
      const p = link.pending;
      if (p.length < 2) return;
      let length = p[1] & 0x7f, at = 2;
      if (length === 126) {
        if (p.length < 4) return;
        length = p.readUInt16BE(2);
        at = 4;
      } else if (length === 127) {
        if (p.length < 10) return;
        length = Number(p.readBigUInt64BE(2));
        at = 10;
      }
      if (p[1] & 0x80) at += 4;
      if (p.length < at + length) return;
      this.out(link, p.subarray(0, at + length));
      link.pending = p.subarray(at + length);
    }
  }
  out(link, frame) {
    if (this.paused) link.held.push(frame);
    else link.client.write(frame);
  }
  // Holds the server's frames back until resume(), which sends them all at once.
  pause() { this.paused = true; }
  resume() {
    this.paused = false;
    for (const link of this.links) {
      if (link.held.length) link.client.write(Buffer.concat(link.held));
      link.held = [];
    }
  }
  // A frame of the test's own on every WebSocket connection, between two of the server's.
  inject(opcode, payload) {
    for (const link of this.links) if (link.mode === "frames") this.out(link, webSocketFrame(opcode, Buffer.from(payload)));
  }
  // Closes every connection at once, as a network that fails.
  drop() {
    for (const link of this.links) {
      link.client.destroy();
      link.upstream.destroy();
    }
    this.links.clear();
  }
  close() {
    this.drop();
    this.server.close();
  }
}

// Counts what the page receives on its WebSockets (Chrome DevTools Protocol), apart from the page's
// own code: FAP frame packets, audio chunks ({utterance, first, count, rate}), the text messages.
export async function watchWebSocket(page) {
  const seen = { frames: 0, framePackets: [], audio: [], messages: [] };
  const cdp = await page.createCDPSession();
  await cdp.send("Network.enable");
  cdp.on("Network.webSocketFrameReceived", ({ response }) => {
    if (response.opcode === 1) {
      try {
        seen.messages.push({ message: JSON.parse(response.payloadData), frames: seen.frames });
      } catch {
        seen.messages.push({ message: null, text: response.payloadData, frames: seen.frames });
      }
      return;
    }
    const bytes = Buffer.from(response.payloadData, "base64");
    if (bytes[0] === 0xff && bytes.subarray(1, 4).toString("latin1") === "MAU") {
      seen.audio.push({ utterance: bytes.readUInt32LE(4), first: bytes.readUInt32LE(8), rate: bytes.readUInt32LE(12), count: (bytes.length - 16) / 2 });
    } else {
      if (bytes[0] !== 0xff) ++seen.frames;
      seen.framePackets.push(bytes);
    }
  });
  return seen;
}
