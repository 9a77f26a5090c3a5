// The station's HTTP + WebSocket server (Boost.Beast; the only file that includes Beast, which
// compiles slowly). One I/O thread: plain requests go to WebApp::respond, an upgrade at /ws is
// checked by WebApp::authorize_websocket, then each message to WebApp::on_message; every
// push_interval the state and the new events go to every open WebSocket. Limits keep a bad or
// slow client from hurting the rest: header and body sizes, read timeouts, message size, and a
// cap on each client's unsent messages. With a certificate and key every connection is TLS
// (Beast's ssl_stream over OpenSSL): the session cookie and the drive commands never travel in
// clear text.
#pragma once

#include <chrono>
#include <memory>
#include <string>

#include "station/web_app.hpp"

namespace rb5::station {

struct WebServerConfig {
  std::string address = "127.0.0.1";  ///< localhost unless configured
  unsigned short port = 8080;         ///< 0: any free port (see port())
  std::size_t header_limit_bytes = 8192;
  std::size_t body_limit_bytes = 16384;
  std::chrono::milliseconds read_timeout{10000};  ///< a request must arrive within this
  std::chrono::milliseconds push_interval{250};   ///< state to every WebSocket
  std::size_t max_queued_messages = 256;          ///< a client that reads slower is dropped
  std::size_t max_connections = 64;
  /// Both set: HTTPS and WSS only, from this PEM certificate chain and PEM private key.
  std::string tls_cert_file;
  std::string tls_key_file;
};

class WebServer {
 public:
  /// Binds at once (throws std::runtime_error naming the address when it cannot).
  WebServer(WebApp& app, WebServerConfig config);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  unsigned short port() const;
  /// Serves on its own thread until stop().
  void start();
  void stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rb5::station
