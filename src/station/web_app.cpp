#include "station/web_app.hpp"

#include <fstream>
#include <sstream>

#include "station/client_message.hpp"

namespace rb5::station {
namespace {

using nlohmann::json;

constexpr std::uintmax_t kMaxStaticFileBytes = 2u << 20;  // the page's files are small

/// Where the joystick library sits inside node_modules (npm's nipplejs 1.0.4).
constexpr const char* kNipplePath = "nipplejs/dist/index.js";

HttpReply json_reply(int status, const json& body) {
  return {status, "application/json", body.dump(), {}};
}

HttpReply error_reply(int status, const std::string& error) {
  return json_reply(status, {{"error", error}});
}

std::string content_type_of(const std::filesystem::path& p) {
  const auto ext = p.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".json") return "application/json";
  if (ext == ".wav") return "audio/wav";
  return "application/octet-stream";
}

std::string path_of(const std::string& target) {
  const auto q = target.find('?');
  return q == std::string::npos ? target : target.substr(0, q);
}

}  // namespace

std::string cookie_value(const std::string& header, const std::string& name) {
  std::size_t pos = 0;
  while (pos < header.size()) {
    while (pos < header.size() && (header[pos] == ' ' || header[pos] == ';')) ++pos;
    const auto end = header.find(';', pos);
    const std::string item =
        header.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    const auto eq = item.find('=');
    if (eq != std::string::npos && item.substr(0, eq) == name) return item.substr(eq + 1);
    if (end == std::string::npos) break;
    pos = end + 1;
  }
  return {};
}

std::optional<std::filesystem::path> safe_path(const std::filesystem::path& root,
                                               const std::string& url_path) {
  if (url_path.empty() || url_path[0] != '/') return std::nullopt;
  for (char c : url_path) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-' || c == '/';
    if (!ok) return std::nullopt;  // also %-escapes, backslashes, NUL
  }
  std::filesystem::path relative;
  std::stringstream parts(url_path.substr(1));
  std::string part;
  while (std::getline(parts, part, '/')) {
    if (part.empty()) continue;
    if (part == "." || part == ".." || part[0] == '.') return std::nullopt;  // no dot files
    relative /= part;
  }
  if (relative.empty()) relative = "index.html";
  return root / relative;
}

WebApp::WebApp(Station& station, std::mutex& station_mutex, std::vector<UserAccount> users,
               WebConfig config, Clock now_s)
    : station_(station),
      mutex_(station_mutex),
      sessions_(std::move(users), config.sessions),
      limiter_(config.login_limit),
      config_(std::move(config)),
      now_s_(std::move(now_s)) {}

void WebApp::note(const std::string& event, json fields) {
  std::lock_guard lock(mutex_);
  station_.note(now_s_(), event, std::move(fields));
}

std::optional<Identity> WebApp::identify(const HttpRequestView& request) {
  const std::string token = cookie_value(request.cookie, kSessionCookie);
  if (!token.empty()) {
    if (auto who = sessions_.find(token, now_s_())) return who;
  }
  if (config_.allow_viewers) return Identity{};
  return std::nullopt;
}

bool WebApp::origin_allowed(const HttpRequestView& request) const {
  if (request.origin.empty()) return false;
  if (request.origin == "http://" + request.host || request.origin == "https://" + request.host)
    return true;
  for (const auto& o : config_.allowed_origins)
    if (request.origin == o) return true;
  return false;
}

HttpReply WebApp::respond(const HttpRequestView& request) {
  const std::string path = path_of(request.target);
  if (path == "/api/login") {
    if (request.method != "POST") return error_reply(405, "use POST for /api/login");
    return login(request);
  }
  if (path == "/api/logout") {
    if (request.method != "POST") return error_reply(405, "use POST for /api/logout");
    return logout(request);
  }
  if (path == "/api/me") {
    if (request.method != "GET") return error_reply(405, "use GET for /api/me");
    const auto who = identify(request);
    if (!who) return error_reply(401, "not logged in");
    return json_reply(200, {{"user", who->user},
                            {"right", to_string(who->right)},
                            {"can_drive", who->can_drive()},
                            {"allow_viewers", config_.allow_viewers}});
  }
  if (path == "/api/log") {
    if (request.method != "GET") return error_reply(405, "use GET for /api/log");
    return log_download(request);
  }
  if (path == "/ws") return error_reply(426, "/ws is a WebSocket: send an upgrade request");
  if (request.method != "GET" && request.method != "HEAD")
    return error_reply(405, "method " + printable(request.method, 16) + " is not allowed here");
  return static_file(path);
}

HttpReply WebApp::static_file(const std::string& path) {
  std::optional<std::filesystem::path> file;
  if (path == "/vendor/nipplejs.js")
    file = config_.vendor_dir / kNipplePath;
  else
    file = safe_path(config_.web_root, path);
  if (!file) return error_reply(400, "bad path: only [A-Za-z0-9._/-], no '..' or dot files");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(*file, ec)) {
    if (path == "/vendor/nipplejs.js")
      return error_reply(404, "nipplejs is not installed: run the CMake build (npm ci in " +
                                  config_.vendor_dir.string() + ")");
    return error_reply(404, "no such file: " + path);
  }
  const auto size = std::filesystem::file_size(*file, ec);
  if (ec || size > kMaxStaticFileBytes) return error_reply(500, "file too large: " + path);
  std::ifstream in(*file, std::ios::binary);
  std::ostringstream body;
  body << in.rdbuf();
  HttpReply reply{200, content_type_of(*file), body.str(), {}};
  reply.headers.emplace_back("Cache-Control", "no-cache");
  return reply;
}

HttpReply WebApp::login(const HttpRequestView& request) {
  const double now = now_s_();
  // A login from another site's page (login CSRF) is refused; a tool without Origin may log in.
  if (!request.origin.empty() && !origin_allowed(request))
    return error_reply(403, "login from origin " + printable(request.origin) + " refused");
  if (!limiter_.admit(request.client, now)) {
    auto reply = error_reply(429, "too many login attempts; wait and try again");
    reply.headers.emplace_back(
        "Retry-After", std::to_string(int(limiter_.retry_after_s(request.client, now)) + 1));
    note("login_limited", {{"client", printable(request.client)}});
    return reply;
  }
  const json body = json::parse(request.body, nullptr, false);
  if (body.is_discarded() || !body.is_object() || !body.contains("user") ||
      !body.contains("password") || !body["user"].is_string() || !body["password"].is_string())
    return error_reply(400, "login body must be JSON {\"user\": \"...\", \"password\": \"...\"}");
  const std::string user = body["user"];
  const auto token = sessions_.login(user, body["password"], now);
  if (!token) {
    note("login_failed", {{"user", printable(user, 64)}, {"client", printable(request.client)}});
    return error_reply(401, "wrong user or password");
  }
  const auto who = sessions_.find(*token, now);
  note("login", {{"user", user}, {"client", printable(request.client)}});
  auto reply = json_reply(
      200, {{"user", user}, {"right", to_string(who->right)}, {"can_drive", who->can_drive()}});
  std::string cookie = std::string(kSessionCookie) + "=" + *token +
                       "; Path=/; HttpOnly; SameSite=Strict; Max-Age=" +
                       std::to_string(static_cast<long>(config_.sessions.lifetime_s));
  if (config_.secure_cookie) cookie += "; Secure";
  reply.headers.emplace_back("Set-Cookie", cookie);
  return reply;
}

HttpReply WebApp::logout(const HttpRequestView& request) {
  const std::string token = cookie_value(request.cookie, kSessionCookie);
  if (auto who = sessions_.find(token, now_s_())) note("logout", {{"user", who->user}});
  sessions_.logout(token);
  auto reply = json_reply(200, {{"ok", true}});
  reply.headers.emplace_back("Set-Cookie", std::string(kSessionCookie) +
                                               "=; Path=/; HttpOnly; SameSite=Strict; Max-Age=0");
  return reply;
}

HttpReply WebApp::log_download(const HttpRequestView& request) {
  if (!identify(request)) return error_reply(401, "log in to read the log");
  std::string body;
  {
    std::lock_guard lock(mutex_);
    for (const auto& e : station_.log().recent()) body += e.dump() + "\n";
  }
  HttpReply reply{200, "application/x-ndjson", std::move(body), {}};
  reply.headers.emplace_back("Content-Disposition", "attachment; filename=\"station-log.jsonl\"");
  return reply;
}

std::variant<Identity, HttpReply> WebApp::authorize_websocket(const HttpRequestView& request) {
  if (path_of(request.target) != "/ws") return error_reply(404, "WebSockets only at /ws");
  if (!origin_allowed(request)) {
    note("ws_refused",
         {{"client", printable(request.client)}, {"origin", printable(request.origin)}});
    return error_reply(403, request.origin.empty() ? "WebSocket without Origin refused"
                                                   : "WebSocket from origin " +
                                                         printable(request.origin) + " refused");
  }
  auto who = identify(request);
  if (!who) {
    note("ws_refused", {{"client", printable(request.client)}, {"error", "no session"}});
    return error_reply(401, "log in first (no valid session cookie)");
  }
  return *who;
}

std::string WebApp::on_message(const Identity& who, const std::string& text) {
  const auto parsed = parse_client_message(text);
  if (!parsed.message)
    return json{{"type", "error"}, {"id", parsed.id}, {"error", "bad message: " + parsed.error}}
        .dump();
  std::lock_guard lock(mutex_);
  return station_.handle(who, *parsed.message, now_s_()).dump();
}

std::string WebApp::hello(const Identity& who) {
  std::lock_guard lock(mutex_);
  json robots = json::array();
  for (std::size_t i = 0; i < station_.robot_count(); ++i) robots.push_back(station_.robot_id(i));
  return json{{"type", "hello"},
              {"user", who.user},
              {"right", to_string(who.right)},
              {"can_drive", who.can_drive()},
              {"robots", robots},
              {"link", station_.link_info()}}
      .dump();
}

std::string WebApp::state_message() {
  std::lock_guard lock(mutex_);
  return station_.state(now_s_()).dump();
}

std::vector<std::string> WebApp::event_messages(std::size_t* next_event) {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (auto& e : station_.events_since(*next_event, next_event))
    out.push_back(json{{"type", "event"}, {"event", std::move(e)}}.dump());
  return out;
}

std::vector<std::string> WebApp::map_messages(std::uint64_t* next_map) {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& m : station_.map_updates(*next_map, next_map)) out.push_back(m.dump());
  return out;
}

}  // namespace rb5::station
