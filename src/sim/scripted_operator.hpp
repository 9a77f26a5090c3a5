// The remote person, scripted: when the explorer is stuck and asks for help, it looks at the true
// map (as a person looks at the camera view and the map), plans a collision-free path for the
// footprint to the nearest not-yet-seen reachable place ahead (through the hard spot), and drives
// it there slowly with the joystick commands a person sends over LoRa (turn and forward, each
// -100..100, at the radio's command rate), checking each command against the true map before
// sending it. Then it hands control back.
#pragma once

#include <cstdint>
#include <vector>

#include "common/geometry.hpp"
#include "common/robot_config.hpp"
#include "common/wheel_command.hpp"
#include "sim/collision_map.hpp"
#include "sim/reachable_space.hpp"

namespace rb5::sim {

/// A joystick command as the base station sends it: turn > 0 turns left, forward > 0 drives
/// forward; each in -100..100 (percent of the robot's top turn rate / speed).
struct JoystickCommand {
  int turn = 0;
  int forward = 0;
  bool operator==(const JoystickCommand&) const = default;
};

/// What the robot does with a joystick command.
WheelCommand to_wheel_command(const JoystickCommand& command, const RobotConfig& robot);

struct OperatorConfig {
  double clearance_margin_m =
      0.03;  ///< the path keeps fit_clearance_m() + this from blocking cells
  /// Cost per metre of path through a passage with less than that (but at least half the
  /// robot's width: where it fits) relative to a roomy one, >= 1.
  double tight_passage_cost_factor = 20.0;
  double safety_margin_m = 0.02;  ///< commands are checked with the footprint grown by this [m]
  int cruise_forward = 35;        ///< careful: 35 % of top speed
  int turn_in_place = 45;         ///< percent of the top turn rate when turning in place
  double turn_in_place_above_rad = 0.45;  ///< heading error above which it turns in place
  double cross_track_gain_per_m = 3.0;    ///< steering toward the path: atan(gain * offset)
  double goal_tolerance_m = 0.2;
  double command_period_s = 0.2;  ///< joystick updates over LoRa (5 Hz)
  double lookahead_s = 0.8;       ///< each command is checked this far ahead [s], > 0
  double back_off_s = 1.0;        ///< a back-off lasts this long, re-checked every command [s]
  /// Blocked, the person escapes with the back-off (or pull-forward, each straight or turning
  /// either way) lasting back_off_s times 1..this that leaves the most room, >= 1.
  int escape_lengths = 3;
  /// An escape begun within this of where an earlier one began (and failed: the robot is back)
  /// is not made again [m], [rad].
  double escape_memory_m = 0.05;
  double escape_memory_rad = 0.1;
  double max_drive_m = 8.0;   ///< drive at most this far along the path, then hand back [m]
  double max_time_s = 180.0;  ///< give up after this long
  double ahead_half_angle_rad = 1.05;  ///< prefer targets within this of the heading (60 deg)
  double min_target_m =
      3.0;  ///< targets at least this far away (straight line) get past the hard spot
  /// The target must be roomy (clearance from blocking cells, so the planner can work there) [m].
  double target_clearance_m = 0.65;
};

class ScriptedOperator {
 public:
  ScriptedOperator(const CollisionMap& collision, const ReachableSpace& reachable,
                   const OperatorConfig& config);

  /// Takes over at the true pose: plans to the nearest unseen reachable place (`seen` per cell).
  /// False when there is nowhere left to go (everything reachable is seen).
  bool begin(const Pose2& true_map, const std::vector<std::uint8_t>& seen, double time_s);
  /// The joystick command for now (call at the control rate; it changes at command_period_s).
  JoystickCommand step(const Pose2& true_map, double time_s);
  /// The target is reached, or the time is up: hand control back.
  bool done() const { return done_; }
  bool gave_up() const { return gave_up_; }
  const std::vector<Vec2>& path_map() const { return path_map_; }
  double driven_m() const { return driven_m_; }

 private:
  bool plan(const Pose2& true_map, const std::vector<std::uint8_t>& seen);
  /// True when `command`, sent after `from` (the body is still moving as that one asked), keeps
  /// the footprint of `map` clear for horizon_s.
  bool safe(const Pose2& true_map, const JoystickCommand& from, const JoystickCommand& command,
            const CollisionMap& map, double horizon_s, Pose2* end_map = nullptr) const;
  /// Blocked: the escape move (and its length) to make from here on `map`, recorded as tried;
  /// false when none is safe. `toward` is the turn towards the wanted heading.
  bool escape(const Pose2& true_map, const JoystickCommand& sent, int toward,
              const CollisionMap& map, bool straight_only, double time_s);

  /// An escape made: where it began and what it was.
  struct Escape {
    Pose2 from_map;
    JoystickCommand move;
    int length = 1;
  };

  const CollisionMap& collision_;
  CollisionMap careful_;  ///< the footprint grown by safety_margin_m, for checking commands
  const ReachableSpace& reachable_;
  OperatorConfig config_;
  std::vector<Vec2> path_map_;
  std::size_t progress_ = 0;
  JoystickCommand current_;
  double next_command_s_ = 0.0;
  double backing_until_s_ = -1.0;
  const CollisionMap* backing_map_ = nullptr;  ///< the map the back-off was checked on
  std::vector<Escape> escapes_;                ///< this take-over's, to not repeat a failed one
  double started_s_ = 0.0;
  bool done_ = true;
  bool gave_up_ = false;
  Vec2 last_position_ = Vec2::Zero();
  double driven_m_ = 0.0;
};

}  // namespace rb5::sim
