// The board's logic, free of Arduino: bytes in, one step() per control tick, PWM pairs and
// STATUS bytes out. The sketch (and the host emulator) supply time, encoder counts and the
// battery voltage, and write the outputs to the pins.
#pragma once

#include <cstddef>
#include <cstdint>

#include "frame_parser.hpp"
#include "motor_mixer.hpp"
#include "protocol.hpp"

namespace rb5::motor {

/// Board thresholds that are not on the wire (firmware constants).
struct Limits {
  std::uint16_t pwm_full = 4096;          ///< always high at analogWriteResolution(12) (1 << bits)
  std::uint16_t battery_low_mv = 22400;   ///< 8S LiFePO4 at 2.8 V/cell
  std::uint16_t battery_high_mv = 29400;  ///< 8S LiFePO4 at 3.675 V/cell (charger on)
  float stall_duty = 0.3f;                ///< a side driven at least this hard...
  std::uint32_t stall_ms = 500;           ///< ...without an encoder count for this long: stall
};

struct BoardInputs {
  std::uint32_t now_ms = 0;  ///< monotonic, wraps modulo 2^32 (millis())
  std::int32_t encoder_left = 0;
  std::int32_t encoder_right = 0;
  std::uint16_t battery_mv = 0;
};

struct MotorOutputs {
  SideDuty duty;  ///< after ramp and watchdog
  DriverPwm pwm{};
};

/// Something worth telling a person (the emulator prints these as JSON lines).
struct Event {
  enum class Type : std::uint8_t {
    kCommand,            ///< a new command is in force (mode, target)
    kWatchdogStop,       ///< the watchdog zeroed the outputs
    kRxError,            ///< a frame was rejected (error, count)
    kConfig,             ///< a CONFIG was accepted
    kConfigRejected,     ///< a CONFIG was refused (reject)
    kDriveUnconfigured,  ///< a drive frame before any CONFIG since boot was ignored (seq)
  };
  Type type = Type::kCommand;
  std::uint32_t time_ms = 0;
  std::uint32_t ms_since_last_valid = 0;      ///< kWatchdogStop
  Mode mode = Mode::kIdle;                    ///< kCommand
  std::uint16_t seq = 0;                      ///< kCommand, kConfig, kConfigRejected
  ConfigReject reject = ConfigReject::kNone;  ///< kConfigRejected
  SideDuty target;                            ///< kCommand
  DecodeResult error = DecodeResult::kOk;     ///< kRxError
  std::uint32_t error_count = 0;              ///< kRxError: errors so far
};

class MotorController {
 public:
  explicit MotorController(const Limits& limits = Limits{});

  /// Bytes from the serial port, as they come. `now_ms` stamps valid frames for the watchdog.
  void receive(const std::uint8_t* bytes, std::size_t size, std::uint32_t now_ms);
  /// One control tick: command lifetime, ramp, mixing, stall detection, STATUS when due.
  void step(const BoardInputs& inputs);

  const MotorOutputs& outputs() const { return outputs_; }
  /// Moves up to `capacity` pending transmit bytes to `out`; returns the count.
  std::size_t read_tx(std::uint8_t* out, std::size_t capacity);
  /// Pops the oldest event; false when there is none.
  bool pop_event(Event& out);

  Mode mode() const { return mode_; }
  const Config& config() const { return config_; }
  const RxCounters& rx_counters() const { return parser_.counters(); }
  std::uint32_t watchdog_trips() const { return watchdog_trips_; }
  /// A CONFIG was accepted since boot (drive frames are ignored before).
  bool configured() const { return configured_; }
  /// Drive frames ignored because no CONFIG had arrived since boot.
  std::uint32_t drives_unconfigured() const { return drives_unconfigured_; }
  /// Heartbeats received (link keep-alive; they never extend a command).
  std::uint32_t heartbeats() const { return heartbeats_; }
  /// When the command in force (a drive or stop frame) arrived.
  std::uint32_t last_valid_ms() const { return last_valid_ms_; }
  /// A drive command is in force or the outputs have not yet reached zero.
  bool moving() const;
  std::uint32_t tx_dropped() const { return tx_dropped_; }
  std::uint32_t events_dropped() const { return events_dropped_; }
  /// The STATUS that would be sent now.
  Status status() const;

 private:
  void handle(const Message& m, std::uint32_t now_ms);
  void handle_config(const Message& m, std::uint32_t now_ms);
  void fade_before_expiry(std::uint32_t since_valid_ms, SideDuty& duty) const;
  void queue_status();
  void push_event(const Event& e);
  void queue_tx(const std::uint8_t* bytes, std::size_t size);
  void update_faults(const BoardInputs& in);

  Limits limits_;
  Config config_;
  FrameParser parser_;

  Mode mode_ = Mode::kIdle;
  // The command in force, fixed when it arrived: a later CONFIG changes neither its target
  // (limits, mixing) nor its lifetime, only the commands after it.
  SideDuty target_;
  std::uint16_t command_lifetime_ms_ = 0;
  std::uint16_t command_fade_ms_ = 0;
  bool stop_immediate_ = false;
  std::uint8_t configs_rejected_ = 0;
  bool configured_ = false;
  std::uint32_t drives_unconfigured_ = 0;
  ConfigReject config_reject_ = ConfigReject::kNone;
  std::uint16_t last_command_seq_ = 0;
  std::uint8_t config_generation_ = 0;

  std::uint32_t last_valid_ms_ = 0;
  bool have_step_ = false;
  std::uint32_t last_step_ms_ = 0;
  std::uint32_t last_status_ms_ = 0;
  std::uint32_t watchdog_trips_ = 0;
  std::uint32_t heartbeats_ = 0;
  std::uint16_t status_seq_ = 0;

  MotorOutputs outputs_;
  BoardInputs last_inputs_;
  std::uint8_t fault_flags_ = 0;
  std::int32_t stall_encoder_[2] = {0, 0};
  std::uint32_t stall_since_ms_[2] = {0, 0};
  bool stall_timing_[2] = {false, false};

  static constexpr std::size_t kTxCapacity = 4 * kMaxWireSize;
  std::uint8_t tx_[kTxCapacity] = {};
  std::size_t tx_head_ = 0;  ///< next byte to send
  std::size_t tx_size_ = 0;
  std::uint32_t tx_dropped_ = 0;

  static constexpr std::size_t kEventCapacity = 16;
  Event events_[kEventCapacity];
  std::size_t event_head_ = 0;
  std::size_t event_size_ = 0;
  std::uint32_t events_dropped_ = 0;
};

}  // namespace rb5::motor
