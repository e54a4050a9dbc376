// `mien serve` benchmarks over real loopback sockets against the real executable (real espeak-ng):
//   * BM_SayToFirstFrameAndAudio: a 20-word `say` to the first FAP frame of the utterance and to
//     its first audio chunk, p50 and p99 (goals: p50 <= 30 ms, p99 <= 60 ms); baseline: the
//     round trip of a `get_state` on the same connection, measured in the same run.
//   * BM_SayAudioToFirstFrame: live audio (`say_audio`, protocol.md "Live audio"): espeak-ng speech
//     streamed in real time in 100 ms chunks; the first chunk to the first FAP frame that reflects
//     it (p50, p99), and the mouth lag: for each chunk, the arrival of the frame that shows its first
//     sample against the chunk's sending (p50, p99, max). Fails when the p99 mouth lag passes 200 ms;
//     baseline: the get_state round trip. /transcript:0 streams the first second of the 20 words
//     alone, /transcript:1 a short sentence whole with its transcript (the forced alignment path);
//     say_audio_reply_p50_ms: say_audio to its reply (with a transcript, espeak-ng renders it first);
//     server_cores_live: the server's CPU (cores) from the first chunk to speech_end, one session.
//   * BM_ConcurrentSessions: 500 sessions streaming at 25 fps from one server, held by one client
//     thread; frames per second per session (min and mean), the server's CPU (cores) and its
//     memory per session (RSS delta / sessions), the live stream's bytes per frame; baseline: the
//     frame rate of one lone session in the same run.
//   * BM_SpeakingSessions: N sessions that all speak, each a new sentence every 2-5 s (real
//     espeak-ng), for S seconds: the slowest session's fps, p99 frame lateness, frames missing at
//     the clients and the server's own count of frames dropped (slow clients, skipped ticks),
//     utterances without their speech_end, the server's CPU and its memory (at the end, its
//     maximum, its growth over the window and from the end of the memory warm-up, min(60 s, a
//     quarter of the window) in), and where the time goes (synthesis per utterance, say to
//     speech_start), with the load average. 100 x 20 s by default; the long
//     run is MIEN_SERVE_BENCH_SPEAKING=500x600 (agent/docs/protocol.md "Performance").
//     Correctness, which fails the program: every session at 25 fps less one frame at each end of
//     the window, no frame missing, every utterance ended; these depend on the server alone. The
//     goals (p99 lateness <= 10 ms, growth after the warm-up < 5 %) are reported as ratios to them
//     (x_lateness_goal, x_growth_goal; <= 1 meets them): they depend on what else the machine runs.
// Compiled as C++17 (websocketpp 0.8.2 is not C++20), like serve_test.cpp.
#define ASIO_STANDALONE
#define _WEBSOCKETPP_CPP11_STL_
#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "tests/agent/live_audio_client.h"
#include "tests/agent/ws_test_client.h"

namespace {

using WsClient = mien::test::WsTestClient::Client;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

// A failed check: printed, and reported as the benchmark's error, which fails the program
// (tests/support/benchmark_main.h).
void fail(benchmark::State& state, const std::string& why) {
  std::fprintf(stderr, "check failed: %s\n", why.c_str());
  state.SkipWithError(why.c_str());
}

const char* const kTwentyWords =
    "The quick brown fox jumps over the lazy dog while a curious cat watches quietly from an old wooden "
    "fence.";

// `mien serve --port 0 --config FILE` with generous message limits (the benchmark sends fast); its
// stderr goes to a log file, read back by stop().
struct ServeProcess {
  pid_t pid = -1;
  int port = 0;
  std::string log = "/tmp/mien-serve-bench-" + std::to_string(getpid()) + ".log";
  ServeProcess() {
    const std::string config = "/tmp/mien-serve-bench-" + std::to_string(getpid()) + ".yaml";
    std::ofstream(config) << "max_messages_per_second: 5000\nmax_sessions: 2000\nstate_period: 0\n";
    int out[2];
    if (pipe(out) != 0) return;
    pid = fork();
    if (pid == 0) {
      dup2(out[1], 1);
      close(out[0]);
      const int err = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (err >= 0) dup2(err, 2);
      const std::string command = std::string(MIEN_BINARY_DIR) + "/mien serve --port 0 --config " + config;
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
  // The server's own count of frames it did not send, from its last line on stderr ("mien serve:
  // stopped: N frames dropped (M ticks skipped), ..."): slow clients' and those of skipped ticks.
  struct Drops {
    long long frames = -1, ticks = -1;  // -1: no such line (the server did not stop cleanly)
  };
  // SIGTERM, wait, and read that line.
  Drops stop() {
    Drops drops;
    if (pid <= 0) return drops;
    kill(pid, SIGTERM);
    int status = 0;
    waitpid(pid, &status, 0);
    pid = -1;
    std::ifstream in(log);
    for (std::string line; std::getline(in, line);) {
      long long frames = 0, ticks = 0;
      if (std::sscanf(line.c_str(), "mien serve: stopped: %lld frames dropped (%lld ticks skipped)", &frames,
                      &ticks) == 2)
        drops = {frames, ticks};
      else if (!line.empty())
        std::fprintf(stderr, "%s\n", line.c_str());  // the server's other messages, as they were
    }
    std::remove(log.c_str());
    return drops;
  }
  // Resident memory, kB (VmRSS of /proc/PID/status).
  double rssKb() const {
    std::ifstream in("/proc/" + std::to_string(pid) + "/status");
    std::string key;
    while (in >> key) {
      if (key == "VmRSS:") {
        double kb = 0;
        in >> kb;
        return kb;
      }
      in.ignore(4096, '\n');
    }
    return 0;
  }
  // CPU seconds used so far (utime + stime of /proc/PID/stat).
  double cpuSeconds() const {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::istringstream fields(text.substr(text.rfind(')') + 2));
    std::string field;
    double utime = 0, stime = 0;
    for (int i = 3; fields >> field; ++i) {
      if (i == 14) utime = std::stod(field);
      if (i == 15) {
        stime = std::stod(field);
        break;
      }
    }
    return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
};

bool isAudio(const std::string& payload) {
  return payload.size() >= 16 && payload.compare(0, 4, "\xFFMAU") == 0;
}

double percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const auto index = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5);
  return values[std::min(index, values.size() - 1)];
}

// One connection whose thread timestamps what arrives.
struct Probe {
  mien::test::WsTestClient socket;
  WsClient& client = socket.client;
  std::mutex mutex;
  std::condition_variable changed;
  bool opened = false;
  // Per utterance: when speech_start, its first frame and its first audio chunk arrived.
  bool in_speech = false;
  std::string audio_header;
  double synthesis_ms = 0;  // as the server measured speech::speak
  Clock::time_point start_at, frame_at, audio_at, reply_at, end_at;
  bool got_start = false, got_frame = false, got_audio = false, got_reply = false, got_end = false;

  explicit Probe(int port) {
    client.set_open_handler([this](websocketpp::connection_hdl opened_handle) {
      // Small messages in a row: a client should disable Nagle's algorithm as the server does.
      std::error_code ec;
      client.get_con_from_hdl(opened_handle)->get_raw_socket().set_option(asio::ip::tcp::no_delay(true), ec);
      std::lock_guard<std::mutex> lock(mutex);
      opened = true;
      changed.notify_all();
    });
    client.set_message_handler([this](websocketpp::connection_hdl, WsClient::message_ptr message) {
      const auto now = Clock::now();
      std::lock_guard<std::mutex> lock(mutex);
      const std::string& payload = message->get_payload();
      if (message->get_opcode() == websocketpp::frame::opcode::binary) {
        if (!in_speech) return;
        if (isAudio(payload)) {
          if (!got_audio) {
            got_audio = true;
            audio_at = now;
            audio_header = payload.substr(0, 16);
          }
        } else if (!got_frame) {
          got_frame = true;
          frame_at = now;
        }
      } else if (payload.find("\"speech_start\"") != std::string::npos) {
        in_speech = got_start = true;
        start_at = now;
        synthesis_ms = json::parse(payload).value("synthesis_ms", 0.0);
      } else if (payload.find("\"speech_end\"") != std::string::npos) {
        in_speech = false;
        got_end = true;
        end_at = now;
      } else if (payload.find("\"type\":\"state\"") != std::string::npos ||
                 payload.find("\"type\":\"ok\"") != std::string::npos) {
        got_reply = true;
        reply_at = now;
      }
      changed.notify_all();
    });
    socket.connect(port);
  }
  ~Probe() { socket.stop(); }  // before the members its handlers touch
  void send(const std::string& text) { socket.send(text); }
  template <class Predicate>
  bool wait(Predicate predicate, double seconds = 10.0) {
    std::unique_lock<std::mutex> lock(mutex);
    return changed.wait_for(lock, std::chrono::duration<double>(seconds), predicate);
  }
  void reset() {
    std::lock_guard<std::mutex> lock(mutex);
    got_start = got_frame = got_audio = got_reply = got_end = false;
  }
};

double ms(Clock::time_point from, Clock::time_point to) {
  return std::chrono::duration<double, std::milli>(to - from).count();
}

void BM_SayToFirstFrameAndAudio(benchmark::State& state) {
  ServeProcess server;
  if (server.port == 0) return fail(state, "mien serve did not start");
  Probe probe(server.port);
  if (!probe.wait([&] { return probe.opened; })) return fail(state, "no connection");
  const std::string say = std::string(R"({"type":"say","text":")") + kTwentyWords + "\"}";
  std::vector<double> to_frame, to_audio, to_state, synthesis, to_start;
  for (auto _ : state) {
    // Baseline: a get_state round trip.
    probe.reset();
    auto sent = Clock::now();
    probe.send(R"({"type":"get_state"})");
    if (!probe.wait([&] { return probe.got_reply; })) return fail(state, "no state reply");
    to_state.push_back(ms(sent, probe.reply_at));

    probe.reset();
    sent = Clock::now();
    probe.send(say);
    if (!probe.wait([&] { return probe.got_frame && probe.got_audio; }))
      return fail(state, "no speech frame or audio");
    to_frame.push_back(ms(sent, probe.frame_at));
    to_audio.push_back(ms(sent, probe.audio_at));
    synthesis.push_back(probe.synthesis_ms);
    to_start.push_back(ms(sent, probe.start_at));
    state.PauseTiming();
    probe.send(R"({"type":"interrupt"})");
    if (!probe.wait([&] { return probe.got_end; })) return fail(state, "interrupt did not end speech");
    state.ResumeTiming();
  }
  // The first chunk is audio of utterance N from sample 0 at 22050 Hz.
  const std::string& header = probe.audio_header;
  if (header.size() != 16 || header[8] != 0 || header[9] != 0 || header[10] != 0 || header[11] != 0 ||
      static_cast<unsigned char>(header[12]) != (22050 & 0xFF))
    return fail(state, "the first audio chunk does not start the utterance");
  const double frame_p50 = percentile(to_frame, 0.5), frame_p99 = percentile(to_frame, 0.99);
  const double audio_p50 = percentile(to_audio, 0.5), audio_p99 = percentile(to_audio, 0.99);
  const double state_p50 = percentile(to_state, 0.5);
  state.counters["frame_p50_ms"] = frame_p50;
  state.counters["frame_p99_ms"] = frame_p99;
  state.counters["audio_p50_ms"] = audio_p50;
  state.counters["audio_p99_ms"] = audio_p99;
  state.counters["get_state_p50_ms"] = state_p50;
  state.counters["synthesis_p50_ms"] = percentile(synthesis, 0.5);
  state.counters["speech_start_p50_ms"] = percentile(to_start, 0.5);
  state.counters["x_get_state"] = frame_p50 / std::max(state_p50, 1e-3);
  state.counters["meets_30_60"] =
      std::max(frame_p50, audio_p50) <= 30.0 && std::max(frame_p99, audio_p99) <= 60.0 ? 1 : 0;
}
BENCHMARK(BM_SayToFirstFrameAndAudio)->Iterations(100)->Unit(benchmark::kMillisecond)->UseRealTime();

// A live-audio client (JSON frames): when speech_start, each frame and each reply arrived.
struct LiveProbe {
  mien::test::WsTestClient socket;
  WsClient& client = socket.client;
  std::mutex mutex;
  std::condition_variable changed;
  bool opened = false;
  std::vector<json> replies;
  std::int64_t start_frame = -1;
  bool ended = false;
  std::map<std::int64_t, Clock::time_point> frame_at;  // frame index -> arrival

  explicit LiveProbe(int port) {
    client.set_open_handler([this](websocketpp::connection_hdl opened_handle) {
      std::error_code ec;
      client.get_con_from_hdl(opened_handle)->get_raw_socket().set_option(asio::ip::tcp::no_delay(true), ec);
      std::lock_guard<std::mutex> lock(mutex);
      opened = true;
      changed.notify_all();
    });
    client.set_message_handler([this](websocketpp::connection_hdl, WsClient::message_ptr message) {
      const auto now = Clock::now();
      if (message->get_opcode() == websocketpp::frame::opcode::binary) return;
      const json parsed = json::parse(message->get_payload(), nullptr, false);
      std::lock_guard<std::mutex> lock(mutex);
      const std::string type = parsed.value("type", "");
      if (type == "fap") {
        frame_at.emplace(parsed["frame"].get<std::int64_t>(), now);
      } else if (type == "speech_start") {
        start_frame = parsed["frame"];
      } else if (type == "speech_end") {
        ended = true;
      } else if (type == "ok" || type == "error" || type == "state") {
        replies.push_back(parsed);
      }
      changed.notify_all();
    });
    socket.connect(port);
  }
  ~LiveProbe() { socket.stop(); }
  template <class Predicate>
  bool wait(Predicate predicate, double seconds = 10.0) {
    std::unique_lock<std::mutex> lock(mutex);
    return changed.wait_for(lock, std::chrono::duration<double>(seconds), predicate);
  }
  void sendBinary(const std::string& bytes) {
    std::error_code ec;
    client.send(socket.handle, bytes, websocketpp::frame::opcode::binary, ec);
  }
};

// Arg 0: the first second of the 20 words, no transcript. Arg 1: a short sentence, all of it, with
// its transcript (say_audio `text`, rendered by the server at say_audio).
const char* const kLiveTranscript = "The quick brown fox jumps over the dog.";

void BM_SayAudioToFirstFrame(benchmark::State& state) {
  const bool transcribed = state.range(0) == 1;
  const std::string wav_path = "/tmp/mien-serve-bench-live-" + std::to_string(getpid()) + ".wav";
  const std::string say = std::string(MIEN_BINARY_DIR) + "/mien speech say \"" +
                          (transcribed ? kLiveTranscript : kTwentyWords) + "\" --voice en-us --wav " +
                          wav_path + " --fap " + wav_path + ".fap > /dev/null 2>&1";
  if (std::system(say.c_str()) != 0) return fail(state, "mien speech say failed");
  const mien::test::Wav16 wav = mien::test::readWav16(wav_path);
  std::remove(wav_path.c_str());
  std::remove((wav_path + ".fap").c_str());
  if (wav.rate != 22050 || wav.pcm.size() < 22050) return fail(state, "no espeak-ng audio");
  ServeProcess server;
  if (server.port == 0) return fail(state, "mien serve did not start");
  LiveProbe probe(server.port);
  if (!probe.wait([&] { return probe.opened; })) return fail(state, "no connection");
  probe.socket.send(R"({"type":"set_format","format":"json"})");
  if (!probe.wait([&] { return probe.replies.size() >= 1; })) return fail(state, "no set_format reply");
  const std::size_t chunk = 2205;                                          // 100 ms
  const std::size_t streamed = transcribed ? wav.pcm.size() : 10 * chunk;  // 1 s, or all of it
  const int fps = 25;
  std::vector<double> first_frame, lag, round_trip, open_reply;
  double live_cpu = 0, live_wall = 0;
  for (auto _ : state) {
    std::size_t replied = probe.replies.size();
    auto sent = Clock::now();
    probe.socket.send(R"({"type":"get_state"})");
    if (!probe.wait([&] { return probe.replies.size() > replied; })) return fail(state, "no state reply");
    round_trip.push_back(ms(sent, Clock::now()));
    replied = probe.replies.size();
    {
      std::lock_guard<std::mutex> lock(probe.mutex);
      probe.frame_at.clear();
      probe.start_frame = -1;
      probe.ended = false;
    }
    probe.socket.send(transcribed ? std::string(R"({"type":"say_audio","sample_rate":22050,"text":")") +
                                        kLiveTranscript + "\"}"
                                  : std::string(R"({"type":"say_audio","sample_rate":22050})"));
    const auto asked = Clock::now();
    if (!probe.wait([&] { return probe.replies.size() > replied; })) return fail(state, "no say_audio reply");
    open_reply.push_back(ms(asked, Clock::now()));
    const json ok = probe.replies.back();
    if (ok.value("to", "") != "say_audio") return fail(state, "say_audio refused: " + ok.dump());
    const std::uint32_t utterance = ok["utterance"];
    std::vector<Clock::time_point> chunk_sent;
    const double cpu_before = server.cpuSeconds();
    auto next = Clock::now();
    for (std::size_t at = 0; at < streamed; at += chunk) {
      chunk_sent.push_back(Clock::now());
      probe.sendBinary(mien::test::liveAudioChunk(utterance, static_cast<std::uint32_t>(at), 22050,
                                                  wav.pcm.data() + at, std::min(chunk, streamed - at)));
      next += std::chrono::milliseconds(100);
      std::this_thread::sleep_until(next);
    }
    probe.socket.send(R"({"type":"say_audio_end","utterance":)" + std::to_string(utterance) + "}");
    if (!probe.wait([&] { return probe.ended; })) return fail(state, "no speech_end");
    live_cpu += server.cpuSeconds() - cpu_before;
    live_wall += ms(chunk_sent[0], Clock::now()) / 1000;
    std::lock_guard<std::mutex> lock(probe.mutex);
    if (probe.start_frame < 0) return fail(state, "no speech_start");
    const auto first = probe.frame_at.find(probe.start_frame);
    if (first == probe.frame_at.end()) return fail(state, "no first frame");
    first_frame.push_back(ms(chunk_sent[0], first->second));
    // The frame that shows sample s: the first at or after start + s / rate.
    for (std::size_t j = 0; j < chunk_sent.size(); ++j) {
      const auto frame =
          probe.start_frame +
          static_cast<std::int64_t>(std::ceil(static_cast<double>(j * chunk) * fps / 22050.0 - 1e-9));
      const auto shown = probe.frame_at.find(frame);
      if (shown == probe.frame_at.end()) return fail(state, "a frame of the stream is missing");
      lag.push_back(ms(chunk_sent[j], shown->second));
    }
  }
  const double lag_p99 = percentile(lag, 0.99);
  state.counters["first_frame_p50_ms"] = percentile(first_frame, 0.5);
  state.counters["first_frame_p99_ms"] = percentile(first_frame, 0.99);
  state.counters["mouth_lag_p50_ms"] = percentile(lag, 0.5);
  state.counters["mouth_lag_p99_ms"] = lag_p99;
  state.counters["mouth_lag_max_ms"] = percentile(lag, 1.0);
  state.counters["get_state_p50_ms"] = percentile(round_trip, 0.5);
  state.counters["say_audio_reply_p50_ms"] = percentile(open_reply, 0.5);  // with a transcript: its rendering
  state.counters["server_cores_live"] = live_wall > 0 ? live_cpu / live_wall : 0;
  state.counters["x_get_state"] = percentile(first_frame, 0.5) / std::max(percentile(round_trip, 0.5), 1e-3);
  if (lag_p99 > 200.0) fail(state, "mouth lag p99 above 200 ms");
}
BENCHMARK(BM_SayAudioToFirstFrame)
    ->ArgName("transcript")
    ->Arg(0)
    ->Arg(1)
    ->Iterations(20)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Many connections on one client thread, counting what each receives.
struct Crowd {
  WsClient client;
  std::thread thread;
  std::vector<websocketpp::connection_hdl> handles;
  std::vector<std::uint64_t> frames, frame_bytes;  // FAP frame messages per connection
  std::atomic<int> opened{0}, failed{0};
  std::mutex mutex;

  Crowd(int port, int count)
      : frames(static_cast<std::size_t>(count)), frame_bytes(static_cast<std::size_t>(count)) {
    client.clear_access_channels(websocketpp::log::alevel::all);
    client.clear_error_channels(websocketpp::log::elevel::all);
    client.init_asio();
    for (int i = 0; i < count; ++i) {
      std::error_code ec;
      auto connection = client.get_connection("ws://127.0.0.1:" + std::to_string(port) + "/", ec);
      const auto slot = static_cast<std::size_t>(i);
      connection->set_open_handler([this](websocketpp::connection_hdl) { ++opened; });
      connection->set_fail_handler([this](websocketpp::connection_hdl) { ++failed; });
      connection->set_message_handler(
          [this, slot](websocketpp::connection_hdl, WsClient::message_ptr message) {
            if (message->get_opcode() != websocketpp::frame::opcode::binary) return;
            const std::string& payload = message->get_payload();
            if (payload.empty() || static_cast<unsigned char>(payload[0]) == 0xFF) return;  // header, audio
            std::lock_guard<std::mutex> lock(mutex);
            ++frames[slot];
            frame_bytes[slot] += payload.size();
          });
      handles.push_back(connection->get_handle());
      client.connect(connection);
    }
    thread = std::thread([this] { client.run(); });
  }
  ~Crowd() {
    for (auto& handle : handles) {
      std::error_code ec;
      client.close(handle, websocketpp::close::status::normal, "", ec);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    client.stop();
    thread.join();
  }
  bool waitOpen(int count, double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    while (Clock::now() < end && opened + failed < count)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return opened == count;
  }
  std::vector<std::uint64_t> snapshot() {
    std::lock_guard<std::mutex> lock(mutex);
    return frames;
  }
  std::uint64_t bytes() {
    std::lock_guard<std::mutex> lock(mutex);
    std::uint64_t total = 0;
    for (auto b : frame_bytes) total += b;
    return total;
  }
};

struct Rates {
  double mean = 0, min = 0;
};

Rates measure(Crowd& crowd, double seconds) {
  const auto before = crowd.snapshot();
  const auto start = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  const auto after = crowd.snapshot();
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  Rates rates;
  rates.min = 1e9;
  for (std::size_t i = 0; i < after.size(); ++i) {
    const double fps = static_cast<double>(after[i] - before[i]) / elapsed;
    rates.mean += fps / static_cast<double>(after.size());
    rates.min = std::min(rates.min, fps);
  }
  return rates;
}

void BM_ConcurrentSessions(benchmark::State& state) {
  const int sessions = static_cast<int>(state.range(0));
  for (auto _ : state) {
    ServeProcess server;
    if (server.port == 0) return fail(state, "mien serve did not start");
    // Baseline: one lone session.
    Rates lone;
    {
      Crowd one(server.port, 1);
      if (!one.waitOpen(1, 10)) return fail(state, "the lone session did not connect");
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      lone = measure(one, 2.0);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const double rss_before = server.rssKb();
    Crowd crowd(server.port, sessions);
    if (!crowd.waitOpen(sessions, 60)) {
      return fail(state, ("only " + std::to_string(crowd.opened.load()) + " of " + std::to_string(sessions) +
                          " sessions connected")
                             .c_str());
    }
    std::this_thread::sleep_for(std::chrono::seconds(1));
    const double cpu_before = server.cpuSeconds();
    const auto wall_before = Clock::now();
    const std::uint64_t bytes_before = crowd.bytes();
    const auto frames_before = crowd.snapshot();
    const Rates rates = measure(crowd, 4.0);
    const double wall = std::chrono::duration<double>(Clock::now() - wall_before).count();
    const double cpu = server.cpuSeconds() - cpu_before;
    const double rss_after = server.rssKb();
    std::uint64_t frames = 0;
    const auto frames_after = crowd.snapshot();
    for (std::size_t i = 0; i < frames_after.size(); ++i) frames += frames_after[i] - frames_before[i];
    const double bytes_per_frame =
        frames > 0 ? static_cast<double>(crowd.bytes() - bytes_before) / static_cast<double>(frames) : 0;
    if (rates.mean < 20.0) fail(state, "sessions stream below 20 fps on average");
    state.counters["sessions"] = sessions;
    state.counters["fps_mean"] = rates.mean;
    state.counters["fps_min"] = rates.min;
    state.counters["lone_fps"] = lone.mean;
    state.counters["x_lone_fps"] = rates.mean / std::max(lone.mean, 1e-9);
    state.counters["server_cores"] = cpu / wall;
    state.counters["kb_per_session"] = (rss_after - rss_before) / sessions;
    state.counters["bytes_per_frame"] = bytes_per_frame;
  }
}
BENCHMARK(BM_ConcurrentSessions)->Arg(500)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// Sessions that speak: a client thread holds every connection and timestamps each frame; a sender
// thread gives each session a new sentence every 2-5 s.
struct SpeakingCrowd {
  static constexpr double kPeriod = 0.04;  // 25 fps
  struct Member {
    websocketpp::connection_hdl handle;
    bool opened = false;
    bool early = false;          // speech_start came: its frame is sent one period early
    std::uint64_t frames = 0;    // frames in the window
    Clock::time_point first;     // arrival of the first frame in the window
    std::vector<float> offsets;  // arrival - (first + k * period), s, ordinary frames
    std::uint64_t says = 0, starts = 0, errors = 0;
    std::uint64_t unended = 0;  // utterances of the window followed by another start, not an end
    bool playing = false;       // an utterance of the window started and has not ended
    Clock::time_point said;     // when the last say left
  };
  WsClient client;
  std::thread thread;
  std::vector<Member> members;
  std::atomic<int> opened{0}, failed{0};
  std::mutex mutex;
  bool counting = false;
  std::vector<double> synthesis_ms, say_to_start_ms;

  SpeakingCrowd(int port, int count) : members(static_cast<std::size_t>(count)) {
    client.clear_access_channels(websocketpp::log::alevel::all);
    client.clear_error_channels(websocketpp::log::elevel::all);
    client.init_asio();
    for (std::size_t slot = 0; slot < members.size(); ++slot) {
      std::error_code ec;
      auto connection = client.get_connection("ws://127.0.0.1:" + std::to_string(port) + "/", ec);
      connection->set_open_handler([this, slot](websocketpp::connection_hdl handle) {
        std::error_code no_delay;
        client.get_con_from_hdl(handle)->get_raw_socket().set_option(asio::ip::tcp::no_delay(true), no_delay);
        std::lock_guard<std::mutex> lock(mutex);
        members[slot].opened = true;
        ++opened;
      });
      connection->set_fail_handler([this](websocketpp::connection_hdl) { ++failed; });
      connection->set_message_handler(
          [this, slot](websocketpp::connection_hdl, WsClient::message_ptr message) {
            const auto now = Clock::now();
            const std::string& payload = message->get_payload();
            std::lock_guard<std::mutex> lock(mutex);
            Member& member = members[slot];
            if (message->get_opcode() == websocketpp::frame::opcode::text) {
              if (payload.find("\"speech_start\"") != std::string::npos) {
                member.early = true;
                if (member.playing) ++member.unended;
                member.playing = counting;
                if (!counting) return;
                ++member.starts;
                synthesis_ms.push_back(json::parse(payload).value("synthesis_ms", 0.0));
                say_to_start_ms.push_back(ms(member.said, now));
              } else if (payload.find("\"speech_end\"") != std::string::npos) {
                member.playing = false;
              } else if (payload.find("\"speech_error\"") != std::string::npos) {
                member.playing = false;
                if (counting) ++member.errors;
              }
              return;
            }
            if (payload.empty() || static_cast<unsigned char>(payload[0]) == 0xFF) return;  // header, audio
            const bool early = member.early;
            member.early = false;
            if (!counting) return;
            if (member.frames == 0) member.first = now;
            const double offset = std::chrono::duration<double>(now - member.first).count() -
                                  kPeriod * static_cast<double>(member.frames);
            ++member.frames;
            if (!early) member.offsets.push_back(static_cast<float>(offset));
          });
      members[slot].handle = connection->get_handle();
      client.connect(connection);
    }
    thread = std::thread([this] { client.run(); });
  }
  ~SpeakingCrowd() {
    for (Member& member : members) {
      std::error_code ec;
      client.close(member.handle, websocketpp::close::status::normal, "", ec);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    client.stop();
    thread.join();
  }
  bool waitOpen(double seconds) {
    const auto end = Clock::now() + std::chrono::duration<double>(seconds);
    const int count = static_cast<int>(members.size());
    while (Clock::now() < end && opened + failed < count)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return opened == count;
  }
  void say(std::size_t slot, const std::string& text) {
    asio::post(client.get_io_service(), [this, slot, text] {
      {
        std::lock_guard<std::mutex> lock(mutex);
        members[slot].said = Clock::now();
        if (counting) ++members[slot].says;
      }
      std::error_code ec;
      client.send(members[slot].handle, json{{"type", "say"}, {"text", text}}.dump(),
                  websocketpp::frame::opcode::text, ec);
    });
  }
};

// CPU seconds of this process (the clients, the sender): whether the load generator kept up.
double ownCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// "SESSIONSxSECONDS" from MIEN_SERVE_BENCH_SPEAKING, else the short run.
std::pair<int, double> speakingLoad() {
  int sessions = 100;
  double seconds = 20.0;
  if (const char* text = std::getenv("MIEN_SERVE_BENCH_SPEAKING")) {
    int n = 0;
    double s = 0;
    if (std::sscanf(text, "%dx%lf", &n, &s) == 2 && n > 0 && s > 0) {
      sessions = n;
      seconds = s;
    } else {
      std::fprintf(stderr,
                   "MIEN_SERVE_BENCH_SPEAKING: expected SESSIONSxSECONDS (e.g. 500x600) but got \"%s\"\n",
                   text);
      std::exit(2);
    }
  }
  return {sessions, seconds};
}

void BM_SpeakingSessions(benchmark::State& state) {
  const auto [sessions, seconds] = speakingLoad();
  const char* const sentences[] = {
      "Hello, I am glad to meet you today.",
      "The weather looks fine [joy 0.6] this afternoon.",
      "Could you tell me a little more about that?",
      "I see. [nod] That makes a lot of sense to me.",
      "Let me think about it for a moment. [pause 0.3] Yes.",
      "We could meet again next week, if you like.",
      "That is a pity, [sadness 0.4] but we will manage.",
      "Thank you for your patience with all my questions.",
  };
  for (auto _ : state) {
    ServeProcess server;
    if (server.port == 0) return fail(state, "mien serve did not start");
    SpeakingCrowd crowd(server.port, sessions);
    if (!crowd.waitOpen(60)) {
      return fail(state, "only " + std::to_string(crowd.opened.load()) + " of " + std::to_string(sessions) +
                             " sessions connected");
    }
    // The sender: every session speaks, a new sentence every 2-5 s, from the start of the warm-up.
    std::atomic<bool> sending{true};
    std::thread sender([&] {
      std::mt19937 random(7);
      std::uniform_real_distribution<double> gap(2.0, 5.0), first(0.0, 2.0);
      std::multimap<Clock::time_point, std::size_t> due;
      const auto now = Clock::now();
      for (std::size_t slot = 0; slot < crowd.members.size(); ++slot)
        due.emplace(
            now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(first(random))),
            slot);
      std::size_t said = 0;
      while (sending) {
        const auto next = due.begin();
        if (next->first > Clock::now()) {
          std::this_thread::sleep_for(std::chrono::milliseconds(5));
          continue;
        }
        const std::size_t slot = next->second;
        due.erase(next);
        crowd.say(slot, sentences[(slot + said++) % std::size(sentences)]);
        due.emplace(Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                       std::chrono::duration<double>(gap(random))),
                    slot);
      }
    });
    std::this_thread::sleep_for(std::chrono::seconds(3));  // warm-up: speech under way everywhere
    const double rss_before = server.rssKb();
    const double cpu_before = server.cpuSeconds();
    const double client_before = ownCpuSeconds();
    const auto wall_before = Clock::now();
    {
      std::lock_guard<std::mutex> lock(crowd.mutex);
      crowd.counting = true;
    }
    // The server's memory once a second; growth is also measured from the end of the memory
    // warm-up, min(60 s, a quarter of the window) in: until every session has spoken a few times
    // the number of utterances playing at once, and the memory they hold, is still rising.
    const double settle = std::min(60.0, seconds / 4.0);
    double rss_settled = 0, rss_max = rss_before;
    for (auto next = wall_before + std::chrono::seconds(1);; next += std::chrono::seconds(1)) {
      const auto end =
          wall_before + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
      std::this_thread::sleep_until(std::min(next, end));
      const double in = std::chrono::duration<double>(Clock::now() - wall_before).count();
      const double rss = server.rssKb();
      rss_max = std::max(rss_max, rss);
      if (rss_settled == 0 && in >= settle) rss_settled = rss;
      if (Clock::now() >= end) break;
    }
    {
      std::lock_guard<std::mutex> lock(crowd.mutex);
      crowd.counting = false;
    }
    const double wall = std::chrono::duration<double>(Clock::now() - wall_before).count();
    const double cpu = server.cpuSeconds() - cpu_before;
    const double client_cpu = ownCpuSeconds() - client_before;
    const double rss_after = server.rssKb();
    sending = false;
    sender.join();
    std::this_thread::sleep_for(std::chrono::seconds(6));  // the last utterances end (at most ~4 s each)

    std::lock_guard<std::mutex> lock(crowd.mutex);
    double fps_min = 1e9, fps_sum = 0;
    const ServeProcess::Drops drops = server.stop();  // over the whole run, warm-up included
    if (drops.frames < 0) return fail(state, "mien serve did not stop cleanly (no stop line on stderr)");
    std::uint64_t missing = 0, says = 0, starts = 0, unended = 0, errors = 0;
    std::vector<double> lateness;
    for (const SpeakingCrowd::Member& member : crowd.members) {
      const double fps = static_cast<double>(member.frames) / wall;
      fps_min = std::min(fps_min, fps);
      fps_sum += fps;
      // Frames the window should hold (one lost at each end at most), against those that came.
      const auto expected = static_cast<std::uint64_t>(std::floor(wall / SpeakingCrowd::kPeriod)) - 1;
      if (member.frames < expected) missing += expected - member.frames;
      // Lateness: each frame's offset from the session's schedule, against its least delayed frame.
      if (!member.offsets.empty()) {
        const float base = *std::min_element(member.offsets.begin(), member.offsets.end());
        for (const float offset : member.offsets)
          lateness.push_back(1e3 * static_cast<double>(offset - base));
      }
      says += member.says;
      starts += member.starts;
      unended += member.unended + (member.playing ? 1 : 0);
      errors += member.errors;
    }
    const double p99 = percentile(lateness, 0.99);
    const double growth = rss_before > 0 ? (rss_after - rss_before) / rss_before : 0;
    const double settled_growth = rss_settled > 0 ? (rss_after - rss_settled) / rss_settled : 0;
    state.counters["sessions"] = sessions;
    state.counters["seconds"] = wall;
    state.counters["fps_min"] = fps_min;
    state.counters["fps_mean"] = fps_sum / sessions;
    state.counters["lateness_p50_ms"] = percentile(lateness, 0.5);
    state.counters["lateness_p99_ms"] = p99;
    state.counters["lateness_max_ms"] =
        lateness.empty() ? 0 : *std::max_element(lateness.begin(), lateness.end());
    state.counters["frames_missing"] = static_cast<double>(missing);
    state.counters["utterances"] = static_cast<double>(starts);
    state.counters["server_cores"] = cpu / wall;
    state.counters["client_cores"] = client_cpu / wall;  // near 1: the one client thread is the limit
    state.counters["server_frames_dropped"] = static_cast<double>(drops.frames);
    state.counters["server_ticks_skipped"] = static_cast<double>(drops.ticks);
    state.counters["rss_mb"] = rss_after / 1024.0;
    state.counters["rss_growth_pct"] = 100.0 * growth;
    state.counters["rss_settled_growth_pct"] = 100.0 * settled_growth;
    state.counters["rss_settled_at_s"] = settle;
    state.counters["rss_max_mb"] = rss_max / 1024.0;
    state.counters["synthesis_p50_ms"] = percentile(crowd.synthesis_ms, 0.5);
    state.counters["synthesis_p99_ms"] = percentile(crowd.synthesis_ms, 0.99);
    double synthesis_total = 0;
    for (const double value : crowd.synthesis_ms) synthesis_total += value;
    // The share of the window espeak-ng was synthesising (wall time; it is serialised: 1 = saturated).
    state.counters["synthesis_busy"] = 1e-3 * synthesis_total / wall;
    state.counters["say_to_start_p50_ms"] = percentile(crowd.say_to_start_ms, 0.5);
    state.counters["say_to_start_p99_ms"] = percentile(crowd.say_to_start_ms, 0.99);
    state.counters["x_lateness_goal"] = p99 / 10.0;
    state.counters["x_growth_goal"] = settled_growth / 0.05;
    double load[3] = {0, 0, 0};
    getloadavg(load, 3);
    state.counters["load_average_1min"] = load[0];
    std::fprintf(
        stderr,
        "%d sessions x %.0f s: fps_min %.2f, frames missing %llu, server frames dropped %lld (%lld "
        "ticks skipped), lateness p99 %.1f ms, server %.2f cores, espeak-ng busy %.2f of the time, "
        "clients %.2f cores, RSS %.1f MB (max %.1f), %+.1f %% over the window, %+.1f %% from %.0f s in; "
        "load average %.1f %.1f %.1f\n",
        sessions, wall, fps_min, static_cast<unsigned long long>(missing), drops.frames, drops.ticks, p99,
        cpu / wall, 1e-3 * synthesis_total / wall, client_cpu / wall, rss_after / 1024.0, rss_max / 1024.0,
        100.0 * growth, 100.0 * settled_growth, settle, load[0], load[1], load[2]);
    if (fps_min < 25.0 - 2.0 / wall) {
      char text[96];
      std::snprintf(text, sizeof text, "the slowest session streamed %.2f fps, expected 25", fps_min);
      return fail(state, text);
    }
    if (missing > 0) return fail(state, std::to_string(missing) + " frames missing");
    if (errors > 0) return fail(state, std::to_string(errors) + " utterances failed (speech_error)");
    if (starts == 0) return fail(state, "no utterance started");
    if (says < starts) return fail(state, "more speech_start than say");
    // Each utterance of the window ends, in it or in the wait after it, before the next starts.
    if (unended > 0) return fail(state, std::to_string(unended) + " utterances without speech_end");
  }
}
BENCHMARK(BM_SpeakingSessions)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace
