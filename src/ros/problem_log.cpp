#include "ros/problem_log.hpp"

#include <ros/console.h>
#include <ros/time.h>

namespace rb5::ros1 {

void ProblemLog::report(const std::string& kind, const std::string& message) {
  Entry& e = entries_[kind];
  ++e.count;
  e.latest = message;
  const double now = ros::WallTime::now().toSec();
  if (now - e.last_logged_wall_s < throttle_s_) {
    ++e.unlogged;
    return;
  }
  if (e.unlogged > 0) {
    ROS_WARN("rb5: %s: %s (and %zu more since the last warning)", kind.c_str(), message.c_str(),
             e.unlogged);
  } else {
    ROS_WARN("rb5: %s: %s", kind.c_str(), message.c_str());
  }
  e.unlogged = 0;
  e.last_logged_wall_s = now;
}

std::size_t ProblemLog::count(const std::string& kind) const {
  const auto it = entries_.find(kind);
  return it == entries_.end() ? 0 : it->second.count;
}

}  // namespace rb5::ros1
