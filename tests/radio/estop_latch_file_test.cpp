// The e-stop latch survives a restart: the file adapter, and RobotLink recording the latch
// before it acknowledges the e-stop.
#include "radio/estop_latch_file.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>

#include "radio/robot_link.hpp"
#include "session_support.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

using testing::ScratchDir;
using testing::test_key;

TEST(EstopLatchFile, MissingFileIsAFirstStartAndSavesRoundTrip) {
  ScratchDir dir;
  EstopLatchFile file(dir.file("estop"));
  EXPECT_FALSE(file.load().estop_latched);
  file.save(true);
  EXPECT_TRUE(EstopLatchFile(dir.file("estop")).load().estop_latched);
  struct stat st {};
  ASSERT_EQ(::stat(dir.file("estop").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  file.save(false);
  EXPECT_FALSE(file.load().estop_latched);
}

TEST(EstopLatchFile, CorruptFileIsAnErrorNamingIt) {
  ScratchDir dir;
  const std::string path = dir.file("estop");
  std::ofstream(path) << "rb5-estop-latch 1\nlatched 2\n";
  try {
    EstopLatchFile(path).load();
    FAIL() << "a corrupt latch file was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

TEST(EstopLatchFile, FifoIsRefusedWithoutHanging) {
  ScratchDir dir;
  const std::string path = dir.file("estop");
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  EXPECT_THROW(EstopLatchFile(path).load(), std::runtime_error);
}

TEST(EstopLatchFile, UnwritableFolderIsAnError) {
  EXPECT_THROW(EstopLatchFile("/nonexistent/folder/estop").save(true), std::runtime_error);
}

/// A store that fails, to check that the e-stop acts even when the latch cannot be saved.
struct FailingStore : EstopLatchStore {
  void save(bool) override { throw std::runtime_error("disk full"); }
};

TEST(EstopLatchAcrossRestart, RobotBootsIntoTheLatchedEstop) {
  ScratchDir dir;
  EstopLatchFile file(dir.file("estop"));
  RobotLinkConfig config;
  config.robot_id = 2;
  {
    config.boot = file.load();
    RobotLink robot(test_key(), config, &file, testing::counting_nonces(testing::kRobotNonce));
    EXPECT_EQ(robot.update(0.0).mode, TeleopMode::hold);  // boots into hold, not autonomy
    testing::join_by_hand(robot, 2, 0.0);
    ASSERT_TRUE(robot.has_session());
    const auto estop = seal_frame(testing::session_key(2), 2, Direction::uplink, 0,
                                  ModeCommand{TeleopMode::emergency_stop}, robot.mic_bytes());
    ASSERT_TRUE(robot.on_frame(estop, 0.1).result.frame);
    EXPECT_TRUE(robot.output().estop_latched);
  }
  // Power cycle: the latch comes back from the file, hand back is refused until a release.
  config.boot = file.load();
  ASSERT_TRUE(config.boot.estop_latched);
  RobotLink robot(test_key(), config, &file);
  EXPECT_EQ(robot.update(0.0).mode, TeleopMode::emergency_stop);
  EXPECT_EQ(robot.teleop().on_message(HandBack{}, 0.1), AckStatus::refused_estop_latched);
  robot.teleop().on_message(EstopRelease{}, 0.2);
  EXPECT_EQ(robot.update(0.2).mode, TeleopMode::hold);
}

TEST(EstopLatchAcrossRestart, EstopActsEvenWhenTheLatchCannotBeSaved) {
  FailingStore store;
  RobotLinkConfig config;
  RobotLink robot(test_key(), config, &store, testing::counting_nonces(testing::kRobotNonce));
  testing::join_by_hand(robot, config.robot_id, 0.0);
  const auto estop =
      seal_frame(testing::session_key(config.robot_id), config.robot_id, Direction::uplink, 0,
                 ModeCommand{TeleopMode::emergency_stop}, robot.mic_bytes());
  const auto in = robot.on_frame(estop, 0.0);
  ASSERT_TRUE(in.result.frame);
  EXPECT_TRUE(robot.output().estop_latched);
  EXPECT_TRUE(in.reply.has_value());
  EXPECT_EQ(robot.stats().latch_save_failures, 1);
}

}  // namespace
}  // namespace rb5::radio
