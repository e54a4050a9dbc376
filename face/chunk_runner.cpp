#include "face/chunk_runner.h"

#include <atomic>
#include <cassert>
#include <chrono>
#include <thread>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mien::face {
namespace {

void cpuRelax() {
#if defined(__SSE2__)
  _mm_pause();
#endif
}

// Spins on `flag` until it differs from `old`, for up to `budget`, then sleeps in wait().
template <typename Budget>
std::uint32_t awaitChange(const std::atomic<std::uint32_t>& flag, std::uint32_t old, Budget budget) {
  std::uint32_t now = flag.load(std::memory_order_acquire);
  const auto until = std::chrono::steady_clock::now() + budget;
  for (std::uint32_t i = 1; now == old; ++i) {
    cpuRelax();
    if (i % 256 == 0 && std::chrono::steady_clock::now() > until) flag.wait(old, std::memory_order_acquire);
    now = flag.load(std::memory_order_acquire);
  }
  return now;
}

}  // namespace

// post() publishes the pass (function, context, chunk count; next_chunk: the first not yet
// taken) with the release of `posted`; wait() returns once the worker has found no chunk left.
struct ChunkRunner::Worker {
  static constexpr std::chrono::microseconds kWorkerSpin{500}, kCallerSpin{3000};
  std::atomic<std::uint32_t> posted{0}, finished{0}, next_chunk{0};
  std::atomic<bool> stop{false};
  ChunkFunction function = nullptr;
  void* context = nullptr;
  std::uint32_t chunks = 0;
  std::thread thread;

  Worker() : thread([this] { loop(); }) {}
  ~Worker() {
    stop.store(true, std::memory_order_relaxed);
    posted.fetch_add(1, std::memory_order_release);
    posted.notify_one();
    thread.join();
  }
  void post() {
    posted.fetch_add(1, std::memory_order_release);
    posted.notify_one();
  }
  void wait() {
    const std::uint32_t target = posted.load(std::memory_order_relaxed);
    for (std::uint32_t done = finished.load(std::memory_order_acquire); done != target;)
      done = awaitChange(finished, done, kCallerSpin);
  }
  void drain(int thread_index) {
    for (;;) {
      const std::uint32_t chunk = next_chunk.fetch_add(1, std::memory_order_relaxed);
      if (chunk >= chunks) return;
      function(context, chunk, thread_index);
    }
  }
  void loop() {
    std::uint32_t seen = 0;
    for (;;) {
      seen = awaitChange(posted, seen, kWorkerSpin);
      if (stop.load(std::memory_order_relaxed)) return;
      drain(1);
      finished.store(seen, std::memory_order_release);
      finished.notify_one();
    }
  }
};

ChunkRunner::ChunkRunner() = default;
ChunkRunner::~ChunkRunner() = default;
ChunkRunner::ChunkRunner(ChunkRunner&&) noexcept = default;
ChunkRunner& ChunkRunner::operator=(ChunkRunner&&) noexcept = default;

void ChunkRunner::setThreads(int count) {
  assert((count == 1 || count == 2) && "face::ChunkRunner::setThreads(): count must be 1 or 2");
  if (count == 1) {
    worker_.reset();
  } else if (!worker_) {
    worker_ = std::make_unique<Worker>();
  }
}

void ChunkRunner::run(std::uint32_t chunks, ChunkFunction function, void* context) {
  if (!worker_ || chunks == 1) {
    for (std::uint32_t chunk = 0; chunk < chunks; ++chunk) function(context, chunk, 0);
    return;
  }
  worker_->function = function;
  worker_->context = context;
  worker_->chunks = chunks;
  worker_->next_chunk.store(0, std::memory_order_relaxed);  // published by post()
  worker_->post();
  worker_->drain(0);
  worker_->wait();
}

}  // namespace mien::face
