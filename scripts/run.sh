#!/usr/bin/env bash
# Installs what is missing, builds, and runs `fleetform run` (default: the paper's Fig. 6 scenario).
# Extra arguments go to `fleetform run`, e.g. scripts/run.sh paper-fig5b -o out/fig5b
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh fleetform_cli
./build/fleetform run "$@"
