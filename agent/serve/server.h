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
// With state_dir set, each session snapshots itself after each change, every snapshot_period
// seconds and on close; a client connecting with ?session=ID resumes that session (HTTP 404
// without a snapshot, 409 while it is connected).
// With config.script, every session runs that dialogue script; the file is checked four times a
// second and a changed one that loads and fits the emotion model replaces it in every session.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <iosfwd>
#include <memory>

#include "agent/serve/session.h"
#include "agent/serve/static_site.h"

namespace mien::agent::serve {

class Server {
 public:
  // Throws InputError for a bad config (e.g. a non-loopback host without a token).
  explicit Server(const ServeConfig& config, SessionHooks* hooks = nullptr);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  // Binds and listens. Returns the port (useful with port 0). Throws RuntimeError when it cannot bind.
  std::uint16_t listen();
  // Also answers plain HTTP GET on the port with the files of `site` (agent/serve/static_site.h);
  // the WebSocket endpoint stays where it is. Call before run().
  void serveSite(StaticSite site);
  // Serves until stop(). Call from one thread.
  void run();
  // Thread-safe: makes run() return soon.
  void stop();
  std::size_t sessionCount() const;
  std::uint64_t framesDropped() const;  // frames skipped for slow clients, in total

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// True for 127.0.0.0/8, ::1 and "localhost".
bool isLoopback(std::string_view host);

// The stdin/stdout JSON-lines mode: one message per input line; replies, JSON frames (at the
// session's rate, in real time), base64 audio and events one per output line. Stops at end of
// input once speech is over, or after `frames` frames when frames > 0. `hooks` (may be null)
// should synthesise synchronously (AgentServices(config, true)).
void serveJsonLines(const ServeConfig& config, std::istream& in, std::ostream& out, std::int64_t frames = 0,
                    SessionHooks* hooks = nullptr);

// Persistence: the snapshot file of `session` in `dir` (DIR/session-ID.json), and its atomic
// write (DIR/session-ID.json.tmp, then rename). Throws RuntimeError when it cannot write.
std::filesystem::path snapshotPath(const std::filesystem::path& dir, std::uint64_t session);
void writeSnapshot(const std::filesystem::path& dir, std::uint64_t session, const std::string& json);

}  // namespace mien::agent::serve
