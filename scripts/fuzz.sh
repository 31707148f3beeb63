#!/usr/bin/env bash
# Coverage-guided fuzzing of the scenario and study readers with libFuzzer (docs/testing.md,
# "Fuzzing"): builds the targets of fuzz/ into build-fuzz/ with clang (ASan + UBSan) and runs each
# for SECONDS (default 30) on a copy of its seed corpus in a temporary folder, so that the inputs it
# finds never land in the repository. Exits non-zero when any target crashes, leaks or times out;
# the reproducers are kept in build-fuzz/artifacts/ (run one again: build-fuzz/<target> <file>).
# Usage: scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
case "$seconds" in
  '' | *[!0-9]*) echo "usage: scripts/fuzz.sh [SECONDS]" >&2; exit 2 ;;
esac
root=$PWD
scripts/setup.sh
if [ ! -f build-fuzz/CMakeCache.txt ]; then
  CC=clang CXX=clang++ cmake -S fuzz -B build-fuzz -G Ninja >/dev/null
fi
cmake --build build-fuzz -j2

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
artifacts=$root/build-fuzz/artifacts
logs=$root/build-fuzz/logs
mkdir -p "$artifacts" "$logs"
export ASAN_OPTIONS=abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1

failed=()
for target in scenario study key_path; do
  corpus=$work/corpus/$target
  mkdir -p "$corpus"
  cp fuzz/corpus/$target/* "$corpus"/
  case $target in
    scenario) cp scenarios/*.yaml "$corpus"/ ;;
    study) cp studies/*.yaml "$corpus"/ ;;
  esac
  log=$logs/fuzz_$target.log
  echo "fuzz_$target: ${seconds} s (log: build-fuzz/logs/fuzz_$target.log)"
  # From the temporary folder: no relative file name a fuzzed input writes can reach the sources.
  status=0
  (cd "$work" && "$root/build-fuzz/fuzz_$target" "$corpus" -dict="$root/fuzz/yaml.dict" \
      -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
      -artifact_prefix="$artifacts/fuzz_$target-" -print_final_stats=1) >"$log" 2>&1 || status=$?
  grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -n 1 || true
  if [ "$status" -ne 0 ]; then
    failed+=("fuzz_$target")
    echo "fuzz_$target FAILED (exit $status):" >&2
    grep -E 'ERROR: |SUMMARY: |^    #[0-9]+ ' "$log" | head -n 30 >&2 || true
    grep -E 'Test unit written to' "$log" | sed 's/^.*Test unit written to /reproducer: /' >&2 || true
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: ${failed[*]} failed; reproduce with build-fuzz/<target> <reproducer>" >&2
  exit 1
fi
echo "fuzz: every target ran ${seconds} s without a crash"
