#!/usr/bin/env bash
# Generated FK against Pinocchio's C++ forwardKinematics on the same URDFs (the TA-40 and the
# UR5), back to back in every round.
#
#   bench/fk_vs_pinocchio.sh PINOCCHIO_TIMER [ROUNDS] [MEASUREMENT_SECONDS]   (defaults: 3 rounds, 2 s)
#   PINOCCHIO_FK=PINOCCHIO_TIMER bench/fk_vs_pinocchio.sh [ROUNDS] [MEASUREMENT_SECONDS]
#
# PINOCCHIO_TIMER is a program run as `PINOCCHIO_TIMER URDF FRAME CALLS` that times
# `pinocchio::forwardKinematics` in a loop writing `q[0] = 1e-3·(i mod 100)` before each call
# (the other q_i = 0.1·i) and prints a line `forwardKinematics: <ns> ns/call`.
#
# Each round runs the criterion FK bench (tests/benches/fk.rs, without plots: generated fk on
# random q and on the timer's q pattern, fk_matrix, the runtime DH loop, the `k` crate, and the
# UR5's fk on both patterns), then the timer on urdf/ta40.urdf and urdf/ur5.urdf, and prints the
# ratios Pinocchio / generated. The load average is printed with every round: the machine may
# be shared, so compare the ratios of one round, not figures of different runs. About a minute
# per round after the build. Not part of CI.
set -eu
if [ $# -gt 0 ] && [ -x "$1" ]; then
  pin=$1
  shift
else
  pin=${PINOCCHIO_FK:-}
fi
if [ -z "$pin" ] || [ ! -x "$pin" ]; then
  echo "usage: $0 PINOCCHIO_TIMER [ROUNDS] [MEASUREMENT_SECONDS] (or set PINOCCHIO_FK): an executable timer of pinocchio::forwardKinematics is needed" >&2
  exit 2
fi
cd "$(dirname "$0")/.."
rounds=${1:-3}
secs=${2:-2}
export CARGO_INCREMENTAL=0
cargo bench -q -p ta40-tests --bench fk --no-run 2>/dev/null
# criterion's point estimate ("time: [low estimate high]", on the id's line or the next) in ns.
ns() {
  awk -v id="$1" '
    $1 == id { want = 1 }
    want && /time:/ {
      gsub(/[\[\]]/, "")
      for (i = 1; i <= NF; i++) if ($i == "time:") { v = $(i + 3); u = $(i + 4) }
      if (u == "ps") v /= 1000; else if (u == "µs" || u == "us") v *= 1000; else if (u == "ms") v *= 1e6
      print v; exit
    }'
}
pinocchio() { "$pin" "$1" tool0 3000000 | sed -n 's/^forwardKinematics: \([0-9.]*\) ns.*/\1/p'; }
ratio() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.2f", a / b }'; }
median() { printf '%s\n' "$@" | sort -n | awk '{ a[NR] = $1 } END { print a[int((NR + 1) / 2)] }'; }
r_rand=() r_pin=() r_mat=() r_ur=() r_urp=()
for r in $(seq "$rounds"); do
  load=$(cut -d' ' -f1 /proc/loadavg)
  out=$(cargo bench -q -p ta40-tests --bench fk -- --noplot --warm-up-time 1 --measurement-time "$secs" 2>/dev/null)
  gen=$(ns ta40_fk/generated <<<"$out")
  genp=$(ns ta40_fk/generated_pinocchio_inputs <<<"$out")
  genm=$(ns ta40_fk/generated_matrix <<<"$out")
  dh=$(ns ta40_fk/runtime_dh_loop <<<"$out")
  kc=$(ns ta40_fk/k_crate <<<"$out")
  ur=$(ns ur5_fk/generated <<<"$out")
  urp=$(ns ur5_fk/generated_pinocchio_inputs <<<"$out")
  p=$(pinocchio "$PWD/urdf/ta40.urdf")
  pu=$(pinocchio "$PWD/urdf/ur5.urdf")
  r_rand+=("$(ratio "$p" "$gen")") r_pin+=("$(ratio "$p" "$genp")") r_mat+=("$(ratio "$p" "$genm")")
  r_ur+=("$(ratio "$pu" "$ur")") r_urp+=("$(ratio "$pu" "$urp")")
  printf 'round %d (load %s): TA-40 generated %.1f ns (random q) / %.1f ns (Pinocchio'"'"'s q) / fk_matrix %.1f ns, runtime DH loop %.1f ns, k %.1f ns, Pinocchio %.1f ns -> %s / %s / %s; UR5 generated %.1f / %.1f ns, Pinocchio %.1f ns -> %s / %s (goal >= 5)\n' \
    "$r" "$load" "$gen" "$genp" "$genm" "$dh" "$kc" "$p" "${r_rand[-1]}" "${r_pin[-1]}" "${r_mat[-1]}" \
    "$ur" "$urp" "$pu" "${r_ur[-1]}" "${r_urp[-1]}"
done
printf 'median Pinocchio/generated over %d rounds: TA-40 %s (random q), %s (Pinocchio'"'"'s q), %s (fk_matrix, random q); UR5 %s (random q), %s (Pinocchio'"'"'s q); load now %s\n' \
  "$rounds" "$(median "${r_rand[@]}")" "$(median "${r_pin[@]}")" "$(median "${r_mat[@]}")" \
  "$(median "${r_ur[@]}")" "$(median "${r_urp[@]}")" "$(cut -d' ' -f1 /proc/loadavg)"
