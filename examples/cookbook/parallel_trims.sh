#!/bin/sh
# Trim many problems at once with GNU parallel, one per core:
#   sh examples/cookbook/parallel_trims.sh [ALPHA_T [PROBLEM ...]]  (default 8 deg, problems/hirt_*.json)
# Prints each minimum margin, then the failed runs; exit 0 if none failed, else 1.
set -u
command -v parallel > /dev/null || { echo "this recipe needs GNU parallel (apt-get install parallel)" >&2; exit 77; }
sting=${STING:-build/sting}
alpha=${1:-8}
[ $# -gt 0 ] && shift
[ $# -gt 0 ] || set -- problems/hirt_*.json
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
log=$out/jobs.log

# --tag starts each output line with the problem; --keep-order keeps their order.
parallel --tag --keep-order --joblog "$log" "$sting" trim {} --target-alpha "$alpha" ::: "$@" | grep "min margin"
# The job log has a line per run; its 7th column is the exit status.
awk -F '\t' 'NR > 1 && $7 != 0 { print "exit " $7 ": " $9; n++ } END { exit n > 0 }' "$log"
