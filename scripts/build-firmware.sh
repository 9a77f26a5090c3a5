#!/usr/bin/env bash
# Cross-compiles the portable motor firmware core for the Teensy 4.0 (i.MX RT1062, Cortex-M7)
# with Debian's arm-none-eabi-gcc, links a bare-metal test image through newlib-nano, and prints
# its code and RAM size. Usage: scripts/build-firmware.sh [OUTPUT_DIR] (default build-firmware/).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
out="${1:-$root/build-firmware}"
mkdir -p "$out"
src="$root/firmware/teensy"
cpu=(-mcpu=cortex-m7 -mthumb -mfloat-abi=hard -mfpu=fpv5-d16)
cxxflags=("${cpu[@]}" -std=c++17 -Os -fno-exceptions -fno-rtti -fno-threadsafe-statics
  -ffunction-sections -fdata-sections -Wall -Wextra -Wpedantic -Wshadow -Wdouble-promotion
  -Werror -I"$src")

objects=()
for f in "$src"/core/*.cpp "$src"/image/size_image.cpp; do
  o="$out/$(basename "${f%.cpp}").o"
  arm-none-eabi-g++ "${cxxflags[@]}" -c "$f" -o "$o"
  objects+=("$o")
done
# Linking through gcc, not g++: the core needs no libstdc++ runtime (no exceptions, no heap).
arm-none-eabi-gcc "${cpu[@]}" --specs=nano.specs --specs=nosys.specs -Wl,--gc-sections \
  -Wl,-Map="$out/rb5_motor_core.map" "${objects[@]}" -lm -o "$out/rb5_motor_core.elf"

echo "firmware: $out/rb5_motor_core.elf (core + newlib-nano startup)"
arm-none-eabi-size "$out/rb5_motor_core.elf"
# Berkeley format: code (flash) = text + data, RAM = data + bss.
arm-none-eabi-size "$out/rb5_motor_core.elf" | awk 'NR == 2 {
  printf "firmware: code %d bytes (flash, text+data), RAM %d bytes (data+bss)\n", $1 + $2, $2 + $3 }'
