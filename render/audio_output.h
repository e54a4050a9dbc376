// Sound for the live view, and the clock that drives its animation.
//
// AudioPlayer plays mono 16-bit PCM through ALSA (libasound2, Debian's own sound API; a PulseAudio
// or PipeWire desktop serves ALSA's "default" device too). A feeder thread keeps the device busy,
// writing silence between utterances, so the device's clock never stops: now() is the number of
// samples the device has played (written minus snd_pcm_delay()) over the sample rate. That is the
// clock the animation follows, so the lips stay on the sound whatever the device's latency.
//
// A device that takes samples faster than it plays them (ALSA's "null", which discards them) is
// paced by the system clock, so the clock stays within the buffer latency of real time.
//
// Without a usable device (a machine with no sound card, as in CI, or `device` "none"), the player
// is silent: play() only schedules, and now() is std::chrono::steady_clock since construction.
// error() then says why the device could not be opened; the caller reports it once. A device
// that fails later (unplugged) goes silent and its clock carries on from the system clock.
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace mien::render {

class AudioPlayer {
 public:
  // Opens ALSA PCM `device` (e.g. "default", "hw:0", "null") for `sample_rate` Hz mono, with about
  // `latency` seconds of buffering. Falls back to the system clock as described above; never throws
  // for a missing device. Throws InputError for a sample rate outside 8000..192000 Hz.
  AudioPlayer(int sample_rate, const std::string& device = "default", double latency = 0.08);
  ~AudioPlayer();
  AudioPlayer(const AudioPlayer&) = delete;
  AudioPlayer& operator=(const AudioPlayer&) = delete;

  // True when sound goes to a device and the device's clock drives now().
  bool hasDevice() const;
  // Why there is no device, e.g. "ALSA default: No such file or directory"; empty with a device.
  const std::string& error() const { return error_; }
  int sampleRate() const { return sample_rate_; }

  // Plays `pcm` (mono, sampleRate() Hz), copying it: after whatever is still queued, or with
  // `interrupt` at once, dropping the queue and the device's buffer (a new line cuts the old one
  // off, and its sound starts within a write of now() instead of after the buffer's latency).
  // Returns the time on now()'s clock, seconds, at which its first sample will be heard.
  double play(std::span<const std::int16_t> pcm, bool interrupt = false);
  // Drops whatever is queued and not yet heard (an interrupted utterance).
  void stop();
  // Seconds on the playback clock (see above). Monotonic.
  double now() const;

 private:
  struct Device;
  std::unique_ptr<Device> device_;  // null: silent, system clock
  std::string error_;
  int sample_rate_;
  std::chrono::steady_clock::time_point start_;
  double silent_queue_end_ = 0.0;  // silent player: when the last scheduled sound would end
};

}  // namespace mien::render
