#!/usr/bin/env bash
# The seed-to-seed scatter of `gpsatt paper`, from which tests/sim/test_cli_paper.cpp's bands
# come: N seeds (default 20), each entry's mean, standard deviation, extremes and verdicts.
# Reduced (the default): 3 h runs, 3 runs a campaign, a 1-day table survey, as the suite runs
# it; full: the paper's own lengths, 20 runs a campaign, as the slow label runs it.
#
#   tests/reference/paper_bands.sh [N] [OUT] [reduced|full]
# GPSATT: the binary (default build/release/gpsatt); a finished seed in OUT is not rerun.
set -euo pipefail
cd "$(dirname "$0")/../.."
n=${1:-20}
out=${2:-$(mktemp -d "${TMPDIR:-/tmp}/gpsatt-bands.XXXXXX")}
case ${3:-reduced} in
  reduced) length=(--runs 3 --duration-s 10800) ;;
  full) length=(--runs 20) ;;
  *) echo "paper_bands.sh: the third argument is reduced or full" >&2; exit 2 ;;
esac
for s in $(seq 1 "$n"); do
  [[ -s $out/s$s/paper.json ]] ||
    ${GPSATT:-build/release/gpsatt} paper --out "$out/s$s" "${length[@]}" --threads 2 -q --seed "$s" \
      > /dev/null
done
python3 - "$out" "$n" << 'PY'
import json, statistics, sys
out, n = sys.argv[1], int(sys.argv[2])
runs = [json.load(open(f"{out}/s{s}/paper.json")) for s in range(1, n + 1)]
print(f"# {n} seeds of gpsatt paper, {runs[0]['runs']} runs a campaign, duration {runs[0]['duration_s'] or 'the scenarios own'} ({out})")
print("table | entry | seed 1 | mean | sd | min | max | verdicts")
for t, table in enumerate(runs[0]["tables"]):
    for e, entry in enumerate(table["entries"]):
        xs = [r["tables"][t]["entries"][e]["ours"] for r in runs]
        vs = [r["tables"][t]["entries"][e]["verdict"] or "-" for r in runs]
        counts = ", ".join(f"{v} {vs.count(v)}" for v in sorted(set(vs)))
        print(f"{t} | {entry['quantity']} | {xs[0]:.6g} | {statistics.mean(xs):.6g} | "
              f"{statistics.stdev(xs):.3g} | {min(xs):.6g} | {max(xs):.6g} | {counts}")
PY
