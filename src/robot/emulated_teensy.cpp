#include "robot/emulated_teensy.hpp"

#include <chrono>
#include <cmath>

namespace rb5::robot {
namespace {

// Encoder counts per metre of the emulator's plant (12 CPR x4 x 90:1 / (pi x 0.2 m)): the board
// checks for stalls with them, so they must move when the wheels are driven.
constexpr double kCountsPerM = 6875.0;

}  // namespace

EmulatedTeensy::EmulatedTeensy(std::string link_path) : link_path_(std::move(link_path)) {
  plug();
}

void EmulatedTeensy::plug() {
  if (pty_) return;
  pty_ = std::make_unique<PseudoTerminal>();
  pty_->create_link(link_path_);
}

void EmulatedTeensy::unplug() {
  pty_.reset();  // closes master and slave and removes the link: the host's port hangs up
}

WheelCommand EmulatedTeensy::wheel_motion() const {
  const motor::Config& config = core_.config();
  const double full_mps = config.full_duty_speed_mmps / 1000.0;
  const double track_m = config.track_width_mm / 1000.0;
  const double left_mps = static_cast<double>(core_.outputs().duty.left) * full_mps;
  const double right_mps = static_cast<double>(core_.outputs().duty.right) * full_mps;
  return {(left_mps + right_mps) / 2.0, (right_mps - left_mps) / track_m};
}

bool EmulatedTeensy::step(std::uint32_t now_ms, std::uint64_t frames_due,
                          std::chrono::milliseconds wall_limit) {
  using std::chrono::milliseconds;
  bool arrived = true;
  if (pty_) {
    std::size_t n = 0;
    while ((n = pty_->read_master(buffer_, milliseconds(0))) > 0) {
      core_.receive(buffer_.data(), n, now_ms);
    }
    const auto until = std::chrono::steady_clock::now() + wall_limit;
    while (frames_heard() < frames_due) {
      if (std::chrono::steady_clock::now() >= until) {
        arrived = false;
        break;
      }
      if ((n = pty_->read_master(buffer_, milliseconds(1))) > 0)
        core_.receive(buffer_.data(), n, now_ms);
    }
  }
  // Encoders from the wheels' motion since the last step (the stall check needs counts).
  const double dt_s = (now_ms - last_ms_) / 1000.0;
  last_ms_ = now_ms;
  const motor::Config& config = core_.config();
  const double full_mps = config.full_duty_speed_mmps / 1000.0;
  encoder_left_m_ += static_cast<double>(core_.outputs().duty.left) * full_mps * dt_s;
  encoder_right_m_ += static_cast<double>(core_.outputs().duty.right) * full_mps * dt_s;
  motor::BoardInputs in;
  in.now_ms = now_ms;
  in.encoder_left = static_cast<std::int32_t>(std::floor(encoder_left_m_ * kCountsPerM));
  // Mounted mirrored (the boot default encoder_invert_mask turns it back).
  in.encoder_right = -static_cast<std::int32_t>(std::floor(encoder_right_m_ * kCountsPerM));
  in.battery_mv = 25600;
  core_.step(in);
  std::size_t tx = 0;
  while ((tx = core_.read_tx(buffer_.data(), buffer_.size())) > 0) {
    if (!pty_) continue;
    pty_->write_master({buffer_.data(), tx});
    for (std::size_t i = 0; i < tx; ++i) frames_written_ += buffer_[i] == 0 ? 1 : 0;
  }
  motor::Event event;
  while (core_.pop_event(event)) {
  }
  const auto& duty = core_.outputs().duty;
  const bool moving = duty.left != 0.0f || duty.right != 0.0f;
  if (was_moving_ && !moving) {
    last_stop_ms_ = now_ms;
    last_stop_since_valid_ms_ = now_ms - core_.last_valid_ms();
  }
  was_moving_ = moving;
  return arrived;
}

}  // namespace rb5::robot
