// One synthesised utterance as the frame loop plays it: its mouth track and loudness (a
// FapSequenceSpeech over the audio) and its inline emotion marks ([joy 0.8]) timed on the frame
// clock. LiveAgent::say and the `say` message of `mien serve` (agent/docs/protocol.md, "say")
// both play speech through it, so a mark fires at the same frame in both.
//
// The timing rule, in integer samples and frames:
//
//   sample = the first sample of the word the mark stands before (wordAt(), live_agent.h; the
//            word events of espeak-ng), or, when the synthesiser's words do not line up with the
//            text's, floor(samples · offset / text bytes): the same fraction of the audio as of
//            the text;
//   frame  = start_frame + floor(sample · fps / sample_rate).
//
// That is the frame whose interval [k / fps, (k + 1) / fps) holds the word's first sample, and
// the mark fires before that frame is mixed (fireDue() ahead of Timeline::step()), so the face
// reacts in the frame where the word is first heard, never a frame before. Integer arithmetic
// makes the rule exact: a word starting on a frame boundary belongs to the frame it opens,
// whatever the floating-point rounding of seconds · fps would say.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "agent/timeline.h"
#include "speech/speak.h"

namespace mien::agent {

// An emotion mark of an utterance, its name already resolved against the emotion model.
struct EmotionCue {
  std::size_t offset = 0;   // byte offset of the mark in the utterance's text (Mark::offset)
  std::size_t emotion = 0;  // index of the emotion in the model
  float intensity = 0.0f;   // the mark's value, 0..1
};

class SpeechPlayback {
 public:
  // A cue timed on the frame clock.
  struct TimedCue {
    std::int64_t frame = 0;  // the frame before which it fires (the agent's clock)
    std::size_t emotion = 0;
    float intensity = 0.0f;
  };

  // Plays `speech` (of `text`, the utterance without its marks) from frame `start_frame` at
  // `fps` frames per second, with `cues` timed by the rule above (a stable sort: cues at the same
  // frame keep their order). Copies what it needs; `speech` need not outlive it. Allocates.
  SpeechPlayback(const speech::Speech& speech, std::string_view text, std::span<const EmotionCue> cues,
                 int fps, std::int64_t start_frame);
  SpeechPlayback(const SpeechPlayback&) = delete;
  SpeechPlayback& operator=(const SpeechPlayback&) = delete;

  // The rule above for one mark at byte `offset` of `text`: the frame, counted from the
  // utterance's first frame (0).
  static std::int64_t cueFrame(const speech::Utterance& utterance, std::string_view text, std::size_t offset,
                               int fps);

  // The speech track for Timeline::attachSpeech(); lives as long as this playback.
  SpeechPort& port() { return port_; }
  double duration() const { return port_.duration(); }
  std::int64_t startFrame() const { return start_frame_; }
  std::span<const TimedCue> cues() const { return cues_; }

  // Calls fire(emotion, intensity) for each cue not fired yet whose frame is <= `frame`, in
  // order. Call it with the frame about to be stepped (Timeline::frameIndex()), before
  // Timeline::step(). Allocation-free.
  template <class Fire>
  void fireDue(std::int64_t frame, Fire&& fire) {
    while (next_cue_ < cues_.size() && cues_[next_cue_].frame <= frame) {
      const TimedCue& cue = cues_[next_cue_++];
      fire(cue.emotion, cue.intensity);
    }
  }

 private:
  FapSequenceSpeech port_;
  std::vector<TimedCue> cues_;  // sorted by frame
  std::size_t next_cue_ = 0;
  std::int64_t start_frame_ = 0;
};

}  // namespace mien::agent
