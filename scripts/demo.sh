#!/usr/bin/env bash
# The main job from a fresh Debian 12 machine: installs what is missing, builds in Release and
# runs `liotrack demo` (arguments are passed on; see `liotrack demo --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
LIOTRACK_SETUP_EXTRA="${LIOTRACK_SETUP_EXTRA:-} viewer" scripts/setup.sh  # + Node.js: the report's 3D viewer
# Only what the demo needs (the tests come with scripts/test.sh).
targets="liotrack"
command -v node >/dev/null && command -v npm >/dev/null && targets="$targets liotrack_viewer"
LIOTRACK_BUILD_TARGETS="$targets" scripts/build.sh
exec "${LIOTRACK_BUILD_DIR:-build}/apps/liotrack/liotrack" demo "$@"
