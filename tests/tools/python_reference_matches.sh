#!/usr/bin/env bash
# The Python reference (tools/python_reference) is the same model as quv-sim: a few seconds of
# the helix (with the paper's parameters and with the controller's model wrong, which tells the
# plant's parameters from the controller's) and of the depth steps (hover, descent, the thrust
# limit) flown by both give the same
# trajectory.csv within 1e-9 on the state and the reference and 1e-7 N (N m) on U. They differ by
# rounding only (numpy's sums, libm's powers): about 1e-14 m and 2e-10 N were measured.
# Skipped (status 77) when /usr/bin/python3 has no numpy.
set -euo pipefail
sim=$1
src=$2
python=${QUV_REFERENCE_PYTHON:-/usr/bin/python3}
if ! "$python" -c 'import numpy' 2>/dev/null; then
  echo "SKIP: $python cannot import numpy (apt-get install python3-numpy, or tools/setup.sh)"
  exit 77
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

for case in "helix 5 defaults.json" "helix 5 model_mismatch.json" "depth 12 defaults.json"; do
  read -r scenario duration params <<<"$case"
  dir="$work/$scenario-$params"
  "$sim" run --scenario "$scenario" --duration "$duration" --dt 0.01 --params "$src/tools/params/$params" \
    --no-plots --out "$dir/sim" >/dev/null
  "$python" "$src/tools/python_reference/run.py" --scenario "$scenario" --duration "$duration" --dt 0.01 \
    --params "$src/tools/params/$params" --out "$dir/py"
  echo "== $scenario, $duration s, $params: quv-sim against the Python reference"
  "$python" "$src/tests/tools/compare_trajectory_csv.py" "$dir/sim/trajectory.csv" "$dir/py/trajectory.csv" 1e-9 1e-7
done
