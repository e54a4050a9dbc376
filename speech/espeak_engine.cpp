#include "speech/espeak_engine.h"

#include <espeak-ng/speak_lib.h>

#include <cctype>
#include <clocale>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <optional>

#include "config/error.h"
#include "speech/ssml.h"

namespace mien::speech {
namespace {

constexpr std::string_view kWhere = "speech::EspeakEngine";

// The one owner of espeak-ng in this process. Everything in it runs under `mutex`.
struct EspeakOwner {
  std::mutex mutex;
  std::optional<std::filesystem::path> data_dir;  // set once espeak-ng is initialised
  int sample_rate = 0;
  std::string voice;  // the voice currently selected
  // The audio of the call in progress, kept between calls: espeak-ng hands it over in short
  // chunks, and collecting them here keeps the doubling of a growing buffer out of every
  // utterance; each utterance then gets one buffer of exactly its length.
  std::vector<std::int16_t> pcm;
};

EspeakOwner& owner() {
  static EspeakOwner instance;  // never destroyed before exit; espeak-ng is never terminated
  return instance;
}

// What one espeak_Synth call collects; handed to the callback as user_data.
struct Collector {
  std::vector<std::int16_t>* pcm;
  std::vector<espeak_EVENT> events;
  std::vector<std::string> phonemes;  // mnemonics of PHONEME events, in order
};

int onSynth(short* wav, int count, espeak_EVENT* events) {
  for (espeak_EVENT* event = events; event->type != espeakEVENT_LIST_TERMINATED; ++event) {
    auto* collector = static_cast<Collector*>(event->user_data);
    if (!collector) continue;
    if (event->type == espeakEVENT_PHONEME) {
      char name[9] = {};  // id.string is not NUL-terminated when all 8 bytes are used
      std::memcpy(name, event->id.string, 8);
      collector->phonemes.emplace_back(name);
      collector->events.push_back(*event);
    } else if (event->type == espeakEVENT_WORD || event->type == espeakEVENT_SENTENCE ||
               event->type == espeakEVENT_END) {
      collector->events.push_back(*event);
    }
  }
  if (wav && count > 0 && events->user_data) {
    auto* collector = static_cast<Collector*>(events->user_data);
    collector->pcm->insert(collector->pcm->end(), wav, wav + count);
  }
  return 0;  // continue
}

// Byte offset of the 1-based character position `position` in UTF-8 `text`.
std::size_t byteOfCharacter(std::string_view text, int position) {
  std::size_t byte = 0;
  for (int c = 1; c < position && byte < text.size(); ++c) {
    ++byte;
    while (byte < text.size() && (static_cast<unsigned char>(text[byte]) & 0xC0) == 0x80) ++byte;
  }
  return byte;
}

std::string charactersAt(std::string_view text, int position, int length) {
  const std::size_t begin = byteOfCharacter(text, position);
  const std::size_t end = byteOfCharacter(text, position + length);
  return std::string(text.substr(std::min(begin, text.size()), end > begin ? end - begin : 0));
}

bool isPause(std::string_view phoneme) {
  return phoneme.empty() || phoneme[0] == '_';
}

// espeak_VOICE::languages: (priority byte, NUL-terminated name) pairs, ending with a 0 priority.
bool listsLanguage(const char* languages, std::string_view wanted) {
  const auto lower = [](std::string_view text) {
    std::string out(text);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
  };
  const std::string target = lower(wanted);
  for (const char* p = languages; *p; p += std::strlen(p + 1) + 2) {
    if (lower(p + 1) == target) return true;
  }
  return false;
}

// Initialises espeak-ng once. Caller holds the mutex.
void initialise(EspeakOwner& state, const std::filesystem::path& requested) {
  const std::filesystem::path data = findEspeakData(requested);
  if (state.data_dir) {
    if (!requested.empty() && *state.data_dir != data) {
      throw RuntimeError(errorText(kWhere, "espeak-ng data folder",
                                   "the folder it was initialised with, " + state.data_dir->string() +
                                       " (espeak-ng cannot be re-initialised)",
                                   data.string()));
    }
    return;
  }
  const char* locale = std::setlocale(LC_CTYPE, nullptr);
  const std::string saved_locale = locale ? locale : "C";
  const int rate = espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, data.c_str(),
                                     espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_DONT_EXIT);
  std::setlocale(LC_CTYPE, saved_locale.c_str());
  if (rate <= 0) {
    throw RuntimeError(errorText(kWhere, "espeak_Initialize failed", "a sample rate", std::to_string(rate)));
  }
  espeak_SetSynthCallback(onSynth);
  state.data_dir = data;
  state.sample_rate = rate;
}

// Selects `voice`. Caller holds the mutex.
void selectVoice(EspeakOwner& state, const std::string& voice) {
  if (state.voice == voice) return;
  const auto reject = [&] {
    return InputError(errorText("speech::EspeakEngine::synthesize", "voice",
                                "an espeak-ng voice or language such as en, en-us, en-gb, fr, de, es",
                                quote(voice)));
  };
  // MBROLA voices are listed but produce only silence without mbrola (docs/platform.md §1.3).
  if (voice.empty() || voice.rfind("mb-", 0) == 0 || voice.find_first_of(" \t\n") != std::string::npos)
    throw reject();
  if (espeak_SetVoiceByName(voice.c_str()) != EE_OK) {
    // Names such as "en-gb" only resolve as languages.
    espeak_VOICE spec{};
    spec.languages = voice.c_str();
    if (espeak_SetVoiceByProperties(&spec) != EE_OK) throw reject();
    // Properties fall back to any voice; insist that the chosen voice lists the language asked for.
    const espeak_VOICE* chosen = espeak_GetCurrentVoice();
    if (!chosen || !chosen->languages || !listsLanguage(chosen->languages, voice)) throw reject();
  }
  state.voice = voice;
}

}  // namespace

std::filesystem::path findEspeakData(const std::filesystem::path& data_dir) {
  std::vector<std::filesystem::path> candidates;
  if (!data_dir.empty()) {
    candidates = {data_dir, data_dir / "espeak-ng-data"};
  } else if (const char* env = std::getenv("ESPEAK_DATA_PATH"); env && *env) {
    candidates = {std::filesystem::path(env) / "espeak-ng-data", env};
  } else {
    candidates = {"/usr/lib/x86_64-linux-gnu/espeak-ng-data", "/usr/lib/aarch64-linux-gnu/espeak-ng-data",
                  "/usr/share/espeak-ng-data", "/usr/lib/espeak-ng-data", "/usr/local/share/espeak-ng-data"};
  }
  std::error_code error;
  for (const auto& candidate : candidates) {
    if (std::filesystem::is_regular_file(candidate / "phontab", error)) return candidate;
  }
  throw RuntimeError(
      errorText(kWhere, "espeak-ng data", "a folder with phontab",
                candidates.front().string() + " (set ESPEAK_DATA_PATH or install espeak-ng-data)"));
}

EspeakEngine::EspeakEngine(const std::filesystem::path& data_dir) {
  EspeakOwner& state = owner();
  const std::lock_guard lock(state.mutex);
  initialise(state, data_dir);
}

int EspeakEngine::sampleRate() const {
  EspeakOwner& state = owner();
  const std::lock_guard lock(state.mutex);
  return state.sample_rate;
}

Utterance EspeakEngine::synthesize(const TtsRequest& request) {
  constexpr std::string_view where = "speech::EspeakEngine::synthesize";
  requireUtf8(request.text, where);
  if (request.ssml) checkSsml(request.text, where);
  if (request.rate < 80 || request.rate > 450) {
    throw InputError(errorText(where, "rate", "words per minute in [80, 450]", std::to_string(request.rate)));
  }
  if (request.pitch < 0 || request.pitch > 100) {
    throw InputError(errorText(where, "pitch", "a value in [0, 100]", std::to_string(request.pitch)));
  }
  Utterance utterance;
  utterance.language = languageOfVoice(request.voice);
  EspeakOwner& state = owner();
  Collector collector{&state.pcm, {}, {}};
  {
    const std::lock_guard lock(state.mutex);
    state.pcm.clear();
    selectVoice(state, request.voice);
    espeak_SetParameter(espeakRATE, request.rate, 0);
    espeak_SetParameter(espeakPITCH, request.pitch, 0);
    utterance.sample_rate = state.sample_rate;
    unsigned int flags = espeakCHARS_UTF8 | (request.ssml ? espeakSSML : 0u);
    unsigned int id = 0;
    const espeak_ERROR result = espeak_Synth(request.text.c_str(), request.text.size() + 1, 0, POS_CHARACTER,
                                             0, flags, &id, &collector);
    if (result != EE_OK) {
      throw RuntimeError(
          errorText(where, "espeak_Synth failed", "EE_OK", std::to_string(static_cast<int>(result))));
    }
    utterance.pcm.assign(state.pcm.begin(), state.pcm.end());
  }
  const auto total = static_cast<std::int64_t>(utterance.pcm.size());
  // Phonemes: each lasts until the next one; the last one until the end of the audio.
  std::size_t phoneme_index = 0;
  for (const espeak_EVENT& event : collector.events) {
    if (event.type != espeakEVENT_PHONEME) continue;
    const std::int64_t start = std::min<std::int64_t>(event.sample, total);
    if (!utterance.phonemes.empty()) {
      auto& previous = utterance.phonemes.back();
      previous.duration = std::max<std::int64_t>(0, start - previous.start);
    }
    utterance.phonemes.push_back({collector.phonemes[phoneme_index++], start, 0});
  }
  if (!utterance.phonemes.empty()) {
    auto& last = utterance.phonemes.back();
    last.duration = std::max<std::int64_t>(0, total - last.start);
  }
  // Drop zero-length events (espeak repeats a pause at the very end).
  std::erase_if(utterance.phonemes, [](const PhonemeEvent& p) { return p.duration == 0; });

  // Words: from the word event's start to the end of the last sounding phoneme before the next word.
  std::vector<const espeak_EVENT*> words;
  for (const espeak_EVENT& event : collector.events) {
    if (event.type == espeakEVENT_WORD) words.push_back(&event);
  }
  for (std::size_t w = 0; w < words.size(); ++w) {
    const std::int64_t start = std::min<std::int64_t>(words[w]->sample, total);
    const std::int64_t next =
        w + 1 < words.size() ? std::min<std::int64_t>(words[w + 1]->sample, total) : total;
    std::int64_t first = -1;
    std::int64_t end = start;
    // A phoneme belongs to the word whose event precedes its start (word events lead their first phoneme).
    for (const auto& p : utterance.phonemes) {
      if (p.start < start || p.start >= next) continue;
      if (isPause(p.phoneme)) continue;
      if (first < 0) first = p.start;
      end = p.start + p.duration;
    }
    utterance.words.push_back({charactersAt(request.text, words[w]->text_position, words[w]->length),
                               first >= 0 ? std::max(first, start) : start, std::max(end, start)});
  }
  // Sentences: a SENTENCE event opens one; it runs to the next one or the end.
  for (const espeak_EVENT& event : collector.events) {
    if (event.type != espeakEVENT_SENTENCE) continue;
    if (!utterance.sentences.empty())
      utterance.sentences.back().end = std::min<std::int64_t>(event.sample, total);
    utterance.sentences.push_back({"", std::min<std::int64_t>(event.sample, total), total});
  }
  // Sentence text: the words it spans.
  for (auto& sentence : utterance.sentences) {
    for (const auto& word : utterance.words) {
      if (word.start >= sentence.start && word.start < sentence.end) {
        sentence.text += (sentence.text.empty() ? "" : " ") + word.text;
      }
    }
  }
  return utterance;
}

std::string EspeakEngine::phonemize(std::string_view text, std::string_view voice) {
  constexpr std::string_view where = "speech::EspeakEngine::phonemize";
  requireUtf8(text, where);
  EspeakOwner& state = owner();
  const std::lock_guard lock(state.mutex);
  selectVoice(state, std::string(voice));
  const std::string copy(text);
  const void* cursor = copy.c_str();
  std::string out;
  while (cursor) {
    const char* clause = espeak_TextToPhonemes(&cursor, espeakCHARS_UTF8, static_cast<int>(' ') << 8);
    if (!clause) break;
    for (const char* c = clause; *c; ++c) {
      if (*c == '\'' || *c == ',' || *c == '%' || *c == '=') continue;  // stress marks are not phonemes
      out += *c;
    }
    out += ' ';
  }
  // Collapse runs of spaces.
  std::string collapsed;
  for (char c : out) {
    if (c == ' ' && (collapsed.empty() || collapsed.back() == ' ')) continue;
    collapsed += c;
  }
  while (!collapsed.empty() && collapsed.back() == ' ') collapsed.pop_back();
  return collapsed;
}

}  // namespace mien::speech
