// The rb5 node's ROS-side teleoperation (services ~take_over, ~hand_back, ~hold, ~estop,
// ~release_estop and the topic rb5/teleop/cmd_vel) as the messages the LoRa base station sends:
// they drive a radio::TeleopStateMachine that the robot runtime uses as its local teleop source
// (RobotRuntime::set_local_teleop). So a ROS take-over is the LoRa take-over with its safety:
// the explorer goes into Manual, the person's command expires (drive_timeout_s), a quiet teleop
// means hold (link_timeout_s), the e-stop latches until released, the command is mapped and
// clamped as a joystick's; a hand-back resumes autonomy from the new pose. No ROS types here.
#pragma once
#include <optional>
#include <string_view>

#include "common/robot_config.hpp"
#include "radio/messages.hpp"
#include "radio/teleop_state_machine.hpp"

namespace rb5::ros1 {

enum class TeleopRequest { kTakeOver, kHandBack, kHold, kEstop, kReleaseEstop };
const char* to_string(TeleopRequest request);
/// The request a name (to_string's: "take_over", ...) stands for; nullopt for any other text.
/// The topic rb5/teleop/request carries these names: a rosbag records it, not a service call.
std::optional<TeleopRequest> teleop_request_from(std::string_view name);

/// The base station's message for a request.
radio::Message teleop_message(TeleopRequest request);

/// A teleop Twist (base_link: forward m/s, counter-clockwise rad/s) as the joystick command that
/// gives it: percent of the robot's top speed and turn rate, rounded, clamped to +-100 (a
/// joystick's turn > 0 is to the right). nullopt when a value is not finite.
std::optional<radio::DriveCommand> drive_from_twist(double linear_mps, double angular_radps,
                                                    const RobotConfig& robot);

/// The state machine for the ROS side: a teleop Twist expires after `command_lifetime_s`, manual
/// mode with nothing heard for `quiet_timeout_s` holds (ranges: NodeParams, validated there).
radio::TeleopConfig ros_teleop_config(double command_lifetime_s, double quiet_timeout_s,
                                      const RobotConfig& robot);

}  // namespace rb5::ros1
