// espeak-ng behind TtsEngine, with its traps wrapped (docs/platform.md §1.1):
//   * it is process-global and not thread-safe: every call goes through one process-wide owner
//     guarded by one mutex, so callers on any thread may share it;
//   * it cannot be re-initialised (espeak_Terminate + espeak_Initialize hangs later): the owner
//     initialises it once, on first use, and never terminates it;
//   * it calls exit(1) when its data is missing: the data folder is checked before initialising
//     and a missing one becomes a RuntimeError;
//   * espeak_Initialize switches LC_CTYPE to C.UTF-8: the caller's LC_CTYPE is restored.
// Timing uses espeak's exact `sample` index of each event, not its truncated millisecond field.
#pragma once

#include <filesystem>
#include <string_view>

#include "speech/tts.h"

namespace mien::speech {

class EspeakEngine final : public TtsEngine {
 public:
  // `data_dir` is espeak-ng's data folder (the one holding phontab) or its parent; empty means
  // $ESPEAK_DATA_PATH, else the Debian default. The first engine of a process initialises
  // espeak-ng with its folder; a later engine naming another folder throws RuntimeError.
  explicit EspeakEngine(const std::filesystem::path& data_dir = {});

  std::string_view name() const override { return "espeak-ng"; }
  Utterance synthesize(const TtsRequest& request) override;

  // Sample rate of every espeak-ng voice, Hz.
  int sampleRate() const;
  // Phoneme mnemonics of `text` without audio (espeak_TextToPhonemes), stress marks removed,
  // separated by spaces: "h @ l oU". For word-only external timings.
  std::string phonemize(std::string_view text, std::string_view voice);
};

// Where espeak-ng's data would be found for `data_dir` (rules above), or throws RuntimeError
// `speech::EspeakEngine(): espeak-ng data, expected a folder with phontab but got DIR`.
std::filesystem::path findEspeakData(const std::filesystem::path& data_dir);

}  // namespace mien::speech
