#!/usr/bin/env bash
# The whole test suite from a fresh Debian 12 machine: installs what is missing, builds in
# Release (warnings are errors) and runs every test with ctest. Extra arguments go to ctest
# (e.g. -R geometry).
set -euo pipefail
cd "$(dirname "$0")/.."
LIOTRACK_SETUP_EXTRA="${LIOTRACK_SETUP_EXTRA:-} browser" scripts/setup.sh  # + Chromium, Node.js: report.browser
scripts/build.sh
ctest --test-dir "${LIOTRACK_BUILD_DIR:-build}" --output-on-failure -j "$(nproc)" --timeout 900 "$@"
