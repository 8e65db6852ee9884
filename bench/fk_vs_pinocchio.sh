#!/usr/bin/env bash
# Generated TA-40 FK against Pinocchio's C++ forwardKinematics on the same URDF, back to back.
#
#   bench/fk_vs_pinocchio.sh [ROUNDS] [MEASUREMENT_SECONDS]      (defaults: 3 rounds, 3 s)
#
# Each round runs the criterion FK bench (tests/benches/fk.rs: generated fk and fk_matrix, runtime DH loop, the
# `k` crate) and then Pinocchio (the script named by $PINOCCHIO_FK, which must be set; it
# installs the `pin` wheel into a venv on first use) and prints the ratio Pinocchio / generated.
# The machine is shared: the load average is printed with every round; compare rounds, not runs.
# Not part of CI.
set -eu
cd "$(dirname "$0")/.."
rounds=${1:-3}
secs=${2:-3}
pin=${PINOCCHIO_FK:?set PINOCCHIO_FK to the Pinocchio FK runner (runs forwardKinematics on a URDF)}
urdf=$PWD/urdf/ta40.urdf
export CARGO_INCREMENTAL=0
cargo bench -q -p ta40-tests --bench fk --no-run 2>/dev/null
# criterion's point estimate ("time: [low estimate high]", on the name's line or the next) in ns.
ns() {
  awk -v name="$1" '
    $1 == "ta40_fk/" name { want = 1 }
    want && /time:/ {
      gsub(/[\[\]]/, "")
      for (i = 1; i <= NF; i++) if ($i == "time:") { v = $(i + 3); u = $(i + 4) }
      if (u == "ps") v /= 1000; else if (u == "µs" || u == "us") v *= 1000; else if (u == "ms") v *= 1e6
      print v; exit
    }'
}
ratios=()
ratiosp=()
ratiosm=()
median() { printf '%s\n' "$@" | sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
for r in $(seq "$rounds"); do
  load=$(cut -d' ' -f1 /proc/loadavg)
  out=$(cargo bench -q -p ta40-tests --bench fk -- --warm-up-time 1 --measurement-time "$secs" 2>/dev/null)
  gen=$(ns generated <<<"$out")
  genp=$(ns generated_pinocchio_inputs <<<"$out")
  genm=$(ns generated_matrix <<<"$out")
  dh=$(ns runtime_dh_loop <<<"$out")
  kc=$(ns k_crate <<<"$out")
  p=$("$pin" "$urdf" tool0 3000000 | sed -n 's/^forwardKinematics: \([0-9.]*\) ns.*/\1/p')
  ratio=$(awk -v a="$p" -v b="$gen" 'BEGIN { printf "%.2f", a / b }')
  ratiop=$(awk -v a="$p" -v b="$genp" 'BEGIN { printf "%.2f", a / b }')
  ratiom=$(awk -v a="$p" -v b="$genm" 'BEGIN { printf "%.2f", a / b }')
  ratios+=("$ratio")
  ratiosp+=("$ratiop")
  ratiosm+=("$ratiom")
  printf 'round %d (load %s): generated %.1f ns (random q) / %.1f ns (Pinocchio'"'"'s q) / fk_matrix %.1f ns, runtime DH loop %.1f ns, k %.1f ns, Pinocchio %.1f ns -> Pinocchio/generated %s / %s / fk_matrix %s (goal >= 5)\n' \
    "$r" "$load" "$gen" "$genp" "$genm" "$dh" "$kc" "$p" "$ratio" "$ratiop" "$ratiom"
done
printf 'median Pinocchio/generated over %d rounds: %s (random q), %s (Pinocchio'"'"'s q), %s (fk_matrix, random q); load now %s\n' \
  "$rounds" "$(median "${ratios[@]}")" "$(median "${ratiosp[@]}")" "$(median "${ratiosm[@]}")" "$(cut -d' ' -f1 /proc/loadavg)"
