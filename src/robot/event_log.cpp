#include "robot/event_log.hpp"

#include <algorithm>

namespace rb5::robot {

void EventLog::write(double t_s, const std::string& event, nlohmann::json fields) {
  nlohmann::json line = {{"t_s", t_s}, {"event", event}};
  if (fields.is_object()) line.update(fields);
  if (out_) {
    // NaN in a field (a pose a source lost) is written as null by nlohmann: still valid JSON.
    *out_ << line.dump() << '\n';
    out_->flush();
  }
  ++total_;
  if (keep_ == 0) return;
  if (recent_.size() == keep_) recent_.erase(recent_.begin());
  recent_.push_back(std::move(line));
}

std::size_t EventLog::count(const std::string& event) const {
  return static_cast<std::size_t>(std::count_if(
      recent_.begin(), recent_.end(), [&](const auto& e) { return e["event"] == event; }));
}

}  // namespace rb5::robot
