#include "sim/scripted_operator.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace rb5::sim {

WheelCommand to_wheel_command(const JoystickCommand& command, const RobotConfig& robot) {
  const double turn = std::clamp(command.turn, -100, 100) / 100.0;
  const double forward = std::clamp(command.forward, -100, 100) / 100.0;
  return {forward * robot.max_speed_mps, turn * robot.max_turn_rate_radps};
}

namespace {

// The spacing of the poses a command is checked at [s].
constexpr double kCheckStepS = 0.05;

RobotConfig with_margin(RobotConfig robot, double margin_m) {
  robot.length_m += 2.0 * margin_m;
  robot.width_m += 2.0 * margin_m;
  return robot;
}

}  // namespace

ScriptedOperator::ScriptedOperator(const CollisionMap& collision, const ReachableSpace& reachable,
                                   const OperatorConfig& config)
    : collision_(collision),
      careful_(collision, with_margin(collision.robot(), config.safety_margin_m)),
      reachable_(reachable),
      config_(config) {}

bool ScriptedOperator::plan(const Pose2& true_map, const std::vector<std::uint8_t>& seen) {
  const HeightGrid& g = collision_.grid();
  // Where the width fits is the reachable space's own rule (ReachableSpace::fits); the person
  // prefers this much room.
  const double need = collision_.fit_clearance_m() + config_.clearance_margin_m;
  const GridIndex s = g.cell_of(true_map.position());
  if (!g.contains(s.ix, s.iy)) return false;
  std::vector<float> dist(g.size(), std::numeric_limits<float>::infinity());
  std::vector<int> parent(g.size(), -1);
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const int start = static_cast<int>(g.index(s.ix, s.iy));
  dist[static_cast<std::size_t>(start)] = 0.0f;
  open.push({0.0f, start});
  int best_ahead = -1, best_any = -1;
  float any_cost = 0.0f;
  const float res = static_cast<float>(g.resolution_m);
  while (!open.empty()) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[static_cast<std::size_t>(i)]) continue;
    const int ix = i % g.width, iy = i / g.width;
    const auto ui = static_cast<std::size_t>(i);
    if (!seen[ui] && reachable_.free[ui] && reachable_.centre[ui] &&
        (g.centre_of(ix, iy) - true_map.position()).norm() >= config_.min_target_m &&
        collision_.clearance_m(ix, iy) >= config_.target_clearance_m) {
      const Vec2 to = g.centre_of(ix, iy) - true_map.position();
      const double bearing = std::abs(wrap_angle(std::atan2(to.y(), to.x()) - true_map.yaw_rad));
      if (best_any < 0) {
        best_any = i;
        any_cost = d;
      }
      if (bearing <= config_.ahead_half_angle_rad) {
        best_ahead = i;
        break;
      }
    }
    // A place ahead (through the hard spot) is preferred, but not at more than 3 m extra: the
    // person helps locally.
    if (best_any >= 0 && d > any_cost + 3.0f) break;

    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int nx = ix + dx, ny = iy + dy;
        if (!g.contains(nx, ny) || collision_.blocked(nx, ny)) continue;
        // The start cell may be tight (the robot is stuck in a tight spot): let it leave.
        const double clearance_m = collision_.clearance_m(nx, ny);
        if (!reachable_.fits[static_cast<std::size_t>(g.index(nx, ny))] && d > 0.5f) continue;
        const int j = static_cast<int>(g.index(nx, ny));
        // Prefer the middle of passages (as a person does): steps near walls cost more, and a
        // passage the robot only just fits (it may have driven itself in there) costs much more
        // but is not refused: a careful person takes the robot out the way it came.
        const double room = std::max(0.0, 0.8 - clearance_m) / 0.8;
        const double tight = clearance_m < need ? config_.tight_passage_cost_factor : 1.0;
        const float nd = d + res * ((dx != 0 && dy != 0) ? 1.41421356f : 1.0f) *
                                 static_cast<float>((1.0 + 3.0 * room) * tight);
        if (nd < dist[static_cast<std::size_t>(j)]) {
          dist[static_cast<std::size_t>(j)] = nd;
          parent[static_cast<std::size_t>(j)] = i;
          open.push({nd, j});
        }
      }
    }
  }
  const int goal = best_ahead >= 0 ? best_ahead : best_any;
  if (goal < 0) return false;
  std::vector<Vec2> reversed;
  for (int i = goal; i >= 0; i = parent[static_cast<std::size_t>(i)]) {
    reversed.push_back(g.centre_of(i % g.width, i / g.width));
  }
  path_map_.assign(reversed.rbegin(), reversed.rend());
  // A person helps locally: at most max_drive_m of the way, then hands back.
  double length = 0.0;
  for (std::size_t k = 1; k < path_map_.size(); ++k) {
    length += (path_map_[k] - path_map_[k - 1]).norm();
    if (length > config_.max_drive_m) {
      path_map_.resize(k + 1);
      break;
    }
  }
  return path_map_.size() >= 2;
}

bool ScriptedOperator::begin(const Pose2& true_map, const std::vector<std::uint8_t>& seen,
                             double time_s) {
  path_map_.clear();
  progress_ = 0;
  gave_up_ = false;
  driven_m_ = 0.0;
  last_position_ = true_map.position();
  started_s_ = time_s;
  next_command_s_ = time_s;
  current_ = {};
  backing_until_s_ = -1.0;
  escapes_.clear();
  done_ = !plan(true_map, seen);
  return !done_;
}

bool ScriptedOperator::safe(const Pose2& true_map, const JoystickCommand& from,
                            const JoystickCommand& command, const CollisionMap& map,
                            double horizon_s, Pose2* end_map) const {
  // A careful person looks ahead: the poses over the horizon of this command as the body
  // follows it from the last command, under its acceleration limits (it coasts after a change),
  // every kCheckStepS (at most 2.5 cm of travel and 0.04 rad of turn apart, so that the samples
  // do not straddle the corner of a cell).
  const RobotConfig& robot = collision_.robot();
  const WheelCommand want = to_wheel_command(command, robot);
  const WheelCommand start = to_wheel_command(from, robot);
  double v = start.linear_mps, w = start.angular_radps;
  const double dv = robot.max_accel_mps2 * kCheckStepS;
  const double dw = robot.max_turn_accel_radps2 * kCheckStepS;
  Pose2 p = true_map;
  const int steps = static_cast<int>(std::ceil(horizon_s / kCheckStepS));
  for (int k = 0; k < steps; ++k) {
    v = std::clamp(want.linear_mps, v - dv, v + dv);
    w = std::clamp(want.angular_radps, w - dw, w + dw);
    p.x_m += kCheckStepS * v * std::cos(p.yaw_rad);
    p.y_m += kCheckStepS * v * std::sin(p.yaw_rad);
    p.yaw_rad = wrap_angle(p.yaw_rad + kCheckStepS * w);
    if (map.collides(p)) return false;
  }
  if (end_map != nullptr) *end_map = p;
  return true;
}

bool ScriptedOperator::escape(const Pose2& true_map, const JoystickCommand& sent, int toward,
                              const CollisionMap& map, bool straight_only, double time_s) {
  // A person who cannot make the wanted move backs off (or pulls forward), turning towards the
  // wanted heading or not, as far as it takes to get room: the move that leaves the footprint's
  // centre farthest from what blocks it (towards the middle of the passage, where the body can
  // turn). A move made from here before brought the robot back here (it failed), so it is not
  // made again; the others are, longer ones too. Without this the first safe move (1 s straight
  // back) and the next (1 s straight on) alternated for the whole take-over.
  const JoystickCommand moves[] = {{toward, -20}, {0, -20},     {-toward, -20},
                                   {0, 20},       {toward, 20}, {-toward, 20}};
  const auto tried_here = [&](const JoystickCommand& move, int length) {
    return std::any_of(escapes_.begin(), escapes_.end(), [&](const Escape& e) {
      return e.move == move && e.length == length &&
             (e.from_map.position() - true_map.position()).norm() <= config_.escape_memory_m &&
             std::abs(wrap_angle(e.from_map.yaw_rad - true_map.yaw_rad)) <=
                 config_.escape_memory_rad;
    });
  };
  double best_room_m = -1.0;
  Escape best;
  for (int length = 1; length <= std::max(1, config_.escape_lengths); ++length) {
    const double hold_s = length * config_.back_off_s;
    for (const JoystickCommand& move : moves) {
      if ((straight_only && move.turn != 0) || tried_here(move, length)) continue;
      Pose2 end;
      if (!safe(true_map, sent, move, map,
                std::max(config_.lookahead_s, hold_s + config_.command_period_s), &end)) {
        continue;
      }
      const double room_m = map.clearance_m(end.position());
      if (room_m > best_room_m + 1e-6) {
        best_room_m = room_m;
        best = {true_map, move, length};
      }
    }
  }
  if (best_room_m < 0.0) return false;
  escapes_.push_back(best);
  current_ = best.move;
  backing_until_s_ = time_s + best.length * config_.back_off_s;
  backing_map_ = &map;
  return true;
}

JoystickCommand ScriptedOperator::step(const Pose2& true_map, double time_s) {
  if (done_) return {};
  driven_m_ += (true_map.position() - last_position_).norm();
  last_position_ = true_map.position();
  if (time_s - started_s_ > config_.max_time_s) {
    done_ = true;
    gave_up_ = true;
    return {};
  }
  if (time_s + 1e-9 < next_command_s_) return current_;
  next_command_s_ = time_s + config_.command_period_s;
  // Progress along the path: the nearest path point ahead of the last one.
  const Vec2 p = true_map.position();
  std::size_t best = progress_;
  double best_d = std::numeric_limits<double>::max();
  for (std::size_t k = progress_; k < std::min(path_map_.size(), progress_ + 40); ++k) {
    const double d = (path_map_[k] - p).norm();
    if (d < best_d) {
      best_d = d;
      best = k;
    }
  }
  progress_ = best;
  if ((path_map_.back() - p).norm() < config_.goal_tolerance_m) {
    done_ = true;
    current_ = {};
    return current_;
  }
  if (time_s < backing_until_s_) {
    // Still backing off, as long as the rest of it (and stopping after) stays clear: a back-off
    // held unchecked for longer than it was checked drove the footprint into the wall behind.
    if (backing_map_ != nullptr && safe(true_map, current_, current_, *backing_map_,
                                        backing_until_s_ - time_s + config_.command_period_s)) {
      return current_;
    }
    backing_until_s_ = -1.0;
  }
  // Stanley-like steering: the path's direction a little ahead, corrected by the cross-track
  // error (positive = the robot is left of the path).
  const std::size_t ahead = std::min(path_map_.size() - 1, progress_ + 6);
  const std::size_t from = progress_ == ahead && progress_ > 0 ? progress_ - 1 : progress_;
  const Vec2 tangent = (path_map_[ahead] - path_map_[from]).normalized();
  const Vec2 off = p - path_map_[from];
  const double cross = tangent.x() * off.y() - tangent.y() * off.x();
  const double desired =
      std::atan2(tangent.y(), tangent.x()) - std::atan(config_.cross_track_gain_per_m * cross);
  const double error = wrap_angle(desired - true_map.yaw_rad);
  JoystickCommand want;
  if (std::abs(error) > config_.turn_in_place_above_rad) {
    want = {error > 0 ? config_.turn_in_place : -config_.turn_in_place, 0};
  } else {
    const int turn = static_cast<int>(std::lround(std::clamp(2.0 * error, -1.0, 1.0) * 60.0));
    const double slow = 1.0 - std::abs(error) / (2.0 * config_.turn_in_place_above_rad);
    want = {turn, static_cast<int>(std::lround(config_.cruise_forward * slow))};
  }
  // Check before sending; fall back to gentler commands, else stop.
  const JoystickCommand options[] = {
      want, {want.turn, want.forward / 2}, {want.turn, 0}, {0, want.forward / 2}};
  const JoystickCommand sent = current_;
  current_ = {};
  // With the margin first; when the robot is already that close (it touched something), without
  // it, so that it can still be moved away: then only straight, since a turn's path is the
  // uncertain one (the body turns 7-17 % less than commanded and sweeps its corners sideways),
  // and without the margin there is no room for that: such a turn drove into the wall.
  for (const CollisionMap* map : {static_cast<const CollisionMap*>(&careful_), &collision_}) {
    const bool straight_only = map == &collision_;
    for (const JoystickCommand& c : options) {
      if ((c.turn != 0 || c.forward != 0) && !(straight_only && c.turn != 0) &&
          safe(true_map, sent, c, *map, config_.lookahead_s)) {
        current_ = c;
        return current_;
      }
    }
    // Blocked: back off (or, wedged from behind, pull forward) and approach again (the steering
    // then has room). Backing up while turning towards the wanted heading is the three-point
    // turn a person makes where there is no room to turn in place.
    if (escape(true_map, sent, error > 0.0 ? 20 : -20, *map, straight_only, time_s)) {
      return current_;
    }
  }
  return current_;
}

}  // namespace rb5::sim
