#!/usr/bin/env bash
# The figures of docs/gallery.md: the (ω, μk22) period maps of the paper preset at
# ζ = 0.013 and 0.023, and the basins of the coexisting 1/1 and 2/2 motions at ω = 1.15.
# Usage: scripts/gallery.sh; outputs in out/gallery (GALLERY_OUT), the PNGs copied to
# docs/gallery. The grids are those of the committed figures (200², 150², 120²); on the 2
# busy shared cores the three runs took about 19, 7 and 4 minutes of wall time (13, 6 and
# 4 minutes of CPU time; BENCHMARKS.md).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${GALLERY_OUT:-out/gallery}
W=target/release/wheelrail
cargo build --release -q -p wheelrail-cli
mkdir -p "$OUT" docs/gallery
# Two-parameter curves (in mu_k22 and omega) at zeta = 0.013, overlaid on the first map
# (seconds): at omega = 1.09 two distinct 1/1 orbits exist; the one reached from rest at
# mu_k22 = 400 ends in a fold at 702.02, the one continued down from 1100 period-doubles at
# 720.05 (the lower edge of the 2/2 band). Curve 1 of the first run and curve 4 (that period
# doubling) of the second are drawn.
"$W" continue --method dp5 --param mu_k22 --from 400 --to 1400 --set zeta=0.013 --set omega=1.09 \
  --second omega --second-from 1.08 --second-to 1.15 --out "$OUT/continue_zeta0013"
"$W" continue --method dp5 --param mu_k22 --from 1100 --to 400 --set zeta=0.013 --set omega=1.09 \
  --set mu_k22=1100 --second omega --second-from 1.08 --second-to 1.15 \
  --out "$OUT/continue_zeta0013_down"
{
  head -1 "$OUT/continue_zeta0013/curves.csv"
  awk -F, 'NR > 1 && $1 == 1' "$OUT/continue_zeta0013/curves.csv"
  awk -F, 'BEGIN { OFS = "," } NR > 1 && $1 == 4 { $1 = 2; print }' "$OUT/continue_zeta0013_down/curves.csv"
} > "$OUT/curves_zeta0013.csv"
map() { # zeta name points [options]
  "$W" map --x "omega:1.08:1.15:$3" --y "mu_k22:100:1400:$3" --set "zeta=$1" --lyapunov \
    --plot --out "$OUT/$2" "${@:4}"
  cp "$OUT/$2/map.png" "docs/gallery/$2.png"
}
map 0.013 map_zeta0013 200 --curves "$OUT/curves_zeta0013.csv"
map 0.023 map_zeta0023 150
# Basins at ω = 1.15 over the wheelset's (x1, x1') with the bogie at rest, at phase τ.
"$W" basins --x x1:-1:1:120 --y v1:-1.5:1.5:120 --set omega=1.15 --plot \
  --out "$OUT/basins_w115"
cp "$OUT/basins_w115/basins.png" docs/gallery/basins_w115.png
# The 1/1 branch over omega with its two Neimark-Sacker points, over a follow-down sweep
# (DP5 reaches the 1/1 orbit from rest at omega = 1.15; seconds).
"$W" sweep --param omega --from 1.15 --to 1.08 --points 71 --follow down --method dp5 \
  --transient 300 --record 40 --out "$OUT/sweep_omega"
"$W" continue --param omega --from 1.15 --to 1.08 --method dp5 --plot \
  --overlay "$OUT/sweep_omega" --out "$OUT/continue_omega"
cp "$OUT/continue_omega/branch.png" docs/gallery/continue_omega.png
