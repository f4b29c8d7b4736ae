#!/usr/bin/env bash
# A bounded fuzz run, as a test: the target binary on a fresh working corpus seeded from the
# given folders (never written to), a fixed number of executions with a fixed seed; then every
# input in tests/fuzz/regressions/<target>/ (the crashes found so far) once.
#   run_fuzz.sh BINARY TARGET RUNS SEED_DIR...
set -euo pipefail
binary=$1 target=$2 runs=$3
shift 3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
here=$(cd "$(dirname "$0")" && pwd)
"$binary" -runs="$runs" -seed=1 -max_len=4096 -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$work/" "$work" "$@" 2>"$work/log" || { tail -50 "$work/log"; exit 1; }
grep -E "^Done|stat::number_of_executed_units" "$work/log" | tail -1 || true
regressions="$here/regressions/$target"
if [ -d "$regressions" ] && [ -n "$(ls -A "$regressions")" ]; then
  "$binary" "$regressions"/* 2>"$work/log" || { tail -50 "$work/log"; exit 1; }
  echo "$(ls "$regressions" | wc -l) regression inputs of $target pass"
fi
