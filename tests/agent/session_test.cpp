// The serve protocol's sessions, transport-free: every message type, its effect, and the exact
// error replies (a bad message never ends the session).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "agent/live_agent.h"
#include "agent/serve/agent_services.h"
#include "agent/serve/server.h"
#include "agent/serve/session.h"
#include "emotion/state_json.h"

namespace {

using mien::agent::serve::LatenessHistogram;
using mien::agent::serve::ServeConfig;
using mien::agent::serve::serveJsonLines;
using mien::agent::serve::Session;
using nlohmann::json;

json reply(Session& session, std::string_view message) {
  return json::parse(session.handle(message));
}

std::string error(Session& session, std::string_view message) {
  const json out = reply(session, message);
  EXPECT_EQ(out.at("type"), "error") << out.dump();
  return out.value("error", "");
}

TEST(Session, WelcomeAndState) {
  Session session({}, 7);
  EXPECT_EQ(session.welcome(), R"({"type":"welcome","protocol":1,"session":7,"fps":25,"format":"compact"})");
  for (int i = 0; i < 10; ++i) session.tick();
  const json state = reply(session, R"({"type":"get_state","id":42})");
  EXPECT_EQ(state.at("type"), "state");
  EXPECT_EQ(state.at("frame"), 10);
  EXPECT_DOUBLE_EQ(state.at("time").get<double>(), 0.4);
  EXPECT_EQ(state.at("id"), 42);
  EXPECT_EQ(state.at("speaking"), false);
}

// get_stats by hand: 3 frames made, one of them not sent (a slow client), 2 ticks skipped; the
// two sent 1.23 ms and 250 ms late (p99: the upper edge of 250 ms's 10 ms bin, capped by the max).
TEST(Session, StatsCountFramesMadeSentAndDropped) {
  Session session({}, 3);
  EXPECT_EQ(reply(session, R"({"type":"get_stats"})"),
            json::parse(R"({"type":"stats","session":3,"frames":0,"frames_sent":0,"dropped_frames":0,)"
                        R"("ticks_skipped":0,"lateness_p99_ms":0.0,"lateness_max_ms":0.0})"));
  for (int i = 0; i < 3; ++i) session.tick();
  session.frameNotSent();
  session.ticksSkipped(2);
  session.frameSentLate(0.00123);
  session.frameSentLate(0.25);
  EXPECT_EQ(reply(session, R"({"type":"get_stats","id":"x"})"),
            json::parse(R"({"type":"stats","session":3,"frames":3,"frames_sent":2,"dropped_frames":3,)"
                        R"("ticks_skipped":2,"lateness_p99_ms":250.0,"lateness_max_ms":250.0,"id":"x"})"));
  EXPECT_EQ(error(session, R"({"type":"get_stats","reset":true})"),
            "agent::Session::handle(): unknown key reset, expected one of: type, id but got \"reset\"");
}

// The lateness histogram by hand: its bins are 0.1 ms wide below 10 ms, 1 ms below 100 ms, 10 ms
// below 1 s, 100 ms below 10 s; a quantile is the upper edge of its bin, capped by the maximum.
TEST(LatenessHistogram, QuantilesAreTheUpperEdgesOfTheirBins) {
  LatenessHistogram histogram;
  EXPECT_EQ(histogram.count(), 0u);
  EXPECT_EQ(histogram.quantile(0.99), 0.0);
  EXPECT_EQ(histogram.max(), 0.0);
  // 98 frames at 0.25 ms (bin 0.2-0.3 ms), one at 4.05 ms (4.0-4.1), one at 37.5 ms (37-38).
  for (int i = 0; i < 98; ++i) histogram.add(0.00025);
  histogram.add(0.00405);
  histogram.add(0.0375);
  EXPECT_EQ(histogram.count(), 100u);
  EXPECT_NEAR(histogram.quantile(0.5), 0.0003, 1e-12);
  EXPECT_NEAR(histogram.quantile(0.98), 0.0003, 1e-12);  // rank 98: the last 0.25 ms frame
  EXPECT_NEAR(histogram.quantile(0.99), 0.0041, 1e-12);  // rank 99: the 4.05 ms frame's bin edge
  EXPECT_NEAR(histogram.quantile(1.0), 0.0375, 1e-12);   // rank 100: 38 ms edge, capped by the max
  EXPECT_NEAR(histogram.max(), 0.0375, 1e-12);
  // Early frames count as on time; 0.1 ms exactly opens the second bin.
  LatenessHistogram edges;
  edges.add(-0.002);
  EXPECT_EQ(edges.quantile(1.0), 0.0);
  edges.add(0.0001);
  EXPECT_NEAR(edges.quantile(1.0), 0.0001, 1e-12);  // capped by the max: the bin's edge is 0.2 ms
  // The coarser ranges: 150.2 ms lies in 150-160 ms, 2.345 s in 2.3-2.4 s, 12 s above them all.
  LatenessHistogram coarse;
  coarse.add(0.1502);
  coarse.add(2.345);
  coarse.add(0.1502);
  EXPECT_NEAR(coarse.quantile(0.6), 0.16, 1e-12);
  EXPECT_NEAR(coarse.quantile(1.0), 2.345, 1e-12);
  coarse.add(12.0);
  coarse.add(12.0);
  EXPECT_NEAR(coarse.quantile(0.6), 2.4, 1e-12);   // rank 3: no longer capped (the max is 12 s)
  EXPECT_NEAR(coarse.quantile(0.8), 12.0, 1e-12);  // rank 4: above 10 s, the max stands in
  EXPECT_NEAR(coarse.quantile(1.0), 12.0, 1e-12);
}

TEST(Session, LivelinessAndEmotionReachBehaviour) {
  Session session({}, 1);
  EXPECT_EQ(reply(session, R"({"type":"set_liveliness","overall":0})").at("type"), "ok");
  for (int i = 0; i < 250; ++i) {
    const auto& frame = session.tick();
    for (int k = 23; k <= 50; ++k) ASSERT_FALSE(frame.mask[static_cast<std::size_t>(k - 1)]) << k;
  }
  EXPECT_EQ(reply(session, R"({"type":"set_liveliness","gaze":1,"blink":0})").at("type"), "ok");
  const json state = reply(session, R"({"type":"get_state"})");
  EXPECT_EQ(state.at("liveliness").at("gaze"), 1.0);
  EXPECT_EQ(state.at("liveliness").at("head"), 0.0);
  EXPECT_EQ(state.at("liveliness").at("blink"), 0.0);
  EXPECT_EQ(reply(session, R"({"type":"set_liveliness","gaze":null})").at("type"), "ok");
  EXPECT_EQ(reply(session, R"({"type":"get_state"})").at("liveliness").at("gaze"), 0.0);
  EXPECT_EQ(reply(session, R"({"type":"set_emotion","arousal":0.8,"valence":-0.5})").at("type"), "ok");
  const json affect = reply(session, R"({"type":"get_state"})");
  EXPECT_FLOAT_EQ(affect.at("arousal").get<float>(), 0.8f);
  EXPECT_FLOAT_EQ(affect.at("valence").get<float>(), -0.5f);
}

TEST(Session, SayParsesMarksAndTriggersGestures) {
  Session session({}, 1);
  EXPECT_EQ(
      session.handle(R"({"type":"say","text":"Hello [nod] world [joy 0.7]","id":"a1"})"),
      R"({"type":"ok","to":"say","text":"Hello world","marks":[{"offset":6,"name":"nod"},{"offset":11,"name":"joy"}],"speech":false,"id":"a1"})");
  Session control({}, 1);  // same seed, no nod
  (void)control.handle(R"({"type":"say","text":"Hello world"})");
  double peak = 0.0;
  for (int i = 0; i < 12; ++i) {
    const float nodding = session.tick().values[47];
    peak = std::max(peak, static_cast<double>(nodding - control.tick().values[47]));
  }
  EXPECT_NEAR(peak, 5236.0, 150.0);  // the nod: 3 degrees of head pitch at its peak
}

TEST(Session, FramesInBothFormats) {
  Session session({}, 1);
  mien::agent::FapStreamDecoder decoder;
  mien::face::FapFrame decoded;
  ASSERT_TRUE(decoder.decode(session.encoder().header(), decoded));
  const auto& frame = session.tick();
  ASSERT_EQ(session.outbox().size(), 1u);
  const std::string& packet = session.outbox()[0].data;
  EXPECT_TRUE(session.outbox()[0].frame);
  EXPECT_TRUE(session.outbox()[0].binary);
  ASSERT_TRUE(decoder.decode({reinterpret_cast<const std::uint8_t*>(packet.data()), packet.size()}, decoded))
      << decoder.error();
  EXPECT_EQ(decoded.mask, frame.mask);
  session.outbox().clear();
  EXPECT_EQ(reply(session, R"({"type":"set_format","format":"json"})").at("type"), "ok");
  EXPECT_FALSE(session.compact());
  session.tick();
  ASSERT_EQ(session.outbox().size(), 1u);
  EXPECT_FALSE(session.outbox()[0].binary);
  const json text = json::parse(session.outbox()[0].data);
  EXPECT_EQ(text.at("type"), "fap");
  EXPECT_EQ(text.at("frame"), 1);
  EXPECT_EQ(text.at("faps").size(), text.at("values").size());
}

// Live audio needs the server's speech (SessionHooks::speechAssets and visemeModel); a binary
// message without an open say_audio is refused (protocol.md "Live audio").
TEST(Session, LiveAudioWithoutSpeechIsRefused) {
  Session session({}, 1);
  const std::string prefix = "agent::Session::handle(): ";
  EXPECT_EQ(error(session, R"({"type":"say_audio","sample_rate":16000})"),
            prefix + "say_audio, expected a server with speech (its assets and viseme model) but got none");
  EXPECT_EQ(error(session, R"({"type":"say_audio_end","utterance":1})"),
            prefix + "say_audio_end utterance, expected an open say_audio but got 1");
  EXPECT_EQ(
      json::parse(session.handleBinary("abc")).at("error"),
      prefix +
          "message, expected a JSON text message or an audio chunk of say_audio but got a binary message");
  EXPECT_EQ(json::parse(session.handleBinary(std::string("\xFFMAI", 4) + std::string(12, '\0'))).at("error"),
            prefix + "audio chunk utterance, expected an open say_audio but got none");
}

// Speech for live audio with a transcript: the shipped assets and viseme model, and a synthesis
// path that keeps each request until the test delivers its result.
class TranscriptHooks final : public mien::agent::serve::SessionHooks {
 public:
  bool say(const mien::agent::serve::SpeechRequest& request, mien::agent::serve::SpeechDone done) override {
    requests.push_back(request);
    dones.push_back(std::move(done));
    return true;
  }
  const mien::speech::SpeechAssets* speechAssets() const override { return &assets; }
  const mien::speech::VisemeModel* visemeModel() const override { return &model; }
  mien::speech::SpeechAssets assets = mien::speech::loadShippedSpeechAssets();
  mien::speech::VisemeModel model = mien::speech::loadShippedVisemeModel();
  std::vector<mien::agent::serve::SpeechRequest> requests;
  std::vector<mien::agent::serve::SpeechDone> dones;
};

std::vector<json> outboxTexts(Session& session, const std::string& type) {
  std::vector<json> out;
  for (const auto& message : session.outbox()) {
    if (message.binary || message.frame) continue;
    const json parsed = json::parse(message.data);
    if (parsed.value("type", "") == type) out.push_back(parsed);
  }
  return out;
}

// A transcript is rendered on the synthesis path (SessionHooks::say, transcript_only), off the
// session's thread in the server; the live utterance takes audio meanwhile and starts once the
// rendering is there. A rendering that fails ends the utterance with its speech_error.
TEST(Session, LiveTranscriptIsRenderedBeforeTheUtteranceStarts) {
  TranscriptHooks hooks;
  Session session({}, 1, &hooks);
  const json ok =
      reply(session, R"({"type":"say_audio","sample_rate":22050,"text":"Bob met my mum.","voice":"en"})");
  ASSERT_EQ(ok.at("type"), "ok") << ok.dump();
  const std::uint32_t utterance = ok.at("utterance");
  ASSERT_EQ(hooks.requests.size(), 1u);
  EXPECT_TRUE(hooks.requests[0].transcript_only);
  EXPECT_EQ(hooks.requests[0].tts.text, "Bob met my mum.");
  EXPECT_EQ(hooks.requests[0].tts.voice, "en");
  EXPECT_EQ(hooks.requests[0].utterance, utterance);
  // Half a second of a 200 Hz tone: taken, but no speech_start before the rendering.
  std::string chunk("\xFFMAI", 4);
  for (const std::uint32_t value : {utterance, 0u, 22050u})
    for (int b = 0; b < 4; ++b) chunk.push_back(static_cast<char>((value >> (8 * b)) & 0xFF));
  for (int i = 0; i < 11025; ++i) {
    const auto sample = static_cast<std::uint16_t>(static_cast<std::int16_t>(8000 * std::sin(i * 0.057)));
    chunk.push_back(static_cast<char>(sample & 0xFF));
    chunk.push_back(static_cast<char>(sample >> 8));
  }
  EXPECT_EQ(session.handleBinary(chunk), "");
  for (int i = 0; i < 5; ++i) session.tick();
  EXPECT_TRUE(outboxTexts(session, "speech_start").empty());
  session.outbox().clear();
  // The rendering, by hand: "Bob met my mum." as espeak-ng's en phonemes, 80 ms each, in 4 words.
  auto rendering = std::make_shared<mien::speech::Speech>();
  std::int64_t at = 0;
  for (const char* phoneme : {"b", "0", "b", "m", "E", "t", "m", "aI", "m", "V", "m", "_:"}) {
    rendering->utterance.phonemes.push_back({phoneme, at, 1764});
    at += 1764;
  }
  rendering->utterance.words = {{"Bob", 0, 3 * 1764},
                                {"met", 3 * 1764, 6 * 1764},
                                {"my", 6 * 1764, 8 * 1764},
                                {"mum", 8 * 1764, 11 * 1764}};
  hooks.dones[0]({.session = 1, .utterance = utterance, .speech = rendering});
  session.tick();
  const auto starts = outboxTexts(session, "speech_start");
  ASSERT_EQ(starts.size(), 1u);
  EXPECT_EQ(starts[0].at("text"), "Bob met my mum.");
  EXPECT_EQ(starts[0].at("words"), 4);
  session.outbox().clear();

  const json second = reply(session, R"({"type":"say_audio","sample_rate":22050,"text":"Hi."})");
  ASSERT_EQ(hooks.requests.size(), 2u);
  EXPECT_EQ(hooks.requests[1].tts.voice, "en");  // the server's voice
  EXPECT_EQ(outboxTexts(session, "speech_end").at(0).at("reason"), "replaced");
  hooks.dones[1]({.session = 1,
                  .utterance = second.at("utterance"),
                  .error = "speech::EspeakEngine(): synthesis failed"});
  const auto errors = outboxTexts(session, "speech_error");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].at("utterance"), second.at("utterance"));
  EXPECT_EQ(errors[0].at("error"), "speech::EspeakEngine(): synthesis failed");
  EXPECT_FALSE(session.liveAudioOpen());
  // A late rendering of the replaced utterance changes nothing.
  hooks.dones[0]({.session = 1, .utterance = utterance, .speech = rendering});
  EXPECT_FALSE(session.liveAudioOpen());
}

// Whatever the text, the reply is one JSON object in the protocol's wording: a quoted value cut
// at 40 bytes never splits a UTF-8 character, numbers too large for a double and nesting too deep
// for anything are "not JSON", and no library's own text reaches the client.
TEST(Session, AnyTextGetsAReplyInTheProtocolsWording) {
  Session session({}, 1);
  const std::string prefix = "agent::Session::handle(): ";
  // 39 ASCII bytes, then "é" across the 40-byte cut.
  const std::string name = std::string(39, 'x') + "\xC3\xA9" + "tail";
  const json answer = json::parse(session.handle(R"({"type":")" + name + R"(","id":"a"})"));
  EXPECT_EQ(answer.at("id"), "a");
  const std::string text = answer.at("error");
  EXPECT_TRUE(text.starts_with(prefix + "type, expected one of say, ")) << text;
  EXPECT_TRUE(text.ends_with(" but got \"" + std::string(39, 'x') + "...\"")) << text;
  EXPECT_EQ(error(session, R"({"type":"say","text":1e999})"),
            prefix + "message, expected a JSON object but got text that is not JSON");
  EXPECT_EQ(error(session, std::string(100000, '[') + std::string(100000, ']')),
            prefix + "message, expected a JSON object but got an array");
  EXPECT_EQ(error(session, R"({"type":"gesture","name":")" + std::string(60, 'n') + R"("})"),
            prefix + "name, expected a gesture (nod, shake, blink, look_away, look_at) but got \"" +
                std::string(40, 'n') + "...\"");
  EXPECT_EQ(reply(session, R"({"type":"get_state"})").at("type"), "state");
  // A repeated key: nlohmann::json would keep the last (here, say "b") without a word.
  EXPECT_EQ(error(session, R"({"type":"say","text":"a","text":"b"})"),
            prefix + "message, expected an object with unique keys but got a second \"text\"");
  EXPECT_EQ(error(session, R"({"type":"event","name":"x","values":{"liking":0.1,"liking":0.2}})"),
            prefix + "message, expected an object with unique keys but got a second \"liking\"");
}

// Over --stdio a line longer than max_message_bytes is answered with an error and dropped (its
// bytes not kept: a line without end filled memory), and the lines after it are read.
TEST(Session, StdioLinesOverTheLimitAreDropped) {
  ServeConfig config;
  config.max_message_bytes = 64;
  std::istringstream in("{\"type\":\"say\",\"text\":\"" + std::string(200, 'x') +
                        "\"}\n{\"type\":\"get_state\",\"id\":7}\n");
  std::ostringstream out;
  serveJsonLines(config, in, out, 3, nullptr);
  std::istringstream lines(out.str());
  std::string line;
  std::vector<json> replies;
  while (std::getline(lines, line)) {
    const json message = json::parse(line);
    if (message.at("type") == "error" || message.contains("id")) replies.push_back(message);
  }
  ASSERT_GE(replies.size(), 2u) << out.str();
  EXPECT_EQ(replies[0].at("error"),
            "agent::Server(): message, expected at most 64 bytes but got 224 bytes; message dropped");
  EXPECT_EQ(replies[1].at("id"), 7);
}

TEST(Session, BadMessagesGetExactErrorsAndTheSessionGoesOn) {
  Session session({}, 1);
  const std::string prefix = "agent::Session::handle(): ";
  EXPECT_EQ(error(session, "not json"),
            prefix + "message, expected a JSON object but got text that is not JSON");
  EXPECT_EQ(error(session, "[1,2]"), prefix + "message, expected a JSON object but got an array");
  EXPECT_EQ(error(session, R"({"text":"hi"})"), prefix + "type, expected a string but got nothing");
  EXPECT_EQ(error(session, R"({"type":5})"), prefix + "type, expected a string but got 5");
  EXPECT_EQ(
      error(session, R"({"type":"dance"})"),
      prefix +
          "type, expected one of say, say_audio, say_audio_chunk, say_audio_end, event, input, set_emotion, "
          "set_liveliness, gesture, interrupt, set_format, get_state, get_stats but got \"dance\"");
  EXPECT_EQ(error(session, R"({"type":"say"})"), prefix + "text, expected a string but got nothing");
  EXPECT_EQ(
      error(session, R"({"type":"say","text":"hi [wave]"})"),
      "agent::parseMarks(): text: mark [wave], expected a gesture (nod, shake, blink, look_away, look_at), "
      "[pause SECONDS] or [EMOTION INTENSITY] but got \"wave\"");
  EXPECT_EQ(error(session, R"({"type":"say","text":"hi","speed":2})"),
            prefix + "unknown key speed, expected one of: type, id, text, voice but got \"speed\"");
  EXPECT_EQ(error(session, R"({"type":"set_emotion","arousal":2})"),
            prefix + "arousal, expected a number in [-1, 1] but got 2");
  EXPECT_EQ(error(session, R"({"type":"set_emotion","arousal":"high"})"),
            prefix + "arousal, expected a number in [-1, 1] but got \"high\"");
  EXPECT_EQ(error(session, R"({"type":"set_liveliness","overall":-0.5})"),
            prefix + "overall, expected a number in [0, 1] but got -0.5");
  EXPECT_EQ(error(session, R"({"type":"gesture","name":"wave"})"),
            prefix + "name, expected a gesture (nod, shake, blink, look_away, look_at) but got \"wave\"");
  EXPECT_EQ(error(session, R"({"type":"event","name":"praise","values":{"desirability":"lots"}})"),
            prefix + "values.desirability, expected a number but got \"lots\"");
  EXPECT_EQ(error(session, R"({"type":"set_format","format":"xml"})"),
            prefix + "format, expected compact, json, arkit or oculus but got \"xml\"");
  // Weight frames need the server's ARKit map; a session without hooks has none.
  EXPECT_EQ(error(session, R"({"type":"set_format","format":"arkit"})"),
            prefix + "format, expected compact or json (this server has no ARKit map) but got \"arkit\"");
  const json with_id = reply(session, R"({"type":"dance","id":9})");
  EXPECT_EQ(with_id.at("id"), 9);
  EXPECT_EQ(reply(session, R"({"type":"interrupt"})").at("type"), "ok");
  EXPECT_EQ(session.handle(R"({"type":"event","name":"praise","values":{"desirability":0.5}})"),
            R"({"type":"ok","to":"event","emotion":false})");
  session.tick();
}

TEST(Session, ErrorsComeInTheOrderOfTheChecks) {
  Session session({}, 1);
  const std::string prefix = "agent::Session::handle(): ";
  // The type first, then unknown keys (in key order), then the fields as the handler reads them.
  EXPECT_EQ(error(session, R"({"type":"dance","zzz":1})"),
            prefix +
                "type, expected one of say, say_audio, say_audio_chunk, say_audio_end, event, input, "
                "set_emotion, set_liveliness, gesture, interrupt, set_format, get_state, get_stats but got "
                "\"dance\"");
  EXPECT_EQ(error(session, R"({"type":"say","text":5,"speed":2,"alpha":1})"),
            prefix + "unknown key alpha, expected one of: type, id, text, voice but got \"alpha\"");
  EXPECT_EQ(error(session, R"({"type":"event","name":"x","values":{"a":"b"},"prospect":5})"),
            prefix + "values.a, expected a number but got \"b\"");
  EXPECT_EQ(error(session, R"({"type":"event","name":"x","values":[1]})"),
            prefix + "values, expected an object of numbers but got an array");
  // Without an emotion model, the model's settings are refused before arousal is range-checked.
  EXPECT_EQ(
      error(session, R"({"type":"set_emotion","arousal":2,"mood":{}})"),
      prefix + "mood, expected arousal and valence only (no emotion model) but got an emotion model setting");
  EXPECT_EQ(error(session, R"({"type":"set_liveliness","gaze":null,"head":2,"blink":4})"),
            prefix + "head, expected a number in [0, 1] but got 2");
  EXPECT_EQ(error(session, R"({"type":"set_liveliness","blink":4})"),
            prefix + "blink, expected a number in [0, 3] but got 4");
  EXPECT_EQ(error(session, R"({"type":"set_format","format":5})"),
            prefix + "format, expected a string but got 5");
  EXPECT_EQ(error(session, R"({"type":"set_format","format":"json","audio":"mp3"})"),
            prefix + "audio, expected binary, base64 or off but got \"mp3\"");
  EXPECT_EQ(error(session, R"({"type":"get_state","x":5})"),
            prefix + "unknown key x, expected one of: type, id but got \"x\"");
}

TEST(SessionPersistence, BadSnapshotsGetExactErrorsInFieldOrder) {
  Session fresh({}, 3);
  json good = json::parse(fresh.snapshot());
  const auto restoreError = [](json snapshot) {
    Session session({}, 3);
    try {
      session.restore(snapshot.dump(), "DIR/session-3.json");
    } catch (const mien::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string prefix = "agent::Session::restore(): DIR/session-3.json: ";
  EXPECT_EQ(restoreError(good), "no error");
  json bad = good;
  bad["fps"] = 30;
  EXPECT_EQ(restoreError(bad), prefix + "fps, expected 25 (the server's rate) but got 30");  // protocol.md
  bad["session"] = 4;  // checked before fps
  EXPECT_EQ(restoreError(bad), prefix + "session, expected 3 but got 4");
  bad = good;
  bad.erase("format");
  EXPECT_EQ(restoreError(bad), prefix + "format, expected a value but got nothing");
  bad = good;
  bad["format"] = 5;
  EXPECT_EQ(restoreError(bad), prefix + "format, expected compact, json, arkit or oculus but got 5");
  bad["format"] = "oculus";  // a session without the server's ARKit map
  EXPECT_EQ(restoreError(bad),
            prefix + "format, expected compact or json (this server has no ARKit map) but got \"oculus\"");
  bad = good;
  bad["frame"] = 1.5;
  EXPECT_EQ(restoreError(bad), prefix + "frame, expected a frame count >= 0 but got 1.5");
  bad = good;
  bad["affect"] = {{"arousal", 1}};
  bad["goals"] = 5;  // checked after affect
  EXPECT_EQ(restoreError(bad),
            prefix + "affect, expected {\"arousal\": number, \"valence\": number} but got {\"arousal\":1}");
  bad = good;
  bad["liveliness"]["gaze"] = "x";
  EXPECT_EQ(
      restoreError(bad),
      prefix +
          "liveliness, expected overall, gaze, head, idle and blink numbers (gaze, head, idle may be null) "
          "but got " +
          bad["liveliness"].dump());
  bad = good;
  bad["goals"] = {"a", nullptr};
  EXPECT_EQ(restoreError(bad), prefix + "goals, expected an array of names but got [\"a\",null]");
}

// ---- with real speech (espeak-ng) and a real emotion engine ----

using mien::agent::serve::AgentServices;

AgentServices& services() {
  static AgentServices instance({}, true);  // synchronous: results arrive inside handle()
  return instance;
}

struct Drained {
  std::vector<json> texts;
  std::vector<std::string> audio;  // binary audio chunks
  std::size_t frames = 0;
};

void drain(Session& session, Drained& out) {
  for (const auto& message : session.outbox()) {
    if (message.frame) {
      ++out.frames;
    } else if (message.binary) {
      out.audio.push_back(message.data);
    } else {
      out.texts.push_back(json::parse(message.data));
    }
  }
  session.outbox().clear();
}

std::vector<json> ofType(const Drained& drained, std::string_view type) {
  std::vector<json> out;
  for (const json& text : drained.texts)
    if (text.at("type") == type) out.push_back(text);
  return out;
}

std::uint32_t le32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (int b = 3; b >= 0; --b)
    value = (value << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(b)]);
  return value;
}

// The worker's queue keeps one utterance per session: 20 says of one session queued faster than
// espeak-ng speaks one leave only the first (already being synthesised) and the last to deliver,
// while another session's utterance is kept. Without the rule all 21 would be synthesised.
TEST(SessionSpeech, TheSynthesisQueueKeepsOneUtterancePerSession) {
  AgentServices worker({}, false);
  std::mutex mutex;
  std::condition_variable delivered;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> results;  // (session, utterance), in order
  const auto done = [&](mien::agent::serve::SpeechResult result) {
    EXPECT_TRUE(result.speech) << result.error;
    const std::lock_guard lock(mutex);
    results.emplace_back(result.session, result.utterance);
    delivered.notify_all();
  };
  mien::agent::serve::SpeechRequest request;
  request.tts.text = "Let me think about it for a moment.";
  request.session = 2;
  request.utterance = 1;
  ASSERT_TRUE(worker.say(request, done));
  request.session = 1;
  for (std::uint32_t u = 1; u <= 20; ++u) {
    request.utterance = u;
    ASSERT_TRUE(worker.say(request, done));
  }
  std::unique_lock lock(mutex);
  ASSERT_TRUE(delivered.wait_for(lock, std::chrono::seconds(20), [&] {
    return std::find(results.begin(), results.end(), std::make_pair(std::uint64_t{1}, std::uint32_t{20})) !=
           results.end();
  }));
  EXPECT_EQ(std::count(results.begin(), results.end(), std::make_pair(std::uint64_t{2}, std::uint32_t{1})),
            1);
  std::vector<std::uint32_t> first_session;
  for (const auto& [session, utterance] : results)
    if (session == 1) first_session.push_back(utterance);
  EXPECT_LT(first_session.size(), 20u);  // queued faster than one synthesis: at most a few ran
  EXPECT_TRUE(std::is_sorted(first_session.begin(), first_session.end()));
  EXPECT_EQ(first_session.back(), 20u);
}

TEST(SessionSpeech, SayPlaysAudioVisemesAndWordsOnTheSessionClock) {
  Session session({}, 3, &services());
  for (int i = 0; i < 5; ++i) session.tick();
  session.outbox().clear();
  const json ok = reply(session, R"({"type":"say","text":"Hello there, my friend.","id":1})");
  ASSERT_EQ(ok.at("speech"), true) << ok.dump();
  EXPECT_EQ(ok.at("utterance"), 1);
  Drained drained;
  drain(session, drained);
  ASSERT_EQ(drained.texts.size(), 1u);
  const json start = drained.texts[0];
  EXPECT_EQ(start.at("type"), "speech_start");
  EXPECT_EQ(start.at("frame"), 5);
  EXPECT_DOUBLE_EQ(start.at("time").get<double>(), 0.2);
  EXPECT_EQ(start.at("sample_rate"), 22050);
  EXPECT_EQ(start.at("words"), 4);
  const auto samples = start.at("samples").get<std::size_t>();
  EXPECT_NEAR(static_cast<double>(samples) / 22050.0, start.at("duration").get<double>(), 1e-4);
  EXPECT_TRUE(json::parse(session.state()).at("speaking"));
  int frames = 0;
  while (ofType(drained, "speech_end").empty() && frames < 200) {
    session.tick();
    drain(session, drained);
    ++frames;
  }
  ASSERT_LT(frames, 200);
  // Audio: contiguous chunks with the header of protocol.md, together exactly the utterance.
  std::size_t total = 0;
  for (const std::string& chunk : drained.audio) {
    ASSERT_GE(chunk.size(), mien::agent::serve::kAudioHeaderBytes);
    EXPECT_EQ(chunk.substr(0, 4), "\xFFMAU");
    EXPECT_EQ(le32(chunk, 4), 1u);
    EXPECT_EQ(le32(chunk, 8), total);
    EXPECT_EQ(le32(chunk, 12), 22050u);
    total += (chunk.size() - mien::agent::serve::kAudioHeaderBytes) / 2;
  }
  EXPECT_EQ(total, samples);
  // The first chunk carries the first frame plus the audio lead (0.2 s), the others one frame.
  ASSERT_GE(drained.audio.size(), 3u);
  EXPECT_EQ((drained.audio[0].size() - 16) / 2, 5292u);  // 0.24 s at 22050 Hz
  EXPECT_EQ((drained.audio[1].size() - 16) / 2, 882u);
  const double begin = 0.2, end = begin + start.at("duration").get<double>();
  double last = 0.0;
  const auto visemes = ofType(drained, "viseme");
  ASSERT_GE(visemes.size(), 12u);
  for (const json& viseme : visemes) {
    const double t = viseme.at("time").get<double>();
    EXPECT_GE(t, last);
    EXPECT_GE(t, begin);
    EXPECT_LE(t, end);
    EXPECT_GE(viseme.at("viseme").get<int>(), 0);
    EXPECT_LE(viseme.at("viseme").get<int>(), 14);
    last = t;
  }
  const auto words = ofType(drained, "word");
  ASSERT_EQ(words.size(), 4u);
  EXPECT_EQ(words[0].at("text"), "Hello");
  EXPECT_EQ(words[3].at("text"), "friend");
  for (std::size_t w = 1; w < words.size(); ++w)
    EXPECT_GE(words[w].at("time").get<double>(), words[w - 1].at("end").get<double>() - 1e-9);
  const json done = ofType(drained, "speech_end").at(0);
  EXPECT_EQ(done.at("reason"), "done");
  EXPECT_NEAR(done.at("time").get<double>(), end, 0.04 + 1e-6);
  EXPECT_FALSE(json::parse(session.state()).at("speaking"));
}

TEST(SessionSpeech, InterruptStopsSpeechAndAudio) {
  Session session({}, 1, &services());
  (void)reply(session,
              R"({"type":"say","text":"This sentence is long enough to be cut off in the middle."})");
  Drained drained;
  for (int i = 0; i < 10; ++i) session.tick();
  drain(session, drained);
  const json ok = reply(session, R"({"type":"interrupt"})");
  EXPECT_EQ(ok.at("utterance"), 1);
  drain(session, drained);
  const auto ends = ofType(drained, "speech_end");
  ASSERT_EQ(ends.size(), 1u);
  EXPECT_EQ(ends[0].at("reason"), "interrupted");
  EXPECT_DOUBLE_EQ(ends[0].at("time").get<double>(), 0.4);
  const std::size_t audio = drained.audio.size(), texts = drained.texts.size();
  EXPECT_FALSE(json::parse(session.state()).at("speaking"));
  for (int i = 0; i < 10; ++i) session.tick();
  drain(session, drained);
  EXPECT_EQ(drained.audio.size(), audio);
  EXPECT_EQ(drained.texts.size(), texts);
  EXPECT_EQ(reply(session, R"({"type":"interrupt"})").at("utterance"), nullptr);
}

TEST(SessionSpeech, EventsAndSetEmotionDriveTheEngine) {
  Session session({}, 1, &services());
  ASSERT_NE(session.engine(), nullptr);
  EXPECT_EQ(session.handle(R"({"type":"event","name":"gift","values":{"desirability":0.9}})"),
            R"({"type":"ok","to":"event","emotion":true})");
  const json state = reply(session, R"({"type":"get_state"})");
  EXPECT_EQ(state.at("model"), "occ");
  EXPECT_GT(state.at("emotion").at("joy").get<double>(), 0.3);
  EXPECT_GT(state.at("mood").at("pleasure").get<double>(), 0.0);
  // Joy shows on the face: the expression layer moves the lip corners (FAPs 12, 13).
  const auto& frame = session.tick();
  EXPECT_TRUE(frame.mask[11]);
  EXPECT_GT(frame.values[11], 0.0f);
  // It decays on the session clock (joy's half-life is a few seconds).
  const double joy = json::parse(session.state()).at("emotion").at("joy");
  for (int i = 0; i < 250; ++i) session.tick();
  EXPECT_LT(json::parse(session.state()).at("emotion").at("joy").get<double>(), 0.5 * joy);

  EXPECT_EQ(reply(session, R"({"type":"set_emotion","emotions":{"anger":0.7},"arousal":0.5})").at("type"),
            "ok");
  const json set = reply(session, R"({"type":"get_state"})");
  EXPECT_DOUBLE_EQ(set.at("emotion").at("anger").get<double>(), 0.7);
  EXPECT_DOUBLE_EQ(set.at("mood").at("arousal").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(set.at("arousal").get<double>(), 0.5);
  // An emotion mark in a say is an impulse.
  const double before = set.at("emotion").at("joy");
  (void)reply(session, R"({"type":"say","text":"[joy 0.8] Great!"})");
  session.tick();  // the mark stands before the first word: it fires with the first frame
  EXPECT_GT(json::parse(session.state()).at("emotion").at("joy").get<double>(), before + 0.3);

  const std::string prefix = "agent::Session::handle(): ";
  EXPECT_EQ(
      error(session, R"({"type":"event","name":"x","values":{"happiness":1}})"),
      prefix +
          "values.happiness, expected an appraisal variable or an emotion of model occ (desirability, "
          "desirability_for_other, likelihood, importance, praiseworthiness, appealingness, liking, joy, "
          "distress, hope, fear, satisfaction, fears_confirmed, relief, disappointment, happy_for, pity, "
          "gloating, resentment, pride, shame, admiration, reproach, gratification, remorse, gratitude, "
          "anger, love, hate, liking, disliking) but got \"happiness\"");
  EXPECT_EQ(error(session, R"({"type":"event","name":"x","values":{"likelihood":1.5}})"),
            prefix + "values.likelihood, expected a number in [0, 1] but got 1.5");
  EXPECT_EQ(error(session, R"({"type":"event","name":"x","prospect":"pending","values":{"desirability":1}})"),
            prefix + "goal, expected a goal for prospect pending but got none");
  EXPECT_EQ(error(session, R"({"type":"event","name":"x","prospect":"maybe"})"),
            prefix + "prospect, expected none, pending, confirmed or disconfirmed but got \"maybe\"");
  EXPECT_EQ(error(session, R"({"type":"set_emotion","emotions":{"glee":1}})"),
            prefix +
                "emotions.glee, expected one of joy, distress, hope, fear, satisfaction, fears_confirmed, "
                "relief, disappointment, happy_for, pity, gloating, resentment, pride, shame, admiration, "
                "reproach, gratification, remorse, gratitude, anger, love, hate, liking, disliking but got "
                "\"glee\"");
  EXPECT_EQ(error(session, R"({"type":"set_emotion","emotions":{"joy":2}})"),
            prefix + "emotions.joy, expected a number in [0, 1] but got 2");
  EXPECT_EQ(
      error(session, R"({"type":"say","text":"[glee 0.5] hi"})"),
      prefix +
          "text, expected emotion marks of model occ (joy, distress, hope, fear, satisfaction, "
          "fears_confirmed, relief, disappointment, happy_for, pity, gloating, resentment, pride, shame, "
          "admiration, reproach, gratification, remorse, gratitude, anger, love, hate, liking, "
          "disliking) but got \"glee\"");
}

TEST(SessionSpeech, EmotionMarksFireWhenTheirWordIsSpoken) {
  Session session({}, 1, &services());
  (void)reply(session, R"({"type":"say","text":"Hello there, my dear old friend [joy 0.9] Alice."})");
  Drained drained;
  drain(session, drained);
  double alice = -1.0;
  double before = 0.0;
  for (int i = 0; i < 200 && ofType(drained, "speech_end").empty(); ++i) {
    const double joy = json::parse(session.state()).at("emotion").at("joy");
    session.tick();
    drain(session, drained);
    const auto words = ofType(drained, "word");
    if (alice < 0 && words.size() == 7) {  // "Alice" (word 6) has just started in this frame
      alice = json::parse(session.state()).at("emotion").at("joy");
      before = joy;
    }
    if (words.size() < 7) {
      EXPECT_LT(json::parse(session.state()).at("emotion").at("joy").get<double>(), 0.1);
    }
  }
  EXPECT_GT(alice - before, 0.5);
}

TEST(SessionSpeech, AMarkFiresAtTheSameFrameAsInTheLiveAgent) {
  // One timing rule (agent/speech_playback.h) for both players of an utterance.
  const std::string text = "One two three four five six [joy 0.9] seven eight nine.";
  mien::agent::LiveAgent agent({});
  const auto& spoken = agent.say(mien::agent::parseMarks(text, "say"));
  const auto joyOf = [&] {
    return agent.emotion().emotions()[static_cast<std::size_t>(agent.model().emotionIndex("joy"))];
  };
  std::int64_t live_frame = -1;
  for (int i = 0; i < 200 && live_frame < 0; ++i) {
    const double before = joyOf();
    const std::int64_t frame = agent.timeline().frameIndex();
    agent.step();
    if (joyOf() > before + 0.3) live_frame = frame;
  }
  const mien::agent::MarkedText marked = mien::agent::parseMarks(text, "say");
  ASSERT_EQ(marked.marks.size(), 1u);
  EXPECT_EQ(live_frame, mien::agent::SpeechPlayback::cueFrame(spoken.speech.utterance, marked.text,
                                                              marked.marks[0].offset, 25));

  Session session({}, 1, &services());
  (void)reply(session, json{{"type", "say"}, {"text", text}}.dump());
  std::int64_t session_frame = -1;
  for (int i = 0; i < 200 && session_frame < 0; ++i) {
    const double before = json::parse(session.state()).at("emotion").at("joy");
    const std::int64_t frame = session.timeline().frameIndex();
    session.tick();
    session.outbox().clear();
    if (json::parse(session.state()).at("emotion").at("joy").get<double>() > before + 0.3)
      session_frame = frame;
  }
  EXPECT_GT(live_frame, 0);
  EXPECT_EQ(session_frame, live_frame);
}

TEST(SessionSpeech, ABadVoiceIsASpeechError) {
  Session session({}, 1, &services());
  EXPECT_EQ(reply(session, R"({"type":"say","text":"hi","voice":"no such voice"})").at("speech"), true);
  Drained drained;
  drain(session, drained);
  ASSERT_EQ(drained.texts.size(), 1u);
  EXPECT_EQ(
      drained.texts[0].dump(),
      R"({"error":"speech::SpeechAssets::table(): language, expected one with a phoneme table: de, en, es, fr but got \"no such voice\"","type":"speech_error","utterance":1})");
}

TEST(SessionPersistence, SnapshotRestoresEmotionClockAndSettings) {
  Session session({}, 9, &services());
  (void)reply(
      session,
      R"({"type":"event","name":"exam","goal":"exam","prospect":"pending","values":{"desirability":0.8,"likelihood":0.5}})");
  (void)reply(session, R"({"type":"set_liveliness","overall":0.3,"gaze":0.9})");
  (void)reply(session, R"({"type":"set_format","format":"json","audio":"off"})");
  for (int i = 0; i < 30; ++i) session.tick();
  EXPECT_TRUE(session.dirty());
  const std::string snapshot = session.snapshot();

  Session resumed({}, 9, &services());
  resumed.restore(snapshot, "session-9.json");
  EXPECT_EQ(resumed.engine()->state(), session.engine()->state());
  EXPECT_EQ(resumed.timeline().frameIndex(), 30);
  EXPECT_EQ(resumed.snapshot(), snapshot);
  const json state = json::parse(resumed.state());
  EXPECT_EQ(state.at("liveliness").at("gaze"), 0.9);
  EXPECT_EQ(state.at("format"), "json");
  EXPECT_EQ(state.at("audio"), "off");
  // Weight frames survive a resume too.
  (void)reply(session, R"({"type":"set_format","format":"arkit"})");
  Session resumed_weights({}, 9, &services());
  resumed_weights.restore(session.snapshot(), "session-9.json");
  EXPECT_EQ(json::parse(resumed_weights.state()).at("format"), "arkit");
  EXPECT_EQ(resumed_weights.frameFormat(), Session::FrameFormat::kArkit);
  // The prospect survives: confirming the goal gives way from hope to satisfaction.
  (void)reply(resumed, R"({"type":"event","name":"exam","goal":"exam","prospect":"confirmed"})");
  EXPECT_GT(json::parse(resumed.state()).at("emotion").at("satisfaction").get<double>(), 0.1);

  Session other({}, 10, &services());
  try {
    other.restore(snapshot, "dir/session-9.json");
    FAIL();
  } catch (const mien::InputError& e) {
    EXPECT_STREQ(e.what(), "agent::Session::restore(): dir/session-9.json: session, expected 10 but got 9");
  }
  try {
    other.restore("{\"mien_session\":1", "s.json");
    FAIL();
  } catch (const mien::InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "agent::Session::restore(): s.json: snapshot, expected a JSON object but got something else");
  }
}

constexpr std::string_view kDesk =
    "start: desk\n"
    "variables: {visits: 0, name: friend}\n"
    "scenes:\n"
    "  desk:\n"
    "    on_enter: [{gesture: nod}]\n"
    "    triggers:\n"
    "      - {input: \"hello|hi\", do: [{add: {var: visits, by: 1}}, {say: \"Hi {name}!\"}]}\n"
    "      - {input: \"I am (\\\\w+)\", do: [{set: {var: name, value: Ada}}, {goto: office}]}\n"
    "  office:\n"
    "    triggers:\n"
    "      - {input: hello, do: [{say: \"Welcome back, {name}.\"}]}\n"
    "      - {event: user_left, do: [{goto: desk}]}\n";

std::shared_ptr<const mien::agent::Script> desk() {
  return std::make_shared<const mien::agent::Script>(mien::agent::loadScriptText(kDesk, "desk.yaml"));
}

TEST(SessionScript, InputDrivesTheRunnerAndStateReportsIt) {
  Session session({}, 3, nullptr, desk());
  session.tick();  // enters the start scene
  EXPECT_EQ(session.handle(R"({"type":"input","text":"Hello there","id":1})"),
            R"({"type":"ok","to":"input","matched":true,"scene":"desk","id":1})");
  EXPECT_EQ(session.handle(R"({"type":"input","text":"what?"})"),
            R"({"type":"ok","to":"input","matched":false,"scene":"desk"})");
  EXPECT_EQ(session.handle(R"({"type":"input","text":"I am Ada"})"),
            R"({"type":"ok","to":"input","matched":true,"scene":"office"})");
  EXPECT_EQ(json::parse(session.state()).at("script"),
            json::parse(R"({"scene":"office","variables":{"visits":"1","name":"Ada"}})"));
  // Named events reach the script as well as the appraisal (no emotion model here).
  EXPECT_EQ(session.handle(R"({"type":"event","name":"user_left"})"),
            R"({"type":"ok","to":"event","emotion":false,"triggered":true,"scene":"desk"})");
  EXPECT_EQ(session.handle(R"({"type":"event","name":"user_left"})"),
            R"({"type":"ok","to":"event","emotion":false,"triggered":false,"scene":"desk"})");
  EXPECT_EQ(error(session, R"({"type":"input","text":7})"),
            "agent::Session::handle(): text, expected a string but got 7");
  EXPECT_EQ(error(session, R"({"type":"input","text":"hi","loud":true})"),
            "agent::Session::handle(): unknown key loud, expected one of: type, id, text but got \"loud\"");
}

TEST(SessionScript, InputWithoutAScriptIsAnErrorAndTheSessionGoesOn) {
  Session session({}, 1);
  EXPECT_EQ(
      session.handle(R"({"type":"input","text":"hello","id":"x"})"),
      R"({"type":"error","error":"agent::Session::handle(): input, expected a dialogue script (mien serve --script FILE) but got none loaded","id":"x"})");
  EXPECT_FALSE(json::parse(session.state()).contains("script"));
  EXPECT_EQ(reply(session, R"({"type":"get_state"})").at("type"), "state");
}

TEST(SessionScript, ScriptSpeechUsesTheSayPathAndWaitsForIt) {
  Session session({}, 5, &services(), desk());
  session.tick();
  (void)reply(session, R"({"type":"input","text":"hi"})");
  bool started = false, ended = false;
  std::string text;
  for (int i = 0; i < 200 && !ended; ++i) {
    for (const auto& message : session.outbox()) {
      if (message.binary) continue;
      const json parsed = json::parse(message.data);
      if (parsed.at("type") == "speech_start") started = true, text = parsed.at("text");
      if (parsed.at("type") == "speech_end") ended = true;
    }
    session.outbox().clear();
    session.tick();
  }
  EXPECT_TRUE(started);
  EXPECT_TRUE(ended);
  EXPECT_EQ(text, "Hi friend!");
  EXPECT_FALSE(session.script()->busy());  // the runner ran on once the utterance was over
}

TEST(SessionScript, SnapshotKeepsTheScriptPosition) {
  Session session({}, 4, nullptr, desk());
  session.tick();
  (void)reply(session, R"({"type":"input","text":"hi"})");
  (void)reply(session, R"({"type":"input","text":"I am Ada"})");
  const std::string snapshot = session.snapshot();
  EXPECT_EQ(json::parse(snapshot).at("script"),
            json::parse(R"({"scene":"office","variables":{"visits":"1","name":"Ada"}})"));

  Session resumed({}, 4, nullptr, desk());
  resumed.restore(snapshot, "session-4.json");
  resumed.tick();  // no restart of the script at the first tick
  EXPECT_EQ(resumed.script()->scene(), "office");
  EXPECT_EQ(json::parse(resumed.snapshot()).at("script"), json::parse(snapshot).at("script"));
  EXPECT_EQ(resumed.handle(R"({"type":"input","text":"hello"})"),
            R"({"type":"ok","to":"input","matched":true,"scene":"office"})");

  json bad = json::parse(snapshot);
  bad["script"]["scene"] = "attic";
  Session other({}, 4, nullptr, desk());
  try {
    other.restore(bad.dump(), "state/session-4.json");
    FAIL();
  } catch (const mien::InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "agent::ScriptRunner::restore(): state/session-4.json: script.scene, expected one of the scenes of "
        "desk.yaml: desk, office but got \"attic\"");
  }
  bad["script"] = {{"scene", "desk"}, {"variables", {{"visits", 2}}}};
  try {
    other.restore(bad.dump(), "state/session-4.json");
    FAIL();
  } catch (const mien::InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "agent::Session::restore(): state/session-4.json: script.variables.visits, expected a text value "
        "but got 2");
  }
}

TEST(SessionScript, ScriptsAreCheckedAgainstTheEmotionModelAtLoad) {
  const mien::emotion::Model* model = services().emotionModel();
  ASSERT_NE(model, nullptr);
  EXPECT_NO_THROW(mien::agent::serve::checkScriptForModel(*desk(), model));
  EXPECT_NO_THROW(mien::agent::serve::checkScriptForModel(*desk(), nullptr));
  const auto error = [&](std::string_view text) -> std::string {
    try {
      mien::agent::serve::checkScriptForModel(mien::agent::loadScriptText(text, "m.yaml"), model);
    } catch (const mien::InputError& e) {
      return e.what();
    }
    return "";
  };
  const std::string emotions =
      "joy, distress, hope, fear, satisfaction, fears_confirmed, relief, disappointment, happy_for, pity, "
      "gloating, "
      "resentment, pride, shame, admiration, reproach, gratification, remorse, gratitude, anger, love, hate, "
      "liking, "
      "disliking";
  EXPECT_EQ(error("start: a\nscenes:\n  a:\n    on_enter:\n      - say: \"Hi [glee 0.5]\"\n"),
            "m.yaml:5:9: agent::checkScriptForModel(): say: mark [glee], expected an emotion of model occ (" +
                emotions + ") but got \"glee\"");
  EXPECT_EQ(error("start: a\nscenes:\n  a:\n    on_enter:\n      - expression: {name: smug}\n"),
            "m.yaml:5:9: agent::checkScriptForModel(): expression, expected an emotion of model occ (" +
                emotions + ") but got \"smug\"");
  EXPECT_EQ(
      error("start: a\nscenes:\n  a:\n    on_enter:\n      - event: {name: x, values: {likelihood: 2}}\n"),
      "m.yaml:5:16: config::load(): scenes.a.on_enter[0].event: values.likelihood, expected a number in [0, 1] "
      "but got 2");
}

TEST(Session, ConfigLoadsStrictly) {
  try {
    mien::config::loadText<ServeConfig>("max_sessions: 0\n", "serve.yaml");
    FAIL();
  } catch (const mien::InputError& e) {
    EXPECT_STREQ(e.what(),
                 "serve.yaml:1:15: config::load(): max_sessions, expected a value in [1, 50000] but got 0");
  }
}

}  // namespace
