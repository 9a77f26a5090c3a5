// One range check for every ROS parameter of the rb5 nodes: the error names the node and the
// parameter, e.g. "rb5 ROS node: ~control_rate_hz = 500 is outside [2, 200]".
#pragma once
#include <cstdio>
#include <stdexcept>
#include <string>

namespace rb5::ros1 {

inline void check_param_range(const char* node, const char* name, double value, double lo,
                              double hi) {
  if (value >= lo && value <= hi) return;
  char text[256];
  std::snprintf(text, sizeof text, "%s: ~%s = %g is outside [%g, %g]", node, name, value, lo, hi);
  throw std::invalid_argument(text);
}

}  // namespace rb5::ros1
