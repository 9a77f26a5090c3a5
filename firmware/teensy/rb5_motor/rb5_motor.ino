// rb5 motor controller, Teensy 4.0 (Teensyduino). A thin layer: pins, interrupts, timing and
// the hardware watchdog here, everything else in the portable core (firmware/teensy/core, an
// Arduino library). Build, compile-check against PJRC's core, flash: docs/motor-protocol.md,
// "Firmware" (with Teensyduino: arduino-cli compile --fqbn teensy:avr:teensy40 --library
// firmware/teensy/core firmware/teensy/rb5_motor).
#include <motor_controller.hpp>
#include <quadrature_decoder.hpp>
#include <status_led.hpp>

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
constexpr uint16_t kPwmFull = 1u << rb5_pins::kPwmResolutionBits;  // always high
/// What each driver pin was last set to, so that a pin changes mode (GPIO / PWM) only on a change.
uint16_t pin_level[rb5::motor::kDriverCount][2];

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

/// 0 and kPwmFull as GPIO levels (steady low / high: coast, brake, full drive); anything
/// between as PWM. The core's QuadTimer PWM (pins 10, 12, 18, 19) never reaches 100 %, and a
/// GPIO level has no edge at all.
void write_level(uint8_t pin, uint16_t level) {
  if (level == 0 || level >= kPwmFull) {
    digitalWriteFast(pin, level == 0 ? LOW : HIGH);  // data register first: no glitch
    pinMode(pin, OUTPUT);                            // pin mux to GPIO
  } else {
    analogWrite(pin, level);  // sets the pin mux to its PWM timer
  }
}

void write_outputs(const rb5::motor::DriverPwm& pwm) {
  for (int i = 0; i < rb5::motor::kDriverCount; ++i) {
    const uint16_t levels[2] = {pwm[i].in1, pwm[i].in2};
    for (int k = 0; k < 2; ++k) {
      if (levels[k] == pin_level[i][k]) continue;
      write_level(rb5_pins::kDriverIn[i][k], levels[k]);
      pin_level[i][k] = levels[k];
    }
  }
}

/// WDOG1 (i.MX RT1062 RM ch. 57; the registers PJRC's WDT_T4 library uses): a timeout resets
/// the chip. Every pin then returns to its reset state (input, high impedance), the DRV8871's
/// internal pull-downs take IN1/IN2 low: the motors coast and the drivers sleep.
void start_hardware_watchdog() {
  CCM_CCGR3 |= CCM_CCGR3_WDOG1(CCM_CCGR_ON);
  WDOG1_WMCR = 0;  // the power-down counter would reset the chip 16 s after boot
  // WDA and SRS are active low: leave them 1 (not asserted). WDE can be set only once.
  WDOG1_WCR =
      WDOG_WCR_WT(rb5_pins::kHardwareWatchdogWt) | WDOG_WCR_WDA | WDOG_WCR_SRS | WDOG_WCR_WDE;
}

void feed_hardware_watchdog() {
  WDOG1_WSR = 0x5555;
  WDOG1_WSR = 0xAAAA;
}

}  // namespace

void setup() {
  analogWriteResolution(rb5_pins::kPwmResolutionBits);
  // Every frequency before the first analogWrite: drivers share timers, and setting a timer's
  // frequency rescales the compare values already written on it.
  for (const auto& pins : rb5_pins::kDriverIn) {
    for (uint8_t pin : pins) analogWriteFrequency(pin, rb5_pins::kPwmFrequencyHz);
  }
  for (int i = 0; i < rb5::motor::kDriverCount; ++i) {
    for (int k = 0; k < 2; ++k) {
      write_level(rb5_pins::kDriverIn[i][k], 0);  // both inputs low: coast (idle)
      pin_level[i][k] = 0;
    }
  }
  for (uint8_t pin : {rb5_pins::kEncoderLeftA, rb5_pins::kEncoderLeftB, rb5_pins::kEncoderRightA,
                      rb5_pins::kEncoderRightB}) {
    pinMode(pin, INPUT_PULLUP);
  }
  delayMicroseconds(10);  // let the pull-ups settle before reading the levels
  encoder_left.begin(digitalReadFast(rb5_pins::kEncoderLeftA),
                     digitalReadFast(rb5_pins::kEncoderLeftB));
  encoder_right.begin(digitalReadFast(rb5_pins::kEncoderRightA),
                      digitalReadFast(rb5_pins::kEncoderRightB));
  attachInterrupt(digitalPinToInterrupt(rb5_pins::kEncoderLeftA), on_encoder_left, CHANGE);
  attachInterrupt(digitalPinToInterrupt(rb5_pins::kEncoderLeftB), on_encoder_left, CHANGE);
  attachInterrupt(digitalPinToInterrupt(rb5_pins::kEncoderRightA), on_encoder_right, CHANGE);
  attachInterrupt(digitalPinToInterrupt(rb5_pins::kEncoderRightB), on_encoder_right, CHANGE);
  analogReadResolution(12);
  pinMode(rb5_pins::kStatusLed, OUTPUT);
  RB5_LINK.begin(rb5_pins::kLinkBaud);
  start_hardware_watchdog();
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
  digitalWriteFast(rb5_pins::kStatusLed, rb5::motor::status_led_on(now, core.mode()));
  // Only a completed control step feeds the watchdog: a loop stuck anywhere (or a fault
  // handler spinning) stops feeding it, and the reset stops the motors.
  feed_hardware_watchdog();
}
