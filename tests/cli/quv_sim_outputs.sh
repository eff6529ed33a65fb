#!/usr/bin/env bash
# A short run writes the documented files, and replaying its own inputs reproduces its trajectory.
set -euo pipefail
sim=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$sim" run --scenario aggressive --controller bsc --duration 20 --no-plots --out "$work/run" >/dev/null
head -1 "$work/run/trajectory.csv" | grep -q '^t,xi,eta,zeta,phi,theta,u,v,w,p,q,xi_d,eta_d,zeta_d,.*U1,U2,U3'
rows=$(($(wc -l <"$work/run/trajectory.csv") - 1))
[ "$rows" -eq 2001 ] || { echo "expected 2001 rows at 100 Hz over 20 s, got $rows"; exit 1; }
for key in scenario controller error_band_after_100s rms_after_100s eta_convergence_s phi_range theta_range peak_abs_U; do
  grep -q "\"$key\"" "$work/run/summary.json" || { echo "summary.json lacks $key"; exit 1; }
done

"$sim" run --scenario depth --duration 30 --no-plots --out "$work/depth" >/dev/null
grep -q '"settling_s"' "$work/depth/summary.json"

"$sim" compare --scenario helix --duration 150 --no-plots --out "$work/cmp" >/dev/null
grep -q '| quantity | nitsmc | bsc |' "$work/cmp/comparison.md"

# Replay the logged U (held over each 10 ms control period) from the logged initial state, at the
# plant step of the run: the open-loop plant must retrace the closed-loop trajectory.
awk -F, 'NR == 2 { printf "%s,%s,%s,%s,%s,%s,%s,%s,%s,%s", $2,$3,$4,$5,$6,$7,$8,$9,$10,$11 }' \
  "$work/run/trajectory.csv" >"$work/x0"
"$sim" replay --inputs "$work/run/trajectory.csv" --x0 "$(cat "$work/x0")" --dt 0.01 --out "$work/replay" >/dev/null
paste -d, "$work/run/trajectory.csv" "$work/replay/trajectory.csv" | awk -F, '
  NR > 1 { for (i = 2; i <= 11; ++i) { d = $i - $(i + 21); if (d < 0) d = -d; if (d > worst) worst = d } }
  END { printf "largest state difference closed-loop vs replay: %.3g\n", worst; exit !(worst < 1e-5) }'
echo "outputs ok"
