#!/usr/bin/env bash
# One sequential benchmark pass (the headline table of BENCHMARKS.md): every criterion
# bench, the branch-free C++ peer (benches/peer), the CLI's plantarflexion run, the rapier example and the Python benches, one
# after the other, with `uptime` before and after. Run it on an otherwise idle machine.
# Usage: benches/quiet_pass.sh [OUT_DIR]   (default: target/bench-pass)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-target/bench-pass}
mkdir -p "$out"
target="${CARGO_TARGET_DIR:-target}"
crit=(-- --warm-up-time 1 --measurement-time 3)
cargo build -q --release -p hill-cli
cargo build -q --release -p hill-rapier --example elbow
uptime | tee "$out/uptime.txt"
cargo bench -p hill-core --features parallel --bench simd "${crit[@]}" > "$out/simd.txt" 2>&1
benches/peer/run.sh 1000000 15 > "$out/peer.txt" 2>&1   # the branch-free C++ limit, same states
cargo bench -p hill-core --features parallel --bench core "${crit[@]}" > "$out/core.txt" 2>&1
cargo bench -p hill-core --bench jacobian "${crit[@]}" > "$out/jacobian.txt" 2>&1
cargo bench -p hill-io --bench energy "${crit[@]}" > "$out/energy.txt" 2>&1
for _ in 1 2 3; do
  /usr/bin/time -f "%e s wall %U s user" "$target/release/hill" plantarflexion --format csv -o /dev/null
done > "$out/plantarflexion.txt" 2>&1
for model in haeufle2014 previous; do "$target/release/examples/elbow" --model "$model"; done > "$out/rapier.txt"
.venv/bin/python benches/python_bench.py > "$out/python.txt" 2>&1
.venv/bin/python benches/mujoco_overhead.py 2000 > "$out/mujoco.txt" 2>&1
.venv/bin/python benches/mujoco_accuracy.py > "$out/mujoco_accuracy.txt" 2>&1   # not timed: errors per Euler step
.venv/bin/python benches/sweep_bench.py > "$out/sweep.txt" 2>&1
uptime | tee -a "$out/uptime.txt"
echo "results in $out/"
