#!/usr/bin/env bash
# Installs the Debian packages liotrack needs (idempotent; silent when everything is present).
# Uses sudo when not root. Usage: scripts/setup.sh [--check]  (--check: list missing, exit 1)
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev libceres-dev libtbb-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libspdlog-dev libfmt-dev libgeographiclib-dev robin-map-dev libcairo2-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libpcl-dev
  libroslz4-dev libbz2-dev python3-rosbag python3-sensor-msgs python3-nav-msgs python3-geometry-msgs
  python3-visualization-msgs python3-tf2-msgs
)
# Extra package groups, installed only when asked for by the scripts that need them.
#   viewer:  Node.js and npm, which bundle the report's 3D viewer (scripts/setup_viewer.sh);
#            Debian's packages only when `node` is missing (a Node.js from elsewhere brings its
#            own npm, and Debian's npm would conflict with it)
#   browser: the viewer's set plus Chromium for the report's browser test (ctest report.browser)
case "${LIOTRACK_SETUP_EXTRA:-}" in
  *browser*|*viewer*) command -v node >/dev/null || packages+=(nodejs npm) ;;
esac
case "${LIOTRACK_SETUP_EXTRA:-}" in
  *browser*) packages+=(chromium) ;;
esac

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
if [ "${1:-}" = "--check" ]; then
  printf 'missing: %s\n' "${missing[*]}"
  exit 1
fi

echo "liotrack setup: installing ${#missing[@]} Debian packages: ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "liotrack setup: need root or sudo to install packages" >&2; exit 1; }
  sudo_cmd=(sudo)
fi
export DEBIAN_FRONTEND=noninteractive
if ! "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" >/tmp/liotrack-apt.log 2>&1; then
  "${sudo_cmd[@]}" apt-get update -q >/tmp/liotrack-apt.log 2>&1
  "${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}" >>/tmp/liotrack-apt.log 2>&1 || {
    echo "liotrack setup: apt-get failed, see /tmp/liotrack-apt.log" >&2; tail -20 /tmp/liotrack-apt.log >&2; exit 1; }
fi
echo "liotrack setup: done" >&2
