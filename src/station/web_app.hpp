// The web side of the station without the sockets: what each HTTP request gets (the page's files,
// login / logout, who am I, the log as JSON lines), whether a WebSocket upgrade is allowed
// (session cookie, Origin), and what each WebSocket message does. web_server.cpp (Boost.Beast)
// moves the bytes; everything here is plain data, so the tests and the fuzzer call it directly.
// Runs on the server's one I/O thread; the Station is shared with the radio thread (its mutex).
#pragma once

#include <filesystem>
#include <functional>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "station/station.hpp"
#include "station/user_sessions.hpp"

namespace rb5::station {

struct HttpRequestView {
  std::string method;  ///< "GET", "POST", ...
  std::string target;  ///< path and query, as sent
  std::string host;    ///< Host header
  std::string origin;  ///< Origin header ("" when absent)
  std::string cookie;  ///< Cookie header
  std::string body;
  std::string client;  ///< the peer's address (for the login limit)
};

struct HttpReply {
  int status = 200;
  std::string content_type = "text/plain; charset=utf-8";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
};

struct WebConfig {
  std::filesystem::path web_root;            ///< the page's files (web/station)
  std::filesystem::path vendor_dir;          ///< node_modules with nipplejs (build tree)
  bool allow_viewers = false;                ///< anyone with the address may watch (never drive)
  std::vector<std::string> allowed_origins;  ///< besides http(s)://<Host>
  bool secure_cookie = false;                ///< behind TLS: the cookie gets Secure
  SessionConfig sessions;
  LoginLimitConfig login_limit;
};

inline constexpr const char* kSessionCookie = "rb5_session";

class WebApp {
 public:
  using Clock = std::function<double()>;
  WebApp(Station& station, std::mutex& station_mutex, std::vector<UserAccount> users,
         WebConfig config, Clock now_s);

  /// A plain HTTP request (not an upgrade).
  HttpReply respond(const HttpRequestView& request);
  /// A WebSocket upgrade to /ws: the identity it runs as, or the refusal to send instead.
  std::variant<Identity, HttpReply> authorize_websocket(const HttpRequestView& request);
  /// One WebSocket text message from `who`: the reply (JSON text).
  std::string on_message(const Identity& who, const std::string& text);
  /// Sent once when a WebSocket opens: who you are, the robots, the link budget.
  std::string hello(const Identity& who);
  /// The periodic push: the state, then the events from `*next_event` on (advanced).
  std::string state_message();
  std::vector<std::string> event_messages(std::size_t* next_event);
  /// The robots' map tiles stored since update `*next_map` (advanced; 0: the whole map).
  std::vector<std::string> map_messages(std::uint64_t* next_map);
  /// The identity of a request's session cookie (or the anonymous viewer when allowed).
  std::optional<Identity> identify(const HttpRequestView& request);

 private:
  HttpReply login(const HttpRequestView& request);
  HttpReply logout(const HttpRequestView& request);
  HttpReply static_file(const std::string& path);
  HttpReply log_download(const HttpRequestView& request);
  bool origin_allowed(const HttpRequestView& request) const;
  void note(const std::string& event, nlohmann::json fields);

  Station& station_;
  std::mutex& mutex_;
  UserSessions sessions_;
  LoginLimiter limiter_;
  WebConfig config_;
  Clock now_s_;
};

/// The value of cookie `name` in a Cookie header, "" when absent.
std::string cookie_value(const std::string& header, const std::string& name);
/// The file under `root` a URL path names, or nullopt for a path that leaves it (.., %2e%2e,
/// backslashes, NUL) or has characters outside [A-Za-z0-9._/-].
std::optional<std::filesystem::path> safe_path(const std::filesystem::path& root,
                                               const std::string& url_path);

}  // namespace rb5::station
