// The runtime's wheel command as geometry_msgs/Twist on /cmd_vel, for robots whose base is driven
// by another controller (REP-105 base_link: linear.x forward, angular.z counter-clockwise). The
// base controller must stop by itself when /cmd_vel stops coming (as ROS base drivers do with
// their cmd_vel timeout); stop() publishes a zero twist at once.
#pragma once
#include <geometry_msgs/Twist.h>
#include <ros/publisher.h>

#include <cstddef>
#include <limits>

#include "robot/motor_output.hpp"

namespace rb5::ros1 {

inline geometry_msgs::Twist twist_of(const WheelCommand& c) {
  geometry_msgs::Twist t;
  t.linear.x = c.linear_mps;
  t.angular.z = c.angular_radps;
  return t;
}

class CmdVelOutput : public robot::MotorOutput {
 public:
  explicit CmdVelOutput(ros::Publisher publisher) : publisher_(std::move(publisher)) {}
  void command(const WheelCommand& command) override {
    publisher_.publish(twist_of(command));
    last_ = command;
    ++published_;
  }
  void stop() override {
    publisher_.publish(geometry_msgs::Twist());
    last_ = WheelCommand{};
    ++published_;
  }
  /// Twists published so far, and the last one (rb5/lock_step repeats it).
  std::size_t published() const { return published_; }
  const WheelCommand& last() const { return last_; }
  void service(std::chrono::milliseconds) override {}
  bool link_up() const override { return publisher_.getNumSubscribers() > 0; }
  double battery_v() const override { return std::numeric_limits<double>::quiet_NaN(); }

 private:
  ros::Publisher publisher_;
  std::size_t published_ = 0;
  WheelCommand last_;
};

}  // namespace rb5::ros1
