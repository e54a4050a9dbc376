// Compiled as C++17 (see ws_transport.h).
#include "agent/serve/ws_transport.h"

#define ASIO_STANDALONE
#define _WEBSOCKETPP_CPP11_STL_
#include <websocketpp/config/asio_no_tls.hpp>
#include <websocketpp/server.hpp>

#include <map>

namespace mien::agent::serve {

namespace {
using WsServer = websocketpp::server<websocketpp::config::asio>;
using Handle = websocketpp::connection_hdl;
}  // namespace

struct WsTransport::Impl {
  Handlers handlers;
  std::chrono::nanoseconds period;
  WsServer server;
  std::unique_ptr<asio::steady_timer> timer;
  std::chrono::steady_clock::time_point next_tick;
  std::map<Handle, Id, std::owner_less<Handle>> ids;
  std::map<Id, Handle> handles;
  Id next_id = 1;

  WsServer::connection_ptr connection(Id id) const {
    const auto found = handles.find(id);
    if (found == handles.end()) return nullptr;
    std::error_code ec;
    auto con = const_cast<WsServer&>(server).get_con_from_hdl(found->second, ec);
    return ec ? nullptr : con;
  }

  void forget(Handle handle) {
    const auto found = ids.find(handle);
    if (found == ids.end()) return;
    const Id id = found->second;
    ids.erase(found);
    handles.erase(id);
    if (handlers.close) handlers.close(id);
  }

  void schedule() {
    next_tick += period;
    const auto now = std::chrono::steady_clock::now();
    if (next_tick < now - 10 * period) {  // far behind: skip the ticks due, no burst to catch up
      const std::chrono::nanoseconds behind = now - next_tick;
      next_tick = now;
      if (handlers.late) handlers.late(static_cast<std::uint64_t>(behind / period), behind);
    }
    timer->expires_at(next_tick);
    timer->async_wait([this, due = next_tick](const std::error_code& ec) {
      if (ec) return;
      if (handlers.tick) handlers.tick(due);
      schedule();
    });
  }
};

WsTransport::WsTransport(Handlers handlers, std::size_t max_message_bytes, std::chrono::nanoseconds period)
    : impl_(new Impl) {
  impl_->handlers = std::move(handlers);
  impl_->period = period;
  WsServer& server = impl_->server;
  server.clear_access_channels(websocketpp::log::alevel::all);
  server.clear_error_channels(websocketpp::log::elevel::all);
  server.init_asio();
  server.set_reuse_addr(true);
  server.set_max_message_size(max_message_bytes);

  Impl* impl = impl_.get();
  server.set_validate_handler([impl](Handle handle) {
    auto con = impl->server.get_con_from_hdl(handle);
    if (!impl->handlers.validate) return true;
    const int status = impl->handlers.validate(con->get_request_header("Authorization"), con->get_resource());
    if (status == 0) return true;
    con->set_status(static_cast<websocketpp::http::status_code::value>(status));
    return false;
  });
  server.set_open_handler([impl](Handle handle) {
    // Frames, audio and events are small writes in a row: without TCP_NODELAY, Nagle's algorithm
    // holds each one back until the previous is acknowledged (up to the peer's 40 ms delayed ACK).
    // (The socket-init handler is too early: the socket is not open before accept.)
    std::error_code ec;
    impl->server.get_con_from_hdl(handle)->get_raw_socket().set_option(asio::ip::tcp::no_delay(true), ec);
    const Id id = impl->next_id++;
    impl->ids[handle] = id;
    impl->handles[id] = handle;
    if (impl->handlers.open) impl->handlers.open(id, impl->server.get_con_from_hdl(handle)->get_resource());
  });
  server.set_http_handler([impl](Handle handle) {
    auto con = impl->server.get_con_from_hdl(handle);
    std::string body, content_type = "text/plain; charset=utf-8";
    int status = 404;
    if (impl->handlers.http) {
      status = impl->handlers.http(con->get_request().get_method(), con->get_resource(), body, content_type);
    }
    if (status != 200 && body.empty()) body = std::to_string(status) + "\n";
    con->set_status(static_cast<websocketpp::http::status_code::value>(status));
    con->replace_header("Content-Type", content_type);
    con->replace_header("Connection", "close");  // websocketpp ends the connection after one response
    con->set_body(body);
  });
  server.set_close_handler([impl](Handle handle) { impl->forget(handle); });
  server.set_fail_handler([impl](Handle handle) { impl->forget(handle); });
  server.set_message_handler([impl](Handle handle, WsServer::message_ptr message) {
    const auto found = impl->ids.find(handle);
    if (found == impl->ids.end() || !impl->handlers.message) return;
    impl->handlers.message(found->second, message->get_payload(),
                           message->get_opcode() == websocketpp::frame::opcode::binary);
  });
}

WsTransport::~WsTransport() = default;

std::uint16_t WsTransport::listen(const std::string& address, std::uint16_t port, std::string& error) {
  std::error_code ec;
  const asio::ip::address ip = asio::ip::make_address(address, ec);
  if (ec) {
    error = "not an IP address";
    return 0;
  }
  impl_->server.listen(asio::ip::tcp::endpoint(ip, port), ec);
  if (!ec) impl_->server.start_accept(ec);
  if (ec) {
    error = ec.message();
    return 0;
  }
  const auto endpoint = impl_->server.get_local_endpoint(ec);
  if (ec) {
    error = ec.message();
    return 0;
  }
  impl_->timer.reset(new asio::steady_timer(impl_->server.get_io_service()));
  impl_->next_tick = std::chrono::steady_clock::now();
  impl_->schedule();
  return endpoint.port();
}

void WsTransport::run() {
  impl_->server.run();
}

void WsTransport::stop() {
  Impl* impl = impl_.get();
  asio::post(impl->server.get_io_service(), [impl] {
    std::error_code ec;
    impl->server.stop_listening(ec);
    if (impl->timer) impl->timer->cancel();
    for (const auto& entry : impl->handles) {
      impl->server.close(entry.second, websocketpp::close::status::going_away, "server stopping", ec);
    }
    impl->server.stop();
  });
}

bool WsTransport::sendText(Id id, const std::string& text) {
  auto con = impl_->connection(id);
  if (!con || con->get_state() != websocketpp::session::state::open) return false;
  return !con->send(text, websocketpp::frame::opcode::text);
}

bool WsTransport::sendBinary(Id id, const std::uint8_t* data, std::size_t size) {
  auto con = impl_->connection(id);
  if (!con || con->get_state() != websocketpp::session::state::open) return false;
  return !con->send(data, size, websocketpp::frame::opcode::binary);
}

std::size_t WsTransport::buffered(Id id) const {
  auto con = impl_->connection(id);
  return con ? con->get_buffered_amount() : 0;
}

void WsTransport::close(Id id, std::uint16_t code, const std::string& reason) {
  const auto found = impl_->handles.find(id);
  if (found == impl_->handles.end()) return;
  std::error_code ec;
  impl_->server.close(found->second, code, reason, ec);
}

void WsTransport::post(std::function<void()> job) {
  asio::post(impl_->server.get_io_service(), std::move(job));
}

}  // namespace mien::agent::serve
