// espeak-ng through TtsEngine: real audio and events, voices, SSML, errors, threads.
#include <gtest/gtest.h>

#include <thread>

#include "config/error.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using namespace mien;
using mien::test::espeak;

TEST(Espeak, HelloHasContiguousPhonemesWordsAndSentence) {
  const speech::Utterance u = espeak().synthesize({.text = "Hello, how are you today?", .voice = "en-us"});
  EXPECT_EQ(u.sample_rate, 22050);
  EXPECT_EQ(u.language, "en");
  // docs/platform.md §1.4: 32290 samples in a fresh process, within 0.2 % afterwards (+ a first run drift).
  EXPECT_NEAR(static_cast<double>(u.pcm.size()), 32290.0, 32290.0 * 0.05);
  ASSERT_GT(u.phonemes.size(), 15u);
  EXPECT_EQ(u.phonemes[0].phoneme, "h");
  EXPECT_NEAR(static_cast<double>(u.phonemes[0].start), 264.0, 40.0);
  for (std::size_t i = 1; i < u.phonemes.size(); ++i) {
    EXPECT_EQ(u.phonemes[i].start, u.phonemes[i - 1].start + u.phonemes[i - 1].duration) << i;
    EXPECT_GT(u.phonemes[i].duration, 0) << i;
  }
  EXPECT_EQ(u.phonemes.back().start + u.phonemes.back().duration, static_cast<std::int64_t>(u.pcm.size()));
  std::vector<std::string> words;
  for (const auto& w : u.words) words.push_back(w.text);
  EXPECT_EQ(words, (std::vector<std::string>{"Hello", "how", "are", "you", "today"}));
  for (std::size_t i = 1; i < u.words.size(); ++i) EXPECT_GE(u.words[i].start, u.words[i - 1].end);
  ASSERT_EQ(u.sentences.size(), 1u);
  EXPECT_EQ(u.sentences[0].text, "Hello how are you today");
  // The pause at the comma is silent in the audio.
  for (const auto& p : u.phonemes) {
    if (p.phoneme != "_:" || p.duration < 1000) continue;
    EXPECT_LT(test::rmsAround(u.pcm, static_cast<double>(p.start) + p.duration / 2.0, 400), 50.0);
  }
}

TEST(Espeak, UnicodeWordsKeepTheirCharacters) {
  const speech::Utterance u = espeak().synthesize({.text = "Schöne Grüße", .voice = "de"});
  ASSERT_EQ(u.words.size(), 2u);
  EXPECT_EQ(u.words[0].text, "Schöne");
  EXPECT_EQ(u.words[1].text, "Grüße");
  EXPECT_EQ(u.language, "de");
}

TEST(Espeak, VoicesRateAndPitch) {
  for (const char* voice : {"en", "en-us", "en-gb", "fr", "de", "es", "en-us+f3"}) {
    const speech::Utterance u = espeak().synthesize({.text = "one two three", .voice = voice});
    EXPECT_GT(u.pcm.size(), 10000u) << voice;
  }
  const auto slow = espeak().synthesize({.text = "Hello, how are you today?", .voice = "en-us", .rate = 80});
  const auto fast = espeak().synthesize({.text = "Hello, how are you today?", .voice = "en-us", .rate = 300});
  EXPECT_GT(slow.pcm.size(), 3 * fast.pcm.size());
  const auto low = espeak().synthesize({.text = "Hello", .voice = "en-us", .pitch = 0});
  const auto high = espeak().synthesize({.text = "Hello", .voice = "en-us", .pitch = 100});
  EXPECT_NEAR(static_cast<double>(low.pcm.size()), static_cast<double>(high.pcm.size()),
              0.1 * low.pcm.size());
  EXPECT_NE(low.pcm, high.pcm);
}

TEST(Espeak, SsmlBreaksAndTagsAreNotRead) {
  const auto plain = espeak().synthesize({.text = "Hello there.", .voice = "en"});
  const auto ssml = espeak().synthesize(
      {.text = "<speak>Hello <break time=\"500ms\"/> there.</speak>", .ssml = true, .voice = "en"});
  const double extra = ssml.duration() - plain.duration();
  EXPECT_GT(extra, 0.35);
  EXPECT_LT(extra, 1.0);  // read aloud, the tags would add seconds
}

TEST(Espeak, OnlyTheDocumentedSsmlIsAccepted) {
  const auto message = [](std::string text) {
    try {
      espeak().synthesize({.text = std::move(text), .ssml = true, .voice = "en"});
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  const std::string where = "speech::EspeakEngine::synthesize(): ";
  EXPECT_EQ(message("<speak>Hi <audio src=\"x.wav\"/> there</speak>"),
            where +
                "SSML element <audio>, expected <speak>, <break>, <prosody>, <emphasis> or <mark> but got "
                "\"audio\"");
  EXPECT_EQ(message("<speak><break time=\"200ms\" src=\"x\"/>Hi</speak>"),
            where +
                "SSML attribute src of <break>, expected one of: time, strength, as NAME=\"VALUE\" but got "
                "\"src=\"x\"\"");
  EXPECT_EQ(
      message("<!DOCTYPE speak [<!ENTITY a \"b\">]><speak>&a;</speak>"),
      where +
          "SSML markup, expected elements only (<speak>, <break>, <prosody>, <emphasis> or <mark>) but got "
          "\"<!DOCTYPE speak [<!ENTITY a \"b\">\"");
  EXPECT_EQ(message("<speak>Tom &amp; Jerry &copy;</speak>"),
            where + "SSML entity, expected &amp; &lt; &gt; &quot; &apos; or &#NUMBER; but got \"&copy;\"");
  EXPECT_EQ(message("<speak>Hi <break time=\"200ms\""),
            where + "SSML tag, expected a tag closed by > but got \"<break time=\"200ms\"\"");
  EXPECT_EQ(message("<speak>Hi <emphasis>there</speak>"),
            where + "SSML closing tag </speak>, expected </emphasis> first but got \"speak\"");
  EXPECT_EQ(
      message("<speak>Hi</speak></prosody>"),
      where +
          "SSML closing tag </prosody>, expected no closing tag (no element is open) but got \"prosody\"");
  EXPECT_EQ(
      message("<speak>Hi <prosody rate=\"slow\">there"),
      where + "SSML element <prosody>, expected its closing tag </prosody> but got the end of the text");
  EXPECT_EQ(message("<speak xml:lang=\"en\"><prosody rate=\"slow\" pitch=\"+10%\">Hello</prosody> "
                    "<emphasis>there</emphasis>"
                    "<mark name=\"m1\"/> &lt;3 &#233;</speak>"),
            "no error");
  // Attribute values are SSML's, and bounded as marks are: a break of 1e9 s or a NaN rate was passed on.
  EXPECT_EQ(message("<speak>a <break time=\"1000000000s\"/> b</speak>"),
            where +
                "SSML attribute time of <break>, expected Ns (N at most 10) or Nms (N at most 10000) but got "
                "\"1000000000s\"");
  EXPECT_EQ(message("<speak>a <break time=\"-1s\"/> b</speak>"),
            where +
                "SSML attribute time of <break>, expected Ns (N at most 10) or Nms (N at most 10000) but got "
                "\"-1s\"");
  EXPECT_EQ(
      message("<speak><prosody rate=\"nan%\">a</prosody></speak>"),
      where +
          "SSML attribute rate of <prosody>, expected x-slow, slow, medium, fast, x-fast, default or N% "
          "(N at most 1000) but got \"nan%\"");
  EXPECT_EQ(
      message("<speak><break strength=\"huge\"/>a</speak>"),
      where +
          "SSML attribute strength of <break>, expected none, x-weak, weak, medium, strong, x-strong but "
          "got \"huge\"");
  EXPECT_EQ(message("<speak>a <break time=\"1.5s\" strength=\"weak\"/> <prosody rate=\"80%\" volume=\"-6dB\" "
                    "pitch=\"-2st\">b</prosody> <break time=\"250ms\"/></speak>"),
            "no error");
}

TEST(Espeak, PhonemizeGivesMnemonicsWithoutStress) {
  EXPECT_EQ(espeak().phonemize("hello", "en-us"), "h @ l oU");
}

TEST(Espeak, BadRequestsHaveOneWording) {
  const auto message = [](const speech::TtsRequest& request) {
    try {
      espeak().synthesize(request);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(
      message({.text = "hi", .voice = "xx-nonsense"}),
      "speech::EspeakEngine::synthesize(): voice, expected an espeak-ng voice or language such as en, en-us, "
      "en-gb, fr, de, es but got \"xx-nonsense\"");
  EXPECT_EQ(
      message({.text = "hi", .voice = "mb-en1"}),
      "speech::EspeakEngine::synthesize(): voice, expected an espeak-ng voice or language such as en, en-us, "
      "en-gb, fr, de, es but got \"mb-en1\"");
  EXPECT_EQ(message({.text = "hello\xff", .voice = "en"}),
            "speech::EspeakEngine::synthesize(): text, expected valid UTF-8 but got byte 0xFF at offset 5");
  EXPECT_EQ(message({.text = "caf\xc3", .voice = "en"}),
            "speech::EspeakEngine::synthesize(): text, expected valid UTF-8 but got byte 0xC3 at offset 3");
  EXPECT_EQ(message({.text = "\xc0\xaf", .voice = "en"}),  // overlong '/'
            "speech::EspeakEngine::synthesize(): text, expected valid UTF-8 but got byte 0xC0 at offset 0");
  EXPECT_EQ(message({.text = "hi", .voice = "en", .rate = 20}),
            "speech::EspeakEngine::synthesize(): rate, expected words per minute in [80, 450] but got 20");
  EXPECT_EQ(message({.text = "hi", .voice = "en", .pitch = 101}),
            "speech::EspeakEngine::synthesize(): pitch, expected a value in [0, 100] but got 101");
  // The engine still works after rejecting.
  EXPECT_GT(espeak().synthesize({.text = "fine", .voice = "en"}).pcm.size(), 1000u);
}

TEST(Espeak, ReinitialisingWithAnotherFolderIsRefused) {
  espeak();
  try {
    speech::EspeakEngine other(std::filesystem::path(MIEN_TEST_DATA) / "speech/fake-espeak-data");
    FAIL() << "expected RuntimeError";
  } catch (const RuntimeError& error) {
    EXPECT_NE(std::string(error.what()).find("espeak-ng cannot be re-initialised"), std::string::npos)
        << error.what();
  }
  speech::EspeakEngine same;  // the default folder again: fine
  EXPECT_EQ(same.sampleRate(), 22050);
}

TEST(Espeak, ManyThreadsShareTheEngineSafely) {
  // espeak-ng itself crashes when two threads synthesise at once (docs/platform.md §1.1).
  std::vector<std::thread> threads;
  std::vector<std::size_t> sizes(8);
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    threads.emplace_back([i, &sizes] {
      speech::EspeakEngine engine;
      const char* voices[] = {"en", "fr", "de", "es"};
      for (int k = 0; k < 3; ++k)
        sizes[i] = engine.synthesize({.text = "Bonjour, hello, hola.", .voice = voices[i % 4]}).pcm.size();
    });
  }
  for (auto& t : threads) t.join();
  for (std::size_t size : sizes) EXPECT_GT(size, 10000u);
}

TEST(Utf8, LanguageOfVoice) {
  EXPECT_EQ(speech::languageOfVoice("en-us+f3"), "en");
  EXPECT_EQ(speech::languageOfVoice("gmw/en-US"), "en");
  EXPECT_EQ(speech::languageOfVoice("FR"), "fr");
  EXPECT_EQ(speech::languageOfVoice("es"), "es");
}

}  // namespace
