#!/usr/bin/env bash
# emvlio sweep and the batch contract on the real binary (issue #18): a local sweep (-j 2) of
# ci_quad over two camera combinations x two seeds; every run's manifest lists its folder's
# files with sha256sum's checksums; the Slurm array script, run as Slurm would (each task with
# its SLURM_ARRAY_TASK_ID), gives the same runs; so does --server (jobs of an `emvlio serve`
# started here); --collect tabulates them; a run that fails leaves a manifest saying so and
# exits 1.
#   sweep_check.sh EMVLIO OUT
set -euo pipefail
emvlio=$1
out=$2
rm -rf "$out" && mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }

"$emvlio" sweep --scenario ci_quad --scenario-set duration_s=2 --cameras none,front+left --seeds 1..2 \
  -j 2 --out "$out/local" > "$out/local.txt" 2> "$out/local.err" || fail "local sweep exited $?: $(tail -3 "$out/local.err")"
cat "$out/local.txt"
grep -q '^| none | 2 / 2 | 0\.0' "$out/local.txt" || fail "no 'none' row with two runs"
grep -q '^| front+left | 2 / 2 | 0\.0' "$out/local.txt" || fail "no 'front+left' row with two runs"
[[ -f "$out/local/table.csv" ]] || fail "no table.csv"
for run in none_seed1 none_seed2 front+left_seed1 front+left_seed2; do
  dir="$out/local/runs/$run"
  manifest="$dir/manifest.json"
  grep -q '"status": "completed"' "$manifest" || fail "$run: not completed"
  listed=$(grep -c '"sha256"' "$manifest")
  present=$(find "$dir" -maxdepth 1 -type f ! -name manifest.json | wc -l)
  [[ "$listed" == "$present" ]] || fail "$run: manifest lists $listed files, the folder has $present"
  for f in trajectory.tum stats.json evaluation.json; do
    sum=$(sha256sum "$dir/$f" | cut -c1-64)
    grep -q "$sum" "$manifest" || fail "$run: $f's checksum is not in the manifest"
  done
done
# The seed reaches the simulator: two seeds, two different trajectories.
! cmp -s "$out/local/runs/none_seed1/trajectory.tum" "$out/local/runs/none_seed2/trajectory.tum" \
  || fail "seeds 1 and 2 gave the same trajectory"

"$emvlio" sweep --scenario ci_quad --scenario-set duration_s=2 --cameras none --seeds 1..2 --slurm \
  --out "$out/slurm" > /dev/null
grep -q '^#SBATCH --array=0-1$' "$out/slurm/sweep.sbatch" || fail "the array does not span the two runs"
for k in 0 1; do SLURM_ARRAY_TASK_ID=$k bash "$out/slurm/sweep.sbatch" > "$out/task$k.log" 2>&1 || fail "task $k failed"; done
"$emvlio" sweep --collect "$out/slurm" > "$out/slurm.txt" || fail "collect exited $?"
grep -q '^| none | 2 / 2 |' "$out/slurm.txt" || fail "the array's runs were not collected"
# The same seed through either path: the same trajectory.
cmp -s "$out/local/runs/none_seed1/trajectory.tum" "$out/slurm/runs/none_seed1/trajectory.tum" \
  || fail "the array task and the local run differ"

port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
"$emvlio" serve --port "$port" --data-dir "$out/server" --quiet > "$out/server.log" 2>&1 &
server=$!
trap 'kill $server 2> /dev/null || true' EXIT
for _ in $(seq 50); do curl -sf "http://127.0.0.1:$port/readyz" > /dev/null && break; sleep 0.2; done
"$emvlio" sweep --server "http://127.0.0.1:$port" --scenario ci_quad --scenario-set duration_s=2 --cameras none,front+left \
  --seeds 1..2 --out "$out/remote" > "$out/remote.txt" 2> "$out/remote.err" || fail "server sweep exited $?: $(tail -3 "$out/remote.err")"
grep -q '^| front+left | 2 / 2 |' "$out/remote.txt" || fail "the server's runs were not collected"
for run in none_seed1 front+left_seed2; do
  cmp -s "$out/local/runs/$run/trajectory.tum" "$out/remote/runs/$run/trajectory.tum" \
    || fail "$run: the server's job and the local run differ"
done
kill $server

set +e
"$emvlio" run --input "$out/nowhere" --out "$out/bad" --manifest "$out/bad.json" 2> /dev/null
rc=$?
set -e
[[ $rc == 1 ]] || fail "a run of a missing input exited $rc, not 1"
grep -q '"status": "failed"' "$out/bad.json" || fail "the failed run's manifest does not say failed"
grep -q '"exit_code": 1' "$out/bad.json" || fail "the failed run's manifest has no exit code 1"
echo "sweep check: ok"
