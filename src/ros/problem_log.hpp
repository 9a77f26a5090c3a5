// Problems with the incoming data (a bad message, a missing tf, an old frame), reported as ROS
// warnings throttled per kind (a broken driver at 30 Hz must not flood the log) and kept for the
// diagnostics: per kind, how often and the latest message.
#pragma once
#include <cstddef>
#include <map>
#include <string>

namespace rb5::ros1 {

class ProblemLog {
 public:
  /// `throttle_s`: at most one warning per kind this often (wall clock) [s].
  explicit ProblemLog(double throttle_s = 2.0) : throttle_s_(throttle_s) {}

  /// Logs `message` under `kind` (e.g. "depth_image", "tf"): ROS_WARN unless throttled.
  void report(const std::string& kind, const std::string& message);

  struct Entry {
    std::size_t count = 0;
    std::size_t unlogged = 0;  ///< since the last warning printed
    std::string latest;
    double last_logged_wall_s = -1e300;
  };
  const std::map<std::string, Entry>& entries() const { return entries_; }
  std::size_t count(const std::string& kind) const;

 private:
  double throttle_s_;
  std::map<std::string, Entry> entries_;
};

}  // namespace rb5::ros1
