// Teensy 4.0 wiring of the rb5 motor controller: every pin and every wiring fact in one place.
// Six DRV8871 drivers (IN1/IN2 each), drivers 0..2 = left set (front, middle, rear), 3..5 =
// right set, the order of rb5::motor::DriverPwm. Pins 0/1 stay free for Serial1 (Jetson UART).
//
// Wiring convention (the firmware's boot defaults assume it; docs/motor-protocol.md, bring-up):
//  - All six motors are wired alike: the motor's red (+) lead to the driver's OUT1, black to
//    OUT2, so IN1 high / IN2 low turns the motor shaft the same way on every motor. The right set
//    is mounted mirrored, so on the right that same shaft direction drives the robot backwards:
//    the boot default invert_mask is 0x38 (drivers 3..5 reversed).
//  - Both encoders are wired alike (A to the lower pin number), so the mirrored right encoder
//    counts down when the robot drives forward: the boot default encoder_invert_mask is 0x02.
//  - A robot wired otherwise sends its masks in CONFIG (MotorLink always sends one).
//
// Encoder supply: the Teensy 4.0's pins are NOT 5 V tolerant. Supply the Hall encoders from
// 3.3 V (most Hall sensors run from 3 V), or put a level shifter (e.g. 74LVC245 at 3.3 V, or a
// resistor divider) between 5 V encoders and pins 14-17. The internal pull-ups (about 22 kOhm
// on the i.MX RT1062) are weak beside motor leads switching at 20 kHz: add 2.2-4.7 kOhm
// external pull-ups to 3.3 V and an RC filter at each pin (e.g. 1 kOhm + 1 nF = 1 us; the
// fastest edges are ~240 us apart: 6875 counts/m at 0.6 m/s is 4.1 k counts/s), and twist each
// encoder cable with its ground, away from the motor leads.
//
// DRV8871 has no fault output: STATUS fault bits 4/5 are unused (always 0).
#pragma once

#include <stdint.h>

namespace rb5_pins {

// {IN1, IN2} per driver; all PWM-capable pins. 2, 3, 4, 5, 6, 7, 8, 9 are FlexPWM; 10, 12, 18,
// 19 are QuadTimer. Levels 0 and full are written as plain GPIO levels (the sketch), because
// the core's QuadTimer PWM cannot reach 100 %.
constexpr uint8_t kDriverIn[6][2] = {
    {2, 3},    // left front
    {4, 5},    // left middle
    {6, 9},    // left rear
    {7, 8},    // right front
    {10, 12},  // right middle
    {18, 19},  // right rear
};
constexpr uint32_t kPwmFrequencyHz = 20000;  // above hearing; DRV8871 takes up to 200 kHz
constexpr uint8_t kPwmResolutionBits = 12;   // rb5::motor::Limits::pwm_full = 4096 = always high

// Quadrature encoders, one per side (middle wheels), interrupt on every edge; 3.3 V only (above).
constexpr uint8_t kEncoderLeftA = 14;
constexpr uint8_t kEncoderLeftB = 15;
constexpr uint8_t kEncoderRightA = 16;
constexpr uint8_t kEncoderRightB = 17;

// Battery through a 100k / 10k divider into A7 (pin 21): 24 V LiFePO4 -> about 2.3 V.
constexpr uint8_t kBatteryAdc = 21;
constexpr uint32_t kBatteryDividerRatioX1000 = 11000;
constexpr uint32_t kAdcReferenceMv = 3300;

// A 100 ms flash each second while the loop runs; 5 Hz while a drive command has expired; a
// steady LED (on or off) means the loop is not running.
constexpr uint8_t kStatusLed = 13;

// The link to the Jetson: USB serial by default; define RB5_LINK_UART for Serial1 (pins 0/1).
constexpr uint32_t kLinkBaud = 115200;
constexpr uint32_t kControlTickMs = 10;

// Hardware watchdog (WDOG1): resets the board when no control step completed for this long.
// WDOG1 counts in 0.5 s steps (WT field = 2 x seconds - 1); 0.5 s is its shortest timeout.
constexpr uint8_t kHardwareWatchdogWt = 0;  // 0.5 s

}  // namespace rb5_pins
