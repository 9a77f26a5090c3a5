// The frame-input rule both baselines share: a non-finite pose or time, or a time before the
// previous frame's, is refused (std::invalid_argument naming the planner) before any state changes.
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/geometry.hpp"

namespace rb5::baselines {

class FrameInputCheck {
 public:
  void check(const char* who, const Pose2& pose_map, double time_s) {
    if (!pose_map.is_finite() || !std::isfinite(time_s)) {
      throw std::invalid_argument(std::string(who) + "::update: non-finite pose or time");
    }
    if (have_frame_ && time_s < last_s_) {
      throw std::invalid_argument(std::string(who) + "::update: time_s " + std::to_string(time_s) +
                                  " is before the previous frame's " + std::to_string(last_s_));
    }
    have_frame_ = true;
    last_s_ = time_s;
  }

 private:
  bool have_frame_ = false;
  double last_s_ = 0.0;
};

}  // namespace rb5::baselines
