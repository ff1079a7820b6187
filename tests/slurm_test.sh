#!/usr/bin/env bash
# uavsim sweep --engine=slurm against a real, single-node Slurm that this test starts on loopback: its own
# munged (own key and socket), slurmctld and slurmd (own config, ports, state and spool in a temporary
# directory), stopped at the end. The array's gathered results must equal, byte for byte, the same sweep
# run through GNU parallel; a failing task is reported like a failing local run.
# Skips (exit 77) without root or without Debian's slurmctld, slurmd, slurm-client and munge.
# Usage: slurm_test.sh BUILD/uavsim SOURCE_DIR
set -uo pipefail
uavsim=$(realpath "$1")
source_dir=$2
skip() { echo "SKIP: $*"; exit 77; }
((EUID == 0)) || skip "slurmd needs root to start job steps; run as root (CI does)"
for tool in munged slurmctld slurmd sbatch squeue sinfo scontrol; do
  command -v "$tool" >/dev/null || skip "$tool not found (Debian packages slurmctld slurmd slurm-client munge)"
done

work=$(mktemp -d /tmp/uavsim-slurm.XXXXXX)
chmod 755 "$work"  # munged wants its socket's directory searchable
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
stop() {
  SLURM_CONF=$work/slurm.conf scontrol shutdown >/dev/null 2>&1
  for pidfile in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    [[ -s $pidfile ]] || continue
    pid=$(cat "$pidfile")
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; kill "$pid" 2>/dev/null; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  rm -rf "$work"
}
trap stop EXIT

# Two free TCP ports on loopback.
read -r ctld_port slurmd_port < <(/usr/bin/python3 -c '
import socket
s = [socket.socket() for _ in range(2)]
for x in s: x.bind(("127.0.0.1", 0))
print(*[x.getsockname()[1] for x in s])')

mkdir -m 700 "$work/munge" "$work/state" "$work/spool"
chmod 711 "$work/munge"
head -c 1024 /dev/urandom >"$work/munge/munge.key"
chmod 400 "$work/munge/munge.key"
munged --force --socket="$work/munge/munge.sock" --key-file="$work/munge/munge.key" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" --seed-file="$work/munge/munged.seed" ||
  skip "munged does not start here: $(tail -3 "$work/munge/munged.log" 2>/dev/null)"

cat >"$work/slurm.conf" <<EOF
ClusterName=uavsimtest
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
AuthInfo=socket=$work/munge/munge.sock
CredType=cred/munge
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/slurmctld.log
SlurmdLogFile=$work/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=1,bf_interval=1
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
MailProg=/bin/true
NodeName=localhost NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=localhost Default=YES MaxTime=10 State=UP
EOF
export SLURM_CONF=$work/slurm.conf
slurmctld -i || skip "slurmctld does not start here: $(tail -3 "$work/slurmctld.log")"
slurmd -N localhost || skip "slurmd does not start here: $(tail -3 "$work/slurmd.log")"
for _ in $(seq 150); do
  [[ $(sinfo --noheader --format=%T 2>/dev/null) == idle ]] && break
  sleep 0.2
done
[[ $(sinfo --noheader --format=%T 2>/dev/null) == idle ]] ||
  skip "the test node did not become idle in 30 s: $(sinfo 2>&1 | tail -2); $(tail -3 "$work/slurmd.log")"

# The same sweep through Slurm and through GNU parallel: 6 runs, one failing case.
quick=(--training.episodes=500 --training.epsilon_hold=50 --training.epsilon_zero=400)
echo '<platform' >"$work/broken.xml"
sweep=(sweep "$source_dir/scenarios/paper-scenario2.ini" --vary revenue.w1=30,30000 --seeds=1-3 "${quick[@]}")
"$uavsim" "${sweep[@]}" --output="$work/local" --jobs=2 --quiet >/dev/null || fail "local sweep exited $?"

# Without --submit: the script is written, nothing runs.
"$uavsim" "${sweep[@]}" --output="$work/slurm" --engine=slurm --sbatch=--time=5 >"$work/out.txt" ||
  fail "writing slurm.sh exited $?"
grep -q "sbatch $work/slurm/slurm.sh" "$work/out.txt" || fail "no submit instructions: $(cat "$work/out.txt")"
grep -q '^#SBATCH --array=1-6$' "$work/slurm/slurm.sh" || fail "slurm.sh: no array of 6"
grep -q '^#SBATCH --time=5$' "$work/slurm/slurm.sh" || fail "slurm.sh: no --sbatch option"
[[ -e "$work/slurm/runs.csv" ]] && fail "slurm.sh without --submit gathered"
# Submitted by hand as a user would, then gathered.
job=$(sbatch --parsable "$work/slurm/slurm.sh") || fail "sbatch slurm.sh"
for _ in $(seq 600); do
  [[ -z $(squeue --noheader --jobs="$job" 2>/dev/null) ]] && break
  sleep 0.2
done
"$uavsim" "${sweep[@]}" --output="$work/slurm" --gather-only --quiet >/dev/null || fail "--gather-only after sbatch exited $?"
for f in runs.csv summary.csv; do
  cmp -s "$work/local/$f" "$work/slurm/$f" || fail "$f through Slurm differs from GNU parallel's"
done
[[ $(ls "$work"/slurm/slurm/*.out 2>/dev/null | wc -l) -eq 6 ]] || fail "expected 6 task logs in slurm/"

# --submit: waits for the array and gathers; the failing runs are reported, the sweep exits 1.
timeout 300 "$uavsim" "${sweep[@]}" --output="$work/submit" --engine=slurm --submit \
  --case good: --case broken:platform="$work/broken.xml" >/dev/null 2>"$work/err.txt"
status=$?
[[ $status -eq 1 ]] || fail "--submit with failing tasks exited $status, expected 1: $(cat "$work/err.txt")"
grep -q 'submitted Slurm job' "$work/err.txt" || fail "--submit: no job id reported"
[[ $(grep -c 'failed with exit status 2' "$work/err.txt") -eq 6 ]] || fail "--submit: failures: $(cat "$work/err.txt")"
grep -qF "platform = '$work/broken.xml': cannot load" "$work/err.txt" || fail "--submit: the run's error is missing"
[[ $(ls "$work"/submit/runs/good,*/seed-*/summary.json | wc -l) -eq 6 ]] || fail "--submit: the good runs are missing"

if ((failures)); then
  echo "$failures failure(s); slurmctld log:"
  tail -20 "$work/slurmctld.log"
  exit 1
fi
echo "all Slurm checks passed"
