// libFuzzer: what the station does with a request or a WebSocket message from anyone on the
// network, i.e. everything behind Beast's parser (web_server.cpp only moves the bytes):
//   byte 0 even: the rest is one WebSocket text message: parse_client_message, then
//     WebApp::on_message as a driver and as a viewer;
//   byte 0 odd: the rest is an HTTP request's fields, separated by '\n': method, target, host,
//     origin, cookie, body (a missing field is empty): WebApp::respond and authorize_websocket.
//     "@S" in the cookie becomes a live session token of the drive user, so the fuzzer reaches
//     what a logged-in page can do.
// Any input must give an answer (an HTTP status with a JSON error, or a JSON reply), never a
// crash, an exception or a hang; an accepted message must hold exactly the values it was sent.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include "station/client_message.hpp"
#include "station/password_hash.hpp"
#include "station/station.hpp"
#include "station/web_app.hpp"

namespace {

using namespace rb5::station;
using nlohmann::json;

struct Harness {
  std::mutex mutex;
  std::unique_ptr<Station> station;
  std::unique_ptr<WebApp> app;
  std::string token;  ///< the drive user's session

  Harness() {
    StationCoreConfig core;
    core.robots = {{1,
                    {0x3c, 0x9a, 0x51, 0xe2, 0x07, 0xb8, 0x6d, 0xf4, 0x20, 0x8e, 0xc7, 0x1b, 0x95,
                     0x4a, 0xd3, 0x66}}};
    core.timing = {0.05, 0.1};
    core.log_keep = 200;  // the log is a ring: keep the fuzzer's memory flat
    station = std::make_unique<Station>(core, nullptr);
    WebConfig web;
    web.web_root = std::string(RB5_SOURCE_DIR) + "/web/station";
    web.allow_viewers = true;
    web.allowed_origins = {"https://proxy.example"};
    const ScryptCost cheap{10, 1, 1};  // the login path runs at most a few times (the limit)
    std::vector<UserAccount> users = {{"alice", Right::drive, hash_password("alice-pw", cheap)},
                                      {"vera", Right::view, hash_password("vera-pw", cheap)}};
    app = std::make_unique<WebApp>(*station, mutex, users, web, [] { return 1000.0; });
    HttpRequestView login{
        "POST", "/api/login", "st", "", "", R"({"user":"alice","password":"alice-pw"})", "setup"};
    const HttpReply r = app->respond(login);
    for (const auto& [name, value] : r.headers)
      if (name == "Set-Cookie")
        token = cookie_value(value.substr(0, value.find(';')), kSessionCookie);
    if (token.empty()) __builtin_trap();
  }
};

Harness& harness() {
  static Harness h;
  return h;
}

bool is_json_object(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  return !j.is_discarded() && j.is_object();
}

/// An accepted message holds what the JSON said, within the documented ranges.
void check_accepted(const std::string& text, const ClientMessage& m) {
  const json j = json::parse(text);
  auto same = [&](const char* key, double value) {
    if (j.contains(key) && j[key].get<double>() != value) __builtin_trap();
  };
  if (m.robot) {
    if (*m.robot < 0 || *m.robot > 255) __builtin_trap();
    same("robot", *m.robot);
  }
  if (m.command == ClientCommand::drive) {
    if (std::abs(m.turn) > 100 || std::abs(m.forward) > 100) __builtin_trap();
    same("turn", m.turn);
    same("forward", m.forward);
  }
  if (m.command == ClientCommand::position) {
    if (!std::isfinite(m.x_m) || !std::isfinite(m.y_m)) __builtin_trap();
    same("x", m.x_m);
    same("y", m.y_m);
  }
  if (j.value("type", "") != to_string(m.command)) __builtin_trap();
}

void fuzz_message(Harness& h, const std::string& text) {
  const ClientMessageResult parsed = parse_client_message(text);
  if (parsed.message)
    check_accepted(text, *parsed.message);
  else if (parsed.error.empty())
    __builtin_trap();  // every refusal says why
  for (const Identity& who : {Identity{"alice", Right::drive}, Identity{}}) {
    const json reply = json::parse(h.app->on_message(who, text));
    const std::string type = reply.value("type", "");
    if (type != "result" && type != "error" && type != "pong") __builtin_trap();
    // However many commands arrive, only a few wait for the link (the robot never answers here).
    if (h.station->commands_waiting(0) > kMaxCommandsWaiting + 1) __builtin_trap();
    // A viewer never drives: whatever it sends, only a ping may succeed.
    if (who.user.empty() && type != "error" && parsed.message &&
        parsed.message->command != ClientCommand::ping)
      __builtin_trap();
  }
}

void fuzz_request(Harness& h, std::string_view rest) {
  std::string fields[6];
  for (auto& f : fields) {
    const auto nl = rest.find('\n');
    f = std::string(rest.substr(0, nl));
    rest = nl == std::string_view::npos ? std::string_view{} : rest.substr(nl + 1);
  }
  if (const auto at = fields[4].find("@S"); at != std::string::npos)
    fields[4].replace(at, 2, h.token);
  HttpRequestView request{fields[0], fields[1], fields[2], fields[3], fields[4], fields[5], "fuzz"};
  const HttpReply reply = h.app->respond(request);
  if (reply.status < 200 || reply.status > 599) __builtin_trap();
  if (reply.status >= 400 && !is_json_object(reply.body)) __builtin_trap();  // a named refusal
  const auto ws = h.app->authorize_websocket(request);
  if (const auto* refused = std::get_if<HttpReply>(&ws)) {
    if (refused->status < 400 || !is_json_object(refused->body)) __builtin_trap();
  }
  // A path that names a file stays inside the web root.
  if (const auto file = safe_path("/root", fields[1])) {
    for (const auto& part : file->lexically_relative("/root"))
      if (part == ".." || part.string().starts_with(".")) __builtin_trap();
    if (file->string().rfind("/root/", 0) != 0) __builtin_trap();
  }
  // The log is quoted back only through printable().
  for (char c : printable(fields[3]))
    if (c < 0x20 || c > 0x7e) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  Harness& h = harness();
  const std::string_view rest(reinterpret_cast<const char*>(data) + 1, size - 1);
  if (data[0] & 1)
    fuzz_request(h, rest);
  else
    fuzz_message(h, std::string(rest));
  return 0;
}
