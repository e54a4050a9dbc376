#include "speech/timings.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <sstream>

#include "config/error.h"
#include "config/schema.h"
#include "config/json_input.h"
#include "speech/espeak_engine.h"
#include "speech/audio_file.h"

namespace mien::speech {
namespace {

double roundTime(double seconds) {
  return std::round(seconds * 1e5) / 1e5;
}

}  // namespace

std::string formatTimings(const Utterance& utterance, const SpeechPlan& plan) {
  nlohmann::ordered_json out;
  out["duration"] = roundTime(utterance.duration());
  auto phonemes = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < utterance.phonemes.size(); ++i) {
    const auto& p = utterance.phonemes[i];
    nlohmann::ordered_json item;
    item["phoneme"] = p.phoneme;
    item["start"] = roundTime(utterance.seconds(p.start));
    item["end"] = roundTime(utterance.seconds(p.start + p.duration));
    item["viseme"] = i < plan.phoneme_visemes.size() ? plan.phoneme_visemes[i] : 0;
    phonemes.push_back(item);
  }
  out["phonemes"] = phonemes;
  auto words = nlohmann::ordered_json::array();
  for (const auto& w : utterance.words) {
    nlohmann::ordered_json item;
    item["word"] = w.text;
    item["start"] = roundTime(utterance.seconds(w.start));
    item["end"] = roundTime(utterance.seconds(w.end));
    words.push_back(item);
  }
  out["words"] = words;
  return out.dump(2) + "\n";
}

Utterance utteranceFromTimings(std::string_view text, std::string_view source, std::vector<std::int16_t> pcm,
                               int sample_rate, const std::string& voice, EspeakEngine* phonemizer) {
  const JsonInput input{source, "speech::readTimings"};
  const auto fail = [&](const std::string& path, std::string_view expected, std::string_view got) {
    return input.error(path, expected, got);
  };
  const nlohmann::json json = input.parse(text);
  if (!json.is_object()) throw fail("the document", "an object", json.type_name());
  for (const auto& [key, value] : json.items()) {
    if (key != "duration" && key != "phonemes" && key != "words") {
      throw fail("unknown key " + key, "one of: duration, phonemes, words", quote(key));
    }
  }
  Utterance utterance;
  utterance.sample_rate = sample_rate;
  utterance.pcm = std::move(pcm);
  utterance.language = languageOfVoice(voice);
  const double audio = utterance.duration();
  const auto toSample = [&](double seconds) {
    return static_cast<std::int64_t>(std::llround(seconds * sample_rate));
  };
  // Reads one timed item: its label key and [start, end] within the audio, after the previous end.
  double previous_end = 0;
  const auto readItem = [&](const nlohmann::json& item, const std::string& path, const char* label,
                            std::string& name, double& start, double& end) {
    if (!item.is_object()) throw fail(path, "an object", item.type_name());
    for (const auto& [key, value] : item.items()) {
      const bool phoneme = std::string_view(label) == "phoneme";
      if (key != label && key != "start" && key != "end" && !(phoneme && key == "viseme")) {
        throw fail(path + "." + key,
                   std::string("one of: ") + label + ", start, end" +
                       (std::string(label) == "phoneme" ? ", viseme" : ""),
                   quote(key));
      }
    }
    if (!item.contains(label) || !item[label].is_string()) {
      throw fail(path + "." + label, "a string", item.contains(label) ? shown(item[label]) : "nothing");
    }
    name = item[label].get<std::string>();
    requireUtf8(name, input.where);
    for (const char* key : {"start", "end"}) {
      if (!item.contains(key) || !item[key].is_number()) {
        throw fail(path + "." + key, "a number of seconds",
                   item.contains(key) ? shown(item[key]) : "nothing");
      }
    }
    start = item["start"].get<double>();
    end = item["end"].get<double>();
    if (start < previous_end - 1e-6) {
      throw fail(path + ".start", "seconds >= the previous end " + std::to_string(previous_end),
                 shown(item["start"]));
    }
    if (end < start)
      throw fail(path + ".end", "seconds >= start " + shown(item["start"]), shown(item["end"]));
    if (end > audio + 0.01) {
      throw fail(path + ".end", "seconds within the audio's " + std::to_string(audio), shown(item["end"]));
    }
    previous_end = end;
  };
  const bool has_phonemes = json.contains("phonemes");
  const bool has_words = json.contains("words");
  if (!has_phonemes && !has_words) throw fail("phonemes", "phoneme or word timings", "neither");
  if (json.contains("duration") && !json["duration"].is_number()) {
    throw fail("duration", "a number of seconds", shown(json["duration"]));
  }
  // Gaps between timed items become pauses, so that phonemes cover the speech contiguously.
  const auto pushPhoneme = [&](const std::string& name, double start, double end) {
    const std::int64_t s = toSample(start);
    const std::int64_t e =
        std::min<std::int64_t>(toSample(end), static_cast<std::int64_t>(utterance.pcm.size()));
    if (!utterance.phonemes.empty()) {
      const auto& last = utterance.phonemes.back();
      const std::int64_t last_end = last.start + last.duration;
      if (s > last_end) utterance.phonemes.push_back({"_", last_end, s - last_end});
    }
    if (e > s) utterance.phonemes.push_back({name, s, e - s});
  };
  if (has_words) {
    const auto& words = json["words"];
    if (!words.is_array()) throw fail("words", "an array", words.type_name());
    previous_end = 0;
    for (std::size_t i = 0; i < words.size(); ++i) {
      std::string word;
      double start = 0, end = 0;
      readItem(words[i], "words[" + std::to_string(i) + "]", "word", word, start, end);
      utterance.words.push_back({word, toSample(start), toSample(end)});
    }
  }
  if (has_phonemes) {
    const auto& phonemes = json["phonemes"];
    if (!phonemes.is_array()) throw fail("phonemes", "an array", phonemes.type_name());
    previous_end = 0;
    for (std::size_t i = 0; i < phonemes.size(); ++i) {
      std::string name;
      double start = 0, end = 0;
      const std::string path = "phonemes[" + std::to_string(i) + "]";
      readItem(phonemes[i], path, "phoneme", name, start, end);
      if (phonemes[i].contains("viseme")) {
        const nlohmann::json& viseme = phonemes[i]["viseme"];
        if (!viseme.is_number_integer() || viseme.get<std::int64_t>() < 0 ||
            viseme.get<std::int64_t>() > 14) {
          throw fail(path + ".viseme", "an integer 0-14", shown(viseme));
        }
      }
      pushPhoneme(name, start, end);
    }
  } else {
    if (!phonemizer) throw fail("phonemes", "phoneme timings (no phonemiser for word timings)", "words only");
    for (const auto& word : utterance.words) {
      std::vector<std::string> names;
      std::istringstream split(phonemizer->phonemize(word.text, voice));
      for (std::string name; split >> name;) {
        if (name != "_" && name != "||" && name != "|") names.push_back(name);
      }
      const double start = utterance.seconds(word.start);
      const double step = (utterance.seconds(word.end) - start) / std::max<std::size_t>(1, names.size());
      for (std::size_t k = 0; k < names.size(); ++k) {
        pushPhoneme(names[k], start + step * static_cast<double>(k),
                    start + step * static_cast<double>(k + 1));
      }
    }
  }
  return utterance;
}

Utterance readExternalUtterance(const std::filesystem::path& wav, const std::filesystem::path& timings,
                                const std::string& voice, EspeakEngine* phonemizer) {
  Audio audio = readAudioFile(wav);
  const std::string text = config::readFile(timings, "speech::readTimings");
  return utteranceFromTimings(text, timings.string(), std::move(audio.pcm), audio.sample_rate, voice,
                              phonemizer);
}

}  // namespace mien::speech
