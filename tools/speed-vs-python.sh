#!/usr/bin/env bash
# How much faster quv-sim flies the helix than the Python reference implementation of the same
# plant and law (tools/python_reference: numpy, a scalar loop, Python's csv module), both writing
# their trajectory.csv: 800 s at dt 0.01 s, control at 100 Hz, ideal actuators.
#
#   tools/speed-vs-python.sh [--repeat N] [--python-duration S] [--sim PATH] [--python PATH]
#
# quv-sim is timed N times (default 5) and Python once; quv-sim's figure is the median. The
# speedup is of CPU seconds (user + system): both are one thread, so on an idle machine that is
# their wall-clock time, and on a shared one (other builds running) it is what each cost, where
# the wall clock only says how busy the machine was. The wall-clock ratio is printed above it. --python-duration times Python on a shorter
# flight and scales it to 800 s; its cost per simulated second is constant (it does the same
# work every step, README "Speed"), but the full flight is the default. The last line is
#   speedup: 102x (quv-sim 0.13 s, python 13.3 s; CPU time, user + system)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
sim=$here/build/host/bin/quv-sim
python=/usr/bin/python3
repeat=5
duration=800
python_duration=$duration
while [ $# -gt 0 ]; do
  case $1 in
    --repeat) repeat=$2; shift 2 ;;
    --python-duration) python_duration=$2; shift 2 ;;
    --sim) sim=$2; shift 2 ;;
    --python) python=$2; shift 2 ;;
    *) echo "speed-vs-python.sh: error: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -x "$sim" ] || { echo "speed-vs-python.sh: error: no $sim (cmake --build --preset host)" >&2; exit 2; }
"$python" -c 'import numpy' 2>/dev/null || { echo "speed-vs-python.sh: error: $python cannot import numpy" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# "WALL CPU" seconds of one command, its output discarded.
timed() {
  local TIMEFORMAT='%R %U %S' t
  t=$( { time "$@" >/dev/null 2>&1; } 2>&1 ) || { echo "speed-vs-python.sh: error: failed: $*" >&2; exit 1; }
  awk '{ printf "%.3f %.3f\n", $1, $2 + $3 }' <<<"$t"
}

echo "load before: $(cut -d' ' -f1-3 /proc/loadavg) on $(nproc) cores"
sim_times=()
for ((i = 0; i < repeat; ++i)); do
  sim_times+=("$(timed "$sim" run --scenario helix --duration "$duration" --dt 0.01 --no-plots --out "$work/sim")")
  echo "quv-sim run, $duration s: ${sim_times[-1]% *} s wall, ${sim_times[-1]#* } s CPU"
done
py=$(timed "$python" "$here/tools/python_reference/run.py" --scenario helix --duration "$python_duration" --dt 0.01 \
  --out "$work/py")
echo "python run.py, $python_duration s: ${py% *} s wall, ${py#* } s CPU"
echo "rows: quv-sim $(($(wc -l <"$work/sim/trajectory.csv") - 1)), python $(($(wc -l <"$work/py/trajectory.csv") - 1))"
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"

printf '%s\n' "${sim_times[@]}" | awk -v pw="${py% *}" -v pc="${py#* }" -v scale="$duration / $python_duration" \
  -v d="$duration" -v pd="$python_duration" '
  { wall[NR] = $1; cpu[NR] = $2 }
  function median(a, n,   i, j, t) {
    for (i = 2; i <= n; ++i) for (j = i; j > 1 && a[j - 1] > a[j]; --j) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
    return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
  }
  END {
    split(scale, s, " / "); k = s[1] / s[2]
    sw = median(wall, NR); sc = median(cpu, NR)
    if (pd != d) printf "python scaled to %g s: x%g (its time per simulated second is constant)\n", d, k
    printf "wall clock: quv-sim %.3f s, python %.1f s: %.0fx\n", sw, pw * k, pw * k / sw
    printf "speedup: %.0fx (quv-sim %.2f s, python %.1f s; CPU time, user + system)\n", pc * k / sc, sc, pc * k
  }'
