// A deliberately small HTTP/1.1 and WebSocket client on POSIX sockets for the station's tests:
// it can send well-formed requests and also any bytes at all (garbage, oversized headers, slow
// requests, unmasked or binary frames), which a full client library would not let through.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

namespace rb5::station::testing {

class Connection {
 public:
  explicit Connection(unsigned short port) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (fd_ < 0 || ::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0)
      throw std::runtime_error("test client: cannot connect to port " + std::to_string(port));
  }
  ~Connection() {
    if (fd_ >= 0) ::close(fd_);
  }
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;

  bool send_bytes(const std::string& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const auto n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }
  /// Reads what arrives within `timeout`; empty on a timeout; sets closed() on EOF.
  std::string read_some(std::chrono::milliseconds timeout) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(timeout.count())) <= 0) return {};
    char buf[65536];
    const auto n = ::recv(fd_, buf, sizeof buf, 0);
    if (n <= 0) {
      closed_ = true;
      return {};
    }
    return std::string(buf, static_cast<std::size_t>(n));
  }
  bool closed() const { return closed_; }

  /// Reads until `buffer_` holds `n` bytes (false on timeout or EOF).
  bool fill(std::size_t n, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (buffer_.size() < n) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0 || closed_) return false;
      buffer_ += read_some(left);
    }
    return true;
  }
  std::string& buffer() { return buffer_; }

 private:
  int fd_ = -1;
  bool closed_ = false;
  std::string buffer_;
};

struct HttpResponse {
  int status = 0;  ///< 0: no answer
  std::string headers;
  std::string body;
  std::string header(const std::string& name) const {
    const auto pos = headers.find("\r\n" + name + ": ");
    if (pos == std::string::npos) return {};
    const auto start = pos + name.size() + 4;
    return headers.substr(start, headers.find("\r\n", start) - start);
  }
};

/// Reads one response (Content-Length bodies) from `c`.
inline HttpResponse read_response(
    Connection& c, std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
  HttpResponse r;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::size_t end = std::string::npos;
  while ((end = c.buffer().find("\r\n\r\n")) == std::string::npos) {
    if (std::chrono::steady_clock::now() > deadline || c.closed()) return r;
    c.buffer() += c.read_some(std::chrono::milliseconds(50));
  }
  r.headers = c.buffer().substr(0, end + 2);
  if (r.headers.size() > 12) r.status = std::stoi(r.headers.substr(9, 3));
  std::size_t length = 0;
  if (auto cl = r.header("Content-Length"); !cl.empty()) length = std::stoul(cl);
  c.buffer().erase(0, end + 4);
  c.fill(length, timeout);
  r.body = c.buffer().substr(0, length);
  c.buffer().erase(0, std::min(length, c.buffer().size()));
  return r;
}

inline HttpResponse request(unsigned short port, const std::string& method,
                            const std::string& target, const std::string& body = {},
                            const std::string& extra_headers = {}) {
  Connection c(port);
  std::string req = method + " " + target + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                    "\r\n" + extra_headers;
  if (!body.empty() || method == "POST")
    req +=
        "Content-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) + "\r\n";
  req += "Connection: close\r\n\r\n" + body;
  c.send_bytes(req);
  return read_response(c);
}

/// The session cookie's value from a login response, "" when none was set.
inline std::string session_cookie(const HttpResponse& r) {
  const std::string set = r.header("Set-Cookie");
  const auto eq = set.find('=');
  const auto semi = set.find(';');
  if (eq == std::string::npos) return {};
  return set.substr(eq + 1, semi - eq - 1);
}

/// A WebSocket client: handshake, masked frames out, (possibly fragmented) frames in.
class WsClient {
 public:
  WsClient(unsigned short port, const std::string& cookie, const std::string& origin = "")
      : c_(port) {
    const std::string host = "127.0.0.1:" + std::to_string(port);
    std::string req = "GET /ws HTTP/1.1\r\nHost: " + host +
                      "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                      "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
                      "Origin: " +
                      (origin.empty() ? "http://" + host : origin) + "\r\n";
    if (!cookie.empty()) req += "Cookie: rb5_session=" + cookie + "\r\n";
    c_.send_bytes(req + "\r\n");
    handshake_ = read_response(c_);
  }
  int status() const { return handshake_.status; }
  const HttpResponse& handshake() const { return handshake_; }

  /// A frame: opcode 1 text, 2 binary, 8 close; `masked` false breaks the protocol on purpose.
  bool send_frame(const std::string& payload, int opcode = 1, bool masked = true) {
    std::string f;
    f += static_cast<char>(0x80 | opcode);
    const std::uint8_t mask_bit = masked ? 0x80 : 0;
    if (payload.size() < 126) {
      f += static_cast<char>(mask_bit | payload.size());
    } else if (payload.size() < 65536) {
      f += static_cast<char>(mask_bit | 126);
      f += static_cast<char>(payload.size() >> 8);
      f += static_cast<char>(payload.size() & 0xFF);
    } else {
      f += static_cast<char>(mask_bit | 127);
      for (int i = 7; i >= 0; --i) f += static_cast<char>((payload.size() >> (8 * i)) & 0xFF);
    }
    std::string body = payload;
    if (masked) {
      const char key[4] = {0x12, 0x34, 0x56, 0x78};
      f.append(key, 4);
      for (std::size_t i = 0; i < body.size(); ++i) body[i] ^= key[i % 4];
    }
    return c_.send_bytes(f + body);
  }
  bool send_text(const std::string& text) { return send_frame(text); }

  /// The next whole message (text or binary), nullopt on timeout or close.
  std::optional<std::string> next(
      std::chrono::milliseconds timeout = std::chrono::milliseconds(3000)) {
    std::string message;
    while (true) {
      if (!c_.fill(2, timeout)) return std::nullopt;
      auto& b = c_.buffer();
      const bool fin = (static_cast<std::uint8_t>(b[0]) & 0x80) != 0;
      const int opcode = b[0] & 0x0F;
      std::size_t len = static_cast<std::uint8_t>(b[1]) & 0x7F;
      std::size_t header = 2;
      if (len == 126) {
        if (!c_.fill(4, timeout)) return std::nullopt;
        len = (std::size_t(std::uint8_t(b[2])) << 8) | std::uint8_t(b[3]);
        header = 4;
      } else if (len == 127) {
        if (!c_.fill(10, timeout)) return std::nullopt;
        len = 0;
        for (int i = 0; i < 8; ++i) len = (len << 8) | std::uint8_t(b[2 + i]);
        header = 10;
      }
      if (!c_.fill(header + len, timeout)) return std::nullopt;
      std::string payload = b.substr(header, len);
      b.erase(0, header + len);
      if (opcode == 8) {
        closed_ = true;
        return std::nullopt;
      }
      if (opcode == 9 || opcode == 10) continue;  // ping / pong
      message += payload;
      if (fin) return message;
    }
  }
  /// Skips messages until one contains `needle` (nullopt after timeout).
  std::optional<std::string> next_with(
      const std::string& needle,
      std::chrono::milliseconds timeout = std::chrono::milliseconds(5000)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      auto m = next(std::chrono::duration_cast<std::chrono::milliseconds>(
          deadline - std::chrono::steady_clock::now()));
      if (!m) return std::nullopt;
      if (m->find(needle) != std::string::npos) return m;
    }
    return std::nullopt;
  }
  bool closed() const { return closed_ || c_.closed(); }

 private:
  Connection c_;
  HttpResponse handshake_;
  bool closed_ = false;
};

}  // namespace rb5::station::testing
