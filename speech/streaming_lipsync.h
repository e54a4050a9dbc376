// Lip-sync of audio as it arrives (a live stream, `say_audio` of `mien serve`): the audio-only
// recogniser (speech/viseme_recognizer.h) and the ordinary co-articulation, legibility and
// expression of speech/lipsync.h, decoded over a sliding window.
//
// Per pushed chunk (push(): the MFCC of the new audio allocates; the stream's own buffers are
// reserved for `max_seconds` at construction):
//   * MFCC rows (speech/mfcc.h, unnormalised) and log energies of each new 10 ms frame once the
//     audio reaches kFeatureReach seconds past its centre (its window, its deltas' ±2 frames and
//     the resampler's margin), computed over the new audio plus kFeatureMargin seconds before it;
//   * rms(k) of the loudness envelope (speech/loudness.h), and the running loudest frame.
// Per mouth frame at audio time t (frame()):
//   * windowed decoding: the Viterbi path of the recogniser over the last `window` seconds of
//     frames, normalised with the mean and variance of every frame so far (the offline recogniser
//     normalises over the whole utterance, which a stream does not have yet), silence below the
//     loudest frame so far less 35 dB (or −60 dB re full scale);
//   * its runs of one class become segments (LipSync::segment, through `table` and
//     kVisemeMnemonics as recognizeVisemes does; a segment's `phoneme` is its run's first frame),
//     the last one open at the newest frame; the
//     envelope over the window (reference: the loudest rms so far) is smoothed;
//   * LipSync::frame of that plan at t, with the expression of the moment: bilabials close and
//     the other legibility constraints hold whatever the expression.
// The lookahead is bounded: frame t sees the audio up to t + lag (ready() is the latest t that
// has it), so the mouth trails the audio by `lag`; co-articulation anticipates only what that
// lookahead holds. Past the newest decoded frame the last class holds and the jaw's loudness share
// falls to 0.
//
// With a transcript (espeak-ng's rendering of the audio's text: its phonemes in order, with their
// durations) the recogniser's free Viterbi gives way to a forced alignment, advanced as frames come:
//   * the phonemes form a left-to-right chain of states (an HMM with minimum durations, as in
//     Rabiner 1989, "A tutorial on hidden Markov models", Proc. IEEE 77(2) §IV.D): phoneme i is
//     min(max(1, round(kTranscriptMinShare · d_i / step)), kTranscriptMinFrames) states in a row (d_i:
//     its rendered duration), the last of which may repeat; a diphthong's later half of them show
//     its end viseme. A pause of the rendering (a mnemonic starting with '_', consecutive ones
//     merged) is one repeating state that may be skipped, and so are the silences before and after
//     the phonemes, since another voice pauses where it likes;
//   * a frame's score in a state is the recogniser's score of the state's viseme class
//     (visemeFrameScores over the frames measured by then, so a frame within the model's context of
//     the newest one sees that one repeated; without the class's prior: the transcript says which
//     class comes next); a silent frame (the silence rule of
//     the recogniser) scores 0 in a pause, −kClosurePenalty in a stop (p b t d k g: their closure
//     is silent) and −kSilentSpeechPenalty in any other phoneme;
//   * each decode advances the Viterbi scores of every state over the frames measured since the
//     last one (each frame once, normalised with the mean and variance of every frame measured by
//     then); the back pointers of the last `window` seconds are kept, and the decode traces the
//     best path back from the newest frame (at the end: from the last phoneme or the silence after it);
//   * the path's runs of one phoneme (and half of a diphthong) become that phoneme's segments
//     (LipSync::segment with its rule in `table`), so a /p b m/ of the transcript is a bilabial
//     segment and its legibility constraint closes the lips.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "speech/lipsync.h"
#include "speech/viseme_recognizer.h"

namespace mien::speech {

struct StreamingOptions {
  double lag = 0.12;         // seconds of audio a frame waits for past its own time
  double window = 1.2;       // seconds of recent frames decoded for each mouth frame
  double max_seconds = 600;  // longest stream; push() refuses audio beyond it
};

inline constexpr double kFeatureReach = 0.05;  // seconds of audio past a frame's centre it needs
inline constexpr double kFeatureMargin = 0.1;  // seconds before new audio recomputed with it
// The transcript's alignment (above): minimum durations and the scores of silent frames.
inline constexpr double kTranscriptMinShare = 0.5;  // of a phoneme's rendered duration
inline constexpr int kTranscriptMinFrames = 5;      // frames: the longest minimum
inline constexpr double kClosurePenalty = 1;        // log-likelihood units per silent frame of a stop
inline constexpr double kSilentSpeechPenalty = 8;   // per silent frame of another phoneme

class StreamingLipSync {
 public:
  // `model`, `lipsync` and `table` outlive this. `sample_rate`: Hz of the pushed mono audio,
  // 8000 to 192000. Allocates for options.max_seconds.
  // With a `transcript` (espeak-ng's rendering of the audio's text, read at construction only;
  // `table` is its language's), the audio is aligned to its phonemes; throws InputError
  // `speech::StreamingLipSync(): transcript, expected phonemes to align the audio to but got none`
  // for a rendering without a phoneme that is not a pause, and `speech::StreamingLipSync():
  // phoneme of language en, expected a mnemonic listed in its phoneme table but got "xx"`.
  StreamingLipSync(const VisemeModel& model, const LipSync& lipsync, const PhonemeTable& table,
                   int sample_rate, StreamingOptions options = {}, const Utterance* transcript = nullptr);
  // The transcript, as the constructor takes it, given later: before the first frame() (the audio
  // pushed until then is aligned at that frame). Throws as the constructor does, changing nothing.
  void setTranscript(const Utterance& transcript);

  // Appends mono 16-bit samples and measures the frames they complete. False, and nothing
  // appended, when the stream would pass max_seconds.
  bool push(std::span<const std::int16_t> samples);
  // No more audio: the last frames are measured without waiting for audio past them.
  void finish();
  bool finished() const { return finished_; }

  int sampleRate() const { return sample_rate_; }
  std::int64_t samples() const { return static_cast<std::int64_t>(pcm_.size()); }
  double received() const { return static_cast<double>(pcm_.size()) / sample_rate_; }
  // The latest audio time whose frame has its whole lookahead: received − lag, all once finished.
  double ready() const { return finished_ ? received() : received() - options_.lag; }
  const StreamingOptions& options() const { return options_; }

  // The mouth at audio time `t` seconds (the latest decode of the window ending at the newest
  // frame), as LipSync::frame makes it; false on the bad data LipSync::frame rejects. No allocation.
  bool frame(double t, const ExpressionInput& expression, face::FapFrame& out);
  // Decodes the newest frames if the last decode lacks them (frame() does so itself): for readers
  // of the decode (decodedClasses(), decodedPhonemes()) after finish().
  void refresh() {
    if (decoded_upto_ != energy_.size() || decoded_finished_ != finished_ || classes_.empty()) decode();
  }
  // The loudness envelope e(t) of the last decode (0..1; 0 outside it).
  double loudness(double t) const { return plan_.loudnessAt(t); }
  // Viseme classes of the last decode and the frame index of the first (for tests and events).
  std::span<const int> decodedClasses() const { return classes_; }
  std::size_t decodedFirstFrame() const { return decoded_first_; }
  // With a transcript: the phoneme of each decoded frame (an index into the transcript's phonemes;
  // −1 in the silences before and after them); empty without one.
  std::span<const int> decodedPhonemes() const { return phonemes_; }
  bool transcribed() const { return !states_.empty(); }
  double step() const { return model_.step; }  // seconds between frames: frame k is at k · step

 private:
  void measure(bool all);  // features of the frames the audio now completes
  void decode();           // Viterbi over the window, then the plan
  // The transcript's alignment: one state of the chain, and the Viterbi step of each new frame.
  struct AlignState {
    int phoneme = -1;  // index into the transcript's phonemes; -1: the silence before or after them
    int viseme = 0;
    bool repeats = false;  // may last more than one frame
    bool skippable = false;
    double silent_score = 0;              // the score of a silent frame in it
    double amplitude = 1, dominance = 1;  // its phoneme's rule
  };
  void align(const std::array<double, kMfccWidth>& mean, const std::array<double, kMfccWidth>& deviation,
             double silence);
  void traceAlignment(std::size_t first, std::size_t count);

  const VisemeModel& model_;
  const LipSync& lipsync_;
  const PhonemeTable& table_;
  int sample_rate_;
  StreamingOptions options_;
  int frame_grain_ = 1;  // frames per whole number of samples (a slice starts on such a frame)
  std::vector<std::int16_t> pcm_;
  std::vector<float> raw_;     // frames × kMfccWidth, unnormalised
  std::vector<float> energy_;  // dB per frame
  std::vector<float> rms_;     // loudness rms(k) per frame (16-bit units)
  std::array<double, kMfccWidth> sum_{}, square_{};
  float loudest_ = -1e30f;
  float loudest_rms_ = 0;
  bool finished_ = false;
  std::size_t decoded_upto_ = 0;   // frames measured when the plan was last decoded
  bool decoded_finished_ = false;  // the last decode knew the audio had ended
  // The decode (reused buffers).
  std::vector<float> normalised_;
  std::vector<std::array<std::uint8_t, kVisemeCount>> back_;
  std::vector<int> classes_;
  std::size_t decoded_first_ = 0;
  std::vector<float> levels_;
  SpeechPlan plan_;
  // The transcript's alignment (empty without one).
  std::vector<AlignState> states_;
  std::vector<double> score_, next_score_;  // per state: the best path ending there at the newest frame
  std::vector<std::uint8_t> steps_;  // window × states ring: 0 stayed, 1 came from s − 1, 2 from s − 2
  std::size_t aligned_ = 0;          // frames the alignment has taken in
  std::vector<int> phonemes_;
  std::vector<std::size_t> path_;  // per decoded frame: its state
};

}  // namespace mien::speech
