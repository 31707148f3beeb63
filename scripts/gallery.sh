#!/usr/bin/env bash
# Regenerates docs/gallery/ (figures of every built-in scenario) and docs/results.md (their
# metrics). Developer tool: run after a change that moves the results.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/build.sh >/dev/null
out=$(mktemp -d)
rm -rf docs/gallery && mkdir -p docs/gallery
for name in $(./build/fleetform list | awk '{print $1}'); do
  ./build/fleetform run "$name" -q -o "$out/$name"
  mkdir -p "docs/gallery/$name"
  cp "$out/$name"/plots/*.png "docs/gallery/$name/"
  cp "$out/$name/metrics.json" "docs/gallery/$name/"
done
/usr/bin/env python3 scripts/results_table.py docs/gallery > docs/results.md
rm -rf "$out"
echo "wrote docs/gallery and docs/results.md"
