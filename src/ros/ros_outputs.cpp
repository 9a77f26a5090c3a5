#include "ros/ros_outputs.hpp"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Path.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "ros/explorer_messages.hpp"
#include "ros/node_diagnostics.hpp"

namespace rb5::ros1 {

RosOutputs::RosOutputs(ros::NodeHandle& nh, const NodeParams& params, const RobotConfig& robot)
    : params_(params),
      robot_(robot),
      grid_(nh.advertise<nav_msgs::OccupancyGrid>("rb5/explored", 1, /*latch=*/true)),
      markers_(nh.advertise<visualization_msgs::MarkerArray>("rb5/plan_markers", 1)),
      stack_(nh.advertise<nav_msgs::Path>("rb5/coverage_stack", 1, true)),
      state_(nh.advertise<std_msgs::String>("rb5/state", 10, true)),
      phi_(nh.advertise<std_msgs::String>("rb5/chosen_phi", 100)),
      events_(nh.advertise<std_msgs::String>("rb5/events", 100)),
      diag_(nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 10)),
      teleop_(ros_teleop_config(params.teleop_command_lifetime_s, params.teleop_quiet_timeout_s,
                                robot)) {
  if (params_.output == "cmd_vel") {
    // A queue of 10: a lock-step simulator counts every Twist (a stop and a command may come
    // out in one step).
    cmd_vel_.emplace(nh.advertise<geometry_msgs::Twist>(params_.cmd_vel_topic, 10));
  }
  if (params_.lock_step) lock_step_ = nh.advertise<std_msgs::String>("rb5/lock_step", 100);
}

void RosOutputs::attach(ros::NodeHandle& nh, ros::NodeHandle& pnh, robot::RobotRuntime& runtime,
                        robot::EventLog& log, const robot::MotorOutput& motors) {
  runtime_ = &runtime;
  log_ = &log;
  motors_ = &motors;
  // Autonomy drives until a ROS teleop takes over (the state machine itself boots holding).
  teleop_.on_message(radio::ModeCommand{radio::TeleopMode::autonomous}, ros::Time::now().toSec());
  runtime.set_local_teleop(&teleop_);

  subs_.push_back(nh.subscribe<geometry_msgs::Twist>(
      "rb5/teleop/cmd_vel", 10,
      boost::function<void(const geometry_msgs::Twist::ConstPtr&)>(
          [this](const geometry_msgs::Twist::ConstPtr& t) {
            ++teleop_in_;
            const auto drive = drive_from_twist(t->linear.x, t->angular.z, robot_);
            if (!drive) {
              ROS_WARN_THROTTLE(2.0, "rb5: rb5/teleop/cmd_vel is not finite: ignored");
              return;
            }
            teleop_.on_message(*drive, ros::Time::now().toSec());
          })));
  subs_.push_back(nh.subscribe<std_msgs::String>(
      "rb5/teleop/request", 10,
      boost::function<void(const std_msgs::String::ConstPtr&)>(
          [this](const std_msgs::String::ConstPtr& m) {
            ++teleop_in_;
            const auto request = teleop_request_from(m->data);
            if (!request) {
              ROS_WARN_THROTTLE(2.0,
                                "rb5: rb5/teleop/request '%s' is not take_over, hand_back, hold, "
                                "estop or release_estop: ignored",
                                m->data.c_str());
              return;
            }
            on_request(*request, nullptr);
          })));
  for (auto request : {TeleopRequest::kTakeOver, TeleopRequest::kHandBack, TeleopRequest::kHold,
                       TeleopRequest::kEstop, TeleopRequest::kReleaseEstop}) {
    services_.push_back(
        pnh.advertiseService<std_srvs::Trigger::Request, std_srvs::Trigger::Response>(
            to_string(request),
            [this, request](std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
              on_request(request, &res);
              return true;
            }));
  }
}

void RosOutputs::on_request(TeleopRequest request, std_srvs::Trigger::Response* res) {
  const double now_s = ros::Time::now().toSec();
  const radio::AckStatus ack = teleop_.on_message(teleop_message(request), now_s);
  const radio::TeleopMode mode = teleop_.output().mode;
  if (res) {
    res->success = ack == radio::AckStatus::accepted;
    res->message = res->success ? std::string("mode ") + radio::to_string(mode)
                                : std::string("e-stop latched: call release_estop first");
  }
  log_->write(now_s, "ros_teleop",
              {{"requested", to_string(request)},
               {"ack", radio::to_string(ack)},
               {"mode", radio::to_string(mode)}});
}

void RosOutputs::after_step(double now_s, double step_ms, RosInputs& inputs) {
  const robot::RobotRuntime& runtime = *runtime_;
  if (runtime.counters().planning_steps != planned_) {
    planned_ = runtime.counters().planning_steps;
    if (std::isfinite(step_ms)) inputs.timings().planning_step.add(step_ms);
    plan_unpublished_ = true;
  }
  // The explorer is the planning thread's while an update runs: read it in a later step.
  if (runtime.planning_idle()) {
    if (plan_unpublished_) {
      plan_unpublished_ = false;
      publish_plan(now_s, inputs);
    }
    if (now_s >= next_grid_s_) {
      grid_.publish(occupancy_grid(runtime.explorer().explored(), params_.sources.map_frame,
                                   ros::Time(now_s)));
      next_grid_s_ = now_s + params_.grid_period_s;
    }
    if (now_s >= next_state_s_) publish_state(now_s, inputs);
    if (now_s >= next_diag_s_) {
      diag_.publish(node_diagnostics(runtime, inputs.counters(), inputs.problems(),
                                     inputs.timings(), teleop_mode(), *motors_, ros::Time(now_s)));
      next_diag_s_ = now_s + params_.diagnostics_period_s;
    }
  }
  publish_events();
  if (params_.lock_step) publish_lock_step(now_s, inputs);
}

// What a lock-step simulator waits for: the node has stepped at `t_s` having taken `frames_in`
// frames, `teleop_in` teleop messages and tf up to `tf_s`. It carries what the simulator acts on
// next, which on their own topics could arrive after it: the last Twist put out on /cmd_vel
// (the `cmd_out`-th) and the help requests so far.
void RosOutputs::publish_lock_step(double now_s, const RosInputs& inputs) {
  const nlohmann::json j = {{"t_s", now_s},
                            {"frames_in", inputs.counters().frames_in},
                            {"teleop_in", teleop_in_},
                            {"tf_s", inputs.latest_pose_stamp_s()},
                            {"cmd_out", cmd_vel_ ? cmd_vel_->published() : 0},
                            {"linear_mps", cmd_vel_ ? cmd_vel_->last().linear_mps : 0.0},
                            {"angular_radps", cmd_vel_ ? cmd_vel_->last().angular_radps : 0.0},
                            {"help_requests", runtime_->counters().help_requests}};
  std::string text = j.dump();
  if (text == last_lock_step_) return;
  std_msgs::String msg;
  msg.data = text;
  lock_step_.publish(msg);
  last_lock_step_ = std::move(text);
}

void RosOutputs::publish_plan(double now_s, const RosInputs& inputs) {
  const Explorer& explorer = runtime_->explorer();
  const ros::Time stamp(now_s);
  markers_.publish(plan_markers(explorer, params_.sources.map_frame, stamp));
  stack_.publish(coverage_stack_path(explorer.coverage_stack(), params_.sources.map_frame, stamp));
  if (explorer.output().new_phi) {
    std_msgs::String msg;
    char head[64];
    std::snprintf(head, sizeof head, "%.3f ", inputs.last_stamp_s());
    msg.data = head + describe(explorer.output().phi);
    phi_.publish(msg);
  }
  publish_state(now_s, inputs);
}

void RosOutputs::publish_state(double now_s, const RosInputs& inputs) {
  std_msgs::String msg;
  msg.data = state_json(*runtime_, inputs.counters(), teleop_mode(), now_s);
  state_.publish(msg);
  next_state_s_ = now_s + params_.state_period_s;
}

void RosOutputs::publish_events() {
  const std::size_t total = log_->total();
  const auto& recent = log_->recent();
  const std::size_t fresh = std::min(total - events_published_, recent.size());
  for (std::size_t i = recent.size() - fresh; i < recent.size(); ++i) {
    std_msgs::String msg;
    msg.data = recent[i].dump();
    events_.publish(msg);
    if (recent[i].value("event", "") == "help_request")
      ROS_WARN("rb5: help request: %s", msg.data.c_str());
  }
  events_published_ = total;
}

}  // namespace rb5::ros1
