// Runs the chunks of one pass on the caller's thread, or on it and one worker thread
// (FaceDeformer::setThreads). Both threads take chunks from one counter until none is left, so a
// slow core (a busy host) takes fewer; the pass's function must let chunks run in any order and
// two at once (each writes only what it owns). run() returns once every chunk has run.
//
// Between passes the worker spins for kWorkerSpin (the next pass of a frame follows within
// microseconds), then sleeps until the next run() wakes it. run() allocates nothing and throws
// nothing; setThreads() allocates (the thread).
#pragma once

#include <cstdint>
#include <memory>

namespace mien::face {

class ChunkRunner {
 public:
  // One chunk of a pass: `thread` 0 is the caller's, 1 the worker's.
  using ChunkFunction = void (*)(void* context, std::uint32_t chunk, int thread);

  ChunkRunner();
  ~ChunkRunner();
  ChunkRunner(ChunkRunner&&) noexcept;
  ChunkRunner& operator=(ChunkRunner&&) noexcept;

  // 1 (no worker) or 2 (starts the worker). Precondition: count is 1 or 2.
  void setThreads(int count);
  int threads() const { return worker_ ? 2 : 1; }

  // Runs function(context, c, thread) for every c in [0, chunks) once; on the caller's thread
  // alone when there is no worker or one chunk.
  void run(std::uint32_t chunks, ChunkFunction function, void* context);

 private:
  struct Worker;
  std::unique_ptr<Worker> worker_;
};

}  // namespace mien::face
