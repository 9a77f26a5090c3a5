#include "radio/frame.hpp"

#include <gtest/gtest.h>

#include "radio/airtime.hpp"
#include "test_support.hpp"

namespace rb5::radio {
namespace {

using testing::test_key;

constexpr std::uint8_t kRobot = 7;

TEST(Frame, AuthenticatedDriveCommandIsAtMost12Bytes) {
  const auto frame = seal_frame(test_key(), kRobot, Direction::uplink, 1, DriveCommand{-30, 80});
  EXPECT_LE(frame.size(), 12u);
  EXPECT_EQ(frame.size(), frame_size(MessageType::drive));
  LoraParams sf7;
  EXPECT_NEAR(airtime_ms(sf7, frame.size()), 41.216, 1e-9);
}

TEST(Frame, EveryMessageRoundTrips) {
  Telemetry t;
  t.x_m = 12.34;
  t.y_m = -5.66;
  t.yaw_rad = 1.2345;
  t.mode = TeleopMode::manual;
  t.activity = RobotActivity::stuck;
  t.estop_latched = true;
  t.coverage_percent = 42.5;
  t.battery_percent = 77;
  t.battery_v = 25.6;
  t.uplink_rssi_dbm = -97;
  t.uplink_snr_db = -7;
  t.uplink_lost = 3;
  const std::vector<std::pair<Message, Direction>> cases = {
      {DriveCommand{-100, 100}, Direction::uplink},
      {ModeCommand{TeleopMode::emergency_stop}, Direction::uplink},
      {PositionCommand{-10.5, 300.02}, Direction::uplink},
      {HandBack{}, Direction::uplink},
      {EstopRelease{}, Direction::uplink},
      {Ack{0xBEEF, AckStatus::refused_estop_latched}, Direction::downlink},
      {Ack{1, AckStatus::accepted}, Direction::uplink},
      {t, Direction::downlink},
      {HelpRequest{HelpReason::stuck, 3.0, -4.0}, Direction::downlink},
  };
  std::uint32_t counter = 100;
  for (const auto& [message, direction] : cases) {
    FrameOpener opener(test_key(), kRobot, direction);
    const auto frame = seal_frame(test_key(), kRobot, direction, counter, message);
    EXPECT_EQ(frame.size(), frame_size(message_type(message)));
    const OpenResult result = opener.open(frame);
    ASSERT_TRUE(result.frame) << describe(message) << ": " << result.error;
    EXPECT_EQ(result.frame->counter, counter);
    // Fixed-point fields come back quantised: the re-encoded payload must be identical.
    EXPECT_EQ(encode_payload(result.frame->message), encode_payload(message))
        << describe(result.frame->message);
    EXPECT_EQ(message_type(result.frame->message), message_type(message));
    ++counter;
  }
}

TEST(Frame, EverySingleBitFlipIsRejected) {
  const auto frame = seal_frame(test_key(), kRobot, Direction::uplink, 5, DriveCommand{10, 20});
  for (std::size_t bit = 0; bit < frame.size() * 8; ++bit) {
    FrameOpener opener(test_key(), kRobot, Direction::uplink);
    auto tampered = frame;
    tampered[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
    const OpenResult result = opener.open(tampered);
    EXPECT_FALSE(result.frame) << "bit " << bit << " flipped was accepted";
    EXPECT_FALSE(result.error.empty());
  }
}

TEST(Frame, WrongKeyFailsAuthenticationWithAClearMessage) {
  Key128 other = test_key();
  other[0] ^= 0x80;
  FrameOpener opener(other, kRobot, Direction::uplink);
  const OpenResult result =
      opener.open(seal_frame(test_key(), kRobot, Direction::uplink, 0, ModeCommand{}));
  ASSERT_FALSE(result.frame);
  EXPECT_EQ(result.reason, RejectReason::bad_mic);
  EXPECT_NE(result.error.find("authentication failed"), std::string::npos);
}

TEST(Frame, ReplaysAndOldCountersAreRejected) {
  FrameOpener opener(test_key(), kRobot, Direction::uplink);
  auto make = [](std::uint32_t c) {
    return seal_frame(test_key(), kRobot, Direction::uplink, c, DriveCommand{0, 50});
  };
  const auto f10 = make(10);
  ASSERT_TRUE(opener.open(f10).frame);
  EXPECT_EQ(opener.open(f10).reason, RejectReason::replay);
  ASSERT_TRUE(opener.open(make(200)).frame);
  // 190 frames back is out of the 64-entry window.
  const auto f11 = make(11);
  EXPECT_EQ(opener.open(f11).reason, RejectReason::too_old);
  // Out-of-order inside the window is accepted once.
  const auto f199 = make(199);
  EXPECT_TRUE(opener.open(f199).frame);
  EXPECT_EQ(opener.open(f199).reason, RejectReason::replay);
  EXPECT_EQ(opener.lost_frames(), 189u);
}

TEST(Frame, CounterHighBitsAreReconstructedAcrossTheWrap) {
  FrameOpener opener(test_key(), kRobot, Direction::uplink);
  ReplayWindow w;
  w.any_accepted = true;
  w.highest = 0x0001FFF0;
  w.seen_mask = 1;
  opener.restore_window(w);
  // Only 0x0005 goes on air; the receiver must rebuild 0x00020005 for the MIC to verify.
  const auto frame = seal_frame(test_key(), kRobot, Direction::uplink, 0x00020005, HandBack{});
  EXPECT_EQ(frame[2], 0x05);
  EXPECT_EQ(frame[3], 0x00);
  const OpenResult result = opener.open(frame);
  ASSERT_TRUE(result.frame) << result.error;
  EXPECT_EQ(result.frame->counter, 0x00020005u);
}

TEST(FrameCounter, Reconstruction) {
  ReplayWindow w{true, 0x12345678, 1};
  EXPECT_EQ(reconstruct_counter(w, 0x5679), 0x12345679u);
  EXPECT_EQ(reconstruct_counter(w, 0x5600), 0x12345600u);  // slightly older
  EXPECT_EQ(reconstruct_counter(w, 0x0001), 0x12340001u);  // 22136 behind: same block, older
  w.highest = 0x1234FFFE;
  EXPECT_EQ(reconstruct_counter(w, 0x0002), 0x12350002u);
  EXPECT_EQ(reconstruct_counter(ReplayWindow{}, 0x0042), 0x42u);
}

TEST(FrameCounter, SenderRefusesToWrap) {
  SendCounter c{0xFFFFFFFE};
  EXPECT_EQ(c.take(), 0xFFFFFFFEu);
  EXPECT_EQ(c.take(), 0xFFFFFFFFu);
  EXPECT_FALSE(c.take());
}

TEST(Frame, StructuralErrorsNameTheProblem) {
  const std::vector<std::uint8_t> tiny{0x41, 7, 0};
  EXPECT_NE(parse_frame_header(tiny).error.find("shorter"), std::string::npos);
  auto frame = seal_frame(test_key(), kRobot, Direction::uplink, 1, DriveCommand{});
  auto bad_version = frame;
  bad_version[0] = static_cast<std::uint8_t>((bad_version[0] & 0x3F) | 0x80);
  EXPECT_NE(parse_frame_header(bad_version).error.find("version"), std::string::npos);
  auto bad_type = frame;
  bad_type[0] = static_cast<std::uint8_t>((bad_type[0] & 0xE0) | 0x1F);
  EXPECT_NE(parse_frame_header(bad_type).error.find("unknown message type 31"), std::string::npos);
  auto longer = frame;
  longer.push_back(0);
  EXPECT_NE(parse_frame_header(longer).error.find("expected 10"), std::string::npos);
  FrameOpener other_robot(test_key(), 8, Direction::uplink);
  EXPECT_EQ(other_robot.open(frame).reason, RejectReason::wrong_robot);
  FrameOpener downlink(test_key(), kRobot, Direction::downlink);
  EXPECT_EQ(downlink.open(frame).reason, RejectReason::wrong_direction);
}

TEST(Frame, OutOfRangeFieldsAreRefusedBeforeSending) {
  EXPECT_THROW(seal_frame(test_key(), kRobot, Direction::uplink, 1, DriveCommand{101, 0}),
               std::invalid_argument);
  EXPECT_THROW(seal_frame(test_key(), kRobot, Direction::uplink, 1, PositionCommand{1e4, 0}),
               std::invalid_argument);
  EXPECT_THROW(seal_frame(test_key(), kRobot, Direction::downlink, 1, DriveCommand{}),
               std::invalid_argument);
}

TEST(Frame, AuthenticButOutOfRangePayloadIsRejected) {
  // A key holder could still send turn = 120 by hand: the robot must refuse it.
  std::vector<std::uint8_t> frame{static_cast<std::uint8_t>((1 << 6) | 1), kRobot, 3, 0, 120, 0};
  const auto mic = compute_mic(test_key(), kRobot, Direction::uplink, 3, frame);
  frame.insert(frame.end(), mic.begin(), mic.end());
  FrameOpener opener(test_key(), kRobot, Direction::uplink);
  const OpenResult result = opener.open(frame);
  EXPECT_EQ(result.reason, RejectReason::bad_payload);
  EXPECT_NE(result.error.find("turn 120"), std::string::npos) << result.error;
}

}  // namespace
}  // namespace rb5::radio
