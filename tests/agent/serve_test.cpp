// `mien serve` end to end: the real executable on a loopback port, real WebSocket clients
// (websocketpp). Compiled as C++17, like agent/serve/ws_transport.cpp (websocketpp 0.8.2 is not C++20).
#define ASIO_STANDALONE
#define _WEBSOCKETPP_CPP11_STL_
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <arpa/inet.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/agent/live_audio_client.h"
#include "tests/agent/ws_test_client.h"
#include "tests/support/run_mien.h"

namespace {

using WsClient = mien::test::WsTestClient::Client;
using nlohmann::json;

// Runs `mien serve ARGS` and reads its {"listening": "HOST:PORT"} line.
struct ServeProcess {
  pid_t pid = -1;
  int port = 0;
  explicit ServeProcess(const std::string& args, int fixed_port = 0) {
    int out[2];
    if (pipe(out) != 0) return;
    pid = fork();
    if (pid == 0) {
      dup2(out[1], 1);
      close(out[0]);
      const std::string command =
          std::string(MIEN_BINARY_DIR) + "/mien serve --port " + std::to_string(fixed_port) + " " + args;
      execl("/bin/sh", "sh", "-c", ("exec " + command).c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    close(out[1]);
    std::string line;
    char c = 0;
    while (read(out[0], &c, 1) == 1 && c != '\n') line.push_back(c);
    close(out[0]);
    const json listening = json::parse(line, nullptr, false);
    if (listening.is_object() && listening.contains("listening")) {
      const std::string address = listening["listening"];
      port = std::stoi(address.substr(address.rfind(':') + 1));
    }
  }
  ~ServeProcess() { stop(); }
  // Waits up to `seconds` for the process to end by itself; its exit status, or -1 (still running).
  int waitExit(double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (pid > 0 && std::chrono::steady_clock::now() < end) {
      int status = 0;
      if (waitpid(pid, &status, WNOHANG) == pid) {
        pid = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return -1;
  }
  // SIGKILL: the process dies at once, saving nothing.
  void kill9() {
    if (pid <= 0) return;
    kill(pid, SIGKILL);
    int status = 0;
    waitpid(pid, &status, 0);
    pid = -1;
  }
  // SIGTERM and wait; returns the exit status.
  int stop() {
    if (pid <= 0) return -1;
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    pid = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
};

// A client that records what it receives, on its own thread.
struct Recorder {
  mien::test::WsTestClient socket;
  WsClient& client = socket.client;
  std::recursive_mutex mutex;
  std::vector<std::string> texts;
  std::vector<std::string> binaries;
  std::vector<std::chrono::steady_clock::time_point> binary_times;  // when each binary came
  std::vector<std::chrono::steady_clock::time_point> text_times;    // when each text came
  std::vector<std::pair<bool, std::string>> all;                    // (binary, payload) in arrival order
  bool opened = false, failed = false, closed = false;
  int http_status = 0;

  Recorder(int port, const std::string& query = "", const std::string& authorization = "") {
    client.set_open_handler([this](websocketpp::connection_hdl) {
      std::lock_guard<std::recursive_mutex> lock(mutex);
      opened = true;
    });
    client.set_fail_handler([this](websocketpp::connection_hdl h) {
      std::lock_guard<std::recursive_mutex> lock(mutex);
      failed = true;
      http_status = client.get_con_from_hdl(h)->get_response().get_status_code();
    });
    client.set_close_handler([this](websocketpp::connection_hdl) {
      std::lock_guard<std::recursive_mutex> lock(mutex);
      closed = true;
    });
    client.set_message_handler([this](websocketpp::connection_hdl, WsClient::message_ptr message) {
      std::lock_guard<std::recursive_mutex> lock(mutex);
      const bool binary = message->get_opcode() == websocketpp::frame::opcode::binary;
      all.emplace_back(binary, message->get_payload());
      if (binary) {
        binaries.push_back(message->get_payload());
        binary_times.push_back(std::chrono::steady_clock::now());
      } else {
        texts.push_back(message->get_payload());
        text_times.push_back(std::chrono::steady_clock::now());
      }
    });
    socket.connect(port, query, authorization);
  }
  ~Recorder() { socket.stop(); }  // before the members its handlers touch
  void send(const std::string& text) { socket.send(text); }
  template <class Predicate>
  bool waitFor(Predicate predicate, double seconds = 5.0) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      {
        std::lock_guard<std::recursive_mutex> lock(mutex);
        if (predicate()) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  std::size_t binaryCount() {
    std::lock_guard<std::recursive_mutex> lock(mutex);
    return binaries.size();
  }
  std::vector<json> textsOfType(const std::string& type) {
    std::lock_guard<std::recursive_mutex> lock(mutex);
    std::vector<json> out;
    for (const std::string& text : texts) {
      const json parsed = json::parse(text);
      if (parsed.value("type", "") == type) out.push_back(parsed);
    }
    return out;
  }
  bool hasText(const std::string& needle) {
    for (const std::string& text : texts)
      if (text.find(needle) != std::string::npos) return true;
    return false;
  }
};

std::uint32_t le32(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  for (int b = 3; b >= 0; --b)
    value = (value << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(b)]);
  return value;
}

bool isAudio(const std::string& binary) {
  return binary.size() >= 16 && binary.compare(0, 4, "\xFFMAU") == 0;
}

TEST(Serve, StreamsFramesAndSurvivesMalformedMessages) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  Recorder client(server.port);
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1 && client.binaries.size() >= 5; }));
  EXPECT_EQ(json::parse(client.texts[0])["type"], "welcome");
  const std::string& header = client.binaries[0];
  ASSERT_EQ(header.size(), 9u);
  EXPECT_EQ(header.substr(0, 4), "\xFFMFS");
  EXPECT_EQ(static_cast<unsigned char>(client.binaries[1][0]) >> 6, 1u);  // the first frame is an I frame

  client.send("this is not json");
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 2; }));
  EXPECT_EQ(
      client.texts[1],
      R"({"type":"error","error":"agent::Session::handle(): message, expected a JSON object but got text that is not JSON"})");
  const std::size_t before = client.binaryCount();
  client.send(R"({"type":"get_state","id":1})");
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 3; }));
  EXPECT_EQ(json::parse(client.texts[2])["type"], "state");
  // Still streaming: about 25 frames a second.
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_GE(client.binaryCount(), before + 5);
}

TEST(Serve, TokenIsRequiredWhenSet) {
  ServeProcess server("--token s3cret");
  ASSERT_GT(server.port, 0);
  {
    Recorder anonymous(server.port);
    ASSERT_TRUE(anonymous.waitFor([&] { return anonymous.failed || anonymous.opened; }));
    EXPECT_TRUE(anonymous.failed);
    EXPECT_EQ(anonymous.http_status, 401);
  }
  {
    Recorder bearer(server.port, "", "Bearer s3cret");
    EXPECT_TRUE(bearer.waitFor([&] { return bearer.texts.size() >= 1; }));
  }
  Recorder query(server.port, "?token=s3cret");
  EXPECT_TRUE(query.waitFor([&] { return query.texts.size() >= 1; }));
}

TEST(Serve, RateLimitRepliesAndKeepsTheConnection) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  Recorder client(server.port);
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
  for (int i = 0; i < 60; ++i) client.send(R"({"type":"get_state"})");
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 61; }));
  int limited = 0;
  for (const std::string& text : client.texts) {
    limited += text.find(
                   "agent::Server(): rate limit, expected at most 20 messages per second but got more; "
                   "message dropped") != std::string::npos;
  }
  EXPECT_GE(limited, 15);  // a burst of 40 passes, the rest is refused
  EXPECT_LE(limited, 25);
  EXPECT_FALSE(client.closed);
}

TEST(Serve, OversizeMessagesCloseOnlyThatConnection) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  Recorder big(server.port);
  Recorder other(server.port);
  ASSERT_TRUE(big.waitFor([&] { return big.texts.size() >= 1; }));
  ASSERT_TRUE(other.waitFor([&] { return other.texts.size() >= 1; }));
  big.send(std::string(200 * 1024, 'x'));
  EXPECT_TRUE(big.waitFor([&] { return big.closed; }));
  const std::size_t before = other.binaryCount();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_GE(other.binaryCount(), before + 4);
}

TEST(Serve, ASlowClientDoesNotStallTheOthers) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  // A client that completes the handshake and never reads again.
  int slow = socket(AF_INET, SOCK_STREAM, 0);
  int small = 4096;
  setsockopt(slow, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(server.port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(connect(slow, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  const std::string request =
      "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";
  ASSERT_EQ(write(slow, request.data(), request.size()), static_cast<ssize_t>(request.size()));
  Recorder fast(server.port);
  ASSERT_TRUE(fast.waitFor([&] { return fast.texts.size() >= 1; }));
  // Ask for JSON frames (bigger) on the slow one too? It cannot ask: it never reads. Just wait.
  const std::size_t before = fast.binaryCount();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  EXPECT_GE(fast.binaryCount(), before + 40);  // 25 fps for 2 s, with some slack
  close(slow);
}

const char* const kTwentyWords =
    "The quick brown fox jumps over the lazy dog while a curious cat watches quietly from an old wooden "
    "fence.";

TEST(Serve, SayStreamsAudioVisemesAndWordsWithRealSpeech) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  Recorder client(server.port);
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
  client.send(std::string(R"({"type":"say","id":"s1","text":")") + kTwentyWords + "\"}");
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("\"speech_end\""); }, 20.0));
  const json ok = client.textsOfType("ok").at(0);
  EXPECT_EQ(ok["to"], "say");
  EXPECT_EQ(ok["speech"], true);
  EXPECT_EQ(ok["utterance"], 1);
  EXPECT_EQ(ok["id"], "s1");
  const json start = client.textsOfType("speech_start").at(0);
  EXPECT_EQ(start["words"], 20);
  const std::size_t samples = start["samples"];
  const double begin = start["time"], duration = start["duration"];
  EXPECT_GT(duration, 4.0);  // 20 words at 175 words per minute
  EXPECT_LT(duration, 9.0);

  std::lock_guard<std::recursive_mutex> lock(client.mutex);
  // After speech_start: a FAP frame first (sent at once), then audio; audio chunks are contiguous
  // and add up to exactly the utterance.
  std::size_t at = 0;
  while (at < client.all.size() && client.all[at].second.find("\"speech_start\"") == std::string::npos) ++at;
  ASSERT_LT(at + 2, client.all.size());
  EXPECT_TRUE(client.all[at + 1].first);
  EXPECT_FALSE(isAudio(client.all[at + 1].second)) << "the first message after speech_start is a FAP frame";
  std::size_t total = 0, chunks = 0;
  double last_viseme = 0.0, last_word_end = 0.0;
  int words = 0, visemes = 0;
  bool ended = false;
  for (std::size_t i = at; i < client.all.size(); ++i) {
    const auto& message = client.all[i];
    if (message.first) {
      if (!isAudio(message.second)) continue;
      EXPECT_FALSE(ended) << "audio after speech_end";
      EXPECT_EQ(le32(message.second, 4), 1u);
      EXPECT_EQ(le32(message.second, 8), total);
      EXPECT_EQ(le32(message.second, 12), 22050u);
      total += (message.second.size() - 16) / 2;
      ++chunks;
      continue;
    }
    const json text = json::parse(message.second);
    const std::string type = text["type"];
    if (type == "viseme") {
      EXPECT_FALSE(ended);
      const double t = text["time"];
      EXPECT_GE(t, last_viseme);
      EXPECT_GE(t, begin);
      EXPECT_LE(t, begin + duration);
      last_viseme = t;
      ++visemes;
    } else if (type == "word") {
      EXPECT_EQ(text["index"], words);
      EXPECT_GE(text["time"].get<double>(), last_word_end - 1e-9);
      last_word_end = text["end"];
      ++words;
    } else if (type == "speech_end") {
      EXPECT_EQ(text["reason"], "done");
      EXPECT_NEAR(text["time"].get<double>(), begin + duration, 0.041);
      ended = true;
    }
  }
  EXPECT_EQ(total, samples);
  EXPECT_NEAR(static_cast<double>(total) / 22050.0, duration, 1e-4);
  EXPECT_GE(chunks, static_cast<std::size_t>(duration * 25 * 0.8));  // about one per frame
  EXPECT_EQ(words, 20);
  EXPECT_GE(visemes, 60);
}

// One weight frame (protocol.md "Weight frames"): FF 4D 57 'A' or 'O', frame u32 LE, count u32 LE,
// then count 32-bit LE floats.
struct WeightFrame {
  std::uint32_t frame = 0;
  std::vector<float> weights;
};

std::vector<WeightFrame> weightFrames(Recorder& client, char kind) {
  std::lock_guard<std::recursive_mutex> lock(client.mutex);
  std::vector<WeightFrame> out;
  for (const std::string& binary : client.binaries) {
    if (binary.size() < 12 || binary.compare(0, 3, "\xFFMW") != 0 || binary[3] != kind) continue;
    WeightFrame frame;
    frame.frame = le32(binary, 4);
    const std::uint32_t count = le32(binary, 8);
    EXPECT_EQ(binary.size(), 12 + 4 * static_cast<std::size_t>(count));
    frame.weights.resize(count);
    for (std::uint32_t i = 0; i < count && 12 + 4 * i + 4 <= binary.size(); ++i) {
      const std::uint32_t word = le32(binary, 12 + 4 * static_cast<std::size_t>(i));
      std::memcpy(&frame.weights[i], &word, 4);
    }
    out.push_back(std::move(frame));
  }
  return out;
}

// Says `text` and waits for its speech_end and then `after` frames more; returns (speech_start
// frame, speech_end frame). `index`: how many utterances the client has had before this one.
std::pair<double, double> sayAndPlayOut(Recorder& client, const std::string& text, std::size_t after,
                                        std::size_t index = 0) {
  client.send(R"({"type":"say","text":")" + text + "\"}");
  EXPECT_TRUE(client.waitFor([&] { return client.textsOfType("speech_end").size() > index; }, 20.0));
  const std::size_t at_end = client.binaryCount();
  EXPECT_TRUE(client.waitFor([&] { return client.binaryCount() >= at_end + after; }, 5.0));
  const json start = client.textsOfType("speech_start").at(index);
  const json end = client.textsOfType("speech_end").at(index);
  return {start["frame"].get<double>(), end["time"].get<double>() * 25.0};
}

// jawOpen's open_jaw in FAPU at weight 1, read from the shipped map (config/faces/arkit_faps.yaml).
double jawOpenRowOpenJaw() {
  std::ifstream file(std::string(MIEN_SOURCE_DIR) + "/config/faces/arkit_faps.yaml");
  std::string line;
  bool in_jaw_open = false;
  while (std::getline(file, line)) {
    if (line.find("- name: ") != std::string::npos)
      in_jaw_open = line.find("- name: jawOpen") != std::string::npos;
    const std::size_t at = line.find("{open_jaw: ");
    if (in_jaw_open && at != std::string::npos) return std::stod(line.substr(at + 11));
  }
  ADD_FAILURE() << "no jawOpen open_jaw in config/faces/arkit_faps.yaml";
  return 1;
}

// Pearson's correlation of the pairs (x, y).
double pearson(const std::vector<std::pair<double, double>>& pairs) {
  double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  const double n = static_cast<double>(pairs.size());
  for (const auto& [x, y] : pairs) sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y;
  const double cov = sxy - sx * sy / n, vx = sxx - sx * sx / n, vy = syy - sy * sy / n;
  return vx > 0 && vy > 0 ? cov / std::sqrt(vx * vy) : 0.0;
}

TEST(Serve, SetFormatArkitStreamsArkitWeightsWhoseJawFollowsTheSpeech) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  Recorder client(server.port);
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
  client.send(R"({"type":"set_format","format":"fap"})");
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 2; }));
  EXPECT_EQ(
      client.texts[1],
      R"({"type":"error","error":"agent::Session::handle(): format, expected compact, json, arkit or oculus but got \"fap\""})");
  client.send(R"({"type":"set_format","format":"arkit","id":7})");
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 3; }));
  EXPECT_EQ(client.texts[2], R"({"type":"ok","to":"set_format","id":7})");
  const std::size_t before = client.binaryCount();
  ASSERT_TRUE(client.waitFor([&] { return client.binaryCount() >= before + 10; }));
  const auto [start, end] = sayAndPlayOut(client, kTwentyWords, 30);
  client.send(R"({"type":"get_state"})");
  ASSERT_TRUE(client.waitFor([&] { return !client.textsOfType("state").empty(); }));
  EXPECT_EQ(client.textsOfType("state").back()["format"], "arkit");

  // One weight frame per frame, none missing, and nothing else in the stream once they start: the
  // frames and the count read under one lock, as frames keep arriving.
  std::vector<WeightFrame> frames;
  std::size_t binaries_after_switch = 0;
  {
    std::lock_guard<std::recursive_mutex> lock(client.mutex);
    frames = weightFrames(client, 'A');
    for (std::size_t i = before; i < client.binaries.size(); ++i)
      if (!isAudio(client.binaries[i])) ++binaries_after_switch;
  }
  ASSERT_GT(frames.size(), 100u);
  const std::uint32_t first = frames.front().frame;
  EXPECT_EQ(binaries_after_switch, frames.size()) << "every frame after set_format is a weight frame";
  constexpr std::size_t kJawOpen = 17;  // kArkitBlendshapeNames[17] == "jawOpen" (face/arkit.h)
  float speaking_max = 0, speaking_mean = 0, rest_max = 0;
  std::size_t speaking = 0, rest = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const WeightFrame& frame = frames[i];
    EXPECT_EQ(frame.frame, first + i);
    ASSERT_EQ(frame.weights.size(), 52u);
    for (float w : frame.weights) {
      ASSERT_TRUE(w >= 0.0f && w <= 1.0f) << w << " in frame " << frame.frame;
    }
    const float jaw = frame.weights[kJawOpen];
    if (frame.frame >= start && frame.frame < end) {
      speaking_max = std::max(speaking_max, jaw);
      speaking_mean += jaw;
      ++speaking;
    } else if (frame.frame < start || frame.frame > end + 10) {  // the mouth settles after speech_end
      rest_max = std::max(rest_max, jaw);
      ++rest;
    }
  }
  speaking_mean /= static_cast<float>(std::max<std::size_t>(speaking, 1));
  std::cout << "jawOpen: speaking mean " << speaking_mean << " max " << speaking_max << ", at rest max "
            << rest_max << " (" << speaking << " speaking frames, " << rest << " at rest)\n";
  EXPECT_GE(speaking, 100u);
  EXPECT_GE(rest, 25u);
  EXPECT_LT(rest_max, 0.002f);

  // The same sentence again as FAP frames: open_jaw (FAP 3) at each frame from its speech_start,
  // paired with jawOpen at the same frame from the first one's. jawOpen explains open_jaw first
  // (face/arkit.h), so it follows it: in step (Pearson r) and in size (open_jaw over jawOpen's row).
  client.send(R"({"type":"set_format","format":"json"})");
  const auto [start_faps, end_faps] = sayAndPlayOut(client, kTwentyWords, 0, 1);
  std::map<std::int64_t, double> open_jaw;
  for (const json& frame : client.textsOfType("fap")) {
    const std::int64_t at = frame["frame"].get<std::int64_t>() - static_cast<std::int64_t>(start_faps);
    if (at < 0 || at >= static_cast<std::int64_t>(end_faps - start_faps)) continue;
    double value = 0;  // a FAP a frame does not list is 0
    for (std::size_t i = 0; i < frame["faps"].size(); ++i)
      if (frame["faps"][i] == 3) value = frame["values"][i];
    open_jaw[at] = value;
  }
  std::vector<std::pair<double, double>> pairs;
  double open_jaw_max = 0;
  for (const WeightFrame& frame : frames) {
    const auto at = open_jaw.find(static_cast<std::int64_t>(frame.frame) - static_cast<std::int64_t>(start));
    if (frame.frame < start || frame.frame >= end || at == open_jaw.end()) continue;
    pairs.emplace_back(frame.weights[kJawOpen], at->second);
    open_jaw_max = std::max(open_jaw_max, at->second);
  }
  const double row = jawOpenRowOpenJaw(), r = pearson(pairs);
  std::cout << "jawOpen against open_jaw over " << pairs.size() << " speaking frames: r " << r
            << ", peak open_jaw " << open_jaw_max << " (/ " << row << " = " << open_jaw_max / row << ")\n";
  EXPECT_GE(pairs.size(), 100u);
  EXPECT_GE(r, 0.8);
  EXPECT_GE(speaking_max, 0.5 * open_jaw_max / row);
}

TEST(Serve, SetFormatOculusStreamsVisemeWeightsThatFollowTheSpeechsVisemes) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  Recorder client(server.port);
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
  client.send(R"({"type":"set_format","format":"oculus"})");
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 2; }));
  EXPECT_EQ(client.texts[1], R"({"type":"ok","to":"set_format"})");
  const std::size_t before = client.binaryCount();
  ASSERT_TRUE(client.waitFor([&] { return client.binaryCount() >= before + 5; }));
  const auto [start, end] = sayAndPlayOut(client, kTwentyWords, 30);
  const std::vector<WeightFrame> frames = weightFrames(client, 'O');
  ASSERT_GT(frames.size(), 100u);
  const std::vector<json> visemes = client.textsOfType("viseme");
  ASSERT_GE(visemes.size(), 60u);
  // The speech's viseme at each frame's time: the viseme event that covers it.
  const auto visemeAt = [&](double t) {
    int current = -1;
    for (const json& v : visemes)
      if (v["time"].get<double>() <= t && t < v["time"].get<double>() + v["duration"].get<double>())
        current = v["viseme"];
    return current;
  };
  // Per viseme v: its mean weight in the frames the speech is at v, and in the frames it is at
  // another spoken viseme. Following the speech: higher in its own frames.
  std::array<double, 15> own{}, elsewhere{};
  std::array<std::size_t, 15> own_frames{};
  std::size_t spoken_frames = 0, rest = 0;
  for (const WeightFrame& frame : frames) {
    ASSERT_EQ(frame.weights.size(), 15u);
    float sum = 0;
    for (float w : frame.weights) {
      ASSERT_TRUE(w >= 0.0f && w <= 1.0f) << w;
      sum += w;
    }
    EXPECT_GE(sum, 1.0f - 1e-4f) << "sil is what the others leave";
    if (frame.frame < start || frame.frame > end + 10) {
      EXPECT_GT(frame.weights[0], 0.99f) << "at rest the face is sil, frame " << frame.frame;
      ++rest;
      continue;
    }
    const int viseme = visemeAt(frame.frame / 25.0);
    if (viseme <= 0) continue;  // a pause, or between events
    ++spoken_frames;
    ++own_frames[static_cast<std::size_t>(viseme)];
    for (std::size_t v = 1; v < 15; ++v)
      (static_cast<int>(v) == viseme ? own : elsewhere)[v] += frame.weights[v];
  }
  ASSERT_GT(spoken_frames, 100u);
  std::size_t visemes_seen = 0, followed = 0;
  double lift = 0;
  for (std::size_t v = 1; v < 15; ++v) {
    if (own_frames[v] < 4) continue;
    const double mean_own = own[v] / static_cast<double>(own_frames[v]);
    const double mean_elsewhere = elsewhere[v] / static_cast<double>(spoken_frames - own_frames[v]);
    std::cout << "viseme " << v << ": " << own_frames[v] << " frames, weight " << mean_own << " there, "
              << mean_elsewhere << " elsewhere\n";
    ++visemes_seen;
    if (mean_own > mean_elsewhere) ++followed;
    lift += mean_own - mean_elsewhere;
  }
  std::cout << "oculus: " << followed << " of " << visemes_seen
            << " visemes weigh more in their own frames; mean lift "
            << lift / static_cast<double>(visemes_seen) << " (" << rest << " frames at rest)\n";
  EXPECT_GE(visemes_seen, 8u);
  EXPECT_GE(followed + 2, visemes_seen);
  EXPECT_GT(lift / static_cast<double>(visemes_seen), 0.15);
  EXPECT_GE(rest, 25u);
}

TEST(Serve, InterruptStopsSpeechAndTheConnectionSurvivesBadMessages) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  Recorder client(server.port);
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
  client.send(std::string(R"({"type":"say","text":")") + kTwentyWords + "\"}");
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("\"speech_start\""); }, 20.0));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  client.send(R"({"type":"interrupt","id":7})");
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("\"speech_end\""); }));
  const json interrupted = client.textsOfType("ok").back();
  EXPECT_EQ(interrupted["to"], "interrupt");
  EXPECT_EQ(interrupted["utterance"], 1);
  const json end = client.textsOfType("speech_end").at(0);
  EXPECT_EQ(end["reason"], "interrupted");
  const double start = client.textsOfType("speech_start").at(0)["time"];
  EXPECT_GT(end["time"].get<double>(), start + 0.3);
  EXPECT_LT(end["time"].get<double>(), start + 2.0);
  // Nothing of the utterance after its end, frames go on.
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  {
    std::lock_guard<std::recursive_mutex> lock(client.mutex);
    bool after_end = false;
    int frames_after = 0;
    for (const auto& message : client.all) {
      if (!message.first && message.second.find("\"speech_end\"") != std::string::npos) after_end = true;
      if (!after_end) continue;
      if (message.first) {
        EXPECT_FALSE(isAudio(message.second)) << "audio after the interrupt";
        ++frames_after;
      } else {
        const std::string type = json::parse(message.second)["type"];
        EXPECT_NE(type, "viseme");
        EXPECT_NE(type, "word");
      }
    }
    EXPECT_GE(frames_after, 5);
  }
  const std::size_t replies = client.texts.size();
  client.send(R"({"type":"say","text":42})");
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("\"error\""); }));
  EXPECT_EQ(client.textsOfType("error").at(0).dump(),
            R"({"error":"agent::Session::handle(): text, expected a string but got 42","type":"error"})");
  client.send(R"({"type":"get_state"})");
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= replies + 2; }));
  const json state = client.textsOfType("state").back();
  EXPECT_EQ(state["speaking"], false);
  EXPECT_EQ(state["model"], "occ");
  EXPECT_FALSE(client.closed);
}

TEST(Serve, StdioModeStreamsBase64AudioAndEvents) {
  const std::string command =
      "printf '%s\\n' '{\"type\":\"say\",\"text\":\"Hi [nod] there.\"}' '{\"type\":\"dance\"}' | " +
      std::string(MIEN_BINARY_DIR) + "/mien serve --stdio";
  const mien::test::CommandResult run = mien::test::runCommand(command);
  EXPECT_EQ(run.code, 0);
  const std::string& out = run.out;
  std::istringstream lines(out);
  std::string line;
  std::vector<json> messages;
  while (std::getline(lines, line)) messages.push_back(json::parse(line));
  ASSERT_GE(messages.size(), 10u);
  EXPECT_EQ(messages[0]["type"], "welcome");
  std::size_t start = 0, error = 0;
  for (std::size_t i = 0; i < messages.size(); ++i) {
    if (messages[i]["type"] == "ok") {
      EXPECT_EQ(messages[i]["speech"], true);
    }
    if (messages[i]["type"] == "speech_start" && start == 0) start = i;
    if (messages[i]["type"] == "error" && error == 0) error = i;
  }
  ASSERT_GT(start, 0u);
  ASSERT_GT(error, 0u);
  EXPECT_EQ(
      messages[error].dump(),
      R"({"error":"agent::Session::handle(): type, expected one of say, say_audio, say_audio_chunk, say_audio_end, event, input, set_emotion, set_liveliness, gesture, interrupt, set_format, get_state, get_stats but got \"dance\"","type":"error"})");
  const std::size_t samples = messages[start]["samples"];
  std::size_t total = 0, words = 0;
  for (const json& message : messages) {
    if (message["type"] == "audio") {
      EXPECT_EQ(message["sample"], total);
      const std::size_t count = message["samples"];
      EXPECT_EQ(message["pcm"].get<std::string>().size(), (2 * count + 2) / 3 * 4);  // base64 of s16le
      total += count;
    }
    words += message["type"] == "word";
  }
  EXPECT_EQ(total, samples);
  EXPECT_EQ(words, 2u);
  EXPECT_EQ(messages.back()["type"], "speech_end");  // ends once input is over and speech is done
  EXPECT_EQ(messages.back()["reason"], "done");
}

std::string freshDir(const std::string& name) {
  const std::string dir = "/tmp/mien-serve-test-" + name + "-" + std::to_string(getpid());
  std::system(("rm -rf " + dir).c_str());
  return dir;
}

TEST(Serve, ARestartedServerResumesSessions) {
  const std::string dir = freshDir("resume");
  std::uint64_t id = 0;
  double joy = 0.0, frame = 0.0;
  {
    ServeProcess first("--state-dir " + dir);
    ASSERT_GT(first.port, 0);
    Recorder client(first.port);
    ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
    id = json::parse(client.texts[0])["session"];
    client.send(R"({"type":"event","name":"gift","values":{"desirability":0.9}})");
    client.send(R"({"type":"set_liveliness","overall":0.25})");
    client.send(R"({"type":"set_format","format":"json"})");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    client.send(R"({"type":"get_state"})");
    ASSERT_TRUE(client.waitFor([&] { return !client.textsOfType("state").empty(); }));
    const json state = client.textsOfType("state").back();
    joy = state["emotion"]["joy"];
    frame = state["frame"];
    EXPECT_GT(joy, 0.3);
    EXPECT_EQ(first.stop(), 0);
  }
  std::ifstream file(dir + "/session-" + std::to_string(id) + ".json");
  ASSERT_TRUE(file.good());
  ServeProcess second("--state-dir " + dir);
  ASSERT_GT(second.port, 0);
  {
    Recorder missing(second.port, "?session=999");
    ASSERT_TRUE(missing.waitFor([&] { return missing.failed || missing.opened; }));
    EXPECT_EQ(missing.http_status, 404);
  }
  Recorder resumed(second.port, "?session=" + std::to_string(id));
  ASSERT_TRUE(resumed.waitFor([&] { return resumed.texts.size() >= 1; }));
  const json welcome = json::parse(resumed.texts[0]);
  EXPECT_EQ(welcome["session"], id);
  EXPECT_EQ(welcome["resumed"], true);
  EXPECT_EQ(welcome["format"], "json");
  {
    Recorder twice(second.port, "?session=" + std::to_string(id));
    ASSERT_TRUE(twice.waitFor([&] { return twice.failed || twice.opened; }));
    EXPECT_EQ(twice.http_status, 409);
  }
  resumed.send(R"({"type":"get_state"})");
  ASSERT_TRUE(resumed.waitFor([&] { return !resumed.textsOfType("state").empty(); }));
  const json state = resumed.textsOfType("state").back();
  EXPECT_GE(state["frame"].get<double>(), frame);       // the clock goes on from where it was
  EXPECT_LT(state["frame"].get<double>(), frame + 50);  // ... not from the wall clock
  EXPECT_NEAR(state["emotion"]["joy"].get<double>(), joy, 0.1 * joy);
  EXPECT_GT(state["mood"]["pleasure"].get<double>(), 0.0);
  EXPECT_EQ(state["liveliness"]["overall"], 0.25);
  Recorder fresh(second.port);
  ASSERT_TRUE(fresh.waitFor([&] { return fresh.texts.size() >= 1; }));
  EXPECT_GT(json::parse(fresh.texts[0])["session"].get<std::uint64_t>(), id);  // numbers are not reused
  EXPECT_EQ(second.stop(), 0);
  std::system(("rm -rf " + dir).c_str());
}

// The script position survives a restart: scene and variables come back, and the next input is
// answered as in that scene. The script file is also edited while the server runs (hot reload).
TEST(Serve, ARestartedServerResumesTheScriptWhereItWas) {
  const std::string dir = freshDir("script");
  std::system(("mkdir -p " + dir).c_str());
  const std::string script = dir + "/desk.yaml";
  const auto write = [&](const std::string& text) {
    std::ofstream out(script, std::ios::trunc);
    out << text;
  };
  write(
      "start: desk\n"
      "variables: {visits: 0, name: friend}\n"
      "scenes:\n"
      "  desk:\n"
      "    triggers:\n"
      "      - {input: hello, do: [{add: {var: visits, by: 1}}]}\n"
      "      - {event: badge, do: [{set: {var: name, value: Ada}}, {goto: office}]}\n"
      "  office:\n"
      "    triggers:\n"
      "      - {input: hello, do: [{add: {var: visits, by: 10}}]}\n"
      "      - {input: bye, do: [{goto: desk}]}\n");
  const std::string args = "--state-dir " + dir + "/state --script " + script;
  std::uint64_t id = 0;
  {
    ServeProcess first(args);
    ASSERT_GT(first.port, 0);
    Recorder client(first.port);
    ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
    id = json::parse(client.texts[0])["session"];
    client.send(R"({"type":"input","text":"hello","id":1})");
    client.send(R"({"type":"input","text":"what?","id":2})");
    client.send(R"({"type":"event","name":"badge","id":3})");
    ASSERT_TRUE(client.waitFor([&] { return client.textsOfType("ok").size() >= 3; }));
    const auto oks = client.textsOfType("ok");
    EXPECT_EQ(oks[0]["matched"], true);
    EXPECT_EQ(oks[1]["matched"], false);
    EXPECT_EQ(oks[2]["triggered"], true);
    EXPECT_EQ(oks[2]["scene"], "office");
    EXPECT_EQ(oks[2]["emotion"], true);  // the appraisal side still runs
    client.send(R"({"type":"get_state"})");
    ASSERT_TRUE(client.waitFor([&] { return !client.textsOfType("state").empty(); }));
    EXPECT_EQ(client.textsOfType("state").back()["script"],
              json::parse(R"({"scene":"office","variables":{"visits":"1","name":"Ada"}})"));
    EXPECT_EQ(first.stop(), 0);
  }
  ServeProcess second(args);
  ASSERT_GT(second.port, 0);
  Recorder resumed(second.port, "?session=" + std::to_string(id));
  ASSERT_TRUE(resumed.waitFor([&] { return resumed.texts.size() >= 1; }));
  EXPECT_EQ(json::parse(resumed.texts[0])["resumed"], true);
  resumed.send(R"({"type":"get_state"})");
  ASSERT_TRUE(resumed.waitFor([&] { return !resumed.textsOfType("state").empty(); }));
  EXPECT_EQ(resumed.textsOfType("state").back()["script"],
            json::parse(R"({"scene":"office","variables":{"visits":"1","name":"Ada"}})"));
  resumed.send(R"({"type":"input","text":"hello"})");  // the office's trigger: +10
  resumed.send(R"({"type":"get_state"})");
  ASSERT_TRUE(resumed.waitFor([&] { return resumed.textsOfType("state").size() >= 2; }));
  EXPECT_EQ(resumed.textsOfType("ok").at(0)["scene"], "office");
  EXPECT_EQ(resumed.textsOfType("state").back()["script"]["variables"]["visits"], "11");

  // Hot reload: the office gains a trigger; the session keeps its scene and variables.
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  write(
      "start: desk\n"
      "variables: {visits: 0, name: friend}\n"
      "scenes:\n"
      "  desk:\n"
      "    triggers:\n"
      "      - {input: hello, do: [{add: {var: visits, by: 1}}]}\n"
      "  office:\n"
      "    triggers:\n"
      "      - {input: coffee, do: [{set: {var: name, value: Bo}}]}\n");
  bool reloaded = false;
  for (int attempt = 0; attempt < 40 && !reloaded; ++attempt) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::size_t before = resumed.textsOfType("ok").size();
    resumed.send(R"({"type":"input","text":"coffee"})");
    ASSERT_TRUE(resumed.waitFor([&] { return resumed.textsOfType("ok").size() > before; }));
    reloaded = resumed.textsOfType("ok").back()["matched"] == true;
  }
  EXPECT_TRUE(reloaded);
  resumed.send(R"({"type":"get_state"})");
  const std::size_t states = resumed.textsOfType("state").size();
  ASSERT_TRUE(resumed.waitFor([&] { return resumed.textsOfType("state").size() > states; }));
  EXPECT_EQ(resumed.textsOfType("state").back()["script"],
            json::parse(R"({"scene":"office","variables":{"visits":"11","name":"Bo"}})"));
  // An edit the emotion model cannot take (no emotion "glee") is refused: the old script runs on.
  write("start: desk\nscenes:\n  desk: {}\n  office:\n    on_enter: [{say: \"[glee 1] Hi\"}]\n");
  std::this_thread::sleep_for(std::chrono::milliseconds(700));
  const std::size_t oks = resumed.textsOfType("ok").size();
  resumed.send(R"({"type":"input","text":"coffee"})");
  ASSERT_TRUE(resumed.waitFor([&] { return resumed.textsOfType("ok").size() > oks; }));
  EXPECT_EQ(resumed.textsOfType("ok").back()["matched"], true);
  EXPECT_EQ(second.stop(), 0);

  // A snapshot whose scene the script lacks: the client is told, naming the file.
  write("start: desk\nscenes:\n  desk: {}\n");
  ServeProcess third(args);
  ASSERT_GT(third.port, 0);
  Recorder refused(third.port, "?session=" + std::to_string(id));
  ASSERT_TRUE(refused.waitFor([&] { return refused.closed; }));
  ASSERT_FALSE(refused.textsOfType("error").empty());
  EXPECT_EQ(refused.textsOfType("error")[0]["error"],
            "agent::ScriptRunner::restore(): " + dir + "/state/session-" + std::to_string(id) +
                ".json: script.scene, expected one of the scenes of " + script + ": desk but got \"office\"");
  EXPECT_EQ(third.stop(), 0);
  std::system(("rm -rf " + dir).c_str());
}

TEST(Serve, InputWithoutAScriptGetsAnErrorAndTheConnectionSurvives) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  Recorder client(server.port);
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
  client.send(R"({"type":"input","text":"hello"})");
  ASSERT_TRUE(client.waitFor([&] { return !client.textsOfType("error").empty(); }));
  EXPECT_EQ(
      client.textsOfType("error")[0]["error"],
      "agent::Session::handle(): input, expected a dialogue script (mien serve --script FILE) but got none "
      "loaded");
  const std::size_t before = client.binaryCount();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_GE(client.binaryCount(), before + 4);
  EXPECT_FALSE(client.closed);
}

// A script whose input trigger backtracks for a long time in a backtracking engine (about 0.3 s
// for 22 letters with std::regex, for ever with 40), and a client in a scene whose on_enter goes
// round a cycle of gotos: the two ways a session's script could hold the server loop.
std::string hostileScript(const std::string& dir, bool goto_cycle) {
  std::system(("mkdir -p " + dir).c_str());
  const std::string path = dir + (goto_cycle ? "/cycle.yaml" : "/backtrack.yaml");
  std::ofstream out(path, std::ios::trunc);
  if (goto_cycle) {
    out << "start: a\n"
           "scenes:\n"
           "  a:\n"
           "    on_enter: [{goto: b}]\n"
           "  b:\n"
           "    on_enter: [{goto: a}]\n";
  } else {
    out << "start: desk\n"
           "scenes:\n"
           "  desk:\n"
           "    triggers:\n"
           "      - {input: \"(a|aa)*c\", do: [{gesture: nod}]}\n";
  }
  return path;
}

// SIGTERM stops the server within 2 s, whatever its sessions do: exit 0 when the loop returns,
// or 1 with a message naming the stuck session when the stop watchdog has to end it.
TEST(Serve, SigtermStopsTheServerWithinTwoSecondsEvenWithAStuckSession) {
  for (const bool goto_cycle : {false, true}) {
    SCOPED_TRACE(goto_cycle ? "goto cycle" : "backtracking input");
    const std::string script = hostileScript(freshDir("hostile"), goto_cycle);
    ServeProcess server("--script " + script);
    if (server.port == 0) {
      // A script runner that rejects the cycle at load: refused at startup, as bad input.
      EXPECT_TRUE(goto_cycle);
      EXPECT_EQ(server.stop(), 2);
      continue;
    }
    Recorder quiet(server.port);
    ASSERT_TRUE(quiet.waitFor([&] { return quiet.texts.size() >= 1; }));
    Recorder hostile(server.port);
    ASSERT_TRUE(hostile.waitFor([&] { return hostile.opened; }));
    if (!goto_cycle) hostile.send(R"({"type":"input","text":")" + std::string(40, 'a') + R"("})");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto begin = std::chrono::steady_clock::now();
    const int status = server.stop();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    std::printf("SIGTERM to exit: %.3f s, exit code %d\n", seconds, status);
    EXPECT_LT(seconds, 2.0);
    EXPECT_TRUE(status == 0 || status == 1) << status;
  }
}

// A call into a session that never returns ends the process after stall_limit seconds (exit 1),
// so that a supervisor can restart it and its clients resume from their snapshots.
TEST(Serve, AStalledLoopEndsTheProcessAfterStallLimit) {
  const std::string dir = freshDir("stall");
  const std::string script = hostileScript(dir, true);
  const std::string config = dir + "/serve.yaml";
  std::ofstream(config) << "stall_limit: 0.5\n";
  ServeProcess server("--config " + config + " --script " + script);
  if (server.port == 0) {  // a script runner that rejects the cycle at load
    EXPECT_EQ(server.stop(), 2);
    return;
  }
  Recorder client(server.port);  // its first frame enters the cycle
  ASSERT_TRUE(client.waitFor([&] { return client.opened; }));
  const auto begin = std::chrono::steady_clock::now();
  EXPECT_EQ(server.waitExit(3.0), 1);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  EXPECT_LT(seconds, 2.0);
}

// One session whose call costs more than max_step_cpu is closed with an error, at its first
// such call: the other sessions' frames are held up once (by that call), then stream on.
TEST(Serve, ASessionOverItsCpuBudgetIsClosedAndTheOthersStream) {
  const std::string script = hostileScript(freshDir("slow"), false);
  ServeProcess server("--script " + script);
  ASSERT_GT(server.port, 0);
  Recorder quiet(server.port);
  ASSERT_TRUE(quiet.waitFor([&] { return quiet.binaries.size() >= 5; }));
  Recorder hostile(server.port);
  ASSERT_TRUE(hostile.waitFor([&] { return hostile.texts.size() >= 1; }));
  const std::size_t from = quiet.binaryCount();
  // 30 letters: about 0.5 s of backtracking for std::regex; microseconds for a linear-time engine.
  const std::string slow = R"({"type":"input","text":")" + std::string(30, 'a') + R"("})";
  for (int i = 0; i < 3; ++i) hostile.send(slow);
  ASSERT_TRUE(hostile.waitFor([&] { return hostile.closed || hostile.textsOfType("ok").size() == 3; }));
  const std::size_t after = quiet.binaryCount();
  ASSERT_TRUE(quiet.waitFor([&] { return quiet.binaries.size() >= after + 10; }));
  double worst_gap = 0.0;
  int long_gaps = 0;
  {
    std::lock_guard<std::recursive_mutex> lock(quiet.mutex);
    for (std::size_t i = from; i < quiet.binary_times.size(); ++i) {
      const double gap =
          std::chrono::duration<double>(quiet.binary_times[i] - quiet.binary_times[i - 1]).count();
      worst_gap = std::max(worst_gap, gap);
      if (gap > 0.3) ++long_gaps;
    }
  }
  const bool closed = hostile.closed;
  std::printf("the other session's longest gap between frames: %.1f ms (hostile session %s)\n",
              1e3 * worst_gap, closed ? "closed" : "answered in time");
  if (closed) {
    const auto errors = hostile.textsOfType("error");
    ASSERT_EQ(errors.size(), 1u);
    EXPECT_EQ(errors[0]["error"].get<std::string>().rfind(
                  "agent::Server(): session 2 call, expected at most 50.0 ms of CPU but got ", 0),
              0u)
        << errors[0]["error"];
    EXPECT_LE(long_gaps, 1);  // its first slow call only
  } else {
    EXPECT_EQ(long_gaps, 0);  // every call short
  }
  EXPECT_FALSE(quiet.closed);
}

// A free TCP port on loopback (bound, read, released).
int freePort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t size = sizeof address;
  int port = 0;
  if (bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
      getsockname(fd, reinterpret_cast<sockaddr*>(&address), &size) == 0)
    port = ntohs(address.sin_port);
  close(fd);
  return port;
}

// A real redis-server (Debian's) on a free loopback port, no persistence, for as long as it lives.
struct RedisProcess {
  pid_t pid = -1;
  int port = 0;
  RedisProcess() {
    if (std::system("command -v redis-server >/dev/null 2>&1") != 0) return;
    port = freePort();
    pid = fork();
    if (pid == 0) {
      const int null = open("/dev/null", O_WRONLY);
      dup2(null, 1);
      const std::string port_text = std::to_string(port);
      execlp("redis-server", "redis-server", "--port", port_text.c_str(), "--bind", "127.0.0.1", "--save", "",
             "--appendonly", "no", static_cast<char*>(nullptr));
      _exit(127);
    }
    // Ready when it accepts a connection.
    for (int attempt = 0; attempt < 200; ++attempt) {
      const int fd = socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in address{};
      address.sin_family = AF_INET;
      address.sin_port = htons(static_cast<std::uint16_t>(port));
      address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      const bool up = connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
      close(fd);
      if (up) return;
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    stop();
  }
  ~RedisProcess() { stop(); }
  void stop() {
    if (pid <= 0) return;
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    pid = -1;
  }
  std::string url() const { return "redis://127.0.0.1:" + std::to_string(port); }
};

// Two instances on one Redis: a client speaks and appraises on A, A is killed (-9) mid-session,
// and the session resumes on B with its emotion state and its pending prospect.
TEST(Serve, ASessionResumesOnAnotherInstanceThroughRedisAfterItsOwnIsKilled) {
  RedisProcess redis;
  if (redis.pid <= 0) GTEST_SKIP() << "redis-server is not installed (.ci/setup installs it)";
  const std::string args = "--state-store " + redis.url();
  ServeProcess a(args);
  ServeProcess b(args);
  ASSERT_GT(a.port, 0);
  ASSERT_GT(b.port, 0);
  std::uint64_t id = 0;
  json before;
  {
    Recorder client(a.port);
    ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
    id = json::parse(client.texts[0])["session"];
    client.send(
        R"({"type":"say","text":"I really hope the exam goes well tomorrow, it matters a lot to me.","id":1})");
    client.send(
        R"({"type":"event","name":"exam","goal":"exam","prospect":"pending","values":{"desirability":0.8,"likelihood":0.6,"importance":0.9},"id":2})");
    client.send(R"({"type":"event","name":"gift","values":{"desirability":0.7},"id":3})");
    client.send(R"({"type":"set_liveliness","overall":0.3,"id":4})");
    ASSERT_TRUE(client.waitFor([&] { return client.textsOfType("ok").size() >= 4; }));
    ASSERT_TRUE(client.waitFor([&] { return !client.textsOfType("speech_start").empty(); }));
    client.send(R"({"type":"get_state"})");
    ASSERT_TRUE(client.waitFor([&] { return !client.textsOfType("state").empty(); }));
    before = client.textsOfType("state").back();
    EXPECT_EQ(before["speaking"], true);  // mid-utterance
    EXPECT_GT(before["emotion"]["hope"].get<double>(), 0.05);
    a.kill9();
    EXPECT_TRUE(client.waitFor([&] { return client.closed || client.failed; }));
  }
  {
    Recorder fresh(b.port);  // numbers come from Redis: B never gives A's number again
    ASSERT_TRUE(fresh.waitFor([&] { return fresh.texts.size() >= 1; }));
    EXPECT_GT(json::parse(fresh.texts[0])["session"].get<std::uint64_t>(), id);
  }
  Recorder resumed(b.port, "?session=" + std::to_string(id));
  ASSERT_TRUE(resumed.waitFor([&] { return resumed.texts.size() >= 1; }));
  const json welcome = json::parse(resumed.texts[0]);
  EXPECT_EQ(welcome["session"], id);
  EXPECT_EQ(welcome["resumed"], true);
  resumed.send(R"({"type":"get_state"})");
  ASSERT_TRUE(resumed.waitFor([&] { return !resumed.textsOfType("state").empty(); }));
  const json after = resumed.textsOfType("state").back();
  // The snapshot is the state after the last change (the set_liveliness), a few frames before
  // `before`; both have decayed little since.
  EXPECT_LE(after["frame"].get<double>(), before["frame"].get<double>() + 25);
  EXPECT_GE(after["frame"].get<double>(), before["frame"].get<double>() - 25);
  EXPECT_EQ(after["speaking"], false);  // an utterance in progress is not resumed
  EXPECT_EQ(after["liveliness"], before["liveliness"]);
  for (const char* group : {"emotion", "mood"}) {
    for (const auto& [name, value] : before[group].items()) {
      const double was = value.get<double>();
      EXPECT_NEAR(after[group][name].get<double>(), was, 0.05 * std::abs(was) + 1e-3) << group << "." << name;
    }
  }
  // The pending prospect came along: confirming it without values takes the desirability and
  // likelihood it was given on A, and hope gives way to satisfaction.
  const double hope = after["emotion"]["hope"];
  resumed.send(R"({"type":"event","name":"exam","goal":"exam","prospect":"confirmed","values":{}})");
  resumed.send(R"({"type":"get_state"})");
  ASSERT_TRUE(resumed.waitFor([&] { return resumed.textsOfType("state").size() >= 2; }));
  const json confirmed = resumed.textsOfType("state").back();
  EXPECT_GT(confirmed["emotion"]["satisfaction"].get<double>(), 0.05);
  EXPECT_LT(confirmed["emotion"]["hope"].get<double>(), 0.5 * hope);
  EXPECT_EQ(b.stop(), 0);
}

TEST(Serve, StateStoreErrorsAreClear) {
  using mien::test::runMien;
  auto result = runMien("serve --port 0 --state-store http://localhost:6379");
  EXPECT_EQ(result.code, 2);
  EXPECT_EQ(result.out,
            "mien: agent::redisStore(): state_store, expected redis://HOST:PORT but got "
            "\"http://localhost:6379\"\n");
  result = runMien("serve --port 0 --state-store redis://localhost:99999");
  EXPECT_EQ(result.code, 2);
  result = runMien("serve --port 0 --state-store redis://127.0.0.1:1 --state-dir /tmp/x");
  EXPECT_EQ(result.code, 2);
  EXPECT_EQ(result.out,
            "mien: agent::Server(): state_store, expected either state_dir or state_store but got both\n");
  result = runMien("serve --port 0 --state-store redis://127.0.0.1:" + std::to_string(freePort()));
  EXPECT_EQ(result.code, 1);
  EXPECT_EQ(result.out.rfind("mien: agent::RedisStore(): cannot connect to redis://127.0.0.1:", 0), 0u)
      << result.out;
  EXPECT_NE(result.out.find(", expected a Redis server that answers but got Connection refused"),
            std::string::npos)
      << result.out;
}

// ---- live audio (say_audio) ---------------------------------------------------------------------

using mien::test::liveAudioChunk;
using mien::test::readWav16;
using mien::test::Wav16;

void sendBinary(Recorder& client, const std::string& bytes) {
  std::error_code ec;
  client.client.send(client.socket.handle, bytes, websocketpp::frame::opcode::binary, ec);
}

// What a client that streams live audio sees (`say_audio`): espeak-ng speech of `sentence` in
// `voice` streamed in real time in 100 ms chunks over a real socket, JSON frames, `extra` fields
// in say_audio (a transcript); the mouth against espeak-ng's own phoneme times (the truth).
struct LiveRun {
  json ok, start, end, ended;
  std::vector<json> visemes, words;
  std::size_t samples = 0, frames_while_streaming = 0;
  int bilabials = 0, closed = 0;
  double bilabial_jaw = 0, vowel_jaw = 0;  // mean FAP 3 (MNS) on the bilabials, on the open vowels
  std::vector<double> lag_ms;  // per chunk: its sending to the arrival of the frame showing its first sample
};

LiveRun streamLive(const std::string& sentence, const std::string& voice, const std::string& extra) {
  LiveRun run;
  const std::string dir = "/tmp/mien_serve_live_test_" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const auto said = mien::test::runMien("speech say \"" + sentence + "\" --voice " + voice + " --wav " + dir +
                                        "/a.wav --timings " + dir + "/a.json --fap " + dir + "/a.fap");
  EXPECT_EQ(said.code, 0) << said.out;
  const Wav16 wav = readWav16(dir + "/a.wav");
  EXPECT_EQ(wav.rate, 22050u);
  EXPECT_GT(wav.pcm.size(), 22050u);
  std::ifstream timings_file(dir + "/a.json");
  const json timings = json::parse(timings_file);
  std::filesystem::remove_all(dir);
  run.samples = wav.pcm.size();

  ServeProcess server("");
  EXPECT_GT(server.port, 0);
  Recorder client(server.port);
  EXPECT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
  client.send(R"({"type":"set_format","format":"json"})");
  client.send(R"({"type":"say_audio","sample_rate":22050,"id":"l")" + extra + "}");
  EXPECT_TRUE(client.waitFor([&] { return client.textsOfType("ok").size() >= 2; }));
  run.ok = client.textsOfType("ok").at(1);
  const std::uint32_t utterance = run.ok.value("utterance", 0u);

  const std::size_t step = 2205;  // 100 ms
  std::vector<std::chrono::steady_clock::time_point> sent;
  auto next = std::chrono::steady_clock::now();
  for (std::size_t at = 0; at < wav.pcm.size(); at += step) {
    const std::size_t count = std::min(step, wav.pcm.size() - at);
    sent.push_back(std::chrono::steady_clock::now());
    sendBinary(client,
               liveAudioChunk(utterance, static_cast<std::uint32_t>(at), 22050, wav.pcm.data() + at, count));
    next += std::chrono::milliseconds(100);
    std::this_thread::sleep_until(next);
  }
  {
    std::lock_guard<std::recursive_mutex> lock(client.mutex);
    const auto starts = client.textsOfType("speech_start");
    EXPECT_EQ(starts.size(), 1u) << "speech_start while streaming";
    for (const json& frame : client.textsOfType("fap"))
      if (!starts.empty() && frame["frame"].get<std::int64_t>() >= starts[0]["frame"].get<std::int64_t>())
        ++run.frames_while_streaming;
  }
  client.send(R"({"type":"say_audio_end","utterance":)" + std::to_string(utterance) + "}");
  EXPECT_TRUE(client.waitFor([&] { return client.hasText("\"speech_end\""); }, 5.0));
  std::lock_guard<std::recursive_mutex> lock(client.mutex);
  run.start = client.textsOfType("speech_start").at(0);
  run.end = client.textsOfType("speech_end").at(0);
  run.ended = client.textsOfType("ok").at(2);
  run.visemes = client.textsOfType("viseme");
  run.words = client.textsOfType("word");

  // The mouth of each audio time t: frame start.frame + t * 25 (FAPs 3, 4, 5: jaw, inner lips), and
  // when each frame came.
  const std::int64_t start_frame = run.start["frame"];
  std::map<std::int64_t, std::array<double, 3>> mouth;
  std::map<std::int64_t, std::chrono::steady_clock::time_point> arrived;
  for (std::size_t i = 0; i < client.texts.size(); ++i) {
    const json frame = json::parse(client.texts[i]);
    if (frame.value("type", "") != "fap") continue;
    std::array<double, 3> m{0, 0, 0};
    for (std::size_t f = 0; f < frame["faps"].size(); ++f) {
      const int fap = frame["faps"][f];
      if (fap >= 3 && fap <= 5) m[static_cast<std::size_t>(fap - 3)] = frame["values"][f];
    }
    mouth[frame["frame"].get<std::int64_t>() - start_frame] = m;
    arrived[frame["frame"].get<std::int64_t>()] = client.text_times[i];
  }
  // The frame that shows sample s: the first at or after start + s / rate.
  for (std::size_t j = 0; j < sent.size(); ++j) {
    const auto frame = start_frame + static_cast<std::int64_t>(
                                         std::ceil(static_cast<double>(j * step) * 25 / 22050.0 - 1e-9));
    const auto shown = arrived.find(frame);
    EXPECT_NE(shown, arrived.end()) << "frame " << frame << " is missing";
    if (shown != arrived.end())
      run.lag_ms.push_back(std::chrono::duration<double, std::milli>(shown->second - sent[j]).count());
  }
  int bilabial_frames = 0, vowel_frames = 0;
  for (const json& p : timings["phonemes"]) {
    const double from = p["start"].get<double>(), to = p["end"].get<double>();
    const int viseme = p["viseme"];
    bool shut = false;
    for (const auto& [k, m] : mouth) {
      const double t = static_cast<double>(k) / 25;
      if (t < from - 0.02 || t > to + 0.02) continue;
      const double gap = m[0] - m[1] - m[2];  // neutral gap 0, the lower lip follows the jaw
      if (viseme == 1) {
        shut = shut || (std::abs(gap) < 2.0 && m[0] <= 30.01);
        run.bilabial_jaw += m[0];
        ++bilabial_frames;
      } else if (viseme == 10 || viseme == 11 || viseme == 13) {  // aa, E, oh: open vowels
        run.vowel_jaw += m[0];
        ++vowel_frames;
      }
    }
    if (viseme == 1) {
      ++run.bilabials;
      run.closed += shut;
    }
  }
  run.bilabial_jaw /= std::max(1, bilabial_frames);
  run.vowel_jaw /= std::max(1, vowel_frames);
  return run;
}

double percentileOf(std::vector<double> values, double share) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(std::ceil(share * static_cast<double>(values.size() - 1)))];
}

constexpr const char* kBilabialSentence = "Bob met my mum by the big pub, maybe, Pam.";

// espeak-ng audio of a sentence full of p, b and m, streamed in real time in 100 ms chunks with no
// transcript: frames reflecting it arrive while it streams, and the lips close on the bilabials
// about as often as the live recogniser finds them (about nine in ten on held-out voices,
// speech/streaming_lipsync_test.cpp); the open vowels open the jaw wider than the bilabials. The
// events are the recogniser's runs, and there are no words.
TEST(Serve, SayAudioLipSyncsStreamedAudioAndClosesTheLipsOnBilabials) {
  const LiveRun run = streamLive(kBilabialSentence, "en-us", "");
  ASSERT_EQ(run.ok["to"], "say_audio");
  EXPECT_EQ(run.ok["id"], "l");
  EXPECT_FALSE(run.ok.contains("words"));
  const double lag = run.ok["lag"];
  EXPECT_GT(lag, 0.0);
  EXPECT_LE(lag, 0.2);
  EXPECT_GE(run.frames_while_streaming, static_cast<std::size_t>(run.samples / 22050.0 * 25 * 0.6));
  EXPECT_EQ(run.start["utterance"], run.ok["utterance"]);
  EXPECT_EQ(run.start["live"], true);
  EXPECT_EQ(run.start["sample_rate"], 22050);
  EXPECT_FALSE(run.start.contains("text"));
  EXPECT_EQ(run.end["reason"], "done");
  const double duration = static_cast<double>(run.samples) / 22050.0;
  EXPECT_NEAR(run.end["time"].get<double>(), run.start["time"].get<double>() + duration, 0.041);
  EXPECT_EQ(run.ended["to"], "say_audio_end");
  EXPECT_EQ(run.ended["samples"], run.samples);

  std::cout << "[ figure ] say_audio: lips closed on " << run.closed << " of " << run.bilabials
            << " bilabials; mean jaw " << run.bilabial_jaw << " on them, " << run.vowel_jaw
            << " on open vowels (MNS); mouth lag p99 " << percentileOf(run.lag_ms, 0.99) << " ms\n";
  EXPECT_GE(run.bilabials, 10);
  // 70 %: measured 12 of 14; the floors over 84 and 150 bilabials in streaming_lipsync_test.cpp are
  // 82 % and 78 %, and one sentence of 14, decoded as the chunks happen to arrive, varies more.
  EXPECT_GE(run.closed * 10, run.bilabials * 7);
  EXPECT_LT(run.bilabial_jaw, 0.75 * run.vowel_jaw);
  // Viseme events: the recogniser's runs, in order, contiguous, within the utterance, named by
  // their class's mnemonic; bilabial runs among them.
  ASSERT_GE(run.visemes.size(), 10u);
  EXPECT_TRUE(run.words.empty());
  double at = run.start["time"];
  int bilabial_runs = 0;
  for (const json& v : run.visemes) {
    EXPECT_NEAR(v["time"].get<double>(), at, 1e-3) << v.dump();
    EXPECT_GT(v["duration"].get<double>(), 0.0) << v.dump();
    at = v["time"].get<double>() + v["duration"].get<double>();
    bilabial_runs += v["viseme"] == 1 && v["phoneme"] == "p";
  }
  EXPECT_NEAR(at, run.end["time"].get<double>(), 0.011);
  EXPECT_GE(bilabial_runs, 3);
}

// The same audio with its transcript (rendered by the server's voice, en): the lips close on at
// least 90 % of the true bilabials, the mouth trails each chunk by at most 200 ms at p99 over the
// socket, and the events are the transcript's phonemes and words, in order.
TEST(Serve, SayAudioWithATranscriptClosesTheLipsOnTheBilabialsAndSendsWords) {
  const LiveRun run =
      streamLive(kBilabialSentence, "en-us", std::string(R"(,"text":")") + kBilabialSentence + "\"");
  ASSERT_EQ(run.ok["to"], "say_audio") << run.ok.dump();
  EXPECT_FALSE(run.ok.contains("words"));  // the transcript is rendered after the reply
  EXPECT_EQ(run.start["text"], kBilabialSentence);
  EXPECT_EQ(run.start["words"], 10);
  EXPECT_EQ(run.end["reason"], "done");
  const double lag_p99 = percentileOf(run.lag_ms, 0.99);
  std::cout << "[ figure ] say_audio with its transcript: lips closed on " << run.closed << " of "
            << run.bilabials << " bilabials; mean jaw " << run.bilabial_jaw << " on them, " << run.vowel_jaw
            << " on open vowels (MNS); mouth lag p50 " << percentileOf(run.lag_ms, 0.5) << " ms, p99 "
            << lag_p99 << " ms over " << run.lag_ms.size() << " chunks\n";
  EXPECT_GE(run.bilabials, 10);
  EXPECT_GE(run.closed * 10, run.bilabials * 9);
  EXPECT_LT(run.bilabial_jaw, 0.75 * run.vowel_jaw);
  EXPECT_LE(lag_p99, 200.0);
  // Words: every one, in order, each within the utterance and after the one before.
  const std::vector<std::string> expected = {"Bob", "met", "my",  "mum",   "by",
                                             "the", "big", "pub", "maybe", "Pam"};
  ASSERT_EQ(run.words.size(), expected.size());
  double last_end = run.start["time"];
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(run.words[i]["index"], i);
    EXPECT_EQ(run.words[i]["text"], expected[i]);
    EXPECT_GE(run.words[i]["time"].get<double>(), last_end - 1e-3) << run.words[i].dump();
    EXPECT_GT(run.words[i]["end"].get<double>(), run.words[i]["time"].get<double>()) << run.words[i].dump();
    last_end = run.words[i]["end"];
  }
  EXPECT_LE(last_end, run.end["time"].get<double>() + 1e-3);
  // Visemes: the transcript's phonemes in order; its bilabials (p, b, m: 14) as viseme 1.
  int bilabial_events = 0;
  double at = run.start["time"];
  for (const json& v : run.visemes) {
    EXPECT_GE(v["time"].get<double>(), at - 1e-3) << v.dump();
    at = v["time"].get<double>() + v["duration"].get<double>();
    const std::string phoneme = v["phoneme"];
    if (phoneme == "p" || phoneme == "b" || phoneme == "m") {
      EXPECT_EQ(v["viseme"], 1) << v.dump();
      ++bilabial_events;
    }
  }
  EXPECT_GE(bilabial_events * 10, run.bilabials * 9);
  EXPECT_LE(bilabial_events, run.bilabials);
}

// Bad live audio gets the documented error, naming the field; the connection and the utterance go on.
TEST(Serve, SayAudioRejectsBadChunksWithExactErrors) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  Recorder client(server.port);
  ASSERT_TRUE(client.waitFor([&] { return client.texts.size() >= 1; }));
  const std::vector<std::int16_t> tone(1600, 1000);
  // The replies (ok and error) in order; pushed state messages are not replies.
  std::size_t replies = 0;
  const auto repliesSoFar = [&] {
    std::vector<json> out;
    for (const std::string& text : client.texts) {
      const json parsed = json::parse(text);
      if (parsed["type"] == "ok" || parsed["type"] == "error") out.push_back(parsed);
    }
    return out;
  };
  const auto reply = [&](const std::function<void()>& send) {
    send();
    EXPECT_TRUE(client.waitFor([&] { return repliesSoFar().size() > replies; }));
    std::lock_guard<std::recursive_mutex> lock(client.mutex);
    const auto all = repliesSoFar();
    return all.size() > replies ? all[replies++] : json();
  };
  const auto error = [&](const json& message) { return message.value("error", std::string()); };
  const std::string prefix = "agent::Session::handle(): ";
  EXPECT_EQ(error(reply([&] { sendBinary(client, liveAudioChunk(1, 0, 16000, tone.data(), 10)); })),
            prefix + "audio chunk utterance, expected an open say_audio but got none");
  EXPECT_EQ(error(reply([&] { client.send(R"({"type":"say_audio","sample_rate":100})"); })),
            prefix + "sample_rate, expected an integer in [8000, 192000] (Hz) but got 100");
  EXPECT_EQ(error(reply([&] { client.send(R"({"type":"say_audio","sample_rate":16000,"channels":6})"); })),
            prefix + "channels, expected 1 or 2 but got 6");
  EXPECT_EQ(error(reply([&] { client.send(R"({"type":"say_audio","sample_rate":16000,"format":"mp3"})"); })),
            prefix + "format, expected s16le or f32le but got \"mp3\"");
  EXPECT_EQ(
      error(reply([&] { client.send(R"({"type":"say_audio","sample_rate":16000,"tempo":1})"); })),
      prefix +
          "unknown key tempo, expected one of: type, id, sample_rate, channels, format, text, voice but got "
          "\"tempo\"");
  EXPECT_EQ(error(reply([&] { client.send(R"({"type":"say_audio","sample_rate":16000,"text":" "})"); })),
            prefix + "text, expected the words the audio says (or no text) but got \" \"");
  EXPECT_EQ(error(reply([&] { client.send(R"({"type":"say_audio","sample_rate":16000,"text":"..."})"); })),
            prefix + "text, expected the words the audio says (or no text) but got \"...\"");
  EXPECT_EQ(
      error(reply(
          [&] { client.send(R"({"type":"say_audio","sample_rate":16000,"text":"ciao","voice":"it"})"); })),
      prefix + "voice, expected a voice of a language with a phoneme table: de, en, es, fr but got \"it\"");
  EXPECT_EQ(error(reply([&] { client.send(R"({"type":"say_audio","sample_rate":16000,"voice":"fr"})"); })),
            prefix + "voice, expected a voice only with a text (the transcript's language) but got \"fr\"");
  const json ok = reply([&] { client.send(R"({"type":"say_audio","sample_rate":16000})"); });
  ASSERT_EQ(ok["to"], "say_audio");
  const std::uint32_t u = ok["utterance"];
  EXPECT_EQ(
      error(reply([&] { sendBinary(client, liveAudioChunk(u, 0, 16000, tone.data(), 10, "\xFFMAU")); })),
      prefix + "audio chunk bytes 0-3, expected FF 4D 41 49 (\"MAI\") but got FF 4D 41 55");
  EXPECT_EQ(error(reply([&] { sendBinary(client, std::string("\xFFMA", 3)); })),
            prefix + "audio chunk, expected a 16-byte header then samples but got 3 bytes");
  EXPECT_EQ(error(reply([&] { sendBinary(client, liveAudioChunk(u + 1, 0, 16000, tone.data(), 10)); })),
            prefix + "audio chunk utterance, expected " + std::to_string(u) +
                " (the open say_audio) but got " + std::to_string(u + 1));
  EXPECT_EQ(error(reply([&] { sendBinary(client, liveAudioChunk(u, 0, 22050, tone.data(), 10)); })),
            prefix + "audio chunk sample_rate, expected 16000 (say_audio's) but got 22050");
  EXPECT_EQ(error(reply([&] { sendBinary(client, liveAudioChunk(u, 0, 16000, tone.data(), 10) + "x"); })),
            prefix +
                "audio chunk samples, expected a positive multiple of 2 bytes (1 channel of s16le) but got "
                "21 bytes");
  // A good chunk is taken without a reply; the next must start where it ended.
  sendBinary(client, liveAudioChunk(u, 0, 16000, tone.data(), 1600));
  EXPECT_EQ(error(reply([&] { sendBinary(client, liveAudioChunk(u, 0, 16000, tone.data(), 10)); })),
            prefix + "audio chunk sample, expected 1600 (the samples received so far) but got 0");
  EXPECT_EQ(error(reply([&] {
              client.send(R"({"type":"say_audio_chunk","utterance":)" + std::to_string(u) +
                          R"(,"sample":1600,"pcm":"AAA!"})");
            })),
            prefix + "say_audio_chunk pcm, expected base64 (RFC 4648, padded) but got character \"!\" at 3");
  const json chunk_ok = reply([&] {
    client.send(R"({"type":"say_audio_chunk","utterance":)" + std::to_string(u) +
                R"(,"sample":1600,"pcm":"6AM="})");
  });
  EXPECT_EQ(chunk_ok["to"], "say_audio_chunk") << chunk_ok.dump();  // 1000 as s16le: E8 03
  EXPECT_EQ(error(reply([&] {
              client.send(R"({"type":"say_audio_end","utterance":)" + std::to_string(u + 5) + "}");
            })),
            prefix + "say_audio_end utterance, expected " + std::to_string(u) +
                " (the open say_audio) but got " + std::to_string(u + 5));
  const json end_ok =
      reply([&] { client.send(R"({"type":"say_audio_end","utterance":)" + std::to_string(u) + "}"); });
  EXPECT_EQ(end_ok["samples"], 1601);
  ASSERT_TRUE(client.waitFor([&] { return client.hasText("\"speech_end\""); }, 5.0));
}

// A frame clock that falls far behind (here: the process stopped for a second) skips the ticks it
// missed rather than bursting them out; each is counted as one dropped frame per open session and
// logged, and the total is printed when the server stops.
TEST(Serve, SkippedFrameTicksAreCountedAsDroppedFramesAndReportedByGetStats) {
  const std::string dir = freshDir("late");
  std::system(("mkdir -p " + dir).c_str());
  const std::string log = dir + "/stderr.log";
  ServeProcess server("2>" + log);
  ASSERT_GT(server.port, 0);
  Recorder first(server.port), second(server.port);
  ASSERT_TRUE(first.waitFor([&] { return first.binaries.size() >= 5; }));
  ASSERT_TRUE(second.waitFor([&] { return second.binaries.size() >= 5; }));
  kill(server.pid, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  kill(server.pid, SIGCONT);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // get_stats: each session open through the stall counts the skipped ticks as dropped frames; a
  // session opened after it has dropped none (a client that reads every frame).
  Recorder later(server.port);
  ASSERT_TRUE(later.waitFor([&] { return later.binaries.size() >= 5; }));
  first.send(R"({"type":"get_stats","id":"s1"})");
  later.send(R"({"type":"get_stats"})");
  ASSERT_TRUE(first.waitFor([&] { return !first.textsOfType("stats").empty(); }));
  ASSERT_TRUE(later.waitFor([&] { return !later.textsOfType("stats").empty(); }));
  const json stalled = first.textsOfType("stats").front(), fresh = later.textsOfType("stats").front();
  EXPECT_EQ(stalled["id"], "s1");
  EXPECT_GE(stalled["dropped_frames"].get<long long>(), 20) << stalled.dump();
  EXPECT_EQ(stalled["dropped_frames"], stalled["ticks_skipped"]) << stalled.dump();  // it reads every frame
  EXPECT_EQ(stalled["frames_sent"], stalled["frames"]) << stalled.dump();
  EXPECT_GE(stalled["frames"].get<long long>(), 4) << stalled.dump();
  EXPECT_EQ(fresh["dropped_frames"], 0) << fresh.dump();
  EXPECT_EQ(fresh["ticks_skipped"], 0) << fresh.dump();
  EXPECT_GE(fresh["frames_sent"].get<long long>(), 4) << fresh.dump();  // 5 binaries: the header, 4 frames
  const long long stalled_dropped = stalled["dropped_frames"].get<long long>();
  EXPECT_EQ(server.stop(), 0);
  std::ifstream in(log);
  long long skipped = 0, dropped = 0, longest = 0, total_dropped = -1, total_skipped = -1;
  for (std::string line; std::getline(in, line);) {
    long long ticks = 0, frames = 0, total = 0;
    double every = 0, behind = 0;
    if (std::sscanf(
            line.c_str(),
            "mien serve: agent::Server::tick(): frame clock, expected a tick every %lf ms but got %lf ms "
            "behind; %lld ticks skipped, %lld frames dropped (%lld in total)",
            &every, &behind, &ticks, &frames, &total) == 5) {
      EXPECT_DOUBLE_EQ(every, 40.0) << line;
      EXPECT_NEAR(static_cast<double>(ticks), behind / 40.0, 1.0) << line;
      // Every open session misses each skipped tick: both, or all three once `later` is open.
      EXPECT_TRUE(frames == 2 * ticks || frames == 3 * ticks) << line;
      skipped += ticks;
      dropped += frames;
      EXPECT_EQ(total, dropped) << line;
      longest = std::max(longest, ticks);
    }
    std::sscanf(line.c_str(), "mien serve: stopped: %lld frames dropped (%lld ticks skipped)", &total_dropped,
                &total_skipped);
  }
  // A second stopped at 25 fps: about 25 ticks at once (a busy machine may add shorter stalls).
  EXPECT_GE(longest, 20);
  EXPECT_LE(longest, 40);
  EXPECT_EQ(total_skipped, skipped);
  EXPECT_EQ(total_dropped, dropped);
  EXPECT_LE(stalled_dropped, skipped);  // the session's share of the server's count
}

// get_stats reports each session's frame lateness (its tick's due time to the hand-over of its
// frame): small for a session on a server that keeps up; a stall of the server shorter than the
// 10 periods that make it skip ticks (here 300 ms stopped) sends the frames it owes late, in a
// burst, and the session's p99 and max show it, while a session opened after it stays small.
TEST(Serve, GetStatsReportsFrameLatenessThatAStallOfTheServerRaises) {
  ServeProcess server("");
  ASSERT_GT(server.port, 0);
  Recorder first(server.port);
  ASSERT_TRUE(first.waitFor([&] { return first.binaries.size() >= 26; }, 10.0));  // a second of frames
  const auto stats = [](Recorder& client, const std::string& id) {
    client.send(R"({"type":"get_stats","id":")" + id + "\"}");
    json found;
    EXPECT_TRUE(client.waitFor([&] {
      for (const json& reply : client.textsOfType("stats"))
        if (reply["id"] == id) found = reply;
      return !found.is_null();
    }));
    return found;
  };
  const json before = stats(first, "before");
  // One frame period: what a server that keeps up stays well within, even on a busy machine.
  EXPECT_LT(before["lateness_p99_ms"].get<double>(), 40.0) << before.dump();
  EXPECT_LE(before["lateness_p99_ms"].get<double>(), before["lateness_max_ms"].get<double>())
      << before.dump();
  kill(server.pid, SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  kill(server.pid, SIGCONT);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const json after = stats(first, "after");
  // The ticks due while it was stopped ran on its return: the first of them about 300 ms late;
  // they are about 7 of some 40 frames, well over 1 %.
  EXPECT_GE(after["lateness_max_ms"].get<double>(), 250.0) << after.dump();
  EXPECT_LT(after["lateness_max_ms"].get<double>(), 2000.0) << after.dump();
  EXPECT_GE(after["lateness_p99_ms"].get<double>(), 200.0) << after.dump();
  EXPECT_LE(after["lateness_p99_ms"].get<double>(), after["lateness_max_ms"].get<double>()) << after.dump();
  Recorder later(server.port);
  ASSERT_TRUE(later.waitFor([&] { return later.binaries.size() >= 26; }, 10.0));
  const json fresh = stats(later, "fresh");
  EXPECT_LT(fresh["lateness_p99_ms"].get<double>(), 40.0) << fresh.dump();
  EXPECT_LT(fresh["lateness_max_ms"].get<double>(), 250.0) << fresh.dump();
  EXPECT_GE(fresh["frames_sent"].get<long long>(), 25) << fresh.dump();
}

}  // namespace
