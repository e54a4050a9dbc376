#include "agent/serve/server.h"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include <fcntl.h>
#include <time.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "agent/serve/ws_transport.h"
#include "config/error.h"

namespace mien::agent::serve {

bool isLoopback(std::string_view host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

namespace {

struct Client {
  std::unique_ptr<Session> session;
  double tokens = 0.0;  // rate-limit bucket
  std::chrono::steady_clock::time_point refilled;
  bool dropped = false;  // missed a frame: send an I frame when it catches up
  int ahead = 0;         // frames sent early (speech start): skip that many ticks
  std::int64_t ticks = 0;
  bool closing = false;  // closed for a call over max_step_cpu: no more calls into it
};

std::int64_t steadyNanoseconds() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// CPU time of the calling thread (seconds): what a call costs, whatever else the machine runs.
double threadCpuSeconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

std::string millisecondsText(double seconds) {
  char buffer[32];
  const int n = std::snprintf(buffer, sizeof buffer, "%.1f ms", 1e3 * seconds);
  return std::string(buffer, static_cast<std::size_t>(std::max(n, 0)));
}

// Where a worker thread's speech results go: the transport's loop, while the server lives.
struct Mailbox {
  std::mutex mutex;
  WsTransport* transport = nullptr;
};

// "a=1&session=42&b" -> "42"; empty when absent.
std::string queryValue(const std::string& resource, std::string_view key) {
  const std::size_t query = resource.find('?');
  if (query == std::string::npos) return {};
  const std::string params = "&" + resource.substr(query + 1) + "&";
  const std::string needle = "&" + std::string(key) + "=";
  const std::size_t at = params.find(needle);
  if (at == std::string::npos) return {};
  const std::size_t begin = at + needle.size();
  return params.substr(begin, params.find('&', begin) - begin);
}

std::optional<std::uint64_t> sessionNumber(const std::string& text) {
  if (text.empty() || text.size() > 19 || text.find_first_not_of("0123456789") != std::string::npos)
    return {};
  return std::stoull(text);
}

}  // namespace

struct Server::Impl {
  ServeConfig config;
  std::optional<StaticSite> site;  // plain HTTP GET (serveSite)
  SessionHooks* hooks = nullptr;
  std::unique_ptr<WsTransport> transport;
  std::shared_ptr<Mailbox> mailbox = std::make_shared<Mailbox>();
  std::map<WsTransport::Id, Client> clients;
  std::map<std::uint64_t, WsTransport::Id> by_session;
  std::uint64_t next_id = 1;          // without a store
  std::unique_ptr<StateStore> store;  // with state_dir or state_store
  std::atomic<std::uint64_t> dropped{0};
  std::atomic<std::size_t> session_count{0};
  std::int64_t snapshot_frames = 0;
  bool snapshot_warned = false;
  std::unique_ptr<ScriptWatcher> script;  // with config.script
  std::shared_ptr<const Script> running;  // the last script that also fits the emotion model
  std::int64_t ticks = 0;
  std::string script_error;  // the last reload error reported
  // For run()'s watchdog thread: the session a call on the loop is in and since when (steady
  // clock, ns; 0: no call), and when stop() was first asked for (0: not yet).
  std::atomic<std::uint64_t> busy_session{0};
  std::atomic<std::int64_t> busy_since{0};
  std::atomic<std::int64_t> stop_asked{0};
  std::atomic<std::uint64_t> slow_closed{0};
  std::atomic<std::uint64_t> ticks_skipped{0};

  // Runs one call into `client`'s session on the loop thread, timed on the thread's CPU clock.
  // A call over max_step_cpu closes the session (an error message, then 1011): each session
  // delays the others' frames by at most one such call. Returns false when it closed it.
  template <class Call>
  bool guarded(WsTransport::Id id, Client& client, Call&& call) {
    busy_session = client.session->id();
    busy_since = steadyNanoseconds();
    const double cpu_begin = threadCpuSeconds();
    call();
    const double cpu = threadCpuSeconds() - cpu_begin;
    busy_since = 0;
    if (cpu <= config.max_step_cpu) return true;
    client.closing = true;
    ++slow_closed;
    const std::string text =
        errorText("agent::Server", "session " + std::to_string(client.session->id()) + " call",
                  "at most " + millisecondsText(config.max_step_cpu) + " of CPU",
                  millisecondsText(cpu) + "; session closed");
    std::cerr << "mien serve: " << text << "\n";
    client.session->outbox().clear();
    transport->sendText(id, nlohmann::ordered_json{{"type", "error"}, {"error", text}}.dump());
    transport->close(id, 1011, "session too slow");
    return false;
  }

  // Four times a second: a changed script goes to every session; a bad edit is reported once
  // and the running script carries on.
  void pollScript() {
    if (!script || ++ticks % std::max(1, config.fps / 4) != 0) return;
    if (auto reloaded = script->poll()) {
      try {
        checkScriptForModel(*reloaded, hooks ? hooks->emotionModel() : nullptr);
      } catch (const InputError& error) {
        script_error = error.what();
        std::cerr << "mien serve: " << script_error << " (the previous script runs on)\n";
        return;
      }
      std::cerr << "mien serve: reloaded " << config.script << "\n";
      script_error.clear();
      running = reloaded;
      for (auto& [id, client] : clients) client.session->replaceScript(reloaded);
    } else if (!script->error().empty() && script->error() != script_error) {
      script_error = script->error();
      std::cerr << "mien serve: " << script_error << " (the previous script runs on)\n";
    }
  }

  int validate(const std::string& authorization, const std::string& resource) const {
    if (clients.size() >= config.max_sessions) return 503;
    if (!config.token.empty() && authorization != "Bearer " + config.token &&
        queryValue(resource, "token") != config.token) {
      return 401;
    }
    const std::string resume = queryValue(resource, "session");
    if (!resume.empty()) {
      const auto number = sessionNumber(resume);
      if (!number || !store) return 404;
      if (by_session.count(*number)) return 409;  // connected here
      try {
        if (!store->contains(*number)) return 404;
      } catch (const RuntimeError& error) {
        std::cerr << "mien serve: " << error.what() << "\n";
        return 503;
      }
    }
    return 0;
  }

  void save(Session& session) {
    if (!store) return;
    try {
      store->save(session.id(), session.snapshot());
      session.clearDirty();
    } catch (const std::exception& error) {
      if (!snapshot_warned) std::cerr << "mien serve: " << error.what() << "\n";
      snapshot_warned = true;
    }
  }

  // Sends what the session queued; frames are skipped for a slow client, which is closed when
  // even its audio and events back up. With `tick_due` (a tick's frame), a frame sent counts
  // its lateness against that time in the session's statistics.
  void flush(WsTransport::Id id, Client& client,
             std::optional<std::chrono::steady_clock::time_point> tick_due = std::nullopt) {
    std::vector<Outgoing>& outbox = client.session->outbox();
    for (Outgoing& message : outbox) {
      const std::size_t buffered = transport->buffered(id);
      if (message.frame) {
        if (buffered > config.max_buffered_bytes) {
          client.dropped = true;  // a slow reader: skip its frame, never wait for it
          client.session->frameNotSent();
          ++dropped;
          continue;
        }
      } else if (buffered > 4 * config.max_buffered_bytes) {
        outbox.clear();
        transport->close(id, 1008, "client too slow");
        return;
      }
      if (message.binary) {
        transport->sendBinary(id, reinterpret_cast<const std::uint8_t*>(message.data.data()),
                              message.data.size());
      } else {
        transport->sendText(id, message.data);
      }
      if (message.frame && tick_due) {
        client.session->frameSentLate(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - *tick_due).count());
      }
    }
    outbox.clear();
  }

  void deliver(SpeechResult result) {
    const auto found_session = by_session.find(result.session);
    if (found_session == by_session.end()) return;  // gone
    const WsTransport::Id id = found_session->second;
    Client& client = clients.at(id);
    if (client.closing) return;
    bool started = false;
    if (!guarded(id, client, [&] {
          started = client.session->startSpeech(std::move(result));
          // The first speech frame and audio leave now, not at the next tick: one frame early.
          if (started) step(id, client);
        }))
      return;
    if (started) ++client.ahead;
    flush(id, client);
  }

  void open(WsTransport::Id id, const std::string& resource) {
    Client client;
    const auto resume = sessionNumber(queryValue(resource, "session"));
    std::uint64_t number = 0;
    try {
      number = resume ? *resume : store ? store->newSession() : next_id++;
    } catch (const RuntimeError& error) {
      transport->sendText(id, nlohmann::ordered_json{{"type", "error"}, {"error", error.what()}}.dump());
      transport->close(id, 1011, "no session number");
      return;
    }
    client.session = std::make_unique<Session>(config, number, hooks, running);
    if (resume) {
      try {
        const std::optional<std::string> text = store->load(number);
        if (!text) {
          throw RuntimeError(errorText("agent::Server", "session " + std::to_string(number),
                                       "a snapshot in " + store->source(number), "none"));
        }
        client.session->restore(*text, store->source(number));
      } catch (const std::exception& error) {
        transport->sendText(id, nlohmann::ordered_json{{"type", "error"}, {"error", error.what()}}.dump());
        transport->close(id, 1011, "cannot resume session");
        return;
      }
    }
    std::weak_ptr<Mailbox> mailbox_ref = mailbox;
    Impl* impl = this;
    client.session->setSpeechDone([mailbox_ref, impl](SpeechResult result) {
      const auto box = mailbox_ref.lock();
      if (!box) return;
      const std::lock_guard lock(box->mutex);
      if (!box->transport) return;
      auto shared = std::make_shared<SpeechResult>(std::move(result));
      box->transport->post([impl, shared] { impl->deliver(std::move(*shared)); });
    });
    client.tokens = 2.0 * config.max_messages_per_second;
    client.refilled = std::chrono::steady_clock::now();
    std::string welcome = client.session->welcome();
    if (resume) welcome.insert(welcome.size() - 1, ",\"resumed\":true");
    transport->sendText(id, welcome);
    const auto header = client.session->encoder().header();
    transport->sendBinary(id, header.data(), header.size());
    by_session[number] = id;
    clients.emplace(id, std::move(client));
    session_count = clients.size();
  }

  void close(WsTransport::Id id) {
    const auto found = clients.find(id);
    if (found == clients.end()) return;
    save(*found->second.session);
    by_session.erase(found->second.session->id());
    clients.erase(found);
    session_count = clients.size();
  }

  void message(WsTransport::Id id, const std::string& payload, bool binary) {
    const auto found = clients.find(id);
    if (found == clients.end() || found->second.closing) return;
    Client& client = found->second;
    const auto now = std::chrono::steady_clock::now();
    const double rate = config.max_messages_per_second;
    client.tokens = std::min(
        2.0 * rate, client.tokens + rate * std::chrono::duration<double>(now - client.refilled).count());
    client.refilled = now;
    std::string reply;
    if (client.tokens < 1.0) {
      reply =
          nlohmann::ordered_json{{"type", "error"},
                                 {"error", errorText("agent::Server", "rate limit",
                                                     "at most " + numberText(rate) + " messages per second",
                                                     "more; message dropped")}}
              .dump();
    } else if (binary) {  // a live audio chunk: no reply when taken
      client.tokens -= 1.0;
      if (!guarded(id, client, [&] { reply = client.session->handleBinary(payload); })) return;
      if (reply.empty()) {
        flush(id, client);
        return;
      }
    } else {
      client.tokens -= 1.0;
      if (!guarded(id, client, [&] { reply = client.session->handle(payload); })) return;
    }
    transport->sendText(id, reply);
    flush(id, client);
    if (client.session->dirty()) save(*client.session);
  }

  void step(WsTransport::Id id, Client& client) {
    if (client.dropped && transport->buffered(id) <= config.max_buffered_bytes) {
      client.session->encoder().forceIntra();  // caught up: start again from an I frame
      client.dropped = false;
    }
    client.session->tick();
  }

  void tick(std::chrono::steady_clock::time_point due) {
    pollScript();
    for (auto& entry : clients) {  // not a structured binding: the lambda below captures them
      const WsTransport::Id id = entry.first;
      Client& client = entry.second;
      if (client.closing) continue;
      ++client.ticks;
      if (snapshot_frames > 0 &&
          (client.ticks + static_cast<std::int64_t>(client.session->id())) % snapshot_frames == 0)
        save(*client.session);
      if (client.ahead > 0) {
        --client.ahead;
        continue;
      }
      if (guarded(id, client, [&] { step(id, client); })) flush(id, client, due);
    }
  }

  // The loop fell behind and the transport skipped `skipped` ticks: each open session misses
  // those frames. Counted as dropped frames and logged, one line per such stall.
  void late(std::uint64_t skipped, std::chrono::nanoseconds behind) {
    std::uint64_t sessions = 0;
    for (auto& entry : clients) {
      if (entry.second.closing) continue;
      ++sessions;
      entry.second.session->ticksSkipped(skipped);
    }
    ticks_skipped += skipped;
    dropped += skipped * sessions;
    std::cerr << "mien serve: "
              << errorText("agent::Server::tick", "frame clock",
                           "a tick every " + millisecondsText(1.0 / config.fps),
                           millisecondsText(1e-9 * static_cast<double>(behind.count())) + " behind; " +
                               std::to_string(skipped) + " ticks skipped, " +
                               std::to_string(skipped * sessions) + " frames dropped (" +
                               std::to_string(dropped.load()) + " in total)")
              << std::endl;
  }

  // run()'s watchdog: the process exits (code 1) when stop() has waited stop_grace seconds
  // for the loop, or one call into a session has held the loop for stall_limit seconds.
  void watch(const std::int64_t now) const {
    const std::int64_t since = busy_since;
    const std::string busy = since == 0
                                 ? "no session call running"
                                 : "session " + std::to_string(busy_session.load()) + " in one call for " +
                                       millisecondsText(1e-9 * static_cast<double>(now - since));
    const std::int64_t asked = stop_asked;
    if (asked != 0 && now - asked > static_cast<std::int64_t>(1e9 * config.stop_grace)) {
      std::cerr << "mien serve: "
                << errorText("agent::Server::stop", "server loop",
                             "it to stop within " + millisecondsText(config.stop_grace), busy + "; exiting")
                << std::endl;
      std::_Exit(1);
    }
    if (config.stall_limit > 0.0 && since != 0 &&
        now - since > static_cast<std::int64_t>(1e9 * config.stall_limit)) {
      std::cerr << "mien serve: "
                << errorText("agent::Server::run", "server loop",
                             "no session call longer than " + millisecondsText(config.stall_limit),
                             busy + "; exiting")
                << std::endl;
      std::_Exit(1);
    }
  }
};

Server::Server(const ServeConfig& config, SessionHooks* hooks) : impl_(std::make_unique<Impl>()) {
  if (!isLoopback(config.host) && config.token.empty()) {
    throw InputError(errorText("agent::Server", "token",
                               "a token when binding " + config.host + " (not loopback)", "none"));
  }
  if (config.fps != 25 && config.fps != 30 && config.fps != 60) {
    throw InputError(errorText("agent::Server", "fps", "25, 30 or 60", std::to_string(config.fps)));
  }
  impl_->config = config;
  impl_->hooks = hooks;
  if (!config.script.empty()) {  // InputError for a bad script
    impl_->script = std::make_unique<ScriptWatcher>(config.script);
    checkScriptForModel(*impl_->script->current(), hooks ? hooks->emotionModel() : nullptr);
    impl_->running = impl_->script->current();
  }
  if (!config.state_dir.empty() && !config.state_store.empty()) {
    throw InputError(errorText("agent::Server", "state_store", "either state_dir or state_store", "both"));
  }
  if (!config.state_store.empty()) impl_->store = redisStore(config.state_store);
  if (!config.state_dir.empty()) impl_->store = directoryStore(config.state_dir);
  if (impl_->store) {
    impl_->snapshot_frames = std::max<std::int64_t>(1, std::llround(config.snapshot_period * config.fps));
  }
  Impl* impl = impl_.get();
  WsTransport::Handlers handlers;
  handlers.validate = [impl](const std::string& authorization, const std::string& resource) {
    return impl->validate(authorization, resource);
  };
  handlers.open = [impl](WsTransport::Id id, const std::string& resource) { impl->open(id, resource); };
  handlers.close = [impl](WsTransport::Id id) { impl->close(id); };
  handlers.message = [impl](WsTransport::Id id, const std::string& payload, bool binary) {
    impl->message(id, payload, binary);
  };
  handlers.tick = [impl](std::chrono::steady_clock::time_point due) { impl->tick(due); };
  handlers.late = [impl](std::uint64_t skipped, std::chrono::nanoseconds behind) {
    impl->late(skipped, behind);
  };
  handlers.http = [impl](const std::string& method, const std::string& resource, std::string& body,
                         std::string& content_type) {
    return impl->site ? impl->site->get(method, resource, body, content_type) : 404;
  };
  impl_->transport = std::make_unique<WsTransport>(std::move(handlers), config.max_message_bytes,
                                                   std::chrono::nanoseconds(1'000'000'000LL / config.fps));
  impl_->mailbox->transport = impl_->transport.get();
}

Server::~Server() {
  {
    const std::lock_guard lock(impl_->mailbox->mutex);
    impl_->mailbox->transport = nullptr;
  }
  for (auto& [id, client] : impl_->clients) impl_->save(*client.session);
}

std::uint16_t Server::listen() {
  std::string error;
  const std::string host = impl_->config.host == "localhost" ? "127.0.0.1" : impl_->config.host;
  const std::uint16_t port =
      impl_->transport->listen(host, static_cast<std::uint16_t>(impl_->config.port), error);
  if (port == 0) {
    throw RuntimeError(
        errorText("agent::Server::listen",
                  "cannot listen on " + impl_->config.host + ":" + std::to_string(impl_->config.port),
                  "a free address and port", error));
  }
  return port;
}

void Server::serveSite(StaticSite site) {
  impl_->site = std::move(site);
}

void Server::run() {
  struct Watchdog {
    std::mutex mutex;
    std::condition_variable wake;
    bool done = false;
  } watchdog;
  const Impl& impl = *impl_;
  std::thread watcher([&watchdog, &impl] {
    std::unique_lock lock(watchdog.mutex);
    while (!watchdog.wake.wait_for(lock, std::chrono::milliseconds(50), [&] { return watchdog.done; }))
      impl.watch(steadyNanoseconds());
  });
  impl_->transport->run();
  {
    const std::lock_guard lock(watchdog.mutex);
    watchdog.done = true;
  }
  watchdog.wake.notify_one();
  watcher.join();
}
void Server::stop() {
  std::int64_t none = 0;
  impl_->stop_asked.compare_exchange_strong(none, steadyNanoseconds());
  impl_->transport->stop();
}
std::size_t Server::sessionCount() const {
  return impl_->session_count;
}
std::uint64_t Server::framesDropped() const {
  return impl_->dropped;
}
std::uint64_t Server::ticksSkipped() const {
  return impl_->ticks_skipped;
}
std::uint64_t Server::sessionsClosedSlow() const {
  return impl_->slow_closed;
}

// --- signals ------------------------------------------------------------------------------------

namespace {
int signal_pipe[2] = {-1, -1};  // written by the handler, read by StopOnSignals' thread

extern "C" void writeSignalByte(int signal_number) {
  const int saved = errno;
  const char byte = static_cast<char>(signal_number);
  [[maybe_unused]] const ssize_t written = ::write(signal_pipe[1], &byte, 1);
  errno = saved;
}
}  // namespace

StopOnSignals::StopOnSignals(Server& server) {
  if (::pipe(signal_pipe) != 0) {
    throw RuntimeError(
        errorText("agent::StopOnSignals", "cannot create a pipe", "a free descriptor", std::strerror(errno)));
  }
  ::fcntl(signal_pipe[1], F_SETFL, O_NONBLOCK);  // a full pipe drops a byte, never blocks a handler
  reader_ = std::thread([&server] {
    char byte = 0;
    while (true) {
      const ssize_t got = ::read(signal_pipe[0], &byte, 1);
      if (got < 0 && errno == EINTR) continue;
      if (got != 1 || byte == 0) return;  // closed, or the destructor's 0
      server.stop();
    }
  });
  struct sigaction action {};
  action.sa_handler = writeSignalByte;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, &previous_[0]);
  sigaction(SIGTERM, &action, &previous_[1]);
}

StopOnSignals::~StopOnSignals() {
  sigaction(SIGINT, &previous_[0], nullptr);
  sigaction(SIGTERM, &previous_[1], nullptr);
  const char stop = 0;
  [[maybe_unused]] const ssize_t written = ::write(signal_pipe[1], &stop, 1);
  reader_.join();
  ::close(signal_pipe[0]);
  ::close(signal_pipe[1]);
  signal_pipe[0] = signal_pipe[1] = -1;
}

// --- stdin/stdout -------------------------------------------------------------------------------

namespace {
// Marks a reader's entry that is the error reply for a line over max_message_bytes (a NUL byte:
// never in a line that is JSON text, whose control characters are escaped).
constexpr std::string_view kTooLongPrefix{"\0too long:", 10};
}  // namespace

void serveJsonLines(const ServeConfig& config, std::istream& in, std::ostream& out, std::int64_t frames,
                    SessionHooks* hooks) {
  std::unique_ptr<ScriptWatcher> script;
  if (!config.script.empty()) {
    script = std::make_unique<ScriptWatcher>(config.script);
    checkScriptForModel(*script->current(), hooks ? hooks->emotionModel() : nullptr);
  }
  Session session(config, 1, hooks, script ? script->current() : nullptr);
  (void)session.handle(R"({"type":"set_format","format":"json","audio":"base64"})");  // text lines only here
  session.outbox().clear();
  const auto drain = [&] {
    for (const Outgoing& message : session.outbox()) out << message.data << "\n";
    session.outbox().clear();
  };
  // Shared with the reader thread, which may outlive this call while blocked on input.
  struct Inbox {
    std::mutex mutex;
    std::deque<std::string> lines;
    bool ended = false;
  };
  auto inbox = std::make_shared<Inbox>();
  // A line longer than max_message_bytes is not kept (a line without end would fill memory): its
  // first max_message_bytes are dropped with the rest, and it is answered with an error.
  const std::size_t limit = config.max_message_bytes;
  std::thread reader([inbox, &in, limit] {
    std::string line;
    std::size_t length = 0;
    const auto push = [&] {
      std::string entry =
          length > limit
              ? nlohmann::ordered_json{{"type", "error"},
                                       {"error",
                                        errorText("agent::Server", "message",
                                                  "at most " + std::to_string(limit) + " bytes",
                                                  std::to_string(length) + " bytes; message dropped")}}
                    .dump()
              : std::move(line);
      const std::lock_guard lock(inbox->mutex);
      inbox->lines.push_back(length > limit ? std::string(kTooLongPrefix) + entry : std::move(entry));
      line.clear();
      length = 0;
    };
    for (int c = in.get(); c != std::char_traits<char>::eof(); c = in.get()) {
      if (c == '\n') {
        push();
      } else if (++length <= limit) {
        line.push_back(static_cast<char>(c));
      } else {
        line.clear();
      }
    }
    if (length > 0) push();
    const std::lock_guard lock(inbox->mutex);
    inbox->ended = true;
  });
  out << session.welcome() << "\n";
  const auto period = std::chrono::nanoseconds(1'000'000'000LL / config.fps);
  auto next = std::chrono::steady_clock::now();
  bool done = false;
  for (std::int64_t frame = 0; frames <= 0 || frame < frames; ++frame) {
    std::deque<std::string> batch;
    {
      const std::lock_guard lock(inbox->mutex);
      batch.swap(inbox->lines);
      done = inbox->ended;
    }
    for (const std::string& line : batch) {
      if (line.empty()) continue;
      if (line.starts_with(kTooLongPrefix)) {
        out << std::string_view(line).substr(kTooLongPrefix.size()) << "\n";
        continue;
      }
      out << session.handle(line) << "\n";
      drain();
    }
    if (done) session.endLiveAudio();  // no more chunks can come
    if (done && frames <= 0 && !session.timeline().speaking() && !session.liveAudioOpen() &&
        !(session.script() && session.script()->busy()))
      break;  // input over, speech and script reactions finished
    if (script && frame % std::max(1, config.fps / 4) == 0) {
      if (auto reloaded = script->poll()) {
        try {
          checkScriptForModel(*reloaded, hooks ? hooks->emotionModel() : nullptr);
          session.replaceScript(reloaded);
        } catch (const InputError& error) {
          std::cerr << "mien serve: " << error.what() << " (the previous script runs on)\n";
        }
      }
    }
    session.tick();
    drain();
    out.flush();
    session.frameSentLate(std::chrono::duration<double>(std::chrono::steady_clock::now() - next).count());
    next += period;
    std::this_thread::sleep_until(next);
  }
  out.flush();
  {
    const std::lock_guard lock(inbox->mutex);
    done = inbox->ended;
  }
  if (done) {
    reader.join();
  } else {
    reader.detach();  // blocked on input: it owns its state and ends with the process
  }
}

}  // namespace mien::agent::serve
