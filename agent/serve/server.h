// `mien serve`: the WebSocket server for chatbot front-ends (websocketpp over standalone asio, one
// thread). Protocol: agent/docs/protocol.md. Each connection gets a Session (session.h); a frame timer
// ticks every session at the configured rate and sends each client its frame.
//
// Exposure rules: binds 127.0.0.1 by default; any other address requires a token, which clients
// send as `Authorization: Bearer TOKEN` or `?token=TOKEN`. Messages above max_message_bytes close
// the connection (1009); more than max_messages_per_second get an error reply and are dropped;
// a client whose unsent bytes pass max_buffered_bytes misses frames (and gets an I frame when it
// catches up), so a slow client never stalls the others; audio and events are never skipped, and a
// client whose unsent bytes pass 4 x max_buffered_bytes is closed (1008). A malformed message gets
// an error reply and the connection stays open.
//
// Speech results arrive from the hooks' worker thread and are posted to the loop; the first frame
// of an utterance is sent at once (not at the next tick), and that session skips its next tick.
// With state_dir or state_store set (state_store.h: a directory, or Redis shared by several
// instances), each session snapshots itself after each change, every snapshot_period seconds and
// on close; a client connecting with ?session=ID resumes that session (HTTP 404 without a
// snapshot, 409 while it is connected to this instance, 503 when the store does not answer).
// With config.script, every session runs that dialogue script; the file is checked four times a
// second and a changed one that loads and fits the emotion model replaces it in every session.
//
// No client can freeze the server: every call into a session (a message, a frame, a speech
// start) runs on the loop thread timed by that thread's CPU clock, and a session whose call takes
// more than max_step_cpu is sent an error and closed (1011), so each session delays the others'
// frames by at most one such call. The script runner bounds a call's work on its side
// (agent/script.h). Should one call still never return, run()'s watchdog ends the process (code 1,
// a message naming the session) after stall_limit seconds, or stop_grace seconds after stop():
// SIGINT and SIGTERM always stop `mien serve` (StopOnSignals).
#pragma once

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <memory>
#include <string>
#include <thread>

#include "agent/serve/session.h"
#include "agent/serve/state_store.h"
#include "agent/serve/static_site.h"

namespace mien::agent::serve {

class Server {
 public:
  // Throws InputError for a bad config (e.g. a non-loopback host without a token, a malformed
  // state_store URL), RuntimeError when the state store cannot be used (Redis unreachable).
  explicit Server(const ServeConfig& config, SessionHooks* hooks = nullptr);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds and listens. Returns the port (useful with port 0). Throws RuntimeError when it cannot bind.
  std::uint16_t listen();
  // Also answers plain HTTP GET on the port with the files of `site` (agent/serve/static_site.h);
  // the WebSocket endpoint stays where it is. Call before run().
  void serveSite(StaticSite site);
  // Serves until stop(). Call from one thread. Ends the process with code 1 (a message on stderr)
  // when a call into a session holds the loop past stall_limit, or the loop is still busy
  // stop_grace seconds after stop().
  void run();
  // Thread-safe (not from a signal handler: see StopOnSignals): makes run() return soon.
  void stop();
  std::size_t sessionCount() const;
  // Frames not sent, in total: those skipped for slow clients, and every open session's frame of
  // each tick skipped when the loop fell more than 10 frames behind (also logged on stderr).
  std::uint64_t framesDropped() const;
  std::uint64_t ticksSkipped() const;        // frame ticks skipped so, in total
  std::uint64_t sessionsClosedSlow() const;  // sessions closed for a call over max_step_cpu

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// While it lives, SIGINT and SIGTERM call server.stop(). The handler only writes one byte to a
// pipe (async-signal-safe); a thread of its own reads it and stops the server. One at a time.
class StopOnSignals {
 public:
  explicit StopOnSignals(Server& server);  // throws RuntimeError without a pipe
  ~StopOnSignals();
  StopOnSignals(const StopOnSignals&) = delete;
  StopOnSignals& operator=(const StopOnSignals&) = delete;

 private:
  std::thread reader_;
  struct sigaction previous_[2]{};
};

// True for 127.0.0.0/8, ::1 and "localhost".
bool isLoopback(std::string_view host);

// The stdin/stdout JSON-lines mode: one message per input line; replies, JSON frames (at the
// session's rate, in real time), base64 audio and events one per output line. Stops at end of
// input once speech is over, or after `frames` frames when frames > 0. `hooks` (may be null)
// should synthesise synchronously (AgentServices(config, true)).
void serveJsonLines(const ServeConfig& config, std::istream& in, std::ostream& out, std::int64_t frames = 0,
                    SessionHooks* hooks = nullptr);

}  // namespace mien::agent::serve
