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
// Rendering: web/mien-renderer.js, the native renderer's look from the same shader files (shaders/,
// render/shaders/ staged); the face fills the canvas; drag (mouse or touch) orbits the camera.

import createMienFaceModule from "./mien_face.mjs";
import { FapDecoder, MienFace } from "./mien-face.js";
import { FaceView } from "./mien-renderer.js";

export { FaceView };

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
    const view = await FaceView.create(canvas, runtime, new URL("shaders/", base));
    const head = new MienHead(canvas, url, wasm, runtime, options, view);
    await head.opened;
    return head;
  }

  constructor(canvas, url, wasm, face, options, view) {
    Object.assign(this, {
      face, url, decoder: new FapDecoder(wasm), view, session: options.session ?? null, fps: 25,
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
      this.view.faps = this.decoder.values;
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
