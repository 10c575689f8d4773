#!/usr/bin/env bash
# Installs the 3D viewer's npm packages (exact versions of viewer/package-lock.json: three.js,
# esbuild, playwright-core for the browser test) and bundles viewer/src/ into one IIFE script.
# Usage: scripts/setup_viewer.sh [OUTPUT.js]   (default: viewer/dist/liotrack_viewer.js)
# Called by the build (viewer/CMakeLists.txt). Without node/npm, or when npm cannot install, it
# says so and exits 0 without writing the bundle: the C++ build goes on and reports have no
# viewer page (they say why).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
viewer="$root/viewer"
out="${1:-$viewer/dist/liotrack_viewer.js}"

if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "liotrack setup_viewer: node/npm not found; the report will have no 3D viewer" >&2
  exit 0
fi

# One install at a time per checkout (several build folders share viewer/node_modules).
lock="${TMPDIR:-/tmp}/liotrack-viewer-$(printf '%s' "$viewer" | md5sum | cut -c1-12).lock"
exec 9>"$lock"
flock 9

stamp="$viewer/node_modules/.liotrack-stamp"
want="$(cat "$viewer/package.json" "$viewer/package-lock.json" | md5sum | cut -c1-32)"
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$want" ]; then
  # --ignore-scripts: esbuild's binary comes as the optional package @esbuild/linux-x64; no
  # install script is needed (and none may download anything).
  if ! (cd "$viewer" && npm ci --no-audit --no-fund --ignore-scripts --loglevel=error) >&2; then
    echo "liotrack setup_viewer: npm ci failed; the report will have no 3D viewer" >&2
    exit 0
  fi
  printf '%s' "$want" >"$stamp"
fi

mkdir -p "$(dirname "$out")"
"$viewer/node_modules/.bin/esbuild" "$viewer/src/main.js" --bundle --format=iife --minify \
  --target=es2020 --legal-comments=eof --log-level=warning --outfile="$out.tmp"
mv "$out.tmp" "$out"
