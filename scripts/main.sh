#!/usr/bin/env bash
# The main job on a fresh Debian 12 machine: set up, build, and run a simulated exploration of the
# hallway-loop world (no hardware needed). Arguments go to `rb5 explore` (see `build/rb5 explore -h`).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
exec build/rb5 explore "$@"
