#include "speech/sphinx.h"

#include <err.h>
#include <pocketsphinx.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <unordered_map>

#include "config/error.h"
#include "speech/audio_file.h"

namespace mien::speech {
namespace {

constexpr int kSphinxRate = 16000;      // Hz: the model's sample rate
constexpr double kFrameSeconds = 0.01;  // the model's frame step (feat.params: -frate 100)

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

struct DecoderDeleter {
  void operator()(ps_decoder_t* decoder) const { ps_free(decoder); }
};
using Decoder = std::unique_ptr<ps_decoder_t, DecoderDeleter>;

// A decoder over the acoustic model with `options` (name, value pairs) on top of the common ones:
// no voice-activity cut (frame indices stay those of the audio), cepstral means per utterance (as
// the model's feat.params), no log, an empty dictionary (the phones are added as words).
Decoder makeSphinxDecoder(const SphinxModelFiles& model,
                          std::vector<std::pair<std::string, std::string>> options) {
  const std::string acoustic = model.acoustic.string();
  std::vector<std::pair<std::string, std::string>> all = {
      {"-hmm", acoustic}, {"-dict", "/dev/null"}, {"-remove_silence", "no"}, {"-cmn", "batch"}};
  all.insert(all.end(), options.begin(), options.end());
  err_set_logfp(nullptr);  // sphinxbase logs every option and model file to stderr otherwise
  // An argv as a program's command line (its first entry the program's name).
  std::vector<const char*> argv = {"mien"};
  for (const auto& [name, value] : all) {
    argv.push_back(name.c_str());
    argv.push_back(value.c_str());
  }
  cmd_ln_t* config = cmd_ln_parse_r(nullptr, ps_args(), static_cast<int32>(argv.size()),
                                    const_cast<char**>(argv.data()), TRUE);
  if (!config) {
    throw RuntimeError(errorText("speech::makeSphinxDecoder", "decoder options",
                                 "options PocketSphinx accepts", "a refusal of its command-line parser"));
  }
  Decoder decoder(ps_init(config));
  cmd_ln_free_r(config);
  if (!decoder) {
    throw RuntimeError(errorText("speech::makeSphinxDecoder", "decoder",
                                 "PocketSphinx to load its model from " + acoustic, "a failure"));
  }
  return decoder;
}

constexpr const char* kPhones[] = {"AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH", "D",  "DH",
                                   "EH", "ER", "EY", "F",  "G",  "HH", "IH", "IY", "JH", "K",
                                   "L",  "M",  "N",  "NG", "OW", "OY", "P",  "R",  "S",  "SH",
                                   "T",  "TH", "UH", "UW", "V",  "W",  "Y",  "Z",  "ZH"};

// The phones as words of their own (lower-case names) and "sil" for silence.
void addPhoneWords(ps_decoder_t* decoder) {
  for (const char* phone : kPhones) ps_add_word(decoder, lower(phone).c_str(), phone, FALSE);
  ps_add_word(decoder, "sil", "SIL", TRUE);
}

struct SphinxState {
  std::mutex mutex;
  std::unique_ptr<SphinxModelFiles> model;
  Decoder aligner, recognizer;
};

SphinxState& state() {
  static SphinxState value;
  return value;
}

const SphinxModelFiles& modelOf(SphinxState& s) {
  if (!s.model) s.model = std::make_unique<SphinxModelFiles>(findSphinxModel());
  return *s.model;
}

// The segments of the decoder's best path, `audio` already at 16 kHz.
std::vector<SphinxPhone> decode(ps_decoder_t* decoder, const Audio& audio) {
  std::vector<SphinxPhone> out;
  if (audio.pcm.empty()) return out;
  // The decoder keeps state across utterances (the first decode of a process differs from later
  // decodes of the same audio; digital silence does not reset it): a fixed utterance first, 100 ms of
  // low pseudo-random noise, makes every result the same whatever was decoded before.
  static const std::vector<std::int16_t> kPrime = [] {
    std::vector<std::int16_t> noise(kSphinxRate / 10);
    std::uint32_t state = 12345;
    for (auto& sample : noise) {
      state = state * 1664525u + 1013904223u;
      sample = static_cast<std::int16_t>(static_cast<int>(state >> 22) - 512);
    }
    return noise;
  }();
  if (ps_start_utt(decoder) < 0) return out;
  ps_process_raw(decoder, kPrime.data(), kPrime.size(), FALSE, TRUE);
  ps_end_utt(decoder);
  if (ps_start_utt(decoder) < 0) return out;
  ps_process_raw(decoder, audio.pcm.data(), audio.pcm.size(), FALSE, TRUE);
  ps_end_utt(decoder);
  std::int32_t score = 0;
  if (!ps_get_hyp(decoder, &score)) return out;
  for (ps_seg_t* seg = ps_seg_iter(decoder); seg; seg = ps_seg_next(seg)) {
    int first = 0, last = 0;
    ps_seg_frames(seg, &first, &last);
    const char* word = ps_seg_word(seg);
    // Null transitions of a grammar (the skipped optional silences) take no frame.
    if (!word || std::string_view(word) == "(NULL)" || last < first) continue;
    out.push_back({word, 0, first * kFrameSeconds, (last + 1) * kFrameSeconds});
  }
  return out;
}

Audio at16k(const Audio& audio) {
  return audio.sample_rate == kSphinxRate ? audio : resampleAudio(audio, kSphinxRate);
}

// "( a b | a c )": a word's pronunciations as a JSGF alternative of phone words.
std::string alternatives(const Pronunciations& word) {
  std::string out = "(";
  for (std::size_t k = 0; k < word.size(); ++k) {
    if (k) out += " |";
    for (const std::string& phone : word[k]) out += " " + lower(phone);
  }
  return out + " )";
}

}  // namespace

SphinxModelFiles findSphinxModel(const std::filesystem::path& dir) {
  std::filesystem::path folder = dir;
  if (folder.empty()) {
    const char* variable = std::getenv("MIEN_POCKETSPHINX_MODEL");
    folder = variable && *variable ? variable : "/usr/share/pocketsphinx/model/en-us";
  }
  SphinxModelFiles files{folder / "en-us", folder / "cmudict-en-us.dict"};
  std::error_code error;
  if (!std::filesystem::is_regular_file(files.acoustic / "mdef", error) ||
      !std::filesystem::is_regular_file(files.dictionary, error)) {
    throw InputError(errorText("speech::findSphinxModel", "PocketSphinx model",
                               "a folder with en-us/mdef and cmudict-en-us.dict (Debian package "
                               "pocketsphinx-en-us)",
                               folder.string()));
  }
  return files;
}

std::vector<Pronunciations> cmuPronunciations(const std::vector<std::string>& words) {
  std::unordered_map<std::string, std::vector<std::size_t>> wanted;
  for (std::size_t k = 0; k < words.size(); ++k) wanted[lower(words[k])].push_back(k);
  std::vector<Pronunciations> out(words.size());
  std::ifstream stream([] {
    SphinxState& s = state();
    const std::lock_guard lock(s.mutex);
    return modelOf(s).dictionary;
  }());
  // One pass over the dictionary (134 000 lines), keeping the lines of the words asked for.
  for (std::string line; std::getline(stream, line);) {
    const std::size_t space = line.find(' ');
    if (space == std::string::npos || space == 0) continue;
    std::string_view name = std::string_view(line).substr(0, space);
    if (const auto paren = name.find('('); paren != std::string_view::npos && paren > 0)
      name = name.substr(0, paren);
    const auto it = wanted.find(std::string(name));
    if (it == wanted.end()) continue;
    std::istringstream fields(line.substr(space));
    std::vector<std::string> phones;
    for (std::string phone; fields >> phone;) phones.push_back(phone);
    if (phones.empty()) continue;
    for (const std::size_t k : it->second) out[k].push_back(phones);
  }
  return out;
}

std::vector<SphinxPhone> sphinxAlign(const Audio& audio, const std::vector<Pronunciations>& words) {
  if (words.empty()) return {};
  std::string grammar = "#JSGF V1.0;\ngrammar mien;\npublic <utterance> = [ sil ]";
  for (const Pronunciations& word : words) grammar += " " + alternatives(word) + " [ sil ]";
  grammar += ";\n";
  const Audio input = at16k(audio);
  std::vector<SphinxPhone> path;
  {
    SphinxState& s = state();
    const std::lock_guard lock(s.mutex);
    if (!s.aligner) {
      // Wide beams: the grammar allows one sentence, so pruning only risks losing it.
      s.aligner = makeSphinxDecoder(modelOf(s), {{"-fsgusefiller", "no"},
                                                 {"-beam", "1e-80"},
                                                 {"-pbeam", "1e-80"},
                                                 {"-wbeam", "1e-60"},
                                                 {"-bestpath", "no"}});
      addPhoneWords(s.aligner.get());
    }
    if (ps_set_jsgf_string(s.aligner.get(), "align", grammar.c_str()) < 0 ||
        ps_set_search(s.aligner.get(), "align") < 0) {
      throw RuntimeError(errorText("speech::sphinxAlign", "grammar", "one PocketSphinx accepts", grammar));
    }
    path = decode(s.aligner.get(), input);
  }
  // Which word each phone belongs to: the path's phones (silences aside) are one pronunciation of
  // each word in turn; reach[w][p]: words 0..w-1 can produce phones 0..p-1.
  std::vector<std::size_t> spoken;
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (path[k].phone != "sil") spoken.push_back(k);
  }
  const std::size_t n = spoken.size();
  std::vector<std::vector<int>> reach(words.size() + 1, std::vector<int>(n + 1, -1));
  reach[0][0] = 0;
  for (std::size_t w = 0; w < words.size(); ++w) {
    for (std::size_t p = 0; p <= n; ++p) {
      if (reach[w][p] < 0) continue;
      for (std::size_t alt = 0; alt < words[w].size(); ++alt) {
        const auto& phones = words[w][alt];
        if (p + phones.size() > n) continue;
        bool same = true;
        for (std::size_t q = 0; q < phones.size() && same; ++q)
          same = lower(phones[q]) == path[spoken[p + q]].phone;
        if (same && reach[w + 1][p + phones.size()] < 0)
          reach[w + 1][p + phones.size()] = static_cast<int>(alt);
      }
    }
  }
  if (n == 0 || reach[words.size()][n] < 0) return {};
  std::vector<std::size_t> word_of(n);
  for (std::size_t w = words.size(), p = n; w > 0; --w) {
    const std::size_t length = words[w - 1][static_cast<std::size_t>(reach[w][p])].size();
    for (std::size_t q = p - length; q < p; ++q) word_of[q] = w - 1;
    p -= length;
  }
  std::size_t next = 0, word = 0;
  for (std::size_t k = 0; k < path.size(); ++k) {
    if (next < n && spoken[next] == k) {
      word = word_of[next++];
      for (char& c : path[k].phone) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    } else {
      path[k].phone = "SIL";
    }
    path[k].word = word;
  }
  return path;
}

std::vector<SphinxPhone> sphinxRecognizePhones(const Audio& audio) {
  const Audio input = at16k(audio);
  SphinxState& s = state();
  const std::lock_guard lock(s.mutex);
  if (!s.recognizer) {
    // Gaussian mixtures evaluated every second frame (-ds 2) with the best 2 Gaussians of each
    // codebook (-topn 2). The phone loop has no phonetic language model (ps_set_allphone with none:
    // any phone may follow any other at no cost; this PocketSphinx computes the loop's insertion
    // penalty before it reads -lw, so -pip has no effect): the model's trigram (en-us-phone.lm.bin)
    // is looked up once per exiting phone and successor, as costly as all the acoustic scores
    // together, and the viseme path of speech/viseme_recognizer.h, which these phones feed, has a
    // change cost of its own. docs/performance.md measures both.
    s.recognizer = makeSphinxDecoder(
        modelOf(s), {{"-allphone_ci", "yes"}, {"-ds", "2"}, {"-topn", "2"}, {"-bestpath", "no"}});
    if (ps_set_allphone(s.recognizer.get(), "phones", nullptr) < 0 ||
        ps_set_search(s.recognizer.get(), "phones") < 0) {
      s.recognizer.reset();
      throw RuntimeError(errorText("speech::sphinxRecognizePhones", "phone loop", "one PocketSphinx accepts",
                                   "a refusal of ps_set_allphone"));
    }
  }
  std::vector<SphinxPhone> out = decode(s.recognizer.get(), input);
  for (SphinxPhone& p : out) {
    if (p.phone.front() == '+' || p.phone.front() == '[') p.phone = "NOISE";
  }
  return out;
}

Utterance utteranceOfSphinxPhones(const Audio& audio, const std::vector<SphinxPhone>& phones,
                                  std::vector<std::size_t>* kept) {
  Utterance out;
  out.sample_rate = audio.sample_rate;
  out.pcm = audio.pcm;
  out.language = "en";
  const auto total = static_cast<std::int64_t>(audio.pcm.size());
  const auto toSample = [&](double seconds) {
    return std::clamp<std::int64_t>(std::llround(seconds * audio.sample_rate), 0, total);
  };
  for (std::size_t k = 0; k < phones.size(); ++k) {
    const std::int64_t start = toSample(phones[k].start), end = toSample(phones[k].end);
    if (end <= start) continue;
    const std::string_view mnemonic = espeakOfArpabet(phones[k].phone);
    out.phonemes.push_back(
        {mnemonic.empty() || mnemonic == "_" ? "_:" : std::string(mnemonic), start, end - start});
    if (kept) kept->push_back(k);
  }
  return out;
}

std::string_view espeakOfArpabet(std::string_view phone) {
  static const std::map<std::string_view, std::string_view> table = {
      {"AA", "A:"}, {"AE", "a"}, {"AH", "@"}, {"AO", "O:"}, {"AW", "aU"}, {"AY", "aI"},  {"B", "b"},
      {"CH", "tS"}, {"D", "d"},  {"DH", "D"}, {"EH", "E"},  {"ER", "3:"}, {"EY", "eI"},  {"F", "f"},
      {"G", "g"},   {"HH", "h"}, {"IH", "I"}, {"IY", "i:"}, {"JH", "dZ"}, {"K", "k"},    {"L", "l"},
      {"M", "m"},   {"N", "n"},  {"NG", "N"}, {"OW", "oU"}, {"OY", "OI"}, {"P", "p"},    {"R", "r"},
      {"S", "s"},   {"SH", "S"}, {"T", "t"},  {"TH", "T"},  {"UH", "U"},  {"UW", "u:"},  {"V", "v"},
      {"W", "w"},   {"Y", "j"},  {"Z", "z"},  {"ZH", "Z"},  {"SIL", "_"}, {"NOISE", "_"}};
  const auto it = table.find(phone);
  return it == table.end() ? std::string_view{} : it->second;
}

std::vector<std::string> arpabetOfEspeak(std::string_view mnemonic) {
  static const std::map<std::string_view, std::vector<std::string>> table = {
      {"p", {"P"}},          {"b", {"B"}},          {"m", {"M"}},          {"f", {"F"}},
      {"v", {"V"}},          {"T", {"TH"}},         {"D", {"DH"}},         {"t", {"T"}},
      {"d", {"D"}},          {"k", {"K"}},          {"g", {"G"}},          {"N", {"NG"}},
      {"x", {"K"}},          {"tS", {"CH"}},        {"dZ", {"JH"}},        {"S", {"SH"}},
      {"Z", {"ZH"}},         {"s", {"S"}},          {"z", {"Z"}},          {"n", {"N"}},
      {"l", {"L"}},          {"@L", {"AH", "L"}},   {"r", {"R"}},          {"w", {"W"}},
      {"j", {"Y"}},          {";", {"Y"}},          {"h", {"HH"}},         {"a", {"AE"}},
      {"aa", {"AA"}},        {"A:", {"AA"}},        {"A", {"AA"}},         {"A@", {"AA", "R"}},
      {"V", {"AH"}},         {"0", {"AA"}},         {"E", {"EH"}},         {"e@", {"EH", "R"}},
      {"@", {"AH"}},         {"3", {"ER"}},         {"3:", {"ER"}},        {"I", {"IH"}},
      {"i", {"IY"}},         {"i:", {"IY"}},        {"O", {"AO"}},         {"O:", {"AO"}},
      {"O@", {"AO", "R"}},   {"o@", {"AO", "R"}},   {"U", {"UH"}},         {"u:", {"UW"}},
      {"U@", {"UH", "R"}},   {"aI", {"AY"}},        {"aU", {"AW"}},        {"eI", {"EY"}},
      {"OI", {"OY"}},        {"oU", {"OW"}},        {"i@", {"IY", "AH"}},  {"i@3", {"IY", "ER"}},
      {"aI@", {"AY", "AH"}}, {"aI3", {"AY", "ER"}}, {"aU@", {"AW", "AH"}}, {"e", {"EH"}},
      {"o", {"OW"}},         {"u", {"UW"}},         {"y", {"IY"}}};
  std::string_view key = mnemonic;
  for (;;) {
    if (const auto it = table.find(key); it != table.end()) return it->second;
    if (key.size() < 2 || std::string_view("0123456789#/-^").find(key.back()) == std::string_view::npos)
      break;
    key.remove_suffix(1);
  }
  return {};
}

}  // namespace mien::speech
