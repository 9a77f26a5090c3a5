// The rb5 node's health for other nodes and people: diagnostic_msgs statuses (camera, pose,
// motor output, explorer) and a one-line JSON state (who drives, the explorer's state, the
// counters), plus the per-frame cost the node adds to the core's (wall clock means).
#pragma once
#include <diagnostic_msgs/DiagnosticArray.h>

#include <cstddef>
#include <string>

#include "radio/messages.hpp"
#include "robot/robot_runtime.hpp"
#include "ros/problem_log.hpp"
#include "ros/ros_sources.hpp"

namespace rb5::ros1 {

struct RunningMean {
  std::size_t count = 0;
  double sum = 0.0;
  double max = 0.0;
  void add(double v) {
    ++count;
    sum += v;
    if (v > max) max = v;
  }
  double mean() const { return count == 0 ? 0.0 : sum / static_cast<double>(count); }
};

/// Wall-clock cost per frame [ms]: the message conversion (callback), the tf look-up at the
/// frame's stamp, and the runtime step that planned (the core's explorer update inside it).
struct NodeTimings {
  RunningMean conversion;
  RunningMean resolve;
  RunningMean planning_step;
};

/// `ros_teleop`: the mode of the ROS-side teleop; `motors`: the motor output (link, battery).
diagnostic_msgs::DiagnosticArray node_diagnostics(
    const robot::RobotRuntime& runtime, const SourceCounters& sources, const ProblemLog& problems,
    const NodeTimings& timings, radio::TeleopMode ros_teleop, const robot::MotorOutput& motors,
    const ros::Time& stamp);

/// {"t_s", "driver", "ros_teleop", "explorer_state", "stuck_reason", "planning_steps",
///  "explored_area_m2", "frames_in", "frames_refused", "loop_closures", "help_requests"}.
std::string state_json(const robot::RobotRuntime& runtime, const SourceCounters& sources,
                       radio::TeleopMode ros_teleop, double now_s);

}  // namespace rb5::ros1
