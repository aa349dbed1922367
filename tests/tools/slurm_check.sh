#!/usr/bin/env bash
# A sweep as a real Slurm job array (issue #18): munged, slurmctld and slurmd from Debian's
# munge and slurm-wlm, started on localhost in a scratch folder (own key, socket, ports and
# state; nothing of the system's), run the 6-task array `emvlio sweep --slurm` writes
# (ci_quad 2 s, cameras none and front, seeds 1..3) with `sbatch --wait`; then
# `emvlio sweep --collect` must find every run completed. Exit 77 (skipped) when the daemons
# are not installed or cannot start here; the daemons are stopped on any exit.
#   slurm_check.sh EMVLIO OUT
set -uo pipefail
emvlio=$1
out=$2
skip() { echo "SKIP: $*"; exit 77; }
fail() { echo "FAIL: $*" >&2; for f in "$out"/log/*.log; do echo "== $f"; tail -20 "$f"; done >&2; exit 1; }
for b in munged mungekey slurmctld slurmd sbatch sinfo; do
  command -v "$b" > /dev/null || [[ -x /usr/sbin/$b ]] || skip "$b not installed (scripts/install-deps --with-cluster)"
done
export PATH=$PATH:/usr/sbin
[[ $(id -u) == 0 ]] || skip "slurmd runs jobs as their submitter; this check starts it as root only"
rm -rf "$out" && mkdir -p "$out"/{state,spool,log,munge}
free_port() { python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
stop() {
  for p in "$out/slurmd.pid" "$out/slurmctld.pid" "$out/munge/munged.pid"; do
    [[ -f $p ]] && kill "$(cat "$p")" 2> /dev/null
  done
}
trap stop EXIT

mungekey --create --keyfile="$out/munge/munge.key" || skip "mungekey failed"
munged -f --key-file="$out/munge/munge.key" --socket="$out/munge/socket" --pid-file="$out/munge/munged.pid" \
  --log-file="$out/log/munged.log" --seed-file="$out/munge/seed" || skip "munged did not start"
cat > "$out/slurm.conf" << CONF
ClusterName=emvliotest
SlurmctldHost=localhost
AuthType=auth/munge
AuthInfo=socket=$out/munge/socket
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$(free_port)
SlurmdPort=$(free_port)
StateSaveLocation=$out/state
SlurmdSpoolDir=$out/spool
SlurmctldPidFile=$out/slurmctld.pid
SlurmdPidFile=$out/slurmd.pid
SlurmctldLogFile=$out/log/slurmctld.log
SlurmdLogFile=$out/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
NodeName=localhost CPUs=$(nproc) RealMemory=2000 State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=30 State=UP
CONF
export SLURM_CONF=$out/slurm.conf
slurmctld || skip "slurmctld did not start"
slurmd -N localhost || skip "slurmd did not start"
for _ in $(seq 50); do sinfo -h -o %t 2> /dev/null | grep -q idle && break; sleep 0.2; done
sinfo -h -o %t | grep -q idle || skip "the node did not come up: $(sinfo 2>&1 | tail -1)"

"$emvlio" sweep --scenario ci_quad --scenario-set duration_s=2 --cameras none,front --seeds 1..3 --slurm \
  --out "$out/sweep" || fail "sweep --slurm exited $?"
grep -q '^#SBATCH --array=0-5$' "$out/sweep/sweep.sbatch" || fail "not a 6-task array"
timeout 600 sbatch --wait "$out/sweep/sweep.sbatch" || fail "the array failed (sbatch --wait exited $?)"
"$emvlio" sweep --collect "$out/sweep" | tee "$out/table.txt" || fail "collect exited $?"
grep -q '^| none | 3 / 3 |' "$out/table.txt" || fail "not every 'none' run completed"
grep -q '^| front | 3 / 3 |' "$out/table.txt" || fail "not every 'front' run completed"
[[ $(ls "$out"/sweep/runs/task-*.log | wc -l) == 6 ]] || fail "Slurm did not run 6 tasks"
echo "slurm check: ok"
