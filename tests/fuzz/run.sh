#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for SECONDS (default
# 60) on a copy of its committed corpus; new crashers land in
# tests/fuzz/findings/. Usage: tests/fuzz/run.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds="${1:-60}"
cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSTING_FUZZ=ON -DSTING_SANITIZE=ON -DSTING_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-fuzz -j2 --target fuzz_problem_reader fuzz_units fuzz_csv fuzz_identify fuzz_study
mkdir -p tests/fuzz/findings
for target in problem_reader units csv identify study; do
  work="build-fuzz/corpus-${target}"
  mkdir -p "$work"
  cp tests/fuzz/corpus/${target}/* "$work/" 2>/dev/null || true
  echo "fuzzing ${target} for ${seconds} s"
  build-fuzz/tests/fuzz/fuzz_${target} -max_total_time="${seconds}" -max_len=4096 \
    -artifact_prefix=tests/fuzz/findings/${target}- "$work"
done
