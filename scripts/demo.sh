#!/usr/bin/env bash
# The main job from a fresh Debian 12 machine: installs what is missing, builds in Release and
# runs `liotrack demo` (arguments are passed on; see `liotrack demo --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
exec "${LIOTRACK_BUILD_DIR:-build}/apps/liotrack/liotrack" demo "$@"
