// Teensy 4.0 wiring of the rb5 motor controller: every pin in one place.
// Six DRV8871 drivers (IN1/IN2 each), drivers 0..2 = left set (front, middle, rear), 3..5 =
// right set, the order of rb5::motor::DriverPwm. Pins 0/1 stay free for Serial1 (Jetson UART).
#pragma once

#include <stdint.h>

namespace rb5_pins {

// {IN1, IN2} per driver; all PWM-capable (FlexPWM / QuadTimer) pins on the board's edge.
constexpr uint8_t kDriverIn[6][2] = {
    {2, 3},    // left front
    {4, 5},    // left middle
    {6, 9},    // left rear
    {7, 8},    // right front
    {10, 12},  // right middle
    {18, 19},  // right rear
};
constexpr uint32_t kPwmFrequencyHz = 20000;  // above hearing; DRV8871 takes up to 200 kHz
constexpr uint8_t kPwmResolutionBits = 12;   // matches rb5::motor::Limits::pwm_max = 4095

// Quadrature encoders, one per side (middle wheels), interrupt on every edge.
constexpr uint8_t kEncoderLeftA = 14;
constexpr uint8_t kEncoderLeftB = 15;
constexpr uint8_t kEncoderRightA = 16;
constexpr uint8_t kEncoderRightB = 17;

// Battery through a 100k / 10k divider into A7 (pin 21): 24 V LiFePO4 -> about 2.3 V.
constexpr uint8_t kBatteryAdc = 21;
constexpr uint32_t kBatteryDividerRatioX1000 = 11000;
constexpr uint32_t kAdcReferenceMv = 3300;

constexpr uint8_t kStatusLed = 13;  // lit while the watchdog holds the motors stopped

// The link to the Jetson: USB serial by default; define RB5_LINK_UART for Serial1 (pins 0/1).
constexpr uint32_t kLinkBaud = 115200;
constexpr uint32_t kControlTickMs = 10;

}  // namespace rb5_pins
