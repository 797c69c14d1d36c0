#!/bin/bash
# `sting study --slurm` on a real one-node Slurm, started for this test:
#   bash tests/cluster/slurm_study.sh STING SOURCE_DIR
# As root, with Debian's slurm-wlm and munge: munged, slurmctld and slurmd
# run on their own socket, ports and folders (a slurm.conf in a temporary
# folder that SLURM_CONF names; nothing of the system's Slurm or munge is
# used or changed). Then, with examples/guide/lhs_radii.study.json (20 cases):
#  1. --slurm --shards 3 into a folder whose path holds a blank, a quote,
#     a '#' and a '$' (each of them special to sbatch or the shell): the merge job
#     completes, its results.csv equals a run on this machine byte for byte,
#     each job's log holds its table,
#     and each task ran its cases on the one CPU Slurm bound it to
#     (task/affinity; the shard's results.json says "jobs": 1).
#  2. The same submitted held: --resume --slurm is refused while its tasks
#     wait. Array task 2 is cancelled (the killed shard) and the rest
#     released: they finish, and the merge waits for ever
#     (DependencyNeverSatisfied). --resume --slurm cancels that merge,
#     submits shard 2 alone and a new
#     merge: results.csv equal again, shards 1 and 3 untouched, each case
#     once in cases.jsonl. A second --resume has nothing to submit.
# The daemons it started are stopped (by their PID files) at the end. Exit
# 77 (a skip) with the reason where Slurm cannot start here.
set -u
sting=$(readlink -f "$1")
study=$(readlink -f "$2")/examples/guide/lhs_radii.study.json
skip() { echo "skipped: $*"; exit 77; }
[ "$(id -u)" -eq 0 ] || skip "starting munged, slurmctld and slurmd needs root"
for c in munged slurmctld slurmd sbatch squeue scontrol scancel sinfo; do
  command -v "$c" > /dev/null || skip "$c is not installed (Debian packages slurm-wlm and munge)"
done

work=$(mktemp -d /tmp/sting-slurm-XXXXXX)
chmod 755 "$work"
mkdir -p "$work/munge" "$work/state" "$work/spool" "$work/log"
stop() {
  local pids=""
  for f in "$work/slurmd.pid" "$work/slurmctld.pid" "$work/munge/munged.pid"; do
    [ -s "$f" ] && pids="$pids $(cat "$f")"
  done
  [ -n "$pids" ] && kill $pids 2> /dev/null
  for _ in $(seq 50); do
    kill -0 $pids 2> /dev/null || break
    sleep 0.2
  done
  rm -rf "$work"
}
trap stop EXIT
logs() { for f in "$work"/log/*.log "$work"/munge/munged.log; do [ -f "$f" ] && { echo "== $f"; tail -n 15 "$f"; }; done; }
fail() { echo "FAILED: $*"; logs; exit 1; }

# munged, with its own key and socket.
dd if=/dev/urandom of="$work/munge/munge.key" bs=128 count=1 2> /dev/null
chmod 600 "$work/munge/munge.key"
munged --force --key-file="$work/munge/munge.key" --socket="$work/munge/munge.sock" \
  --pid-file="$work/munge/munged.pid" --log-file="$work/munge/munged.log" \
  --seed-file="$work/munge/munge.seed" || { logs; skip "munged did not start"; }

host=$(hostname -s)
port=$((20000 + RANDOM % 20000))
export SLURM_CONF=$work/slurm.conf
cat > "$SLURM_CONF" << EOF
ClusterName=stingtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$work/munge/munge.sock
StateSaveLocation=$work/state
SlurmdSpoolDir=$work/spool
SlurmctldPidFile=$work/slurmctld.pid
SlurmdPidFile=$work/slurmd.pid
SlurmctldLogFile=$work/log/slurmctld.log
SlurmdLogFile=$work/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
MpiDefault=none
ReturnToService=2
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=test Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
slurmctld -c -i || { logs; skip "slurmctld did not start"; }
slurmd -c || { logs; skip "slurmd did not start"; }
ready=""
for _ in $(seq 60); do
  [ "$(sinfo --noheader --format=%T 2> /dev/null)" = idle ] && { ready=1; break; }
  sleep 0.5
done
[ -n "$ready" ] || { logs; skip "the node did not come up idle in 30 s"; }
echo "Slurm $(sinfo --version | cut -d' ' -f2) is up: node $host, $(nproc) CPUs"

# The last submission's array and merge job ids in OUT/slurm/jobs.json.
job() { sed -n "s/.*\"$1\": \"\\([0-9]*\\)\".*/\\1/p" "$2/slurm/jobs.json" | tail -n 1; }
state() { scontrol show job "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }
# Until Slurm's queue holds none of the job's tasks (at most 180 s).
wait_gone() {
  for _ in $(seq 360); do
    [ -z "$(squeue --noheader --jobs="$1" 2> /dev/null)" ] && return 0
    sleep 0.5
  done
  fail "job $1 is still in the queue after 180 s: $(squeue --jobs="$1")"
}
same_results() { cmp "$work/local/results.csv" "$1/results.csv" || fail "$1/results.csv differs from the local run's"; }

"$sting" study "$study" --out "$work/local" --quiet || fail "the local run"

# 1. A submission that runs to the end.
out="$work/cluster runs/o'neil #1 \$x"
"$sting" study "$study" --slurm --shards 3 --out "$out" || fail "the submission"
array=$(job array "$out")
merge=$(job merge "$out")
[ -n "$array" ] && [ -n "$merge" ] || fail "no job ids in $out/slurm/jobs.json"
grep -q '^#SBATCH --array=1-3$' "$out/slurm/array.sbatch" || fail "array.sbatch has no --array=1-3"
wait_gone "$array"
wait_gone "$merge"
[ "$(state "$merge")" = COMPLETED ] || { cat "$out/slurm/merge.out"; fail "merge job $merge ended $(state "$merge")"; }
same_results "$out"
for log in shard-1 shard-2 shard-3 merge; do
  grep -q "^Study " "$out/slurm/$log.out" || fail "no table in the log $out/slurm/$log.out"
done
for k in 1 2 3; do
  grep -q '"jobs": 1,' "$out/shards/$k/results.json" || fail "shard $k did not run on the one CPU of its task"
done
echo "1. array $array and merge $merge: results.csv equal to the local run's"

# 2. A killed shard, then --resume --slurm.
out="$work/cluster runs/b"
"$sting" study "$study" --slurm --shards 3 --sbatch-arg=--hold --out "$out" --quiet || fail "the held submission"
array=$(job array "$out")
merge=$(job merge "$out")
"$sting" study "$study" --resume --slurm --out "$out" > "$work/early.txt" 2>&1
[ $? -eq 2 ] && grep -q "array job $array of the earlier submission is still in Slurm's queue" "$work/early.txt" ||
  { cat "$work/early.txt"; fail "a resume while the array waits was not refused"; }
scancel "${array}_2" || fail "scancel ${array}_2"
scontrol release "$array" "$merge" || fail "scontrol release $array $merge"
wait_gone "$array"
reason=""
for _ in $(seq 20); do
  reason=$(squeue --noheader --format=%r --jobs="$merge")
  [ "$reason" = DependencyNeverSatisfied ] && break
  sleep 0.5
done
[ "$reason" = DependencyNeverSatisfied ] || fail "merge job $merge waits for '$reason', not for the failed array"
[ ! -e "$out/results.csv" ] || fail "a merge ran although shard 2 was cancelled"
sums=$(cat "$out/shards/1/cases.jsonl" "$out/shards/3/cases.jsonl" | sha256sum)
"$sting" study "$study" --resume --slurm --sbatch-arg=--comment=resumed --out "$out" \
  > "$work/resume.txt" 2>&1 || { cat "$work/resume.txt"; fail "the resume"; }
grep -q "cancelled the earlier merge job $merge" "$work/resume.txt" || { cat "$work/resume.txt"; fail "merge $merge not cancelled"; }
[ "$(state "$merge")" = CANCELLED ] || fail "merge job $merge is $(state "$merge")"
grep -q '"tasks": "2"' "$out/slurm/jobs.json" || fail "the resume did not submit shard 2 alone"
array2=$(job array "$out")
merge2=$(job merge "$out")
wait_gone "$array2"
wait_gone "$merge2"
[ "$(state "$merge2")" = COMPLETED ] || fail "merge job $merge2 ended $(state "$merge2")"
same_results "$out"
[ "$(cat "$out/shards/1/cases.jsonl" "$out/shards/3/cases.jsonl" | sha256sum)" = "$sums" ] ||
  fail "shards 1 and 3 changed"
cases=$(grep -o '"case":[0-9]*' "$out/cases.jsonl" | sort | uniq | wc -l)
lines=$(grep -c . "$out/cases.jsonl")
[ "$cases" -eq 20 ] && [ "$lines" -eq 20 ] || fail "cases.jsonl holds $lines lines of $cases cases, not 20 of 20"
"$sting" study "$study" --resume --slurm --out "$out" | grep -q "nothing to submit" ||
  fail "a second resume submitted again"
echo "2. task ${array}_2 cancelled, merge $merge waited; the resume ran shard 2 (array $array2, merge $merge2):" \
  "results.csv equal, shards 1 and 3 untouched, 20 cases once each"
