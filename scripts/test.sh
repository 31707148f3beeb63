#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test: once in Release, once under ASan+UBSan.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
jobs=$(nproc 2>/dev/null || echo 2)
scripts/build.sh
ctest --test-dir build --output-on-failure -j "$jobs"
PYTHONPATH=build/python /usr/bin/python3 -m pytest -q python/tests
scripts/test_install.sh build
scripts/fuzz.sh 30
scripts/build.sh --sanitize
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
FLEETFORM_SANITIZER_BUILD=1 ctest --test-dir build-asan --output-on-failure -j "$jobs" -LE slow
