#include "agent/speech_playback.h"

#include <algorithm>
#include <cassert>

#include "agent/live_agent.h"

namespace mien::agent {

std::int64_t SpeechPlayback::cueFrame(const speech::Utterance& utterance, std::string_view text,
                                      std::size_t offset, int fps) {
  assert(fps > 0 && utterance.sample_rate > 0 &&
         "agent::SpeechPlayback::cueFrame(): expected positive rates");
  const std::size_t word = wordAt(text, offset);
  std::int64_t sample = 0;
  if (word < utterance.words.size()) {
    sample = utterance.words[word].start;
  } else if (!text.empty()) {
    const auto samples = static_cast<std::int64_t>(utterance.pcm.size());
    const auto bytes = static_cast<std::int64_t>(text.size());
    sample = samples * static_cast<std::int64_t>(std::min(offset, text.size())) / bytes;
  }
  return std::max<std::int64_t>(sample, 0) * fps / utterance.sample_rate;
}

SpeechPlayback::SpeechPlayback(const speech::Speech& speech, std::string_view text,
                               std::span<const EmotionCue> cues, int fps, std::int64_t start_frame)
    : port_(speech.faps, speech.utterance.pcm, speech.utterance.sample_rate), start_frame_(start_frame) {
  cues_.reserve(cues.size());
  for (const EmotionCue& cue : cues)
    cues_.push_back(
        {start_frame + cueFrame(speech.utterance, text, cue.offset, fps), cue.emotion, cue.intensity});
  std::stable_sort(cues_.begin(), cues_.end(),
                   [](const TimedCue& a, const TimedCue& b) { return a.frame < b.frame; });
}

}  // namespace mien::agent
