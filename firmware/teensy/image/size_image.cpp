// A bare-metal test image for the Cortex-M7 cross build: links the whole firmware core the way
// the sketch uses it, so arm-none-eabi-size reports what the core costs on the Teensy 4.0. The
// volatile "registers" stand for the UART, millis() and the PWM compare registers, so that the
// optimiser cannot drop any of it. Not for flashing (no vector table, no clock setup).
#include <cstdint>

#include "core/motor_controller.hpp"
#include "core/quadrature_decoder.hpp"
#include "core/status_led.hpp"

namespace {

volatile std::uint8_t g_uart_rx;
volatile std::uint8_t g_uart_rx_ready;
volatile std::uint8_t g_uart_tx;
volatile std::uint32_t g_millis;
volatile std::uint16_t g_adc_battery;
volatile std::uint8_t g_encoder_pins;
volatile std::uint16_t g_pwm[2 * rb5::motor::kDriverCount];
volatile bool g_led;

rb5::motor::MotorController g_core;
rb5::motor::QuadratureDecoder g_left;
rb5::motor::QuadratureDecoder g_right;

}  // namespace

int main() {
  std::uint32_t last_tick = 0;
  const std::uint8_t start_pins = g_encoder_pins;
  g_left.begin(start_pins & 1u, start_pins & 2u);
  g_right.begin(start_pins & 4u, start_pins & 8u);
  for (;;) {
    const std::uint8_t pins = g_encoder_pins;
    g_left.update(pins & 1u, pins & 2u);
    g_right.update(pins & 4u, pins & 8u);
    if (g_uart_rx_ready) {
      const std::uint8_t byte = g_uart_rx;
      g_core.receive(&byte, 1, g_millis);
    }
    const std::uint32_t now = g_millis;
    if (now - last_tick >= 10) {
      last_tick = now;
      rb5::motor::BoardInputs in;
      in.now_ms = now;
      in.encoder_left = g_left.count();
      in.encoder_right = g_right.count();
      in.battery_mv = static_cast<std::uint16_t>(g_adc_battery * 8u);
      g_core.step(in);
      const auto& pwm = g_core.outputs().pwm;
      for (int i = 0; i < rb5::motor::kDriverCount; ++i) {
        g_pwm[2 * i] = pwm[static_cast<unsigned>(i)].in1;
        g_pwm[2 * i + 1] = pwm[static_cast<unsigned>(i)].in2;
      }
      g_led = rb5::motor::status_led_on(now, g_core.mode());
      std::uint8_t out[64];
      const std::size_t n = g_core.read_tx(out, sizeof out);
      for (std::size_t i = 0; i < n; ++i) g_uart_tx = out[i];
    }
  }
}
