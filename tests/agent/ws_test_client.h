// A real WebSocket client (websocketpp) for the tests and benchmarks that talk to a running
// `mien serve`. The owner sets its handlers on `client`, then connect()s; stop() (also run by the
// destructor) closes the connection and joins the client's thread. An owner whose handlers touch
// its own members calls stop() in its destructor, before those members go.
// C++17 like its users (websocketpp 0.8.2 is not C++20).
#pragma once

#include <websocketpp/client.hpp>
#include <websocketpp/config/asio_no_tls_client.hpp>

#include <string>
#include <system_error>
#include <thread>

namespace mien::test {

struct WsTestClient {
  using Client = websocketpp::client<websocketpp::config::asio_client>;
  Client client;
  websocketpp::connection_hdl handle;
  std::thread thread;

  WsTestClient() {
    client.clear_access_channels(websocketpp::log::alevel::all);
    client.clear_error_channels(websocketpp::log::elevel::all);
    client.init_asio();
  }
  ~WsTestClient() { stop(); }
  WsTestClient(const WsTestClient&) = delete;
  WsTestClient& operator=(const WsTestClient&) = delete;

  // ws://127.0.0.1:PORT/QUERY, with an Authorization header when `authorization` is not empty.
  void connect(int port, const std::string& query = "", const std::string& authorization = "") {
    std::error_code ec;
    auto connection = client.get_connection("ws://127.0.0.1:" + std::to_string(port) + "/" + query, ec);
    if (!authorization.empty()) connection->append_header("Authorization", authorization);
    handle = connection->get_handle();
    client.connect(connection);
    thread = std::thread([this] { client.run(); });
  }
  void stop() {
    if (!thread.joinable()) return;
    std::error_code ec;
    client.close(handle, websocketpp::close::status::normal, "", ec);
    client.stop();
    thread.join();
  }
  void send(const std::string& text) {
    std::error_code ec;
    client.send(handle, text, websocketpp::frame::opcode::text, ec);
  }
};

}  // namespace mien::test
