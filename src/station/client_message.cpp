#include "station/client_message.hpp"

#include <algorithm>
#include <cmath>

namespace rb5::station {
namespace {

using nlohmann::json;

/// Map coordinates fit the position message's int16 in 2 cm (docs/radio-protocol.md).
constexpr double kMaxPositionM = 655.0;

struct Named {
  const char* name;
  ClientCommand command;
};
constexpr Named kCommands[] = {
    {"drive", ClientCommand::drive},         {"take_over", ClientCommand::take_over},
    {"hand_back", ClientCommand::hand_back}, {"hold", ClientCommand::hold},
    {"estop", ClientCommand::estop},         {"estop_release", ClientCommand::estop_release},
    {"position", ClientCommand::position},   {"ack_help", ClientCommand::ack_help},
    {"ping", ClientCommand::ping},
};

/// An integer field in [lo, hi]; error names it.
std::optional<int> int_field(const json& j, const char* name, int lo, int hi, std::string& error) {
  const auto it = j.find(name);
  if (it == j.end()) {
    error = std::string("'") + name + "' is missing";
    return std::nullopt;
  }
  if (!it->is_number_integer()) {
    error = std::string("'") + name + "' must be an integer";
    return std::nullopt;
  }
  // An unsigned value above INT64_MAX must not wrap into the range (2^64 - 1 is not -1).
  const bool too_big = it->is_number_unsigned() &&
                       it->get<std::uint64_t>() > static_cast<std::uint64_t>(std::max(hi, 0));
  const auto v = too_big ? std::int64_t{hi} + 1 : it->get<std::int64_t>();
  if (v < lo || v > hi) {
    error = std::string("'") + name + "' " + it->dump() + " is outside " + std::to_string(lo) +
            ".." + std::to_string(hi);
    return std::nullopt;
  }
  return static_cast<int>(v);
}

std::optional<double> number_field(const json& j, const char* name, double limit,
                                   std::string& error) {
  const auto it = j.find(name);
  if (it == j.end()) {
    error = std::string("'") + name + "' is missing";
    return std::nullopt;
  }
  if (!it->is_number() || !std::isfinite(it->get<double>()) ||
      std::abs(it->get<double>()) > limit) {
    error = std::string("'") + name + "' must be a finite number within +-" +
            std::to_string(static_cast<int>(limit));
    return std::nullopt;
  }
  return it->get<double>();
}

}  // namespace

std::string printable(const std::string& text, std::size_t max) {
  std::string out = text.substr(0, max);
  for (char& c : out)
    if (c < 0x20 || c > 0x7e) c = '?';
  return out;
}

const char* to_string(ClientCommand command) {
  for (const auto& n : kCommands)
    if (n.command == command) return n.name;
  return "?";
}

bool needs_drive_right(ClientCommand command) {
  return command != ClientCommand::ping;
}

ClientMessageResult parse_client_message(const std::string& text) {
  ClientMessageResult out;
  if (text.size() > kMaxClientMessageBytes) {
    out.error = "message of " + std::to_string(text.size()) + " bytes is over the limit of " +
                std::to_string(kMaxClientMessageBytes);
    return out;
  }
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    out.error = "not JSON";
    return out;
  }
  if (!j.is_object()) {
    out.error = "must be a JSON object";
    return out;
  }
  if (auto id = j.find("id"); id != j.end()) {
    if (id->is_number() || (id->is_string() && id->get_ref<const std::string&>().size() <= 64))
      out.id = *id;
    else {
      out.error = "'id' must be a number or a string of up to 64 characters";
      return out;
    }
  }
  const auto type = j.find("type");
  if (type == j.end() || !type->is_string()) {
    out.error = "'type' is missing or not a string";
    return out;
  }
  ClientMessage m;
  bool known = false;
  for (const auto& n : kCommands) {
    if (type->get_ref<const std::string&>() == n.name) {
      m.command = n.command;
      known = true;
    }
  }
  if (!known) {
    out.error = "unknown type '" + printable(type->get<std::string>(), 40) + "'";
    return out;
  }
  std::string& error = out.error;
  const bool robot_optional = m.command == ClientCommand::estop || m.command == ClientCommand::ping;
  if (!robot_optional || j.contains("robot")) {
    m.robot = int_field(j, "robot", 0, 255, error);
    if (!m.robot) return out;
  }
  if (m.command == ClientCommand::drive) {
    auto turn = int_field(j, "turn", -100, 100, error);
    if (!turn) return out;
    auto forward = int_field(j, "forward", -100, 100, error);
    if (!forward) return out;
    m.turn = *turn;
    m.forward = *forward;
  }
  if (m.command == ClientCommand::position) {
    auto x = number_field(j, "x", kMaxPositionM, error);
    if (!x) return out;
    auto y = number_field(j, "y", kMaxPositionM, error);
    if (!y) return out;
    m.x_m = *x;
    m.y_m = *y;
  }
  if (auto f = j.find("force"); f != j.end()) {
    if (!f->is_boolean()) {
      error = "'force' must be true or false";
      return out;
    }
    m.force = f->get<bool>();
  }
  if (j.contains("t")) {
    auto t = number_field(j, "t", 1e15, error);
    if (!t) return out;
    m.browser_time = *t;
  }
  m.id = out.id;
  out.message = std::move(m);
  return out;
}

}  // namespace rb5::station
