#!/bin/sh
# Gate a design on sting's exit status: sh examples/cookbook/ci_gate.sh [PROBLEM] [ALPHA_T]
# (default problems/hirt_composite.json at 8 deg). Validates the problem, trims
# it to the model angle and checks the stress; exits with sting's status.
# Outputs go to a temporary folder (a CI job would keep trim.json).
set -u
problem=${1:-problems/hirt_composite.json}
alpha=${2:-8}
sting=${STING:-build/sting}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

"$sting" check "$problem" > "$out/check.txt" || exit $?
"$sting" trim "$problem" --target-alpha "$alpha" --json "$out/trim.json" > "$out/trim.txt"
status=$?
grep "min margin" "$out/trim.txt"
echo "$problem at alpha_T = $alpha deg: exit $status"
exit "$status"
