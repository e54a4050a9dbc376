// PocketSphinx (speech/sphinx.h): the model's files, the dictionary, the phone mappings, and that a
// result does not depend on what the decoder heard before.
#include <gtest/gtest.h>

#include <cstdlib>

#include "config/error.h"
#include "speech/sphinx.h"
#include "tests/speech/speech_fixtures.h"

namespace {

using namespace mien;

TEST(Sphinx, MissingModelIsNamed) {
  try {
    speech::findSphinxModel("/nonexistent/model");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "speech::findSphinxModel(): PocketSphinx model, expected a folder with en-us/mdef and "
                 "cmudict-en-us.dict (Debian package pocketsphinx-en-us) but got "
                 "/nonexistent/model");
  }
  // The installed model (Debian's folder, or MIEN_POCKETSPHINX_MODEL's).
  const speech::SphinxModelFiles files = speech::findSphinxModel();
  EXPECT_EQ(files.acoustic.filename(), "en-us");
  EXPECT_EQ(files.dictionary.filename(), "cmudict-en-us.dict");
}

TEST(Sphinx, DictionaryPronunciations) {
  // cmudict-en-us.dict: "to T UW", "to(2) T IH", "to(3) T AH", in that order; matched lower-case.
  const auto words = speech::cmuPronunciations({"To", "lightly", "qqxzv", "to"});
  ASSERT_EQ(words.size(), 4u);
  ASSERT_EQ(words[0].size(), 3u);
  EXPECT_EQ(words[0][0], (std::vector<std::string>{"T", "UW"}));
  EXPECT_EQ(words[0][2], (std::vector<std::string>{"T", "AH"}));
  EXPECT_EQ(words[1], (speech::Pronunciations{{"L", "AY", "T", "L", "IY"}}));
  EXPECT_TRUE(words[2].empty());
  EXPECT_EQ(words[3], words[0]);  // a word asked for twice
}

TEST(Sphinx, PhoneMappings) {
  EXPECT_EQ(speech::espeakOfArpabet("AA"), "A:");
  EXPECT_EQ(speech::espeakOfArpabet("NG"), "N");
  EXPECT_EQ(speech::espeakOfArpabet("SIL"), "_");
  EXPECT_EQ(speech::espeakOfArpabet("XX"), "");
  EXPECT_EQ(speech::arpabetOfEspeak("aI"), (std::vector<std::string>{"AY"}));
  EXPECT_EQ(speech::arpabetOfEspeak("i@"), (std::vector<std::string>{"IY", "AH"}));
  EXPECT_EQ(speech::arpabetOfEspeak("t#"), (std::vector<std::string>{"T"}));  // variant mark dropped
  EXPECT_EQ(speech::arpabetOfEspeak("I2"), (std::vector<std::string>{"IH"}));
  EXPECT_TRUE(speech::arpabetOfEspeak("_:").empty());
  // Every mnemonic an ARPAbet phone maps to is one the shipped English table knows, with the
  // viseme of that sound.
  const auto& table = test::speechAssets().table("en");
  for (const char* phone : {"AA", "AE", "AH", "AO", "AW", "AY", "B",  "CH", "D", "DH", "EH", "ER", "EY",
                            "F",  "G",  "HH", "IH", "IY", "JH", "K",  "L",  "M", "N",  "NG", "OW", "OY",
                            "P",  "R",  "S",  "SH", "T",  "TH", "UH", "UW", "V", "W",  "Y",  "Z",  "ZH"}) {
    EXPECT_NE(table.find(std::string(speech::espeakOfArpabet(phone))), nullptr) << phone;
  }
  EXPECT_EQ(table.find("p")->viseme, table.find(std::string(speech::espeakOfArpabet("B")))->viseme);
}

TEST(Sphinx, ResultsDoNotDependOnWhatCameBefore) {
  const speech::Utterance a =
      test::espeak().synthesize({.text = "Bob bought a big blue map.", .voice = "en-us"});
  const speech::Utterance b = test::espeak().synthesize({.text = "Seven silly sheep.", .voice = "en+m3"});
  const auto first = speech::sphinxRecognizePhones({a.sample_rate, a.pcm});
  speech::sphinxRecognizePhones({b.sample_rate, b.pcm});
  const auto again = speech::sphinxRecognizePhones({a.sample_rate, a.pcm});
  ASSERT_EQ(first.size(), again.size());
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].phone, again[k].phone) << k;
    EXPECT_EQ(first[k].start, again[k].start) << k;
  }
  // Contiguous over the audio, in 10 ms frames.
  ASSERT_FALSE(first.empty());
  EXPECT_EQ(first.front().start, 0.0);
  for (std::size_t k = 1; k < first.size(); ++k) EXPECT_NEAR(first[k].start, first[k - 1].end, 1e-9);
  EXPECT_NEAR(first.back().end, a.duration(), 0.02);
}

TEST(Sphinx, AlignmentFollowsTheGrammar) {
  const speech::Utterance u = test::espeak().synthesize({.text = "to take", .voice = "en-us"});
  const auto phones = speech::sphinxAlign({u.sample_rate, u.pcm}, speech::cmuPronunciations({"to", "take"}));
  std::vector<std::string> spoken;
  for (const auto& p : phones) {
    if (p.phone != "SIL") spoken.push_back(p.phone + std::to_string(p.word));
  }
  // One of "to"'s three pronunciations, then "take": T EY K.
  ASSERT_EQ(spoken.size(), 5u);
  EXPECT_EQ(spoken[0], "T0");
  EXPECT_EQ(spoken[2], "T1");
  EXPECT_EQ(spoken[3], "EY1");
  EXPECT_EQ(spoken[4], "K1");
}

}  // namespace
