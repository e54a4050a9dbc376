// Where `mien serve` keeps session snapshots (protocol.md "Persistence"): a directory of one JSON
// file per session (`--state-dir DIR`), or a Redis server shared by several instances
// (`--state-store redis://HOST:PORT`), so that a session resumes on any instance after its own
// one dies. The snapshot text is the same in both (Session::snapshot()).
//
// Redis keys: `mien:session:ID` holds a session's snapshot (SET replaces it whole, atomically),
// `mien:next_session` the last session number given (INCR: numbers are unique across instances).
// Redis over hiredis (Debian's libhiredis-dev), synchronous, with a 2 s timeout on connecting and
// on each command; a dropped connection is opened again at the next call.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace mien::agent::serve {

class StateStore {
 public:
  virtual ~StateStore() = default;
  // Stores `json` as the snapshot of `session`, replacing the old one whole. Throws RuntimeError.
  virtual void save(std::uint64_t session, const std::string& json) = 0;
  // The snapshot of `session`, or nullopt when there is none. Throws RuntimeError.
  virtual std::optional<std::string> load(std::uint64_t session) = 0;
  virtual bool contains(std::uint64_t session) = 0;
  // A number for a new session, above every stored one (and, with Redis, never given twice).
  virtual std::uint64_t newSession() = 0;
  // How errors name a snapshot: DIR/session-ID.json, or redis://HOST:PORT/mien:session:ID.
  virtual std::string source(std::uint64_t session) const = 0;
};

// DIR/session-ID.json, written atomically (DIR/session-ID.json.tmp, then a rename). Throws
// RuntimeError when DIR cannot be created.
std::unique_ptr<StateStore> directoryStore(const std::filesystem::path& dir);

// Connects to `url` (redis://HOST:PORT, or redis://HOST for port 6379) and checks it answers
// PING. Throws InputError for a malformed URL, RuntimeError when Redis cannot be reached.
std::unique_ptr<StateStore> redisStore(const std::string& url);

// Persistence: the snapshot file of `session` in `dir` (DIR/session-ID.json), and its atomic
// write. Throws RuntimeError when it cannot write.
std::filesystem::path snapshotPath(const std::filesystem::path& dir, std::uint64_t session);
void writeSnapshot(const std::filesystem::path& dir, std::uint64_t session, const std::string& json);

}  // namespace mien::agent::serve
