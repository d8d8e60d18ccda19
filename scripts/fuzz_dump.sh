#!/usr/bin/env bash
# Builds the libFuzzer harness of the LAMMPS dump reader with clang and runs it for FUZZ_SECONDS
# (default 300), as scripts/fuzz_csv.sh does for the CSV reader. Crashes are written to
# build-fuzz/dump-crash-*; rerun one with build-fuzz/fuzz_lammps_dump FILE.
set -euo pipefail
cd "$(dirname "$0")/.."
for p in clang libclang-rt-14-dev libeigen3-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || MISSING="${MISSING:-} $p"
done
if [ -n "${MISSING:-}" ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $MISSING >&2
fi
mkdir -p build-fuzz/dump-corpus
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -I. -I/usr/include/eigen3 \
  tests/fuzz_lammps_dump.cc dem/lammps_dump.cc -o build-fuzz/fuzz_lammps_dump
cp -n tests/data/fuzz_dump_seeds/* build-fuzz/dump-corpus/ 2>/dev/null || true
# -rss_limit_mb: an allocation the input cannot justify (a count of 1e12) must fail the run.
build-fuzz/fuzz_lammps_dump build-fuzz/dump-corpus -max_total_time="${FUZZ_SECONDS:-300}" -rss_limit_mb=512 \
  -artifact_prefix=build-fuzz/dump- -print_final_stats=1 2>&1 | tail -n 15
