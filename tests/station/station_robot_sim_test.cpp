// `rb5 robot --sim WORLD` against `rb5 station` over UDP, in one process on the simulated clock
// (station_sim_fixture.hpp): a person's WebSocket hands the robot to autonomy, sees its state,
// pose, map and help request, takes over and drives it, and the simulated robot moves as
// commanded (its true pose).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "station_sim_fixture.hpp"

namespace rb5::station::testing {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;

/// A WebSocket logged in as alice.
WsClient open_page(StationWithSimRobot& t) {
  const auto r = request(t.process_->port(), "POST", "/api/login",
                         R"({"user":"alice","password":"alice-password"})");
  return WsClient(t.process_->port(), session_cookie(r));
}

/// Sends one drive message, runs `s` simulated seconds and returns how far the true pose moved
/// along the heading it had [m].
double drive_along_m(StationWithSimRobot& t, WsClient& ws, int forward, double s) {
  const Pose2 before = t.run_->world().true_pose();
  EXPECT_EQ(t.ask(ws, {{"type", "drive"}, {"robot", 1}, {"turn", 0}, {"forward", forward}})["type"],
            "result");
  t.run_until([] { return false; }, s);
  const Pose2 after = t.run_->world().true_pose();
  return (after.x_m - before.x_m) * std::cos(before.yaw_rad) +
         (after.y_m - before.y_m) * std::sin(before.yaw_rad);
}

TEST(StationRobotSim, StateMapHelpAndDrivingReachTheSimulatedRobot) {
  StationWithSimRobot t(world_file("slot-dead-end.yaml"));
  robot::SimRobotRun& run = *t.run_;
  ASSERT_TRUE(t.run_until(
      [&] { return t.with_station([](Station& s) { return s.link(0).has_session(); }); }, 10.0))
      << t.events_.str();
  // The robot's state and pose: it holds at its start until someone hands it back.
  ASSERT_TRUE(t.run_until(
      [&] { return t.with_station([](Station& s) { return s.status(0).telemetry.has_value(); }); },
      5.0));
  t.with_station([&](Station& s) {
    const radio::Telemetry& tm = *s.status(0).telemetry;
    EXPECT_EQ(robot_state_name(tm), "hold");
    EXPECT_NEAR(tm.x_m, run.world().true_pose().x_m, 0.05);
    EXPECT_NEAR(tm.y_m, run.world().true_pose().y_m, 0.05);
  });

  WsClient ws = open_page(t);
  ASSERT_EQ(ws.status(), 101);
  EXPECT_EQ(t.ask(ws, {{"type", "hand_back"}, {"robot", 1}})["type"], "result");
  ASSERT_TRUE(t.run_until([&] { return run.runtime().driver() == robot::Driver::kAutonomy; }, 5.0));

  // It explores up to the slot, cannot go on and asks for help; the map comes meanwhile.
  ASSERT_TRUE(t.run_until(
      [&] { return t.with_station([](Station& s) { return s.status(0).help_active; }); }, 120.0))
      << "no help request by t = " << run.time_s() << " s; robot "
      << to_string(run.runtime().explorer_status().state);
  const double help_s = run.time_s();
  t.with_station([&](Station& s) {
    ASSERT_FALSE(s.status(0).help.empty());
    EXPECT_GT(s.map(0).size(), 4u) << "map tiles at the station";
    EXPECT_FALSE(s.state(t.sim_now_s())["robots"][0]["path"].is_null());
    EXPECT_GT(s.status(0).track.size(), 3u);
  });
  EXPECT_EQ(run.runtime().explorer_status().state, ExplorerState::kStuck);
  // Coverage, two measures (docs/station.md): the page shows the robot's own estimate (the share
  // of its boundary V seen free, from its telemetry) and the free ground of the map it sent; the
  // simulator's truth (the reachable space seen) is another figure. Stuck, nothing changes, so
  // the station's figures must equal the robot's.
  t.run_until([] { return false; }, 3.0);  // the next telemetry and the last tiles
  const robot::ExplorerStatus robot_view = run.runtime().explorer_status();
  t.with_station([&](Station& s) {
    const json state = s.state(t.sim_now_s())["robots"][0];
    EXPECT_NEAR(state["coverage_percent"].get<double>(), 100.0 * robot_view.coverage, 0.5);
    ASSERT_TRUE(state["map_free_m2"].is_number());
    EXPECT_NEAR(state["map_free_m2"].get<double>(), robot_view.explored_area_m2,
                0.05 * robot_view.explored_area_m2);
    std::printf(
        "slot-dead-end at %.1f s: page %.1f %% of V and %.1f m^2 in the map; robot "
        "%.1f %% of V, %.1f m^2 explored; simulator's truth %.1f %% of the reachable "
        "space\n",
        run.time_s(), state["coverage_percent"].get<double>(), state["map_free_m2"].get<double>(),
        100.0 * robot_view.coverage, robot_view.explored_area_m2, 100.0 * run.world().coverage());
  });
  EXPECT_EQ(run.runtime().counters().help_requests, 1u);
  // The page was told (pushes are in wall time: read until the help shows).
  EXPECT_TRUE(ws.next_with("\"help_active\":true", 5s)) << "help not pushed to the page";

  // Take over and drive: backwards at half speed for 2 s, the true pose moves back along the
  // robot's heading; then turning right (positive turn) turns it clockwise.
  EXPECT_EQ(t.ask(ws, {{"type", "take_over"}, {"robot", 1}})["type"], "result");
  ASSERT_TRUE(t.run_until([&] { return run.runtime().driver() == robot::Driver::kManual; }, 5.0));
  const double along_m = drive_along_m(t, ws, -50, 2.0);
  EXPECT_LT(along_m, -0.3) << "backwards 0.25 m/s for 2 s (the first 0.1 s to reach the robot)";
  EXPECT_GT(along_m, -0.6);
  EXPECT_EQ(t.ask(ws, {{"type", "drive"}, {"robot", 1}, {"turn", 50}, {"forward", 0}})["type"],
            "result");
  const double yaw_before = run.world().true_pose().yaw_rad;
  t.run_until([] { return false; }, 1.0);
  const double turned_rad = wrap_angle(run.world().true_pose().yaw_rad - yaw_before);
  EXPECT_LT(turned_rad, -0.1) << "a positive turn is clockwise";
  EXPECT_EQ(t.ask(ws, {{"type", "drive"}, {"robot", 1}, {"turn", 0}, {"forward", 0}})["type"],
            "result");
  t.run_until([] { return false; }, 0.5);
  EXPECT_FALSE(run.teensy().moving()) << "the zero command stops the wheels";
  t.with_station([&](Station& s) {
    std::printf("slot-dead-end: help (%s) at %.1f s simulated, %zu map tiles at the station\n",
                radio::to_string(s.status(0).help.back().request.reason), help_s, s.map(0).size());
  });
}

// `rb5 explore --station`'s run (SimStationRun over the emulated RN2903 pair at SF7/125 kHz,
// the field setting, in lock-step): the robot joins over LoRa, the page is told the LoRa drive
// rate, the hand-back starts exploring, the help request comes over the air, a take-over and a
// drive message move the true pose, the e-stop latches and, released and handed back, the robot
// explores again.
TEST(StationRobotSim, ExploreStationRunsOverTheEmulatedLora) {
  StationWithSimRobot t(world_file("slot-dead-end.yaml"), 1000.0, 2.0, SimStationLinkKind::lora);
  robot::SimRobotRun& run = *t.run_;
  ASSERT_TRUE(t.run_until(
      [&] { return t.with_station([](Station& s) { return s.link(0).has_session(); }); }, 20.0))
      << t.events_.str();
  WsClient ws = open_page(t);
  ASSERT_EQ(ws.status(), 101);
  const json hello = json::parse(*ws.next());
  EXPECT_EQ(hello["link"]["radio"], "lora");
  // SF7/125: a drive frame is 41.2 ms on air, 20 % of the channel: one per 206 ms.
  EXPECT_NEAR(hello["link"]["drive_rate_hz"].get<double>(), 4.85, 0.05);
  EXPECT_EQ(t.ask(ws, {{"type", "hand_back"}, {"robot", 1}})["type"], "result");
  ASSERT_TRUE(
      t.run_until([&] { return run.runtime().driver() == robot::Driver::kAutonomy; }, 10.0));
  ASSERT_TRUE(t.run_until(
      [&] { return t.with_station([](Station& s) { return s.status(0).help_active; }); }, 120.0))
      << "no help request over LoRa by t = " << run.time_s() << " s; robot "
      << to_string(run.runtime().explorer_status().state);
  const double help_s = run.time_s();

  EXPECT_EQ(t.ask(ws, {{"type", "take_over"}, {"robot", 1}})["type"], "result");
  ASSERT_TRUE(t.run_until([&] { return run.runtime().driver() == robot::Driver::kManual; }, 10.0));
  const double along_m = drive_along_m(t, ws, -50, 2.0);
  EXPECT_LT(along_m, -0.25) << "backwards 0.25 m/s for 2 s (the first frame within 0.3 s)";
  EXPECT_GT(along_m, -0.6);

  EXPECT_EQ(t.ask(ws, {{"type", "estop"}})["type"], "result");
  ASSERT_TRUE(t.run_until([&] { return !run.teensy().moving(); }, 1.0))
      << "the e-stop stops the wheels within 1 s";
  ASSERT_TRUE(t.run_until(
      [&] {
        return t.with_station([](Station& s) {
          return s.status(0).telemetry && s.status(0).telemetry->estop_latched;
        });
      },
      10.0));
  EXPECT_EQ(t.ask(ws, {{"type", "estop_release"}, {"robot", 1}})["type"], "result");
  ASSERT_TRUE(t.run_until([&] { return run.runtime().driver() == robot::Driver::kHold; }, 10.0));
  EXPECT_EQ(t.ask(ws, {{"type", "hand_back"}, {"robot", 1}})["type"], "result");
  ASSERT_TRUE(
      t.run_until([&] { return run.runtime().driver() == robot::Driver::kAutonomy; }, 10.0));
  const Pose2 handed_back = run.world().true_pose();
  ASSERT_TRUE(t.run_until(
      [&] {
        const Pose2 p = run.world().true_pose();
        return std::hypot(p.x_m - handed_back.x_m, p.y_m - handed_back.y_m) > 0.3;
      },
      60.0))
      << "the robot explores again after the release and the hand-back";
  t.with_station([&](Station& s) {
    std::printf(
        "explore --station over LoRa SF7/125: help at %.1f s, %zu map tiles, robot "
        "exploring again at %.1f s\n",
        help_s, s.map(0).size(), run.time_s());
  });
}

}  // namespace
}  // namespace rb5::station::testing
