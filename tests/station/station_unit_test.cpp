// The station's pure parts: password hashes, sessions and the login limit, the frames-lost
// window, the page's message parser, and the core's rights and one-driver rule.
#include <gtest/gtest.h>

#include <chrono>

#include "../radio/test_support.hpp"
#include "radio/robot_link.hpp"
#include "station/client_message.hpp"
#include "station/password_hash.hpp"
#include "station/robot_status.hpp"
#include "station/station.hpp"
#include "station/user_sessions.hpp"
#include "station/web_app.hpp"

namespace rb5::station {
namespace {

constexpr ScryptCost kCheap{10, 8, 1};

TEST(PasswordHash, VerifiesOnlyTheRightPasswordAndSaltsEachHash) {
  const auto a = hash_password("correct horse", kCheap);
  const auto b = hash_password("correct horse", kCheap);
  EXPECT_NE(a, b);  // a fresh salt each time
  EXPECT_EQ(a.rfind("scrypt$10$8$1$", 0), 0u);
  EXPECT_TRUE(verify_password("correct horse", a));
  EXPECT_TRUE(verify_password("correct horse", b));
  EXPECT_FALSE(verify_password("correct horsf", a));
  EXPECT_FALSE(verify_password("", a));
  EXPECT_THROW(hash_password(""), std::invalid_argument);
  EXPECT_THROW(hash_password("x", {30, 8, 1}), std::invalid_argument);
}

TEST(PasswordHash, MalformedHashesMatchNothingAndSayWhy) {
  EXPECT_FALSE(check_password_hash_format("plaintext").empty());
  EXPECT_FALSE(check_password_hash_format("scrypt$10$8$1$zz$00").empty());
  EXPECT_NE(check_password_hash_format("scrypt$40$8$1$0011223344556677$" + std::string(64, '0'))
                .find("log2 N"),
            std::string::npos);
  EXPECT_FALSE(verify_password("x", "scrypt$10$8$1$00$00"));
  EXPECT_TRUE(check_password_hash_format(hash_password("pw", kCheap)).empty());
}

TEST(UserSessions, TokensExpireAndWrongPasswordsGetNone) {
  UserSessions s({{"alice", Right::drive, hash_password("pw-alice", kCheap)}}, {10.0, 2});
  EXPECT_FALSE(s.login("alice", "wrong", 0.0));
  EXPECT_FALSE(s.login("mallory", "pw-alice", 0.0));
  const auto token = s.login("alice", "pw-alice", 0.0);
  ASSERT_TRUE(token);
  EXPECT_EQ(token->size(), 64u);
  ASSERT_TRUE(s.find(*token, 9.0));
  EXPECT_TRUE(s.find(*token, 9.0)->can_drive());
  EXPECT_FALSE(s.find(*token, 10.5));  // expired
  EXPECT_FALSE(s.find("", 0.0));
}

TEST(LoginLimiter, BurstThenOnePerRefill) {
  LoginLimiter l({3, 10.0, 100});
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(l.admit("a", 0.0));
  EXPECT_FALSE(l.admit("a", 1.0));
  EXPECT_TRUE(l.admit("b", 1.0));  // per address
  EXPECT_GT(l.retry_after_s("a", 1.0), 8.0);
  EXPECT_TRUE(l.admit("a", 10.5));
  EXPECT_FALSE(l.admit("a", 11.0));
}

TEST(LossWindow, CountsGapsInTheLastHundred) {
  LossWindow w;
  EXPECT_EQ(w.lost(), 0);
  for (std::uint32_t c = 10; c < 20; ++c) w.accepted(c);
  EXPECT_EQ(w.lost(), 0);
  w.accepted(25);  // 20..24 missing
  EXPECT_EQ(w.lost(), 5);
  w.accepted(22);  // late
  EXPECT_EQ(w.lost(), 4);
  for (std::uint32_t c = 26; c < 200; c += 2) w.accepted(c);  // every second one
  EXPECT_EQ(w.lost(), 50);
  w.accepted(0);  // a new session
  EXPECT_EQ(w.lost(), 0);
  EXPECT_EQ(w.seen(), 1);
}

TEST(ClientMessage, ParsesAndNamesWhatIsWrong) {
  auto ok = parse_client_message(R"({"type":"drive","robot":2,"turn":-30,"forward":80,"id":5})");
  ASSERT_TRUE(ok.message) << ok.error;
  EXPECT_EQ(ok.message->command, ClientCommand::drive);
  EXPECT_EQ(*ok.message->robot, 2);
  EXPECT_EQ(ok.message->turn, -30);
  EXPECT_EQ(ok.message->forward, 80);
  EXPECT_EQ(ok.message->id, 5);
  EXPECT_TRUE(parse_client_message(R"({"type":"estop"})").message);
  const std::pair<const char*, const char*> bad[] = {
      {"", "not JSON"},
      {"[]", "JSON object"},
      {R"({"robot":1})", "'type'"},
      {R"({"type":"jump","robot":1})", "unknown type 'jump'"},
      {R"({"type":"drive","robot":1,"turn":101,"forward":0})", "'turn' 101 is outside -100..100"},
      {R"({"type":"drive","robot":1,"turn":1.5,"forward":0})", "'turn' must be an integer"},
      {R"({"type":"drive","turn":1,"forward":0})", "'robot' is missing"},
      {R"({"type":"position","robot":1,"x":700,"y":0})", "'x' must be a finite number"},
      {R"({"type":"take_over","robot":1,"force":"yes"})", "'force'"},
      {R"({"type":"hold","robot":300})", "'robot' 300 is outside 0..255"},
      // Found by fuzz_station_request: 2^64 - 1 read as int64 was -1, inside the range.
      {R"({"type":"drive","robot":1,"turn":18446744073709551615,"forward":0})",
       "'turn' 18446744073709551615 is outside -100..100"},
      {R"({"type":"hold","robot":18446744073709551617})", "'robot' must be an integer"},
  };
  for (const auto& [text, expected] : bad) {
    const auto r = parse_client_message(text);
    EXPECT_FALSE(r.message) << text;
    EXPECT_NE(r.error.find(expected), std::string::npos) << text << " -> " << r.error;
  }
  EXPECT_FALSE(parse_client_message(std::string(5000, ' ')).message);
  EXPECT_EQ(printable("a\xc3\x01z"), "a??z");
}

TEST(SafePath, StaysUnderTheRoot) {
  EXPECT_EQ(*safe_path("/w", "/"), std::filesystem::path("/w/index.html"));
  EXPECT_EQ(*safe_path("/w", "/a/b.js"), std::filesystem::path("/w/a/b.js"));
  for (const char* bad : {"/../x", "/a/../../x", "/%2e%2e/x", "/a\\..\\x", "/.git/config", "x"})
    EXPECT_FALSE(safe_path("/w", bad)) << bad;
  EXPECT_EQ(cookie_value("a=1; rb5_session=abc; b=2", "rb5_session"), "abc");
  EXPECT_EQ(cookie_value("xrb5_session=abc", "rb5_session"), "");
}

StationCoreConfig one_robot() {
  StationCoreConfig c;
  c.robots.push_back({1, radio::testing::test_key()});
  c.timing = {0.05, 0.1};
  return c;
}

ClientMessage message(const std::string& text) {
  return *parse_client_message(text).message;
}

TEST(Station, RightsAndOneDriverAtATime) {
  Station s(one_robot(), nullptr);
  const Identity alice{"alice", Right::drive}, bob{"bob", Right::drive}, vera{"vera", Right::view},
      anonymous{};
  EXPECT_EQ(s.handle(vera, message(R"({"type":"take_over","robot":1})"), 0.0)["type"], "error");
  EXPECT_EQ(s.handle(anonymous, message(R"({"type":"estop"})"), 0.0)["type"], "error");
  EXPECT_EQ(s.handle(alice, message(R"({"type":"take_over","robot":1})"), 0.0)["ok"], true);
  EXPECT_EQ(s.driver(0), "alice");
  EXPECT_EQ(s.handle(bob, message(R"({"type":"hold","robot":1})"), 0.0)["type"], "error");
  EXPECT_EQ(s.handle(bob, message(R"({"type":"take_over","robot":1,"force":true})"), 0.0)["ok"],
            true);
  EXPECT_EQ(s.driver(0), "bob");
  EXPECT_EQ(
      s.handle(alice, message(R"({"type":"drive","robot":1,"turn":0,"forward":9})"), 0.0)["type"],
      "error");
  EXPECT_EQ(s.handle(alice, message(R"({"type":"estop"})"), 0.0)["ok"], true);  // anyone may stop
  EXPECT_EQ(s.handle(bob, message(R"({"type":"hand_back","robot":1})"), 0.0)["ok"], true);
  EXPECT_EQ(s.driver(0), "");
  EXPECT_EQ(s.handle(alice, message(R"({"type":"hold","robot":4})"), 0.0)["type"], "error");
  EXPECT_GE(s.log().count("control"), 4u);
  EXPECT_GE(s.log().count("refused"), 2u);
}

/// A RobotLink beside the station in simulated time: `run(until, deliver)` moves the frames
/// between them (deliver false: the station's frames are lost).
struct SimulatedPair {
  Station station{one_robot(), nullptr};
  radio::RobotLink robot{radio::testing::test_key(), [] {
                           radio::RobotLinkConfig c;
                           c.robot_id = 1;
                           return c;
                         }()};
  double t = 0.0;
  void run(double until_s, bool deliver) {
    for (; t < until_s; t += 0.002) {
      if (auto down = robot.next_frame(t, radio::Telemetry{})) {
        auto in = station.on_frame(0, {*down, {}, {}}, t);
        if (in.reply && deliver) robot.on_frame(*in.reply, t);
      }
      if (auto up = station.next_frame(0, t); up && deliver) {
        auto in = robot.on_frame(*up, t);
        if (in.reply) station.on_frame(0, {*in.reply, {}, {}}, t);
      }
      robot.update(t);
      station.tick(t);
    }
  }
};

// Found by fuzz_station_request: every hold / take-over queued one more command while the link
// could not deliver, without bound: memory grew, and a later command waited behind minutes of
// stale ones (each is tried for 2.5 s). Now at most kMaxCommandsWaiting wait; the e-stop is
// never refused and is queued once (it is retried until acknowledged anyway).
TEST(Station, AFloodOfCommandsCannotQueueWithoutBound) {
  SimulatedPair pair;
  Station& s = pair.station;
  pair.run(3.0, true);
  ASSERT_TRUE(s.link(0).has_session());
  const Identity alice{"alice", Right::drive};
  const double t = pair.t;
  EXPECT_EQ(s.handle(alice, message(R"({"type":"take_over","robot":1})"), t)["ok"], true);
  for (int i = 1; i < kMaxCommandsWaiting; ++i)
    EXPECT_EQ(s.handle(alice, message(R"({"type":"hold","robot":1})"), t)["ok"], true) << i;
  EXPECT_EQ(s.commands_waiting(0), kMaxCommandsWaiting);
  const nlohmann::json refused = s.handle(alice, message(R"({"type":"hold","robot":1})"), t);
  EXPECT_EQ(refused["type"], "error");
  EXPECT_NE(refused["error"].get<std::string>().find("waiting for the link"), std::string::npos);
  EXPECT_EQ(s.commands_waiting(0), kMaxCommandsWaiting);
  // Driving queues nothing and goes on; the e-stop goes past the cap, once.
  EXPECT_EQ(s.handle(alice, message(R"({"type":"drive","robot":1,"turn":0,"forward":9})"), t)["ok"],
            true);
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(s.handle(alice, message(R"({"type":"estop"})"), t)["ok"], true);
  EXPECT_EQ(s.commands_waiting(0), kMaxCommandsWaiting + 1);
  // The robot hears nothing: each command is given up after its 2.5 s and frees its place;
  // the e-stop is queued again each time until acknowledged.
  pair.run(t + 9 * 2.6, false);
  EXPECT_EQ(s.commands_waiting(0), 1);
  EXPECT_EQ(s.handle(alice, message(R"({"type":"hold","robot":1})"), pair.t)["ok"], true);
  pair.run(pair.t + 6.0, true);
  EXPECT_TRUE(pair.robot.output().estop_latched);
  EXPECT_EQ(s.commands_waiting(0), 0);
}

TEST(Station, TheStickTimesOutToZeroThenNothing) {
  Station s(one_robot(), nullptr);
  const Identity alice{"alice", Right::drive};
  s.handle(alice, message(R"({"type":"take_over","robot":1})"), 0.0);
  s.handle(alice, message(R"({"type":"drive","robot":1,"turn":0,"forward":60})"), 0.0);
  s.tick(0.3);
  EXPECT_EQ(s.state(0.3)["robots"][0]["stick"]["forward"], 60);
  s.tick(0.6);  // joystick_hold_s 0.5 passed without a message
  EXPECT_TRUE(s.state(0.6)["robots"][0]["stick"].is_null());
  EXPECT_EQ(s.log().count("drive_timeout"), 1u);
}

// drive_on_air's from_input_ms is measured from a new input event only: the page re-sending a
// held key's old event time after the station let the stick go is not one (it read 1.4 s).
TEST(Station, InputLatencyIsMeasuredFromNewInputEventsOnly) {
  Station s(one_robot(), nullptr);
  radio::RobotLinkConfig robot_config;
  robot_config.robot_id = 1;
  radio::RobotLink robot(radio::testing::test_key(), robot_config);
  double t = 0.0;
  const auto run = [&](double until_s) {
    for (; t < until_s; t += 0.002) {
      if (auto down = robot.next_frame(t, radio::Telemetry{})) {
        auto in = s.on_frame(0, {*down, {}, {}}, t);
        if (in.reply) robot.on_frame(*in.reply, t);
      }
      if (auto up = s.next_frame(0, t)) {
        auto in = robot.on_frame(*up, t);
        if (in.reply) s.on_frame(0, {*in.reply, {}, {}}, t);
      }
      robot.update(t);
      s.tick(t);
    }
  };
  const auto drive = [&](int forward, double browser_t_ms) {
    s.handle({"alice", Right::drive},
             message(R"({"type":"drive","robot":1,"turn":0,"forward":)" + std::to_string(forward) +
                     R"(,"t":)" + std::to_string(browser_t_ms) + "}"),
             t);
  };
  const double now_ms =
      std::chrono::duration<double, std::milli>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  run(3.0);
  ASSERT_TRUE(s.link(0).has_session());
  s.handle({"alice", Right::drive}, message(R"({"type":"take_over","robot":1})"), t);
  run(t + 1.0);
  drive(40, now_ms - 5.0);  // a key press
  run(t + 0.3);
  run(t + 1.0);             // joystick_hold_s: the station lets the stick go
  drive(40, now_ms - 5.0);  // the same key still held: its event's time again
  run(t + 0.3);
  drive(60, now_ms - 1.0);  // a new event (the stick moved)
  run(t + 0.3);
  std::vector<bool> measured;
  for (const auto& e : s.log().recent())
    if (e.value("event", "") == "drive_on_air") measured.push_back(e.contains("from_input_ms"));
  EXPECT_EQ(measured, (std::vector<bool>{true, false, true}));
}

TEST(Station, TheEstopIsSentAgainUntilTheRobotAcknowledgesIt) {
  Station s(one_robot(), nullptr);
  radio::RobotLinkConfig robot_config;
  robot_config.robot_id = 1;
  radio::RobotLink robot(radio::testing::test_key(), robot_config);
  // Frames between the two in simulated time; `deliver` false drops the station's frames.
  double t = 0.0;
  const auto run = [&](double until_s, bool deliver) {
    for (; t < until_s; t += 0.002) {
      if (auto down = robot.next_frame(t, radio::Telemetry{})) {
        auto in = s.on_frame(0, {*down, {}, {}}, t);
        if (in.reply && deliver) robot.on_frame(*in.reply, t);
      }
      if (auto up = s.next_frame(0, t); up && deliver) {
        auto in = robot.on_frame(*up, t);
        if (in.reply) s.on_frame(0, {*in.reply, {}, {}}, t);
      }
      robot.update(t);
      s.tick(t);
    }
  };
  run(3.0, true);
  ASSERT_TRUE(s.link(0).has_session());
  s.handle({"alice", Right::drive}, message(R"({"type":"estop"})"), t);
  run(t + 6.0, false);  // the link gives up after 2.5 s: the station queues it again
  EXPECT_FALSE(robot.output().estop_latched);
  EXPECT_GE(s.log().count("undelivered"), 1u);
  EXPECT_GE(s.log().count("retry"), 1u);
  EXPECT_EQ(s.state(t)["robots"][0]["estop_pending"], true);
  run(t + 3.0, true);
  EXPECT_TRUE(robot.output().estop_latched);
  EXPECT_EQ(s.state(t)["robots"][0]["estop_pending"], false);
  EXPECT_EQ(s.state(t)["robots"][0]["estop_latched"], true);  // from the robot's telemetry
}

}  // namespace
}  // namespace rb5::station
