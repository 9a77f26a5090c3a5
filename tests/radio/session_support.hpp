// Sessions in tests: fixed nonces (so a test can seal frames with the session key, as only the
// base station could) and a join between an in-process robot and base station.
#pragma once

#include <cstdint>

#include "radio/base_link.hpp"
#include "radio/robot_link.hpp"
#include "radio/session.hpp"
#include "test_support.hpp"

namespace rb5::radio::testing {

inline constexpr std::uint64_t kRobotNonce = 0x5a17c0de00000001ull;
inline constexpr std::uint64_t kBaseNonce = 0xba5e000000000042ull;

/// Returns `first`, then first + 1, ...: a new nonce per join, known to the test.
inline NonceSource counting_nonces(std::uint64_t first) {
  return [next = first]() mutable { return next++; };
}

/// The session key of the n-th join (0-based) with counting_nonces(kRobotNonce / kBaseNonce).
inline Key128 session_key(std::uint8_t robot_id, int robot_join = 0, int base_join = 0) {
  return derive_session_key(test_key(), robot_id, kRobotNonce + robot_join, kBaseNonce + base_join);
}

/// Moves frames between the two links in simulated time until the base station has confirmed a
/// new session (the robot's first frame under the new key). Advances t_s; false after limit_s.
inline bool join_in_process(RobotLink& robot, BaseLink& base, double& t_s, double limit_s = 30.0) {
  const double end_s = t_s + limit_s;
  const int base_sessions = base.stats().sessions;
  for (; t_s < end_s; t_s += 0.001) {
    if (auto up = robot.next_frame(t_s, Telemetry{})) {
      auto in = base.on_frame(*up, t_s);
      if (in.reply) robot.on_frame(*in.reply, t_s);
    }
    if (auto down = base.next_frame(t_s)) {
      auto in = robot.on_frame(*down, t_s);
      if (in.reply) base.on_frame(*in.reply, t_s);
    }
    if (base.stats().sessions > base_sessions && robot.has_session()) return true;
  }
  return false;
}

/// Completes the robot's join by hand, as the base station would with nonce kBaseNonce (the robot
/// must use counting_nonces(kRobotNonce)); frames sealed with session_key(robot_id) then count.
inline void join_by_hand(RobotLink& robot, std::uint8_t robot_id, double t_s) {
  robot.next_frame(t_s, Telemetry{});  // its join request
  const auto accept = seal_join_frame(derive_join_key(test_key(), robot_id), robot_id,
                                      JoinAccept{kBaseNonce}, kRobotNonce, robot.mic_bytes());
  robot.on_frame(accept, t_s);
}

}  // namespace rb5::radio::testing
