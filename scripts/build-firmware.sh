#!/usr/bin/env bash
# Cross-compiles the portable firmware core for the Teensy 4.0 (placeholder until the
# motor-controller issue lands).
set -euo pipefail
echo "firmware: not built yet"
