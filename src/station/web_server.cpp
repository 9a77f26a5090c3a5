#include "station/web_server.hpp"

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/ssl.hpp>
#include <boost/beast/websocket.hpp>
#include <boost/beast/websocket/ssl.hpp>
#include <deque>
#include <list>
#include <stdexcept>
#include <thread>

namespace rb5::station {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;
using Request = http::request<http::string_body>;
using PlainStream = beast::tcp_stream;
using TlsStream = beast::ssl_stream<beast::tcp_stream>;

struct Shared {
  WebApp& app;
  WebServerConfig config;
  std::size_t connections = 0;
};

HttpRequestView view_of(const Request& req, const tcp::socket& socket) {
  HttpRequestView v;
  v.method = std::string(req.method_string());
  v.target = std::string(req.target());
  v.host = std::string(req[http::field::host]);
  v.origin = std::string(req[http::field::origin]);
  v.cookie = std::string(req[http::field::cookie]);
  v.body = req.body();
  beast::error_code ec;
  const auto remote = socket.remote_endpoint(ec);
  v.client = ec ? "?" : remote.address().to_string();
  return v;
}

http::response<http::string_body> to_response(const HttpReply& r, unsigned version,
                                              bool keep_alive) {
  http::response<http::string_body> res{static_cast<http::status>(r.status), version};
  res.set(http::field::server, "rb5-station");
  res.set(http::field::content_type, r.content_type);
  // The page loads only its own files and talks only to this station.
  res.set("Content-Security-Policy",
          "default-src 'self'; connect-src 'self'; img-src 'self' data:; frame-ancestors 'none'");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("Referrer-Policy", "no-referrer");
  for (const auto& [name, value] : r.headers) res.set(name, value);
  res.body() = r.body;
  res.keep_alive(keep_alive);
  res.prepare_payload();
  return res;
}

/// What the push timer sees of a WebSocket client, plain or TLS.
class WsClient {
 public:
  virtual ~WsClient() = default;
  virtual bool open() const = 0;
  virtual void push(std::string text) = 0;
};

/// One WebSocket client: reads messages, answers, and takes pushes; at most one write at a time.
template <class Stream>
class WsSession : public WsClient, public std::enable_shared_from_this<WsSession<Stream>> {
 public:
  WsSession(Stream&& stream, Shared& shared, Identity who)
      : ws_(std::move(stream)), shared_(shared), who_(std::move(who)) {}
  ~WsSession() override { --shared_.connections; }
  using std::enable_shared_from_this<WsSession<Stream>>::shared_from_this;

  void run(Request req) {
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    ws_.read_message_max(kMaxClientMessageBytes);
    ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
      if (ec) return;
      self->open_ = true;
      self->push(self->shared_.app.hello(self->who_));
      self->push(self->shared_.app.state_message());
      std::uint64_t whole_map = 0;  // the map so far; the push timer sends what comes next
      for (auto& m : self->shared_.app.map_messages(&whole_map)) self->push(std::move(m));
      self->read();
    });
  }
  bool open() const override { return open_; }
  void push(std::string text) override {
    if (!open_) return;
    if (queue_.size() >= shared_.config.max_queued_messages) {
      // It does not read what it is sent: drop it rather than hold its backlog.
      open_ = false;
      beast::get_lowest_layer(ws_).close();
      return;
    }
    queue_.push_back(std::move(text));
    if (queue_.size() == 1) write();
  }

 private:
  void read() {
    ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) {
        self->open_ = false;  // closed, too big (message_too_big), or a protocol error
        return;
      }
      if (!self->ws_.got_text()) {
        self->push(R"({"type":"error","error":"bad message: text (JSON) messages only"})");
      } else {
        std::string reply;
        try {
          reply = self->shared_.app.on_message(self->who_,
                                               beast::buffers_to_string(self->buffer_.data()));
        } catch (const std::exception& e) {  // a bug must cost this message, not the station
          reply = nlohmann::json{{"type", "error"}, {"error", std::string("internal: ") + e.what()}}
                      .dump();
        }
        self->push(std::move(reply));
      }
      self->buffer_.consume(self->buffer_.size());
      self->read();
    });
  }
  void write() {
    ws_.text(true);
    ws_.async_write(asio::buffer(queue_.front()),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      if (ec) {
                        self->open_ = false;
                        return;
                      }
                      self->queue_.pop_front();
                      if (!self->queue_.empty()) self->write();
                    });
  }

  websocket::stream<Stream> ws_;
  Shared& shared_;
  Identity who_;
  beast::flat_buffer buffer_;
  std::deque<std::string> queue_;
  bool open_ = false;
};

/// The push list: WebSocket clients still open (weak: a closed one goes away by itself).
using WsList = std::list<std::weak_ptr<WsClient>>;

/// One HTTP connection, plain or TLS: (the TLS handshake, then) reads requests (keep-alive)
/// until it closes or upgrades.
template <class Stream>
class HttpSession : public std::enable_shared_from_this<HttpSession<Stream>> {
 public:
  HttpSession(Stream stream, Shared& shared, WsList& ws)
      : stream_(std::move(stream)), shared_(shared), ws_(ws) {
    ++shared_.connections;
  }
  ~HttpSession() {
    if (!upgraded_) --shared_.connections;
  }
  using std::enable_shared_from_this<HttpSession<Stream>>::shared_from_this;
  void run() {
    if constexpr (std::is_same_v<Stream, TlsStream>) {
      // A client that does not complete the handshake in time (or speaks plain HTTP to the TLS
      // port) is cut off; nothing is answered in clear text.
      beast::get_lowest_layer(stream_).expires_after(shared_.config.read_timeout);
      stream_.async_handshake(ssl::stream_base::server,
                              [self = shared_from_this()](beast::error_code ec) {
                                if (!ec) self->read();
                              });
    } else {
      read();
    }
  }

 private:
  void read() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(shared_.config.header_limit_bytes));
    parser_->body_limit(shared_.config.body_limit_bytes);
    // Slow clients are cut off.
    beast::get_lowest_layer(stream_).expires_after(shared_.config.read_timeout);
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](beast::error_code ec, std::size_t) { self->on_read(ec); });
  }
  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == asio::error::eof ||
        ec == asio::error::connection_reset)
      return close();
    if (ec) {
      // The request could not be parsed: say why, then close.
      int status = 400;
      if (ec == http::error::header_limit) status = 431;
      if (ec == http::error::body_limit) status = 413;
      HttpReply reply{status,
                      "application/json",
                      nlohmann::json{{"error", "bad request: " + ec.message()}}.dump(),
                      {}};
      return send(to_response(reply, 11, false));
    }
    Request req = parser_->release();
    const HttpRequestView view = view_of(req, beast::get_lowest_layer(stream_).socket());
    if (websocket::is_upgrade(req)) {
      auto decision = shared_.app.authorize_websocket(view);
      if (auto* who = std::get_if<Identity>(&decision)) {
        beast::get_lowest_layer(stream_).expires_never();
        upgraded_ = true;
        auto ws = std::make_shared<WsSession<Stream>>(std::move(stream_), shared_, *who);
        ws_.push_back(ws);
        ws->run(std::move(req));
        return;
      }
      return send(to_response(std::get<HttpReply>(decision), req.version(), false));
    }
    HttpReply reply;
    try {
      reply = shared_.app.respond(view);
    } catch (const std::exception& e) {
      reply = {500,
               "application/json",
               nlohmann::json{{"error", std::string("internal: ") + e.what()}}.dump(),
               {}};
    }
    if (req.method() == http::verb::head) reply.body.clear();
    send(to_response(reply, req.version(), req.keep_alive()));
  }
  void send(http::response<http::string_body> res) {
    auto message = std::make_shared<http::response<http::string_body>>(std::move(res));
    http::async_write(stream_, *message,
                      [self = shared_from_this(), message](beast::error_code ec, std::size_t) {
                        if (ec || !message->keep_alive()) return self->close();
                        self->read();
                      });
  }
  void close() {
    if constexpr (std::is_same_v<Stream, TlsStream>) {
      beast::get_lowest_layer(stream_).expires_after(shared_.config.read_timeout);
      stream_.async_shutdown([self = shared_from_this()](beast::error_code) {
        beast::error_code ignored;
        beast::get_lowest_layer(self->stream_)
            .socket()
            .shutdown(tcp::socket::shutdown_send, ignored);
      });
    } else {
      beast::error_code ec;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    }
  }

  Stream stream_;
  Shared& shared_;
  WsList& ws_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  bool upgraded_ = false;
};

/// The server's TLS context from the configured certificate chain and key (PEM files); throws
/// naming the file OpenSSL could not use.
std::unique_ptr<ssl::context> make_tls_context(const WebServerConfig& c) {
  auto ctx = std::make_unique<ssl::context>(ssl::context::tls_server);
  // TLS 1.2 and 1.3 only: every browser of the last years has them; older ones are broken.
  ctx->set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                   ssl::context::no_sslv3 | ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1 |
                   ssl::context::single_dh_use);
  beast::error_code ec;
  ctx->use_certificate_chain_file(c.tls_cert_file, ec);
  if (ec)
    throw std::runtime_error("station: TLS certificate '" + c.tls_cert_file +
                             "' cannot be used: " + ec.message());
  ctx->use_private_key_file(c.tls_key_file, ssl::context::pem, ec);
  // OpenSSL checks the key against the certificate here ("key values mismatch") or below.
  if (ec || SSL_CTX_check_private_key(ctx->native_handle()) != 1)
    throw std::runtime_error("station: TLS key '" + c.tls_key_file +
                             "' cannot be used with the certificate '" + c.tls_cert_file +
                             "': " + (ec ? ec.message() : "it does not belong to it"));
  return ctx;
}

}  // namespace

struct WebServer::Impl {
  Impl(WebApp& app, WebServerConfig config)
      : shared{app, std::move(config)}, acceptor(io), timer(io) {}
  Shared shared;  // before io: sessions still queued in io refer to it while io is destroyed
  std::unique_ptr<ssl::context> tls;  ///< set: every connection is TLS
  asio::io_context io;
  tcp::acceptor acceptor;
  asio::steady_timer timer;
  WsList ws;
  std::size_t next_event = 0;
  std::uint64_t next_map = 0;
  std::thread thread;

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (!acceptor.is_open()) return;
      if (!ec) {
        if (shared.connections >= shared.config.max_connections) {
          beast::error_code ignored;
          socket.close(ignored);  // full: refuse rather than slow everyone
        } else if (tls) {
          std::make_shared<HttpSession<TlsStream>>(TlsStream(std::move(socket), *tls), shared, ws)
              ->run();
        } else {
          std::make_shared<HttpSession<PlainStream>>(PlainStream(std::move(socket)), shared, ws)
              ->run();
        }
      }
      accept();
    });
  }
  void push() {
    timer.expires_after(shared.config.push_interval);
    timer.async_wait([this](beast::error_code ec) {
      if (ec) return;
      const std::string state = shared.app.state_message();
      const auto events = shared.app.event_messages(&next_event);
      const auto maps = shared.app.map_messages(&next_map);
      for (auto it = ws.begin(); it != ws.end();) {
        auto session = it->lock();
        if (!session) {
          it = ws.erase(it);
          continue;
        }
        if (session->open()) {
          for (const auto& e : events) session->push(e);
          for (const auto& m : maps) session->push(m);
          session->push(state);
        }
        ++it;
      }
      push();
    });
  }
};

WebServer::WebServer(WebApp& app, WebServerConfig config)
    : impl_(std::make_unique<Impl>(app, std::move(config))) {
  const auto& c = impl_->shared.config;
  if (c.tls_cert_file.empty() != c.tls_key_file.empty())
    throw std::runtime_error("station: TLS needs both a certificate and a key file");
  if (!c.tls_cert_file.empty()) impl_->tls = make_tls_context(c);
  beast::error_code ec;
  const auto address = asio::ip::make_address(c.address, ec);
  if (ec)
    throw std::runtime_error("station: listen address '" + c.address + "' is not an IP address");
  const tcp::endpoint endpoint{address, c.port};
  impl_->acceptor.open(endpoint.protocol(), ec);
  if (!ec) impl_->acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) impl_->acceptor.bind(endpoint, ec);
  if (!ec) impl_->acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec)
    throw std::runtime_error("station: cannot listen on " + c.address + ":" +
                             std::to_string(c.port) + ": " + ec.message());
  // The first push takes every event logged so far.
}

WebServer::~WebServer() {
  stop();
}

unsigned short WebServer::port() const {
  return impl_->acceptor.local_endpoint().port();
}

void WebServer::start() {
  impl_->accept();
  impl_->push();
  impl_->thread = std::thread([this] { impl_->io.run(); });
}

void WebServer::stop() {
  if (!impl_->thread.joinable()) return;
  asio::post(impl_->io, [this] {
    beast::error_code ec;
    impl_->acceptor.close(ec);
    impl_->timer.cancel();
    impl_->io.stop();
  });
  impl_->thread.join();
}

}  // namespace rb5::station
