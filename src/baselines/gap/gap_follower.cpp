#include "baselines/gap/gap_follower.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "control/guiding_vector_field.hpp"
#include "control/path_controller.hpp"
#include "path/path_factory.hpp"

namespace rb5::baselines {

GapFollower::GapFollower(const Config& core, const GapConfig& config)
    : core_(core),
      config_(config),
      perception_(core.perception, core.camera, core.robot),
      safety_(footprint_safety_params(core.robot, core.control, core.explorer)) {
  validate(config_);
}

void GapFollower::update(const DepthImageView& depth, const Pose2& pose_map, double time_s) {
  update(perception_.update(depth), pose_map, time_s);
}

void GapFollower::update(const Scan& scan, const Pose2& pose_map, double time_s) {
  input_check_.check("GapFollower", pose_map, time_s);
  if (grid_.empty()) {
    grid_ =
        ExploredGrid(pose_map.position(), core_.explorer.grid_size_m, core_.explorer.grid_cell_m);
    grid_.set_clearing(core_.explorer.clear_from_m, core_.explorer.clear_short_m);
  }
  last_scan_ = scan;
  last_scan_pose_ = pose_map;
  safety_.set_scan(scan, pose_map);
  if (scan.free_space.size() > 0) grid_.mark_scan(scan, pose_map);
  if (state_ != ExplorerState::kExploring) return;

  gap_ = find_gap(gap_points(scan, config_), config_);
  if (gap_.warning) ++warnings_;
  // The gap's middle, back in base_link (their x is to the right) and in the map frame.
  const Vec2 middle_base =
      scan.free_space.origin_base + Vec2(gap_.middle.forward_m, -gap_.middle.lateral_m);
  target_map_ = pose_map.to_parent(middle_base);
  if ((target_map_ - pose_map.position()).norm() > 1e-6) {
    line_ = make_line(pose_map.position(), target_map_);
    has_line_ = true;
  }
}

WheelCommand GapFollower::control(const Pose2& pose_map, double time_s) {
  if (!pose_map.is_finite() || !std::isfinite(time_s)) {
    throw std::invalid_argument("GapFollower::control: non-finite pose or time");
  }
  if (jump_pending_ && have_control_) {
    const Pose2 correction = pose_map.compose(last_pose_.inverse());
    safety_.reanchor(correction);
    target_map_ = correction.to_parent(target_map_);
    if (has_line_) line_ = make_line(pose_map.position(), target_map_);
    grid_.new_epoch();
  }
  jump_pending_ = false;
  have_control_ = true;
  last_pose_ = pose_map;
  if (grid_.empty()) return {};
  const double half_length = 0.5 * core_.robot.length_m, half_width = core_.robot.half_width_m();
  grid_.mark_footprint_free(pose_map, half_length - grid_.cell_m(), half_width - grid_.cell_m());
  if (state_ != ExplorerState::kExploring || !has_line_) return {};

  // Eq. 4 on the line, heading towards the gap.
  const Vec2 p = pose_map.position();
  const double s = choose_direction_sign(line_, p, target_map_ - line_.point_map);
  const Vec2 field = guiding_vector(line_, p, s, config_.k_e);
  const double error = wrap_angle(std::atan2(field.y(), field.x()) - pose_map.yaw_rad);
  const JoystickPercent j = bang_bang(error, config_);
  joystick_ = j;
  WheelCommand cmd{j.forward / 100.0 * core_.robot.max_speed_mps,
                   j.turn / 100.0 * core_.robot.max_turn_rate_radps};
  cmd = saturate_skid_steer(cmd, core_.robot, core_.control.track_width_m);
  safety_.gather(pose_map, grid_);
  const SafetyVerdict safe = safety_.filter(cmd, pose_map, true);
  const bool held =
      std::abs(safe.command.linear_mps) < 1e-3 && std::abs(safe.command.angular_radps) < 0.05;
  if (!held) {
    blocked_since_s_ = -1.0;
  } else if (blocked_since_s_ < 0.0) {
    blocked_since_s_ = time_s;
  } else if (time_s - blocked_since_s_ > config_.blocked_to_stuck_s) {
    state_ = ExplorerState::kStuck;  // no passable gap: a person drives
    return {};
  }
  return safe.command;
}

std::string GapFollower::stuck_reason() const {
  return state_ == ExplorerState::kStuck ? "no_passable_gap" : "";
}

void GapFollower::take_manual() {
  state_ = ExplorerState::kManual;
}

void GapFollower::hand_back() {
  state_ = ExplorerState::kExploring;
  has_line_ = false;  // steer again from the next frame
  blocked_since_s_ = -1.0;
}

}  // namespace rb5::baselines
