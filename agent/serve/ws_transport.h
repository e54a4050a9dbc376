// A small WebSocket server transport over websocketpp + standalone asio, one thread.
// websocketpp 0.8.2 (Debian 12) does not compile as C++20, so this header stays C++17 and plain:
// ws_transport.cpp is the only file that includes websocketpp, and is compiled as C++17.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace mien::agent::serve {

class WsTransport {
 public:
  using Id = std::uint64_t;  // one per connection, never reused
  struct Handlers {
    // Accept a new connection? `authorization` is the Authorization header, `resource` the
    // request path with its query. Return 0 to accept, else an HTTP status (401, 503 ...).
    std::function<int(const std::string& authorization, const std::string& resource)> validate;
    std::function<void(Id, const std::string& resource)> open;
    std::function<void(Id, const std::string& payload, bool binary)> message;
    std::function<void(Id)> close;
    // Every `period`; `scheduled` is when this tick was due (it runs at or after it).
    std::function<void(std::chrono::steady_clock::time_point scheduled)> tick;
    // The loop fell more than 10 periods behind: `ticks` ticks are skipped (not run late in a
    // burst) and the next tick runs now; `behind` is how late the first skipped one was.
    std::function<void(std::uint64_t ticks, std::chrono::nanoseconds behind)> late;
    // A plain HTTP request on the same port (not a WebSocket upgrade): `resource` is the path with
    // its query; fill `body` and `content_type` and return the status (200, 404 ...). Unset: 404.
    std::function<int(const std::string& method, const std::string& resource, std::string& body,
                      std::string& content_type)>
        http;
  };

  WsTransport(Handlers handlers, std::size_t max_message_bytes, std::chrono::nanoseconds period);
  ~WsTransport();
  WsTransport(const WsTransport&) = delete;
  WsTransport& operator=(const WsTransport&) = delete;

  // Binds; returns the port. On failure returns 0 and sets `error`.
  std::uint16_t listen(const std::string& address, std::uint16_t port, std::string& error);
  void run();
  void stop();  // thread-safe

  bool sendText(Id id, const std::string& text);
  bool sendBinary(Id id, const std::uint8_t* data, std::size_t size);
  std::size_t buffered(Id id) const;  // bytes queued but not yet written
  // Closes one connection with a WebSocket close code (1008 policy, 1011 server error ...).
  void close(Id id, std::uint16_t code, const std::string& reason);
  // Thread-safe: runs `job` on the transport's thread, soon.
  void post(std::function<void()> job);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mien::agent::serve
