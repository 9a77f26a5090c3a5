// The page's WebSocket messages (JSON text, one object per message), parsed and range-checked
// before anything acts on them. A bad message gets an error naming the field, never a crash.
//   {"type": "drive", "robot": 1, "turn": -100..100, "forward": -100..100}
//   {"type": "take_over" | "hand_back" | "hold" | "estop_release" | "ack_help", "robot": 1}
//   {"type": "take_over", "robot": 1, "force": true}   (take it from another driver)
//   {"type": "estop"}  (every robot)  or  {"type": "estop", "robot": 1}
//   {"type": "position", "robot": 1, "x": metres, "y": metres}   (map frame)
//   {"type": "ping", "t": browser time}
// Any message may carry "id" (a number or string the reply repeats).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace rb5::station {

enum class ClientCommand {
  drive,
  take_over,
  hand_back,
  hold,
  estop,
  estop_release,
  position,
  ack_help,
  ping
};
const char* to_string(ClientCommand command);
/// Everything except ping needs the drive right.
bool needs_drive_right(ClientCommand command);

/// Longest message the station reads (bigger ones are refused before parsing).
inline constexpr std::size_t kMaxClientMessageBytes = 4096;

struct ClientMessage {
  ClientCommand command = ClientCommand::ping;
  std::optional<int> robot;  ///< required except for estop (all robots) and ping
  int turn = 0;
  int forward = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  bool force = false;
  double browser_time = 0.0;  ///< ping, and optionally drive: the page's clock (ms), echoed back
  nlohmann::json id;          ///< null when absent
};

struct ClientMessageResult {
  std::optional<ClientMessage> message;
  std::string error;  ///< names the field when message is empty
  nlohmann::json id;  ///< the request id, if one could be read
};

ClientMessageResult parse_client_message(const std::string& text);

/// At most `max` characters of `text` with everything outside printable ASCII replaced by '?':
/// safe to quote from a request in a JSON reply or the log (a cut UTF-8 sequence would not be).
std::string printable(const std::string& text, std::size_t max = 80);

}  // namespace rb5::station
