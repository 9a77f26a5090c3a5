// The robot's event log: one JSON object per line ({"t_s": ..., "event": "...", ...fields}),
// written and flushed as it happens so a crash or power cut loses at most the line in progress.
// State changes, help requests, take-overs, faults and link changes go here.
#pragma once
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace rb5::robot {

class EventLog {
 public:
  /// `out` may be null (events are then only counted and kept in memory up to `keep`).
  explicit EventLog(std::ostream* out, std::size_t keep = 1000) : out_(out), keep_(keep) {}

  void write(double t_s, const std::string& event,
             nlohmann::json fields = nlohmann::json::object());

  /// The most recent events (at most `keep`), oldest first: for tests and the status line.
  const std::vector<nlohmann::json>& recent() const { return recent_; }
  std::size_t count(const std::string& event) const;
  std::size_t total() const { return total_; }

 private:
  std::ostream* out_;
  std::size_t keep_;
  std::vector<nlohmann::json> recent_;
  std::size_t total_ = 0;
};

}  // namespace rb5::robot
