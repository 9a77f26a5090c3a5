#include "ros/node_diagnostics.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace rb5::ros1 {
namespace {

using diagnostic_msgs::DiagnosticStatus;

void add(DiagnosticStatus& s, const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  kv.value = value;
  s.values.push_back(kv);
}

std::string num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", v);
  return text;
}

DiagnosticStatus status(const std::string& name, std::uint8_t level, const std::string& message) {
  DiagnosticStatus s;
  s.name = "rb5: " + name;
  s.hardware_id = "rb5";
  s.level = level;
  s.message = message;
  return s;
}

DiagnosticStatus camera_status(const SourceCounters& c, const ProblemLog& problems,
                               const NodeTimings& t) {
  const std::size_t bad = c.frames_refused;
  DiagnosticStatus s = status("camera", bad > 0 ? DiagnosticStatus::WARN : DiagnosticStatus::OK,
                              bad > 0 ? std::to_string(bad) + " frames refused" : "ok");
  if (c.frames_accepted == 0) {
    s.level = DiagnosticStatus::ERROR;
    s.message = "no frame planned on yet";
  }
  add(s, "frames_in", std::to_string(c.frames_in));
  add(s, "frames_accepted", std::to_string(c.frames_accepted));
  add(s, "frames_refused", std::to_string(c.frames_refused));
  add(s, "frames_replaced", std::to_string(c.frames_replaced));
  add(s, "conversion_ms_mean", num(t.conversion.mean()));
  add(s, "tf_lookup_ms_mean", num(t.resolve.mean()));
  for (const auto& [kind, e] : problems.entries()) {
    add(s, "problem." + kind, std::to_string(e.count) + " x, latest: " + e.latest);
  }
  return s;
}

}  // namespace

diagnostic_msgs::DiagnosticArray node_diagnostics(
    const robot::RobotRuntime& runtime, const SourceCounters& sources, const ProblemLog& problems,
    const NodeTimings& timings, radio::TeleopMode ros_teleop, const robot::MotorOutput& motors,
    const ros::Time& stamp) {
  diagnostic_msgs::DiagnosticArray array;
  array.header.stamp = stamp;
  array.status.push_back(camera_status(sources, problems, timings));

  const auto& pose = runtime.latest_pose();
  DiagnosticStatus p = status("pose", pose ? DiagnosticStatus::OK : DiagnosticStatus::ERROR,
                              pose ? "ok" : "no tf pose yet");
  if (pose) add(p, "age_s", num(stamp.toSec() - pose->stamp_s));
  add(p, "loop_closures", std::to_string(runtime.counters().loop_closures));
  array.status.push_back(p);

  const bool up = motors.link_up();
  DiagnosticStatus m = status("motor output", up ? DiagnosticStatus::OK : DiagnosticStatus::ERROR,
                              up ? radio::to_string(ros_teleop)
                                 : "link down (no listener on /cmd_vel, or the "
                                   "motor link lost)");
  add(m, "driver", robot::to_string(runtime.driver()));
  add(m, "ros_teleop", radio::to_string(ros_teleop));
  add(m, "link_up", up ? "true" : "false");
  add(m, "battery_v", std::isfinite(motors.battery_v()) ? num(motors.battery_v()) : "unknown");
  add(m, "linear_mps", num(runtime.last_command().linear_mps));
  add(m, "angular_radps", num(runtime.last_command().angular_radps));
  array.status.push_back(m);

  const Explorer& explorer = runtime.explorer();
  const bool stuck = explorer.state() == ExplorerState::kStuck;
  DiagnosticStatus e = status("explorer", stuck ? DiagnosticStatus::WARN : DiagnosticStatus::OK,
                              to_string(explorer.state()));
  add(e, "stuck_reason", to_string(explorer.stuck_reason()));
  add(e, "planning_steps", std::to_string(runtime.counters().planning_steps));
  add(e, "explorer_errors", std::to_string(runtime.counters().explorer_errors));
  add(e, "explored_area_m2", num(explorer.output().explored_area_m2));
  add(e, "planning_step_ms_mean", num(timings.planning_step.mean()));
  add(e, "planning_step_ms_max", num(timings.planning_step.max));
  array.status.push_back(e);
  return array;
}

std::string state_json(const robot::RobotRuntime& runtime, const SourceCounters& sources,
                       radio::TeleopMode ros_teleop, double now_s) {
  const Explorer& explorer = runtime.explorer();
  const auto& c = runtime.counters();
  nlohmann::json j = {{"t_s", now_s},
                      {"driver", robot::to_string(runtime.driver())},
                      {"ros_teleop", radio::to_string(ros_teleop)},
                      {"explorer_state", to_string(explorer.state())},
                      {"stuck_reason", to_string(explorer.stuck_reason())},
                      {"planning_steps", c.planning_steps},
                      {"explored_area_m2", explorer.output().explored_area_m2},
                      {"frames_in", sources.frames_in},
                      {"frames_refused", sources.frames_refused},
                      {"loop_closures", c.loop_closures},
                      {"help_requests", c.help_requests}};
  return j.dump();
}

}  // namespace rb5::ros1
