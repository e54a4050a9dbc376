"""Abuses of `mien serve`, over a real socket (a WebSocket client written here on plain sockets, so
that it can send what no well-behaved library would) and over --stdio.

Each abuse is a Case of kind "serve:ws" or "serve:stdio". After every WebSocket abuse a new client
must still connect, get its `welcome` and an answer to `get_state`: one client never kills or
freezes the server. Every `error` reply must be in the one wording
(`agent::...(): FIELD, expected ... but got ...`), and every stdout line of --stdio one JSON object.
"""

from __future__ import annotations

import base64
import json
import os
import re
import select
import signal
import socket
import struct
import subprocess
import time
from pathlib import Path

import corpus

WORDED = re.compile(r"^agent::[\w:]+\(\): .+ expected .+ but got ")
LEAKS = ("json.exception", "vector::", "basic_string", "what():", "std::", "websocketpp", "asio")


class Ws:
    """A WebSocket client on a plain socket."""

    def __init__(self, port: int, path: str = "/", timeout: float = 5.0, handshake: bool = True):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=timeout)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buffer = b""
        self.status = None
        if handshake:
            key = base64.b64encode(os.urandom(16)).decode()
            self.sock.sendall((f"GET {path} HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\n"
                               f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
            while b"\r\n\r\n" not in self.buffer:
                data = self.sock.recv(65536)
                if not data:
                    break
                self.buffer += data
            head, _, self.buffer = self.buffer.partition(b"\r\n\r\n")
            self.status = int(head.split(b" ")[1]) if head.startswith(b"HTTP/") else None

    def send(self, payload: bytes, opcode: int = 1, fin: bool = True) -> None:
        mask = os.urandom(4)
        header = bytes([(0x80 if fin else 0) | opcode])
        n = len(payload)
        if n < 126:
            header += bytes([0x80 | n])
        elif n < 65536:
            header += bytes([0x80 | 126]) + struct.pack(">H", n)
        else:
            header += bytes([0x80 | 127]) + struct.pack(">Q", n)
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload)) if n < 200000 else _mask(payload, mask)
        self.sock.sendall(header + mask + masked)

    def text(self, value) -> None:
        self.send(value if isinstance(value, bytes) else json.dumps(value).encode(), 1)

    def frame(self, timeout: float = 5.0):
        """(opcode, payload) of the next frame, or None when the connection closed or timed out."""
        deadline = time.monotonic() + timeout
        while True:
            if len(self.buffer) >= 2:
                b0, b1 = self.buffer[0], self.buffer[1]
                n, at = b1 & 0x7F, 2
                if n == 126 and len(self.buffer) >= 4:
                    n, at = struct.unpack(">H", self.buffer[2:4])[0], 4
                elif n == 127 and len(self.buffer) >= 10:
                    n, at = struct.unpack(">Q", self.buffer[2:10])[0], 10
                if (b1 & 0x7F) < 126 or at > 2:
                    if len(self.buffer) >= at + n:
                        payload, self.buffer = self.buffer[at : at + n], self.buffer[at + n :]
                        return b0 & 0x0F, payload
            left = deadline - time.monotonic()
            if left <= 0:
                return None
            ready, _, _ = select.select([self.sock], [], [], left)
            if not ready:
                return None
            try:
                data = self.sock.recv(1 << 16)
            except OSError:
                return None
            if not data:
                return None
            self.buffer += data

    def reply(self, timeout: float = 5.0):
        """The next text message that is a reply (ok, state, stats, error), skipping the stream."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            got = self.frame(deadline - time.monotonic())
            if got is None:
                return None
            opcode, payload = got
            if opcode == 8:
                return {"closed": struct.unpack(">H", payload[:2])[0] if len(payload) >= 2 else 0}
            if opcode == 1:
                message = json.loads(payload)
                if message.get("type") in ("ok", "state", "stats", "error"):
                    return message
        return None

    def close(self) -> None:
        try:
            self.sock.close()
        except OSError:
            pass


def _mask(payload: bytes, mask: bytes) -> bytes:
    whole = (mask * (len(payload) // 4 + 1))[: len(payload)]
    return (int.from_bytes(payload, "little") ^ int.from_bytes(whole, "little")).to_bytes(len(payload), "little")


def _error_problem(message) -> str:
    """'' when `message` is an error reply in the one wording."""
    if not isinstance(message, dict) or message.get("type") != "error":
        return f"expected an error reply but got {str(message)[:200]}"
    text = message.get("error", "")
    if not WORDED.match(text):
        return f"error not in the one wording: {text[:300]}"
    for leak in LEAKS:
        if leak in text:
            return f"error with library text {leak!r}: {text[:300]}"
    return ""


class Server:
    def __init__(self, mien: str, work: Path, extra: list[str]):
        self.process = subprocess.Popen([mien, "serve", "--port", "0", *extra], stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, start_new_session=True)
        line = self.process.stdout.readline().decode()
        self.port = int(json.loads(line)["listening"].split(":")[1]) if line else 0

    def alive(self) -> str:
        """'' when a new client gets its welcome and a state."""
        if self.process.poll() is not None:
            return f"server exited with {self.process.returncode}: {self.process.stderr.read().decode()[-300:]}"
        try:
            client = Ws(self.port, timeout=10)
            got = client.frame(10)
            if not got or b"welcome" not in got[1]:
                return f"no welcome: {got}"
            client.text({"type": "get_state", "id": "alive"})
            state = client.reply(10)
            client.close()
            if not state or state.get("type") != "state":
                return f"no state reply: {state}"
        except OSError as error:
            return f"cannot connect: {error}"
        return ""

    def stop(self) -> tuple[int | str, float]:
        start = time.monotonic()
        self.process.send_signal(signal.SIGTERM)
        try:
            code = self.process.wait(10)
        except subprocess.TimeoutExpired:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait()
            return "hang", time.monotonic() - start
        return code, time.monotonic() - start


def ws_abuses(client_factory):
    """(name, function(server) -> problem)."""

    def expect_error(message, after=None):
        def abuse(server):
            c = Ws(server.port)
            c.frame()  # welcome
            c.text(message) if not isinstance(message, tuple) else c.send(*message)
            problem = _error_problem(c.reply())
            if not problem and after:
                c.text(after)
                reply = c.reply()
                if not reply or reply.get("type") == "error":
                    problem = f"the connection did not stay: {reply}"
            c.close()
            return problem
        return abuse

    def expect_close(payload, opcode=1, codes=(1009, 1007, 1002, 1008)):
        def abuse(server):
            c = Ws(server.port)
            c.frame()
            try:
                c.send(payload, opcode)
            except OSError:  # closed (reset) while the message was still being sent
                c.close()
                return ""
            deadline = time.monotonic() + 10
            while time.monotonic() < deadline:
                got = c.frame(deadline - time.monotonic())
                if got is None:
                    c.close()
                    return ""  # the server closed the socket
                if got[0] == 8:
                    code = struct.unpack(">H", got[1][:2])[0] if len(got[1]) >= 2 else 0
                    c.close()
                    return "" if code in codes else f"closed with {code}, expected one of {codes}"
                if got[0] == 1 and b'"error"' in got[1]:
                    c.close()
                    return _error_problem(json.loads(got[1]))
            c.close()
            return "connection neither closed nor answered in 10 s"
        return abuse

    def flood(server):
        c = Ws(server.port)
        c.frame()
        for i in range(400):
            c.text({"type": "get_state", "id": i})
        errors = replies = 0
        deadline = time.monotonic() + 15
        while replies + errors < 400 and time.monotonic() < deadline:
            r = c.reply(deadline - time.monotonic())
            if r is None:
                break
            if r.get("type") == "error":
                if _error_problem(r):
                    return _error_problem(r)
                errors += 1
            else:
                replies += 1
        c.close()
        return "" if errors > 0 and replies >= 20 else f"{replies} replies and {errors} rate-limit errors for 400 messages"

    def slow_client(server):
        slow = Ws(server.port)
        slow.sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        slow.text({"type": "say", "text": "A long sentence for a client that never reads. " * 20})
        time.sleep(0.5)
        fast = Ws(server.port)
        frames = 0
        start = time.monotonic()
        while time.monotonic() - start < 3:
            got = fast.frame(1)
            if got and got[0] == 2 and got[1][:1] != b"\xff":
                frames += 1
        slow.close()
        fast.close()
        return "" if frames >= 50 else f"the other client got {frames} frames in 3 s (expected about 75)"

    def half_closed(server):
        c = Ws(server.port)
        c.frame()
        c.text({"type": "say", "text": "half closed"})
        c.sock.shutdown(socket.SHUT_WR)
        time.sleep(1)
        c.close()
        return ""

    def raw(payload: bytes):
        def abuse(server):
            s = socket.create_connection(("127.0.0.1", server.port), timeout=5)
            try:
                s.sendall(payload)
                s.settimeout(2)  # the server may keep it open: the check is that others are served
                while s.recv(65536):
                    pass
            except OSError:
                pass
            s.close()
            return ""
        return abuse

    def chunk(utterance, sample, rate, pcm):
        return struct.pack("<4sIII", b"\xffMAI", utterance, sample, rate) + pcm

    def audio_out_of_order(server):
        c = Ws(server.port)
        c.frame()
        c.text({"type": "say_audio", "sample_rate": 16000})
        opened = c.reply()
        if not opened or opened.get("type") != "ok":
            return f"say_audio: {opened}"
        u = opened["utterance"]
        c.send(chunk(u, 5000, 16000, b"\0" * 3200), 2)  # a gap before the first sample
        problem = _error_problem(c.reply())
        c.send(chunk(u, 0, 8000, b"\0" * 3200), 2)  # another rate
        problem = problem or _error_problem(c.reply())
        c.send(chunk(u + 7, 0, 16000, b"\0" * 3200), 2)  # another utterance
        problem = problem or _error_problem(c.reply())
        c.send(chunk(u, 0, 16000, b"\0" * 3), 2)  # half a sample
        problem = problem or _error_problem(c.reply())
        c.close()
        return problem

    def many_sessions(server):
        clients, refused = [], 0
        for _ in range(60):
            c = Ws(server.port, timeout=10)
            if c.status == 503:
                refused += 1
                c.close()
            else:
                clients.append(c)
        problem = "" if refused == 60 - 20 else f"{len(clients)} sessions opened and {refused} refused with max_sessions 20"
        for c in clients:
            c.close()
        time.sleep(1)
        return problem

    def many_sockets(server):
        socks = []
        for _ in range(500):
            try:
                socks.append(socket.create_connection(("127.0.0.1", server.port), timeout=5))
            except OSError:
                break
        problem = server.alive()
        for s in socks:
            s.close()
        return "" if not problem else f"with 500 idle sockets open: {problem}"

    return [
        ("malformed JSON", expect_error(b'{"type": "say", "text": ', {"type": "get_state"})),
        ("a JSON array", expect_error(b"[1, 2, 3]", {"type": "get_state"})),
        ("unknown type", expect_error({"type": "dance"}, {"type": "get_state"})),
        ("no type", expect_error({"text": "hi"}, {"type": "get_state"})),
        ("type a number", expect_error({"type": 5}, {"type": "get_state"})),
        ("text a number", expect_error({"type": "say", "text": 42}, {"type": "get_state"})),
        ("nested 30,000 deep", expect_error(b"[" * 30000 + b"]" * 30000, {"type": "get_state"})),
        ("number 1e999", expect_error(b'{"type":"set_emotion","arousal":1e999}', {"type": "get_state"})),
        ("arousal nan-like string", expect_error({"type": "set_emotion", "arousal": "nan"}, {"type": "get_state"})),
        ("likelihood 1.5", expect_error({"type": "event", "name": "x", "values": {"likelihood": 1.5}}, {"type": "get_state"})),
        ("duplicate key", expect_error(b'{"type":"say","text":"a","text":"b"}', {"type": "get_state"})),
        ("say_audio rate 0", expect_error({"type": "say_audio", "sample_rate": 0}, {"type": "get_state"})),
        ("say_audio_end of no utterance", expect_error({"type": "say_audio_end", "utterance": 99}, {"type": "get_state"})),
        ("input without a script", expect_error({"type": "input", "text": "hi"}, {"type": "get_state"})),
        ("a mark of no emotion", expect_error({"type": "say", "text": "hi [glee 0.5]"}, {"type": "get_state"})),
        ("a pause of 1e9 s", expect_error({"type": "say", "text": "hi [pause 1000000000] there"}, {"type": "get_state"})),
        ("binary garbage", expect_error((os.urandom(64), 2), {"type": "get_state"})),
        ("audio chunks out of order", audio_out_of_order),
        ("text not UTF-8", expect_close(b'{"type":"say","text":"\xff\xfe"}', 1)),
        ("a message of 1 MB", expect_close(b'{"type":"say","text":"' + b"x" * (1 << 20) + b'"}', 1)),
        ("a binary message of 1 MB", expect_close(os.urandom(1 << 20), 2)),
        ("flood of 400 messages", flood),
        ("slow client", slow_client),
        ("half-closed socket", half_closed),
        ("HTTP garbage before the handshake", raw(os.urandom(4000))),
        ("a handshake header of 1 MB", raw(b"GET / HTTP/1.1\r\nX: " + b"a" * (1 << 20) + b"\r\n\r\n")),
        ("handshake cut in the middle", raw(b"GET / HTTP/1.1\r\nHost: x\r\nUpgra")),
        ("60 sessions past max_sessions 20", many_sessions),
        ("500 idle sockets", many_sockets),
    ]


def stdio_cases(mien: str, work: Path):
    """(name, stdin lines, extra args, what must hold)."""
    bad_lines = [
        b'{"type": "say", "text": ',
        b"[1, 2, 3]",
        b'{"type":"dance"}',
        b'{"type":"say","text":"\xff\xfe"}',
        b"[" * 30000 + b"]" * 30000,
        b'{"type":"say","text":"' + b"x" * 70000 + b'"}',
        b'{"type":"say_audio_chunk","utterance":99,"sample":0,"pcm":"AAAA"}',
        b'{"type":"say_audio","sample_rate":16000}',
        b'{"type":"say_audio_chunk","utterance":1,"sample":999,"pcm":"AAAA"}',
        b'{"type":"say_audio_chunk","utterance":1,"sample":0,"pcm":"!!!not base64!!!"}',
        b'{"type":"say_audio_chunk","utterance":1,"sample":0,"pcm":"AAA"}',
        b'{"type":"set_emotion","arousal":1e999}',
        b'{"type":"say","text":"a","text":"b"}',
        b"\x00\x01\x02\x03 binary",
        os.urandom(2000).replace(b"\n", b" "),
    ]
    return [
        ("bad lines of every class", bad_lines, ["--frames", "40"], len(bad_lines) - 1),  # say_audio is good
        ("a flood of 3,000 lines", [b'{"type":"get_state"}'] * 3000, ["--frames", "40"], 0),
        ("stdin ends mid-line", [b'{"type":"say","text":"half'], ["--frames", "10"], 1),
    ]


def run_all(mien: str, work: Path):
    results = []
    config = work / "serve-abuse.yaml"
    config.write_text("max_sessions: 20\n")
    server = Server(mien, work, ["--config", str(config)])
    for name, abuse in ws_abuses(None):
        case = corpus.Case("serve:ws", name, ["serve", "--port", "0", "--config", str(config)], [])
        start = time.monotonic()
        try:
            problem = abuse(server)
        except (OSError, ValueError) as error:
            problem = f"the client failed: {error!r}"
        alive = server.alive()
        klass = ""
        if alive:
            klass = "crash" if server.process.poll() is not None and server.process.returncode < 0 else "hang"
            problem = f"{problem}; after it, {alive}" if problem else f"after it, {alive}"
        elif problem:
            klass = "wording" if "wording" in problem or "library" in problem else "accepted"
        results.append((case, (klass, problem), time.monotonic() - start))
        if alive:  # a new server for the next abuse
            server.stop()
            server = Server(mien, work, ["--config", str(config)])
    # SIGTERM while a session speaks
    c = Ws(server.port)
    c.frame()
    c.text({"type": "say", "text": "Stop me while I am speaking this rather long sentence. " * 5})
    time.sleep(0.3)
    code, seconds = server.stop()
    case = corpus.Case("serve:ws", "SIGTERM while a session speaks", ["serve", "--port", "0"], [])
    problem = "" if code == 0 and seconds < 3 else f"exit {code} after {seconds:.1f} s"
    results.append((case, ("hang" if code == "hang" else ("exit" if problem else ""), problem), seconds))
    c.close()
    # --script: a 30,000-character input against `.+`
    script = work / "corpus/script/dot-plus.yaml"
    if script.exists():
        server = Server(mien, work, ["--script", str(script)])
        c = Ws(server.port)
        c.frame()
        c.text({"type": "input", "text": "x" * 30000})
        reply = c.reply(10)
        c.close()
        alive = server.alive()
        case = corpus.Case("serve:ws", "--script: a 30,000-character input against .+", ["serve", "--script", str(script)], [])
        problem = alive or ("" if reply and reply.get("type") == "ok" else f"reply {reply}")
        results.append((case, ("crash" if alive else ("accepted" if problem else ""), problem), 0.0))
        server.stop()
    # --stdio
    for name, lines, extra, errors in stdio_cases(mien, work):
        case = corpus.Case("serve:stdio", name, ["serve", "--stdio", *extra], [])
        stdin = b"\n".join(lines) + (b"\n" if not name.startswith("stdin ends") else b"")
        start = time.monotonic()
        try:
            done = subprocess.run([mien, "serve", "--stdio", *extra], input=stdin, capture_output=True, timeout=60)
        except subprocess.TimeoutExpired:
            results.append((case, ("hang", "killed after 60 s"), 60.0))
            continue
        problem, klass = "", ""
        replies = []
        for line in done.stdout.splitlines():
            try:
                message = json.loads(line)
            except ValueError:
                problem, klass = f"stdout line not JSON: {line[:200]!r}", "wording"
                break
            if not isinstance(message, dict):
                problem, klass = f"stdout line not an object: {line[:200]!r}", "wording"
                break
            if message.get("type") == "error":
                replies.append(message)
                if _error_problem(message):
                    problem, klass = _error_problem(message), "wording"
        if done.returncode < 0:
            problem, klass = f"signal {-done.returncode}", "crash"
        elif done.returncode != 0:
            problem, klass = f"exit {done.returncode}: {done.stderr.decode()[-300:]}", "exit"
        elif not problem and len(replies) < errors:
            problem, klass = f"{len(replies)} error replies for {errors} bad lines", "accepted"
        results.append((case, (klass, problem), time.monotonic() - start))
    return results
