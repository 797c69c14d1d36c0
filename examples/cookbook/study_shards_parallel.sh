#!/bin/sh
# A trade study's shards as separate processes under GNU parallel, then one
# merge, on this machine or on several that share the output folder:
#   sh examples/cookbook/study_shards_parallel.sh [STUDY [OUT [N [HOSTS]]]]
# (default examples/guide/lhs_radii.study.json, a new temporary folder, 4
# shards, HOSTS ":" = this machine; e.g. HOSTS=host1,host2 runs them over ssh,
# in the same working folder). Shard K goes to OUT/shards/K, GNU parallel's
# job log to OUT/shards/parallel.log, the merged results to OUT/results.csv.
# A shard that fails is named in the job log; running the script again with
# the same OUT goes on from the cases that are there.
set -eu
command -v parallel > /dev/null || { echo "this recipe needs GNU parallel (apt-get install parallel)" >&2; exit 77; }
sting=${STING:-build/sting}
study=${1:-examples/guide/lhs_radii.study.json}
out=${2:-$(mktemp -d)}
[ -n "$out" ] || out=$(mktemp -d)
n=${3:-4}
hosts=${4:-:}
mkdir -p "$out/shards"

# -q: each word as it is (a folder with spaces); --resume: a shard that
# stopped goes on; --joblog: one line per shard.
parallel -q -S "$hosts" --workdir . --joblog "$out/shards/parallel.log" \
  "$sting" study "$study" --out "$out/shards/{}" --shard "{}/$n" --resume --quiet ::: $(seq "$n") ||
  { echo "a shard failed; see $out/shards/parallel.log, then run this again with OUT $out" >&2; exit 1; }
"$sting" study "$study" --merge "$out"/shards/*/ --out "$out" --quiet
echo "merged: $out/results.csv"
