#include "render/audio_output.h"

#include <alsa/asoundlib.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>
#include <vector>

#include "config/error.h"

namespace mien::render {
namespace {

using Clock = std::chrono::steady_clock;

// alsa-lib prints its own lines ("ALSA lib confmisc.c:855:... cannot find card '0'") on stderr
// while it fails; the player reports the failure once, in its own words.
void ignoreAlsaMessage(const char*, int, const char*, int, const char*, ...) {}

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

// The ALSA handle and its feeder thread. Only the feeder calls into ALSA after construction.
struct AudioPlayer::Device {
  snd_pcm_t* pcm = nullptr;
  int rate = 0;
  snd_pcm_uframes_t chunk = 512;  // samples per write, about a period
  double latency = 0.08;          // seconds of buffering asked for

  std::mutex mutex;
  std::deque<std::int16_t> queue;  // guarded by mutex
  std::int64_t written = 0;        // samples handed to ALSA, guarded by mutex
  bool quit = false;               // guarded by mutex
  bool restart = false;            // drop the device's buffer before the next write, guarded by mutex

  // The clock: samples played at `stamp` (written - delay), published by the feeder.
  std::atomic<std::int64_t> played{0};
  std::atomic<std::int64_t> stamp_ns{0};  // steady_clock, since `start`
  Clock::time_point start;
  std::thread feeder;

  void run() {
    std::vector<std::int16_t> buffer(chunk);
    while (true) {
      std::size_t take = 0;
      {
        std::lock_guard lock(mutex);
        if (quit) return;
        if (restart) {
          // What the device holds but has not played is dropped: the written count falls back to
          // the played one, so the clock runs on without a jump.
          snd_pcm_drop(pcm);
          snd_pcm_prepare(pcm);
          written = std::min(written, static_cast<std::int64_t>(std::llround(now() * rate)));
          written_atomic.store(written);
          played.store(written);
          stamp_ns.store(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count());
          restart = false;
        }
        take = std::min<std::size_t>(queue.size(), chunk);
        std::copy_n(queue.begin(), take, buffer.begin());
        queue.erase(queue.begin(), queue.begin() + static_cast<std::ptrdiff_t>(take));
        // Silence keeps the device, and so the clock, running between utterances.
        std::fill(buffer.begin() + static_cast<std::ptrdiff_t>(take), buffer.end(), std::int16_t{0});
        written += static_cast<std::int64_t>(chunk);
        written_atomic.store(written);
      }
      // A device that swallows samples without a clock of its own (ALSA's "null") would let the
      // written count, and so the clock, run away: never get more than the buffer ahead of real time.
      const double ahead = static_cast<double>(written_atomic.load()) / rate - secondsSince(start) - latency;
      if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
      snd_pcm_uframes_t done = 0;
      while (done < chunk) {
        snd_pcm_sframes_t n = snd_pcm_writei(pcm, buffer.data() + done, chunk - done);
        if (n < 0) n = snd_pcm_recover(pcm, static_cast<int>(n), 1);  // an underrun: prepare and go on
        if (n < 0) {  // the device is gone (unplugged): the clock runs on, on the system clock
          failed.store(true);
          return;
        }
        done += static_cast<snd_pcm_uframes_t>(n);
      }
      snd_pcm_sframes_t delay = 0;
      if (snd_pcm_delay(pcm, &delay) < 0) delay = 0;
      std::int64_t total = 0;
      {
        std::lock_guard lock(mutex);
        total = written;
      }
      played.store(std::max<std::int64_t>(total - delay, 0));
      stamp_ns.store(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count());
    }
  }

  double now() const {
    // Between the feeder's reports the clock runs on the system clock, never past what was written.
    const double at = static_cast<double>(stamp_ns.load()) * 1e-9;
    const double played_seconds = static_cast<double>(played.load()) / rate;
    const double written_seconds = static_cast<double>(written_atomic.load()) / rate;
    const double extrapolated = played_seconds + std::max(0.0, secondsSince(start) - at);
    const double t = failed.load() ? extrapolated : std::min(extrapolated, written_seconds);
    // A report that comes in slower than the extrapolation must not turn the clock back.
    double previous = last.load();
    while (t > previous && !last.compare_exchange_weak(previous, t)) {
    }
    return std::max(t, previous);
  }
  mutable std::atomic<double> last{0.0};
  std::atomic<bool> failed{false};  // the feeder stopped on an ALSA error
  std::atomic<std::int64_t> written_atomic{0};
};

AudioPlayer::AudioPlayer(int sample_rate, const std::string& device, double latency)
    : sample_rate_(sample_rate), start_(Clock::now()) {
  if (sample_rate < 8000 || sample_rate > 192000)
    throw InputError(
        errorText("render::AudioPlayer", "sample rate", "8000..192000 Hz", std::to_string(sample_rate)));
  if (device == "none") {
    error_ = "audio output disabled (--audio-device none)";
    return;
  }
  snd_lib_error_set_handler(ignoreAlsaMessage);
  snd_pcm_t* pcm = nullptr;
  int code = snd_pcm_open(&pcm, device.c_str(), SND_PCM_STREAM_PLAYBACK, 0);
  if (code >= 0) {
    code = snd_pcm_set_params(pcm, SND_PCM_FORMAT_S16_LE, SND_PCM_ACCESS_RW_INTERLEAVED, 1,
                              static_cast<unsigned>(sample_rate), 1,
                              static_cast<unsigned>(std::clamp(latency, 0.01, 1.0) * 1e6));
    if (code < 0) snd_pcm_close(pcm);
  }
  if (code < 0) {
    error_ = "ALSA " + device + ": " + snd_strerror(code);
    return;
  }
  device_ = std::make_unique<Device>();
  device_->pcm = pcm;
  device_->rate = sample_rate;
  device_->latency = std::clamp(latency, 0.01, 1.0);
  device_->start = start_;
  device_->feeder = std::thread([d = device_.get()] { d->run(); });
}

AudioPlayer::~AudioPlayer() {
  if (!device_) return;
  {
    std::lock_guard lock(device_->mutex);
    device_->quit = true;
  }
  device_->feeder.join();
  snd_pcm_drop(device_->pcm);
  snd_pcm_close(device_->pcm);
}

bool AudioPlayer::hasDevice() const {
  return device_ != nullptr;
}

double AudioPlayer::play(std::span<const std::int16_t> pcm, bool interrupt) {
  if (!device_) {
    const double start = interrupt ? now() : std::max(now(), silent_queue_end_);
    silent_queue_end_ = start + static_cast<double>(pcm.size()) / sample_rate_;
    return start;
  }
  std::lock_guard lock(device_->mutex);
  if (interrupt) {
    device_->queue.clear();
    device_->restart = true;
    device_->queue.insert(device_->queue.end(), pcm.begin(), pcm.end());
    return device_->now();  // the feeder restarts the device from here
  }
  const std::int64_t first = device_->written + static_cast<std::int64_t>(device_->queue.size());
  device_->queue.insert(device_->queue.end(), pcm.begin(), pcm.end());
  return static_cast<double>(first) / sample_rate_;
}

void AudioPlayer::stop() {
  if (!device_) {
    silent_queue_end_ = 0.0;
    return;
  }
  std::lock_guard lock(device_->mutex);
  device_->queue.clear();
  device_->restart = true;
}

double AudioPlayer::now() const {
  return device_ ? device_->now() : secondsSince(start_);
}

}  // namespace mien::render
