#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — all benchmarks, then docs/performance.md from their results.
#   bench/run.sh            step costs (4 models x rect/disc x 1/2 threads), JCFpm peer,
#                           reference kernel (timing + bit-for-bit check), growth series
#   bench/run.sh --no-growth   the same without the growth series (minutes instead of an hour)
# Results: bench/results/ (not committed); run it on an otherwise idle machine.
# VGCM_BENCH_ROUNDS (default 3): rounds of the whole matrix.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
yade=${VGCM_BUILD_DIR:-$root/build}/bin/yade
res=bench/results
rm -rf "$res" && mkdir -p "$res"
growth=1
[[ "${1:-}" == "--no-growth" ]] && growth=0
rounds=${VGCM_BENCH_ROUNDS:-3}
# the host is shared and its speed drifts: every configuration runs once per round, round-robin,
# and the report keeps each configuration's fastest round (the least disturbed one)
exe=/tmp/vgcm_ref_kernel
g++ -O3 -march=native -fopenmp bench/ref/kernel.cpp -o $exe
"$yade" -n -x bench/ref/export_flat.py /tmp/vgcm_ref_bench.bin 300 2>&1 | grep '^export'
for r in $(seq 1 $rounds); do
  for t in 1 2; do
    for spec in rect disc; do
      for m in pcm-rigid rigid flexible pcm-flexible; do
        "$yade" -j $t -n -x bench/steps.py model=$m specimen=$spec out=$res/steps-$m-$spec-j$t-r$r.json 2>&1 | grep '^vgcm '
      done
    done
    "$yade" -j $t -n -x bench/jcfpm.py out=$res/jcfpm-j$t-r$r.json 2>&1 | grep '^jcfpm'
    # the flat-array reference kernel on the exported default flexible scene
    OMP_NUM_THREADS=$t $exe /tmp/vgcm_ref_bench.bin 200 9 | tee $res/ref-j$t-r$r.txt
  done
done
"$yade" -n -x bench/ref/check.py 2>&1 | grep '^check' | tee $res/ref-check.txt
if (( growth )); then
  "$yade" -j 1 -n -x bench/growth.py out=$res/growth.json 2>&1 | grep '^growth'
fi
/usr/bin/python3 bench/report.py "$res" docs/performance.md
