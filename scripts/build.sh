#!/usr/bin/env bash
# Configures (first time only) and builds liotrack in Release into build/.
# Warnings are errors, as in CI. Extra arguments go to the first cmake configure.
# LIOTRACK_BUILD_TARGETS="a b" builds only those targets (default: everything).
# A unity build (8 files a batch: 0.57x the compile time, docs/benchmarks.md) unless
# LIOTRACK_UNITY=0; it applies when the build folder is first configured.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir="${LIOTRACK_BUILD_DIR:-build}"
if [ ! -f "$build_dir/build.ninja" ]; then
  mkdir -p "$build_dir"
  launcher=()
  command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
  unity=ON
  if [ "${LIOTRACK_UNITY:-1}" = 0 ]; then unity=OFF; fi
  cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLIOTRACK_WERROR=ON \
    -DCMAKE_UNITY_BUILD="$unity" -DCMAKE_UNITY_BUILD_BATCH_SIZE=8 \
    "${launcher[@]}" "$@" >"$build_dir/configure.log" 2>&1 || {
      cat "$build_dir/configure.log" >&2; exit 1; }
fi
targets=()
for t in ${LIOTRACK_BUILD_TARGETS:-}; do targets+=(--target "$t"); done
if [ -t 1 ]; then
  exec cmake --build "$build_dir" ${targets[@]+"${targets[@]}"}
fi
# In a pipe (CI): only warnings, errors and the final line, not one line per object file.
set +e
cmake --build "$build_dir" ${targets[@]+"${targets[@]}"} 2>&1 | grep -vE '^\[[0-9]+/[0-9]+\] (Building|Linking|Automatic|Generating)'
status=${PIPESTATUS[0]}
exit "$status"
