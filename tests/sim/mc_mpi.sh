#!/usr/bin/env bash
# mpirun -n 2 gpsatt mc gives the runs.csv, summary.json and failures.csv of gpsatt mc on
# threads (sim/campaign/README.md's cluster recipe, on one machine).
set -euo pipefail
gpsatt=$1
mpirun=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/c.yaml" <<'YAML'
name: mc_mpi
seed: 3
duration_s: 600
integrator: {method: exact}
spacecraft: {inertia_kgm2: !normal {mean: 200, std: 10}}
raw_attitude: {source: statistical, a_mp: 0.98, b_mp_deg: 0.0345, white_noise_std_deg: 0.1}
estimators:
  - {name: simple_kf, type: simple_kinematic, process_noise_std_deg: !uniform {min: 0.005, max: 0.02}}
  - {name: multipath_kf, type: multipath_kinematic, process_noise_std_deg: 0.015}
YAML
"$gpsatt" mc "$dir/c.yaml" --runs 9 --threads 2 -q --out "$dir/threads" >/dev/null
# As root (CI), OpenMPI must be told that it is allowed; --oversubscribe lets 2 ranks run
# on any machine. Under the sanitizer build, OpenMPI's own allocations (in its plugins,
# unloaded by MPI_Finalize, so no suppression can name them) are not reported as leaks; every
# other check stays on.
mpi_asan="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
ASAN_OPTIONS=$mpi_asan OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
  "$mpirun" -n 2 --oversubscribe "$gpsatt" mc "$dir/c.yaml" --runs 9 --threads 1 -q \
  --out "$dir/mpi" >/dev/null
for f in runs.csv summary.json failures.csv; do
  cmp "$dir/threads/$f" "$dir/mpi/$f"
done
grep -q '"mpi_ranks": 2' "$dir/mpi/timing.json"
# Without a seed in the scenario, rank 0 draws the master seed and every rank uses it: one
# seed in the journal, that of campaign.json, and a replayed run draws the values of its row.
sed -i '/^seed:/d' "$dir/c.yaml"
ASAN_OPTIONS=$mpi_asan OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 \
  "$mpirun" -n 2 --oversubscribe "$gpsatt" mc "$dir/c.yaml" --runs 4 --threads 1 -q \
  --out "$dir/free" >/dev/null
seeds=$(grep -o '"seed":[0-9]*' "$dir/free/runs.jsonl" | sort -u)
[ "$(echo "$seeds" | wc -l)" = 1 ]
grep -q "\"seed\": ${seeds#\"seed\":}," "$dir/free/campaign.json"
"$gpsatt" mc "$dir/free" --replay 1 >/dev/null
row=$(sed -n 3p "$dir/free/runs.csv" | cut -d, -f4)
grep -q "inertia_kgm2: $row\$" "$dir/free/runs/1/scenario.yaml"
echo "2 MPI ranks: runs.csv, summary.json, failures.csv identical to 2 threads; one drawn seed"
