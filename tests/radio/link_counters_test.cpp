#include "radio/link_counters.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "radio/base_link.hpp"
#include "radio/robot_link.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

using testing::test_key;

// A robot restarting after the base station has sent more than 65536 frames keeps working with
// its saved counters, and does not without them.
TEST(LinkCounters, RobotRestartPastCounter65535) {
  testing::ScratchDir dir;
  const std::string path = dir.file("robot.counters");
  RobotLinkConfig config;
  config.robot_id = 1;
  BaseLinkConfig base_config;
  base_config.robot_id = 1;
  BaseLink base(test_key(), base_config);
  base.restore_counters({70000, {}});  // the base station has been talking for hours
  base.set_joystick(DriveCommand{0, 10});
  {
    RobotLink robot(test_key(), config);
    EXPECT_FALSE(load_link_counters(path));  // first start: no file
    const auto frame = base.next_frame(0.0);
    ASSERT_TRUE(frame);
    // A fresh robot cannot know the counter's high bits: authentication fails.
    EXPECT_EQ(robot.on_frame(*frame, 0.0).result.reason, RejectReason::bad_mic);
    robot.restore_counters({0, ReplayWindow{true, 69990, 1}});  // e.g. saved before
    EXPECT_TRUE(robot.on_frame(*frame, 0.0).result.frame);
    save_link_counters(path, robot.counters());
  }
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const auto saved = load_link_counters(path);
  ASSERT_TRUE(saved);
  EXPECT_EQ(saved->rx.highest, 70000u);
  EXPECT_EQ(saved->tx_next, 1000u);  // 0 + the 1000-frame reserve
  RobotLink restarted(test_key(), config);
  restarted.restore_counters(*saved);
  const auto next = base.next_frame(1.0);
  ASSERT_TRUE(next);
  EXPECT_TRUE(restarted.on_frame(*next, 1.0).result.frame);
  EXPECT_GE(restarted.counters().tx_next, 1000u);  // never reuses a counter sent before the crash
}

TEST(LinkCounters, ACorruptFileIsRefusedNotGuessed) {
  testing::ScratchDir dir;
  const std::string path = dir.file("bad.counters");
  std::ofstream(path) << "rb5-link-counters 1\ntx_next banana\n";
  try {
    load_link_counters(path);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

}  // namespace
}  // namespace rb5::radio
