#!/usr/bin/env bash
# Instructions per MTC evaluation, counted by callgrind (stable on a noisy machine).
# Usage: benches/instructions.sh [N]   (default N = 100000)
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-100000}
cargo build -q --release -p hill-core --example instructions
bin=target/release/examples/instructions
count() {
  valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$1" "$2" 2>&1 |
    sed -n 's/.*Collected : \([0-9]*\).*/\1/p'
}
for mode in concentric eccentric previous; do
  base=$(count "$mode" 0)
  total=$(count "$mode" "$n")
  echo "$mode: $(( (total - base) / n )) instructions per evaluation"
done
