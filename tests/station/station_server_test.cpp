// The station's web server against a real BaseLink over UDP with a real RobotLink on the other
// side: the page's files, login and sessions, WebSocket rights (viewer, driver, one driver at a
// time), commands reaching the robot, and bad input of every kind refused without a crash.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "station_fixture.hpp"

namespace rb5::station::testing {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using radio::testing::wait_until;

json parse(const std::optional<std::string>& m) {
  return m ? json::parse(*m, nullptr, false) : json();
}

/// The next message of `type` (state, event, hello, ...); null after the timeout.
json next_of(WsClient& ws, const std::string& type, std::chrono::milliseconds timeout = 5000ms) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const json m = parse(ws.next(std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now())));
    if (m.is_null()) return m;
    if (m.is_object() && m.value("type", "") == type) return m;
  }
  return json();
}

/// The reply (result, error or pong) to the request with this id.
json reply_to(WsClient& ws, int id, std::chrono::milliseconds timeout = 5000ms) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    const json m = parse(ws.next(std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now())));
    if (m.is_null()) return m;
    const std::string type = m.value("type", "");
    if (type != "state" && type != "event" && m.contains("id") && m["id"] == id) return m;
  }
  return json();
}

TEST(StationServer, ServesThePageAndRefusesBadPaths) {
  StationFixture f;
  const auto page = request(f.port(), "GET", "/");
  EXPECT_EQ(page.status, 200);
  EXPECT_NE(page.body.find("<title>"), std::string::npos);
  EXPECT_NE(page.header("Content-Security-Policy").find("default-src 'self'"), std::string::npos);
  EXPECT_EQ(request(f.port(), "GET", "/station.js").status, 200);
  EXPECT_EQ(request(f.port(), "GET", "/../../CMakeLists.txt").status, 400);
  EXPECT_EQ(request(f.port(), "GET", "/%2e%2e/%2e%2e/CMakeLists.txt").status, 400);
  EXPECT_EQ(request(f.port(), "GET", "/.hidden").status, 400);
  EXPECT_EQ(request(f.port(), "GET", "/no-such-file.js").status, 404);
  EXPECT_EQ(request(f.port(), "DELETE", "/index.html").status, 405);
  EXPECT_EQ(request(f.port(), "GET", "/api/login").status, 405);
  EXPECT_EQ(request(f.port(), "GET", "/ws").status, 426);  // not an upgrade
}

TEST(StationServer, LoginSessionsAndTheLimit) {
  StationFixture f;
  EXPECT_EQ(request(f.port(), "GET", "/api/me").status, 401);
  const auto wrong =
      request(f.port(), "POST", "/api/login", R"({"user":"alice","password":"not-it"})");
  EXPECT_EQ(wrong.status, 401);
  EXPECT_TRUE(session_cookie(wrong).empty());
  EXPECT_EQ(request(f.port(), "POST", "/api/login", "{not json").status, 400);
  const auto ok =
      request(f.port(), "POST", "/api/login", R"({"user":"alice","password":"alice-password"})");
  ASSERT_EQ(ok.status, 200);
  const std::string cookie_header = ok.header("Set-Cookie");
  EXPECT_NE(cookie_header.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie_header.find("SameSite=Strict"), std::string::npos);
  const std::string cookie = session_cookie(ok);
  const auto me = request(f.port(), "GET", "/api/me", "", "Cookie: rb5_session=" + cookie + "\r\n");
  EXPECT_EQ(me.status, 200);
  EXPECT_EQ(json::parse(me.body)["user"], "alice");
  EXPECT_EQ(request(f.port(), "GET", "/api/me", "", "Cookie: rb5_session=deadbeef\r\n").status,
            401);
  // Three attempts so far from this address; the burst is 5: the 6th and later are refused.
  request(f.port(), "POST", "/api/login", R"({"user":"bob","password":"x"})");
  request(f.port(), "POST", "/api/login", R"({"user":"bob","password":"y"})");
  const auto limited =
      request(f.port(), "POST", "/api/login", R"({"user":"bob","password":"bob-password"})");
  EXPECT_EQ(limited.status, 429);
  EXPECT_FALSE(limited.header("Retry-After").empty());
  // A login from another site's page is refused before the limit counts it.
  EXPECT_EQ(request(f.port(), "POST", "/api/login", R"({"user":"bob","password":"bob-password"})",
                    "Origin: http://evil.example\r\n")
                .status,
            403);
  // Logged out: the cookie is dead.
  request(f.port(), "POST", "/api/logout", "", "Cookie: rb5_session=" + cookie + "\r\n");
  EXPECT_EQ(
      request(f.port(), "GET", "/api/me", "", "Cookie: rb5_session=" + cookie + "\r\n").status,
      401);
}

TEST(StationServer, WebSocketNeedsASessionAndTheStationsOrigin) {
  StationFixture f;
  EXPECT_EQ(WsClient(f.port(), "").status(), 401);
  EXPECT_EQ(WsClient(f.port(), "0123").status(), 401);
  const std::string cookie = f.login(kAlice);
  ASSERT_FALSE(cookie.empty());
  EXPECT_EQ(WsClient(f.port(), cookie, "http://evil.example").status(), 403);
  WsClient ws(f.port(), cookie);
  ASSERT_EQ(ws.status(), 101);
  const json hello = parse(ws.next());
  EXPECT_EQ(hello["type"], "hello");
  EXPECT_EQ(hello["user"], "alice");
  EXPECT_EQ(hello["can_drive"], true);
  EXPECT_DOUBLE_EQ(hello["link"]["drive_rate_hz"].get<double>(), 20.0);
}

TEST(StationServer, ViewersWatchButTheServerRefusesTheirCommands) {
  StationFixture f({1, /*allow_viewers=*/true, ""});
  ASSERT_TRUE(wait_until([&] { return f.joined(); }, 10s));
  WsClient anonymous(f.port(), "");
  ASSERT_EQ(anonymous.status(), 101);
  const json state = next_of(anonymous, "state");
  ASSERT_EQ(state["robots"].size(), 1u);
  for (auto* ws_user : {"", "vera"}) {
    std::string cookie = std::string(ws_user).empty() ? "" : f.login(kVera);
    WsClient ws(f.port(), cookie);
    ASSERT_EQ(ws.status(), 101);
    ws.send_text(R"({"type":"take_over","robot":1,"id":7})");
    const json reply = reply_to(ws, 7);
    EXPECT_EQ(reply["type"], "error") << reply;
    ws.send_text(R"({"type":"estop","id":8})");
    EXPECT_EQ(reply_to(ws, 8)["type"], "error");
  }
  std::this_thread::sleep_for(300ms);
  for (const auto& m : f.robot(0).snapshot().accepted)
    EXPECT_FALSE(std::holds_alternative<radio::ModeCommand>(m)) << "a viewer's command arrived";
}

TEST(StationServer, DriverTakesOverDrivesAndStopsTheRobot) {
  StationFixture f;
  ASSERT_TRUE(wait_until([&] { return f.joined(); }, 10s));
  WsClient ws(f.port(), f.login(kAlice));
  ASSERT_EQ(ws.status(), 101);
  ws.send_text(R"({"type":"drive","robot":1,"turn":0,"forward":50,"id":1})");
  EXPECT_EQ(reply_to(ws, 1)["type"], "error");  // not taken over yet
  ws.send_text(R"({"type":"take_over","robot":1,"id":2})");
  EXPECT_EQ(reply_to(ws, 2)["ok"], true);
  // Drive as the page does (every 50 ms while held) until the robot moves.
  const bool moving = wait_until(
      [&] {
        ws.send_text(R"({"type":"drive","robot":1,"turn":0,"forward":50})");
        std::this_thread::sleep_for(40ms);
        return f.robot(0).snapshot().output.command.linear_mps > 0.0;
      },
      3s);
  ASSERT_TRUE(moving);
  EXPECT_DOUBLE_EQ(f.robot(0).snapshot().output.command.linear_mps, 0.25);  // 50 % of 0.5 m/s
  // A second driver sees who has it and cannot take it without saying so.
  WsClient bob(f.port(), f.login(kBob));
  bob.send_text(R"({"type":"take_over","robot":1,"id":3})");
  const json refused = reply_to(bob, 3);
  EXPECT_EQ(refused["type"], "error");
  EXPECT_NE(refused["error"].get<std::string>().find("alice"), std::string::npos);
  bob.send_text(R"({"type":"drive","robot":1,"turn":0,"forward":-50,"id":4})");
  EXPECT_EQ(reply_to(bob, 4)["type"], "error");
  // Release: the station sends zero, the robot stops.
  ASSERT_TRUE(
      wait_until([&] { return f.robot(0).snapshot().output.command.linear_mps == 0.0; }, 2s));
  // E-stop by anyone with the drive right; shown as the robot reports it.
  bob.send_text(R"({"type":"estop","id":5})");
  EXPECT_EQ(reply_to(bob, 5)["ok"], true);
  ASSERT_TRUE(wait_until([&] { return f.robot(0).snapshot().output.estop_latched; }, 3s));
  const bool reported = wait_until(
      [&] {
        const json s = next_of(ws, "state", 500ms);
        return s.is_object() && s["robots"][0].value("estop_latched", false);
      },
      5s);
  EXPECT_TRUE(reported) << "the robot's telemetry never showed the latch on the page";
  // Bob takes over explicitly; the log names both.
  bob.send_text(R"({"type":"take_over","robot":1,"force":true,"id":6})");
  EXPECT_EQ(reply_to(bob, 6)["ok"], true);
  const auto log =
      request(f.port(), "GET", "/api/log", "", "Cookie: rb5_session=" + f.login(kVera) + "\r\n");
  EXPECT_EQ(log.status, 200);
  EXPECT_NE(log.body.find("\"taken_from\""), std::string::npos);
  EXPECT_NE(log.body.find("emergency_stop"), std::string::npos);
  EXPECT_NE(log.body.find("\"user\":\"bob\""), std::string::npos);
}

TEST(StationServer, HelpRequestsReachThePage) {
  StationFixture f;
  ASSERT_TRUE(wait_until([&] { return f.joined(); }, 10s));
  WsClient ws(f.port(), f.login(kVera));
  ASSERT_EQ(ws.status(), 101);
  f.robot(0).request_help({radio::HelpReason::recovery_failed, 3.0, -1.5});
  json event = next_of(ws, "event");
  while (event.is_object() && event["event"]["event"] != "help_request")
    event = next_of(ws, "event");
  ASSERT_TRUE(event.is_object());
  EXPECT_EQ(event["event"]["reason"], "recovery_failed");
  EXPECT_DOUBLE_EQ(event["event"]["x"].get<double>(), 3.0);
  json state = next_of(ws, "state");
  while (state.is_object() && !state["robots"][0]["help_active"].get<bool>())
    state = next_of(ws, "state");
  EXPECT_EQ(state["robots"][0]["help"][0]["reason"], "recovery_failed");
}

TEST(StationServer, GarbageGetsClearRefusalsAndTheServerStaysUp) {
  StationFixture f;
  {
    Connection c(f.port());
    c.send_bytes("\x01\x02\x03 garbage \r\n\r\n");
    const auto r = read_response(c);
    EXPECT_EQ(r.status, 400);
    EXPECT_NE(r.body.find("bad request"), std::string::npos);
  }
  {
    Connection c(f.port());
    c.send_bytes("GET / HTTP/1.1\r\nHost: x\r\nX-Big: " + std::string(20000, 'a') + "\r\n\r\n");
    EXPECT_EQ(read_response(c).status, 431);
  }
  {
    Connection c(f.port());
    c.send_bytes("POST /api/login HTTP/1.1\r\nHost: x\r\nContent-Length: 100000\r\n\r\n");
    EXPECT_EQ(read_response(c).status, 413);
  }
  WsClient ws(f.port(), f.login(kAlice));
  ASSERT_EQ(ws.status(), 101);
  const char* bad[] = {"",
                       "null",
                       "[1,2]",
                       "{\"type\":7}",
                       "{\"type\":\"fly\"}",
                       "{\"type\":\"drive\",\"robot\":1,\"turn\":500,\"forward\":0}",
                       "{\"type\":\"drive\",\"robot\":\"1\",\"turn\":0,\"forward\":0}",
                       "{\"type\":\"position\",\"robot\":1,\"x\":1e300,\"y\":0}",
                       "{\"type\":\"take_over\",\"robot\":9}",
                       "{\"type\":\"ping\",\"t\":\"x\"}"};
  int id = 100;
  for (std::string text : bad) {
    // Each with an id where it is an object, so the reply can be told from the pushes.
    if (text.size() > 2 && text.front() == '{')
      text = "{\"id\":" + std::to_string(++id) + "," + text.substr(1);
    ws.send_text(text);
    const json reply = text.front() == '{' ? reply_to(ws, id) : next_of(ws, "error");
    ASSERT_TRUE(reply.is_object()) << "no answer to: " << text;
    EXPECT_EQ(reply["type"], "error") << text;
    EXPECT_FALSE(reply["error"].get<std::string>().empty());
  }
  ws.send_frame("\x01\x02", 2);  // binary
  EXPECT_NE(next_of(ws, "error")["error"].get<std::string>().find("text"), std::string::npos);
  {
    // Text frames must be UTF-8 (RFC 6455): Beast closes such a connection (1007), nothing else.
    WsClient bad_utf8(f.port(), f.login(kAlice));
    bad_utf8.send_text("\xff\xfe{");
    for (int i = 0; i < 100 && !bad_utf8.closed(); ++i) bad_utf8.next(100ms);
    EXPECT_TRUE(bad_utf8.closed());
    // A frame without the client mask breaks the protocol too: closed.
    WsClient unmasked(f.port(), f.login(kBob));
    unmasked.send_frame(R"({"type":"ping"})", 1, false);
    for (int i = 0; i < 100 && !unmasked.closed(); ++i) unmasked.next(100ms);
    EXPECT_TRUE(unmasked.closed());
  }
  // A flood of messages: every one answered or the client dropped, the server alive after.
  for (int i = 0; i < 2000; ++i) ws.send_text(R"({"type":"ping","t":1})");
  ws.send_frame(std::string(10000, 'x'));  // over the message limit: the server closes it
  for (int i = 0; i < 3000 && !ws.closed(); ++i) ws.next(200ms);
  EXPECT_TRUE(ws.closed());
  // A slow client holds nothing: the next request is served at once.
  Connection slow(f.port());
  slow.send_bytes("GET / HT");
  EXPECT_EQ(request(f.port(), "GET", "/").status, 200);
  WsClient again(f.port(), f.login(kBob));
  EXPECT_EQ(again.status(), 101);
}

TEST(StationServer, TwoRobotsOnOneStation) {
  StationFixture f({2, false, ""});
  ASSERT_TRUE(wait_until([&] { return f.joined(); }, 10s));
  WsClient ws(f.port(), f.login(kAlice));
  ws.send_text(R"({"type":"take_over","robot":2,"id":1})");
  EXPECT_EQ(reply_to(ws, 1)["ok"], true);
  ASSERT_TRUE(wait_until(
      [&] {
        ws.send_text(R"({"type":"drive","robot":2,"turn":50,"forward":0})");
        std::this_thread::sleep_for(40ms);
        return f.robot(1).snapshot().output.command.angular_radps != 0.0;
      },
      3s));
  EXPECT_LT(f.robot(1).snapshot().output.command.angular_radps, 0.0);  // turn > 0 is right
  EXPECT_EQ(f.robot(0).snapshot().output.command.angular_radps, 0.0);  // robot 1 untouched
  // Click-to-go: a position command for robot 2.
  ws.send_text(R"({"type":"position","robot":2,"x":1.5,"y":-2.25,"id":2})");
  EXPECT_EQ(reply_to(ws, 2)["ok"], true);
  EXPECT_TRUE(wait_until(
      [&] {
        for (const auto& m : f.robot(1).snapshot().accepted)
          if (const auto* p = std::get_if<radio::PositionCommand>(&m))
            return std::abs(p->x_m - 1.5) < 0.02 && std::abs(p->y_m + 2.25) < 0.02;
        return false;
      },
      3s));
  const json state = next_of(ws, "state");
  ASSERT_EQ(state["robots"].size(), 2u);
  EXPECT_EQ(state["robots"][1]["driver"], "alice");
  EXPECT_EQ(state["robots"][0]["driver"], "");
}

}  // namespace
}  // namespace rb5::station::testing
