// `rb5 radio`: LoRa link tools. airtime (Semtech's formula), frames (sizes and times on air of
// every frame), keygen (a new link key file), encode / decode (inspect a frame as hex; the key
// given is the frame's key: on the air that is the session key, see docs/radio-protocol.md).
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.hpp"
#include "radio/airtime.hpp"
#include "radio/frame.hpp"
#include "radio/key_file.hpp"
#include "radio/tx_scheduler.hpp"

namespace rb5::cli {
namespace {

using namespace rb5::radio;

struct LoraOptions {
  int sf = 7;
  int bw_khz = 125;
  std::string cr = "4/5";
  int preamble = 8;
  bool no_crc = false;

  void add_to(CLI::App& cmd) {
    cmd.add_option("--sf", sf, "spreading factor 7..12")->check(CLI::Range(7, 12));
    cmd.add_option("--bw", bw_khz, "bandwidth in kHz: 125, 250, 500")
        ->check(CLI::IsMember({125, 250, 500}));
    cmd.add_option("--cr", cr, "coding rate 4/5..4/8")
        ->check(CLI::IsMember({"4/5", "4/6", "4/7", "4/8"}));
    cmd.add_option("--preamble", preamble, "preamble symbols")->check(CLI::Range(6, 65535));
    cmd.add_flag("--no-crc", no_crc, "payload CRC off");
  }
  LoraParams params() const {
    LoraParams p;
    p.spreading_factor = sf;
    p.bandwidth_khz = bw_khz;
    p.coding_rate_denominator = cr.back() - '0';
    p.preamble_symbols = preamble;
    p.crc_on = !no_crc;
    return p;
  }
};

struct FrameOptions {
  std::string key_file;
  int robot_id = 1;
  std::size_t mic_bytes = kLoraMicBytes;
  std::string direction;  // encode: from the type; decode: from the header
};

struct EncodeOptions {
  std::string type;
  int turn = 0, forward = 0;
  std::string mode;  // required for mode; telemetry: autonomous when empty
  double x_m = 0, y_m = 0, yaw_rad = 0;
  int counter_low = 0;
  std::string status = "accepted";
  std::string reason = "stuck";
  std::string activity = "exploring";
  double coverage_percent = 0, battery_v = 0;
  int battery_percent = 0;
  std::uint32_t counter = 0;
};

TeleopMode parse_mode(const std::string& s) {
  for (auto m :
       {TeleopMode::autonomous, TeleopMode::manual, TeleopMode::hold, TeleopMode::emergency_stop})
    if (s == to_string(m)) return m;
  throw std::runtime_error("unknown mode '" + s + "' (autonomous, manual, hold, emergency_stop)");
}

Message build_message(const EncodeOptions& o) {
  if (o.type == "drive") return DriveCommand{o.turn, o.forward};
  if (o.type == "mode") {
    if (o.mode.empty()) throw std::runtime_error("--type mode needs --mode");
    return ModeCommand{parse_mode(o.mode)};
  }
  if (o.type == "position") return PositionCommand{o.x_m, o.y_m};
  if (o.type == "hand_back") return HandBack{};
  if (o.type == "estop_release") return EstopRelease{};
  if (o.type == "ack") {
    for (auto s :
         {AckStatus::accepted, AckStatus::refused_estop_latched, AckStatus::refused_invalid})
      if (o.status == to_string(s)) return Ack{static_cast<std::uint16_t>(o.counter_low), s};
    throw std::runtime_error("unknown ack status '" + o.status + "'");
  }
  if (o.type == "help_request") {
    for (auto r : {HelpReason::stuck, HelpReason::recovery_failed, HelpReason::low_battery,
                   HelpReason::fault})
      if (o.reason == to_string(r)) return HelpRequest{r, o.x_m, o.y_m};
    throw std::runtime_error("unknown help reason '" + o.reason + "'");
  }
  if (o.type == "telemetry") {
    Telemetry t;
    t.x_m = o.x_m;
    t.y_m = o.y_m;
    t.yaw_rad = o.yaw_rad;
    t.mode = o.mode.empty() ? TeleopMode::autonomous : parse_mode(o.mode);
    bool found = false;
    for (int a = 0; a <= 6; ++a)
      if (o.activity == to_string(static_cast<RobotActivity>(a))) {
        t.activity = static_cast<RobotActivity>(a);
        found = true;
      }
    if (!found) throw std::runtime_error("unknown activity '" + o.activity + "'");
    t.coverage_percent = o.coverage_percent;
    t.battery_percent = o.battery_percent;
    t.battery_v = o.battery_v;
    return t;
  }
  throw std::runtime_error("unknown --type '" + o.type +
                           "' (drive, mode, position, hand_back, estop_release, ack, telemetry, "
                           "help_request)");
}

Direction parse_direction(const std::string& s) {
  if (s == "uplink") return Direction::uplink;
  if (s == "downlink") return Direction::downlink;
  throw std::runtime_error("unknown --direction '" + s + "' (uplink, downlink)");
}

void add_frame_options(CLI::App& cmd, FrameOptions& f) {
  cmd.add_option("--key", f.key_file, "link key file (mode 0600)")->required();
  cmd.add_option("--robot-id", f.robot_id, "robot id 0..255")->check(CLI::Range(0, 255));
  cmd.add_option("--mic-bytes", f.mic_bytes, "MIC length: 4 (LoRa), 8 (UDP), up to 16")
      ->check(CLI::Range(4, 16));
}

// `rb5 radio airtime`: time on air of one LoRa frame.
void add_airtime(CLI::App& radio) {
  auto lora_airtime = std::make_shared<LoraOptions>();
  auto payload = std::make_shared<int>(10);
  auto* airtime = radio.add_subcommand("airtime", "time on air of one LoRa frame [ms]");
  lora_airtime->add_to(*airtime);
  airtime->add_option("--payload", *payload, "payload bytes 0..255")
      ->check(CLI::Range(0, 255))
      ->required();
  airtime->callback([lora_airtime, payload] {
    std::printf("%.3f ms\n",
                airtime_ms(lora_airtime->params(), static_cast<std::size_t>(*payload)));
  });
}

// `rb5 radio frames`: size and time on air of every rb5 frame.
void add_frames(CLI::App& radio) {
  auto lora_frames = std::make_shared<LoraOptions>();
  auto duty = std::make_shared<double>(1.0);
  auto frames_mic = std::make_shared<std::size_t>(kLoraMicBytes);
  auto* frames = radio.add_subcommand("frames", "size and time on air of every rb5 frame");
  lora_frames->add_to(*frames);
  frames->add_option("--mic-bytes", *frames_mic, "MIC length: 4 (LoRa), 8 (UDP), up to 16")
      ->check(CLI::Range(4, 16));
  frames->add_option("--duty-cycle", *duty, "transmitter duty cycle 0..1")
      ->check(CLI::Range(1e-4, 1.0));
  frames->callback([lora_frames, duty, frames_mic] {
    const LoraParams p = lora_frames->params();
    std::printf("SF%d / %d kHz / CR %s, preamble %d, CRC %s\n", p.spreading_factor, p.bandwidth_khz,
                p.coding_rate_text().c_str(), p.preamble_symbols, p.crc_on ? "on" : "off");
    std::printf("%-14s %6s %10s %s\n", "frame", "bytes", "airtime_ms", "under 400 ms dwell");
    for (auto type :
         {MessageType::drive, MessageType::mode, MessageType::position, MessageType::hand_back,
          MessageType::estop_release, MessageType::ack, MessageType::telemetry,
          MessageType::help_request, MessageType::join_request, MessageType::join_accept,
          MessageType::rejoin, MessageType::map_tile, MessageType::path_preview}) {
      const std::size_t bytes = frame_size(type, *frames_mic);
      const double t = airtime_ms(p, bytes);
      std::printf("%-14s %6zu %10.3f %s\n", to_string(type), bytes, t,
                  t < kUs915DwellLimitMs ? "yes" : "NO");
    }
    TxPolicy policy;
    policy.duty_cycle = *duty;
    const LinkTiming timing = lora_link_timing(p, policy);
    std::printf("drive command interval %.1f ms (%.2f Hz), ack timeout %.1f ms\n",
                timing.drive_interval_s * 1000.0, 1.0 / timing.drive_interval_s,
                timing.ack_timeout_s * 1000.0);
  });
}

// `rb5 radio keygen`: a new random link key file.
void add_keygen(CLI::App& radio) {
  auto keygen_path = std::make_shared<std::string>();
  auto* keygen = radio.add_subcommand("keygen", "write a new random link key file (mode 0600)");
  keygen->add_option("--key", *keygen_path, "file to create (never overwritten)")->required();
  keygen->callback([keygen_path] {
    generate_key_file(*keygen_path);
    std::printf("wrote %s (mode 0600); copy it to the robot and the base station\n",
                keygen_path->c_str());
  });
}

// `rb5 radio encode`: an authenticated frame built and printed as hex.
void add_encode(CLI::App& radio) {
  auto enc_frame = std::make_shared<FrameOptions>();
  auto enc = std::make_shared<EncodeOptions>();
  auto enc_lora = std::make_shared<LoraOptions>();
  auto* encode = radio.add_subcommand("encode", "build an authenticated frame, print it as hex");
  add_frame_options(*encode, *enc_frame);
  enc_lora->add_to(*encode);
  encode
      ->add_option("--type", enc->type,
                   "drive, mode, position, hand_back, estop_release, ack, telemetry, help_request")
      ->required();
  encode->add_option("--counter", enc->counter, "full 32-bit frame counter");
  encode->add_option("--direction", enc_frame->direction, "uplink or downlink (acks only)");
  encode->add_option("--turn", enc->turn, "drive: -100..100 (> 0 right)");
  encode->add_option("--forward", enc->forward, "drive: -100..100");
  encode->add_option("--mode", enc->mode,
                     "mode/telemetry: autonomous, manual, hold, emergency_stop");
  encode->add_option("--x", enc->x_m, "position/telemetry/help: map x [m]");
  encode->add_option("--y", enc->y_m, "position/telemetry/help: map y [m]");
  encode->add_option("--yaw", enc->yaw_rad, "telemetry: map yaw [rad]");
  encode->add_option("--acked-counter", enc->counter_low, "ack: low 16 bits of the acked counter")
      ->check(CLI::Range(0, 65535));
  encode->add_option("--status", enc->status,
                     "ack: accepted, refused_estop_latched, refused_invalid");
  encode->add_option("--reason", enc->reason, "help: stuck, recovery_failed, low_battery, fault");
  encode->add_option("--activity", enc->activity, "telemetry: idle, exploring, ..., stuck, ...");
  encode->add_option("--coverage", enc->coverage_percent, "telemetry: 0..100 %");
  encode->add_option("--battery-percent", enc->battery_percent, "telemetry: 0..100");
  encode->add_option("--battery-v", enc->battery_v, "telemetry: volts");
  encode->callback([enc_frame, enc, enc_lora] {
    const Key128 key = load_key_file(enc_frame->key_file);
    const Message message = build_message(*enc);
    const auto natural = message_direction(message_type(message));
    Direction direction = natural.value_or(Direction::downlink);
    if (!enc_frame->direction.empty()) direction = parse_direction(enc_frame->direction);
    const auto frame = seal_frame(key, static_cast<std::uint8_t>(enc_frame->robot_id), direction,
                                  enc->counter, message, enc_frame->mic_bytes);
    std::printf("%s\n", to_hex(frame).c_str());
    std::fprintf(stderr, "%zu bytes, %.3f ms on air at SF%d/%d kHz: %s\n", frame.size(),
                 airtime_ms(enc_lora->params(), frame.size()), enc_lora->sf, enc_lora->bw_khz,
                 describe(message).c_str());
  });
}

// `rb5 radio decode`: a frame given as hex verified and printed.
void add_decode(CLI::App& radio) {
  auto dec_frame = std::make_shared<FrameOptions>();
  auto dec_hex = std::make_shared<std::string>();
  auto last_counter = std::make_shared<std::int64_t>(-1);
  auto* decode = radio.add_subcommand("decode", "verify and print a frame given as hex");
  add_frame_options(*decode, *dec_frame);
  decode->add_option("--direction", dec_frame->direction,
                     "uplink or downlink (default: as the header says)");
  decode->add_option("--last-counter", *last_counter,
                     "highest counter already accepted (rebuilds the counter's high bits)");
  decode->add_option("hex", *dec_hex, "the frame, hex digits")->required();
  decode->callback([dec_frame, dec_hex, last_counter] {
    const Key128 key = load_key_file(dec_frame->key_file);
    const auto bytes = from_hex(*dec_hex);
    if (!bytes) throw std::runtime_error("not a hex string (odd length or a non-hex character)");
    const HeaderResult header = parse_frame_header(*bytes, dec_frame->mic_bytes);
    if (!header.header) throw std::runtime_error("frame rejected (malformed): " + header.error);
    Direction direction = header.header->direction;
    if (!dec_frame->direction.empty()) direction = parse_direction(dec_frame->direction);
    // An inspection tool: no counter-gap limit (the link refuses jumps, decode shows them).
    FrameOpener opener(key, static_cast<std::uint8_t>(dec_frame->robot_id), direction,
                       dec_frame->mic_bytes, 0xFFFFFFFFu);
    if (*last_counter >= 0) {
      ReplayWindow w;
      w.any_accepted = true;
      w.highest = static_cast<std::uint32_t>(*last_counter);
      w.seen_mask = 1;
      opener.restore_window(w);
    }
    const OpenResult result = opener.open(*bytes);
    if (!result.frame)
      throw std::runtime_error(
          std::string("frame rejected (") + to_string(result.reason) + "): " + result.error +
          (result.reason == RejectReason::bad_mic && *last_counter < 0
               ? "; if the sender's counter is above 65535, pass --last-counter"
               : ""));
    const OpenedFrame& f = *result.frame;
    std::printf("ok: robot %u %s counter %u (%zu bytes): %s\n",
                static_cast<unsigned>(f.header.robot_id),
                f.header.direction == Direction::uplink ? "uplink" : "downlink", f.counter,
                bytes->size(), describe(f.message).c_str());
  });
}

}  // namespace

void add_radio_command(CLI::App& app) {
  auto* radio =
      app.add_subcommand("radio", "LoRa link tools: airtime, frames, keygen, encode, decode");
  radio->require_subcommand(1);
  add_airtime(*radio);
  add_frames(*radio);
  add_keygen(*radio);
  add_encode(*radio);
  add_decode(*radio);
}

}  // namespace rb5::cli
