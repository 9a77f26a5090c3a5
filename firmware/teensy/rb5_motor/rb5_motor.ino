// rb5 motor controller, Teensy 4.0 (Teensyduino). A thin layer: pins, interrupts and timing
// here, everything else in the portable core (firmware/teensy/core, an Arduino library):
//   arduino-cli compile --fqbn teensy:avr:teensy40 --library firmware/teensy/core \
//     firmware/teensy/rb5_motor
#include <motor_controller.hpp>
#include <quadrature_decoder.hpp>

#include "pins.h"

#ifdef RB5_LINK_UART
#define RB5_LINK Serial1
#else
#define RB5_LINK Serial
#endif

namespace {

rb5::motor::MotorController core;
rb5::motor::QuadratureDecoder encoder_left;
rb5::motor::QuadratureDecoder encoder_right;
uint32_t last_tick_ms = 0;

void on_encoder_left() {
  encoder_left.update(digitalReadFast(rb5_pins::kEncoderLeftA),
                      digitalReadFast(rb5_pins::kEncoderLeftB));
}
void on_encoder_right() {
  encoder_right.update(digitalReadFast(rb5_pins::kEncoderRightA),
                       digitalReadFast(rb5_pins::kEncoderRightB));
}

uint16_t battery_mv() {
  const uint32_t adc = analogRead(rb5_pins::kBatteryAdc);  // 12 bit
  return static_cast<uint16_t>(adc * rb5_pins::kAdcReferenceMv / 4095u *
                               rb5_pins::kBatteryDividerRatioX1000 / 1000u);
}

void write_outputs(const rb5::motor::DriverPwm& pwm) {
  for (int i = 0; i < rb5::motor::kDriverCount; ++i) {
    analogWrite(rb5_pins::kDriverIn[i][0], pwm[i].in1);
    analogWrite(rb5_pins::kDriverIn[i][1], pwm[i].in2);
  }
}

}  // namespace

void setup() {
  analogWriteResolution(rb5_pins::kPwmResolutionBits);
  for (const auto& pins : rb5_pins::kDriverIn) {
    for (uint8_t pin : pins) {
      pinMode(pin, OUTPUT);
      analogWriteFrequency(pin, rb5_pins::kPwmFrequencyHz);
      analogWrite(pin, 0);  // both inputs low: coast
    }
  }
  for (uint8_t pin : {rb5_pins::kEncoderLeftA, rb5_pins::kEncoderLeftB, rb5_pins::kEncoderRightA,
                      rb5_pins::kEncoderRightB}) {
    pinMode(pin, INPUT_PULLUP);
  }
  attachInterrupt(digitalPinToInterrupt(rb5_pins::kEncoderLeftA), on_encoder_left, CHANGE);
  attachInterrupt(digitalPinToInterrupt(rb5_pins::kEncoderLeftB), on_encoder_left, CHANGE);
  attachInterrupt(digitalPinToInterrupt(rb5_pins::kEncoderRightA), on_encoder_right, CHANGE);
  attachInterrupt(digitalPinToInterrupt(rb5_pins::kEncoderRightB), on_encoder_right, CHANGE);
  analogReadResolution(12);
  pinMode(rb5_pins::kStatusLed, OUTPUT);
  RB5_LINK.begin(rb5_pins::kLinkBaud);
}

void loop() {
  uint8_t buffer[64];
  size_t n = 0;
  while (n < sizeof buffer && RB5_LINK.available() > 0) {
    buffer[n++] = static_cast<uint8_t>(RB5_LINK.read());
  }
  if (n > 0) core.receive(buffer, n, millis());

  const uint32_t now = millis();
  if (now - last_tick_ms < rb5_pins::kControlTickMs) return;
  last_tick_ms = now;

  rb5::motor::BoardInputs in;
  in.now_ms = now;
  noInterrupts();
  in.encoder_left = encoder_left.count();
  in.encoder_right = encoder_right.count();
  interrupts();
  in.battery_mv = battery_mv();
  core.step(in);
  write_outputs(core.outputs().pwm);

  const int room = RB5_LINK.availableForWrite();
  if (room > 0) {
    n = core.read_tx(buffer, static_cast<size_t>(room) < sizeof buffer ? room : sizeof buffer);
    RB5_LINK.write(buffer, n);
  }
  rb5::motor::Event event;
  while (core.pop_event(event)) {
  }  // the host reads STATUS; events are for the emulator's log
  digitalWriteFast(rb5_pins::kStatusLed, core.mode() == rb5::motor::Mode::kWatchdog);
}
