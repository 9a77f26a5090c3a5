// The e-stop latch across restarts. The teleoperation state machine takes the latch as plain data
// (TeleopBootState) at start-up; RobotLink reports every change to an EstopLatchStore before it
// acknowledges the command, and EstopLatchFile keeps it in a small text file (the adapter).
#pragma once

#include <string>

#include "radio/teleop_state_machine.hpp"

namespace rb5::radio {

/// Where RobotLink records the latch. save() throws std::runtime_error when it cannot.
class EstopLatchStore {
 public:
  virtual ~EstopLatchStore() = default;
  virtual void save(bool latched) = 0;
};

/// "rb5-estop-latch 1\nlatched 0|1\n", written atomically (temporary file, fsync, rename).
class EstopLatchFile : public EstopLatchStore {
 public:
  explicit EstopLatchFile(std::string path) : path_(std::move(path)) {}
  /// A missing file is a first start (not latched; the robot still boots into hold). A file that
  /// exists but is not a regular file or does not parse throws std::runtime_error naming it:
  /// never guess that an e-stop was released.
  TeleopBootState load() const;
  void save(bool latched) override;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace rb5::radio
