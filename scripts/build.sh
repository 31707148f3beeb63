#!/usr/bin/env bash
# Configures and builds fleetform into build/ (Release) or, with --sanitize, build-asan/
# (ASan + UBSan, no benchmarks). Further arguments name the targets to build (default: all).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
if [ "${1:-}" = "--sanitize" ]; then
  shift
  # Clang for the sanitizer build: it compiles ASan+UBSan about a third faster than GCC, and a
  # second compiler's warnings come for free.
  # A build-asan/ configured by another compiler (older checkouts used GCC) is started afresh:
  # CMake cannot change the compiler of a configured build folder.
  if [ -f build-asan/CMakeCache.txt ] && ! grep -q '^CMAKE_CXX_COMPILER:FILEPATH=.*clang++' build-asan/CMakeCache.txt; then
    rm -rf build-asan
  fi
  CC=clang CXX=clang++ cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g1" \
    -DFLEETFORM_SANITIZE=ON -DFLEETFORM_BUILD_BENCHMARKS=OFF >/dev/null
  dir=build-asan
else
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  dir=build
fi
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build "$dir" -j "$jobs" "${targets[@]}"
